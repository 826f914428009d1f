// Constant-velocity Kalman filter of one obstacle (paper eq. 2-7).
// State x = [p v] (6D, frame E), observation x_t = [p^m_2, \hat{v}^m_2], H = I6.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

namespace dynavoid::perception {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

class ConstantVelocityKf {
 public:
  void init(const Vec6& x0, const Mat6& p0) {
    x_ = x0;
    p_ = p0;
  }

  /// Prediction over dt (s) with the control input a = a_{t-1} (m/s^2):
  ///   x^- = F x + B a           (eq. 2; the paper's a_{t-1} = 0 is the default)
  ///   P^- = F P F^T + Q         (eq. 3)
  /// with F = [I dt*I; 0 I], B = [dt^2/2 I; dt I] (eq. 7).
  void predict(double dt, const Mat6& q, const Eigen::Vector3d& a = Eigen::Vector3d::Zero()) {
    Mat6 f = Mat6::Identity();
    f.block<3, 3>(0, 3) = dt * Eigen::Matrix3d::Identity();
    x_ = f * x_;
    x_.head<3>() += 0.5 * dt * dt * a;
    x_.tail<3>() += dt * a;
    p_ = f * p_ * f.transpose() + q;
  }

  /// Correction with the observation z = [p v] (H = I6):
  ///   K = P^- H^T (H P^- H^T + R)^-1   (eq. 4)
  ///   P = (I - K H) P^-                (eq. 5; symmetrised against round-off)
  ///   x = x^- + K (z - H x^-)          (eq. 6, "found dynamic obstacle")
  /// Not calling update() after predict() is eq. 6's other branch (x = x^-, P = P^-).
  void update(const Vec6& z, const Mat6& r) {
    const Mat6 k = p_ * (p_ + r).inverse();
    x_ = x_ + k * (z - x_);
    p_ = (Mat6::Identity() - k) * p_;
    p_ = 0.5 * (p_ + p_.transpose()).eval();
  }

  /// Position-only correction (not part of eq. 2-7: H = [I3 0], R = r's position
  /// block), for a matched cluster that gives no velocity observation.
  void update_position(const Eigen::Vector3d& z, const Mat6& r) {
    const Eigen::Matrix3d s = p_.block<3, 3>(0, 0) + r.block<3, 3>(0, 0);
    const Eigen::Matrix<double, 6, 3> k = p_.block<6, 3>(0, 0) * s.inverse();
    x_ = x_ + k * (z - x_.head<3>());
    Mat6 h = Mat6::Zero();
    h.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity();
    p_ = (Mat6::Identity() - k * h.topRows<3>()) * p_;
    p_ = 0.5 * (p_ + p_.transpose()).eval();
  }

  /// Manoeuvre (not part of eq. 2-7): the state is uncertain again. P becomes p0,
  /// except that the position block keeps its own value when that is larger, so
  /// the next update follows the observation instead of the broken prediction.
  void reset_covariance(const Mat6& p0) {
    const Eigen::Matrix3d pp = p_.block<3, 3>(0, 0);
    p_ = p0;
    p_.block<3, 3>(0, 0) = pp + p0.block<3, 3>(0, 0);
  }

  const Vec6& x() const { return x_; }
  const Mat6& P() const { return p_; }
  Eigen::Vector3d position() const { return x_.head<3>(); }
  Eigen::Vector3d velocity() const { return x_.tail<3>(); }

 private:
  Vec6 x_ = Vec6::Zero();
  Mat6 p_ = Mat6::Identity();
};

}  // namespace dynavoid::perception
