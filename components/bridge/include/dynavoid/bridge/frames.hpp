// Frame conversions between PX4 (NED earth frame, FRD body frame) and dynavoid (ENU
// earth frame E, FLU body frame). This is the ONLY place in dynavoid that knows NED
// exists (DESIGN.md 2). All functions are pure and allocation-free.
//
//   earth vectors (position, velocity, acceleration, jerk):  (x, y, z)_ENU = (y, x, -z)_NED
//   body vectors (angular rates, body forces):               (x, y, z)_FLU = (x, -y, -z)_FRD
//   attitude: PX4's q rotates FRD body -> NED (Hamilton, w x y z); dynavoid's q rotates
//             FLU body -> ENU:  q_enu = q_NED->ENU (x) q_ned (x) q_FLU->FRD
//   yaw:      yaw_ned = pi/2 - yaw_enu   (yaw 0 in ENU faces east = yaw pi/2 in NED)
//
// Every conversion is its own inverse in form (the maps are involutions), so
// ned_to_enu(enu_to_ned(v)) == v bit for bit for vectors.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dynavoid::bridge::frames {

/// Earth-frame vector NED -> ENU: (y, x, -z).
inline Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
/// Earth-frame vector ENU -> NED: (y, x, -z).
inline Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
/// Body-frame vector FRD -> FLU: (x, -y, -z).
inline Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }
/// Body-frame vector FLU -> FRD: (x, -y, -z).
inline Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

/// PX4 float[3] <-> Eigen (no frame change).
inline Eigen::Vector3d to_vec(const std::array<float, 3>& a) {
  return {static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2])};
}
inline std::array<float, 3> to_array(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

/// Attitude FRD->NED (PX4) to FLU->ENU (dynavoid):
/// q_enu = q_NED->ENU (x) q_ned (x) q_FLU->FRD, with q_NED->ENU = (0, 1/sqrt2, 1/sqrt2, 0)
/// (pi about (1,1,0)/sqrt2) and q_FLU->FRD = (0, 1, 0, 0) (pi about x). Expanded:
/// q_enu = (w+z, x+y, x-y, w-z)/sqrt2 (up to the overall sign, which is the same rotation).
/// The result is normalised. A NaN input gives a NaN output.
Eigen::Quaterniond q_ned_frd_to_enu_flu(const Eigen::Quaterniond& q_ned);
/// Inverse of q_ned_frd_to_enu_flu (same closed form).
Eigen::Quaterniond q_enu_flu_to_ned_frd(const Eigen::Quaterniond& q_enu);
/// PX4 float[4] (w, x, y, z) <-> Eigen quaternion (no frame change).
inline Eigen::Quaterniond to_quat(const std::array<float, 4>& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}
inline std::array<float, 4> to_array(const Eigen::Quaterniond& q) {
  return {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
          static_cast<float>(q.z())};
}

/// Wraps an angle to [-pi, pi).
double wrap_pi(double a);
/// Yaw ENU (0 = east, counter-clockwise) -> yaw NED (0 = north, clockwise): pi/2 - yaw, wrapped.
double yaw_enu_to_ned(double yaw_enu);
/// Yaw NED -> ENU: pi/2 - yaw, wrapped.
double yaw_ned_to_enu(double yaw_ned);
/// Yaw (heading of the body x axis about +z) of a FLU->ENU attitude, rad in [-pi, pi).
double yaw_of(const Eigen::Quaterniond& q_enu_flu);

}  // namespace dynavoid::bridge::frames
