// ENU/FLU <-> NED/FRD conversions used at the PX4 boundary (DESIGN.md 2, 4). The sim
// works in E = ENU with body FLU; PX4 speaks NED with body FRD. These are the only
// conversions in the simulator and they are unit-tested.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dynavoid::sim::frames {

/// A vector in ENU to NED (positions, velocities, accelerations): (y, x, -z).
inline Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
/// NED to ENU: the same swap (the map is its own inverse).
inline Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
/// A body vector in FLU to FRD (rates, body forces): (x, -y, -z).
inline Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }
/// FRD to FLU: the same map.
inline Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

/// Rotation matrix mapping ENU coordinates to NED coordinates (symmetric, own inverse).
inline Eigen::Matrix3d R_ned_enu() {
  Eigen::Matrix3d m;
  m << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return m;
}
/// Rotation matrix mapping FRD coordinates to FLU coordinates (own inverse).
inline Eigen::Matrix3d R_flu_frd() { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

/// Attitude body FLU -> ENU to attitude body FRD -> NED: q_ned_frd = R_ned_enu q R_flu_frd.
inline Eigen::Quaterniond q_enu_flu_to_ned_frd(const Eigen::Quaterniond& q_enu_flu) {
  Eigen::Quaterniond q(Eigen::Matrix3d(R_ned_enu() * q_enu_flu.toRotationMatrix() * R_flu_frd()));
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // canonical sign
  return q;
}
/// Attitude body FRD -> NED to body FLU -> ENU.
inline Eigen::Quaterniond q_ned_frd_to_enu_flu(const Eigen::Quaterniond& q_ned_frd) {
  Eigen::Quaterniond q(Eigen::Matrix3d(R_ned_enu() * q_ned_frd.toRotationMatrix() * R_flu_frd()));
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

/// Wraps an angle to (-pi, pi].
inline double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}
/// Heading ENU (0 = +x east, CCW) to NED (0 = north, CW): pi/2 - yaw_enu, wrapped.
inline double yaw_enu_to_ned(double yaw_enu) { return wrap_pi(M_PI / 2 - yaw_enu); }
/// Heading NED to ENU: pi/2 - yaw_ned, wrapped.
inline double yaw_ned_to_enu(double yaw_ned) { return wrap_pi(M_PI / 2 - yaw_ned); }

}  // namespace dynavoid::sim::frames
