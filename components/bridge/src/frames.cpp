#include "dynavoid/bridge/frames.hpp"

#include <cmath>
#include <numbers>

namespace dynavoid::bridge::frames {

namespace {
constexpr double kInvSqrt2 = 0.70710678118654752440;  // 1/sqrt(2)

// Both directions have the same closed form: the two fixed rotations are involutions.
Eigen::Quaterniond swap_convention(const Eigen::Quaterniond& q) {
  Eigen::Quaterniond r(kInvSqrt2 * (q.w() + q.z()), kInvSqrt2 * (q.x() + q.y()),
                       kInvSqrt2 * (q.x() - q.y()), kInvSqrt2 * (q.w() - q.z()));
  const double n = r.norm();
  if (n > 0 && std::isfinite(n)) r.coeffs() /= n;
  return r;
}
}  // namespace

Eigen::Quaterniond q_ned_frd_to_enu_flu(const Eigen::Quaterniond& q_ned) {
  return swap_convention(q_ned);
}

Eigen::Quaterniond q_enu_flu_to_ned_frd(const Eigen::Quaterniond& q_enu) {
  return swap_convention(q_enu);
}

double wrap_pi(double a) {
  constexpr double kPi = std::numbers::pi;
  if (a >= -kPi && a < kPi) return a;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

double yaw_enu_to_ned(double yaw_enu) { return wrap_pi(std::numbers::pi / 2.0 - yaw_enu); }
double yaw_ned_to_enu(double yaw_ned) { return wrap_pi(std::numbers::pi / 2.0 - yaw_ned); }

double yaw_of(const Eigen::Quaterniond& q) {
  // Heading of the rotated body x axis projected on the horizontal plane.
  const double siny = 2.0 * (q.w() * q.z() + q.x() * q.y());
  const double cosy = 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z());
  return wrap_pi(std::atan2(siny, cosy));
}

}  // namespace dynavoid::bridge::frames
