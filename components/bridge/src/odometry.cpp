#include "dynavoid/bridge/odometry.hpp"

#include <cmath>

#include "dynavoid/bridge/frames.hpp"
#include "dynavoid/bridge/px4_time.hpp"

namespace dynavoid::bridge {

const char* to_string(OdometryReject r) {
  switch (r) {
    case OdometryReject::kNone: return "ok";
    case OdometryReject::kBadPosition: return "position not finite";
    case OdometryReject::kBadAttitude: return "attitude quaternion not finite or zero";
    case OdometryReject::kBadVelocity: return "velocity not finite";
    case OdometryReject::kUnsupportedFrame: return "unsupported pose_frame or velocity_frame";
  }
  return "?";
}

OdometryResult to_vehicle_state(const Px4Odometry& odom, const Px4LocalAcceleration* accel,
                                double offset_s, double accel_max_age_s) {
  OdometryResult r;
  const Eigen::Vector3d p_ned = frames::to_vec(odom.position);
  const Eigen::Quaterniond q_ned = frames::to_quat(odom.q);
  const Eigen::Vector3d v_raw = frames::to_vec(odom.velocity);
  if (odom.pose_frame != Px4Odometry::kPoseFrameNed && odom.pose_frame != Px4Odometry::kPoseFrameFrd) {
    r.reject = OdometryReject::kUnsupportedFrame;
    return r;
  }
  if (!p_ned.allFinite()) {
    r.reject = OdometryReject::kBadPosition;
    return r;
  }
  const double qn = q_ned.norm();
  if (!q_ned.coeffs().allFinite() || qn < 1e-6) {
    r.reject = OdometryReject::kBadAttitude;
    return r;
  }
  if (!v_raw.allFinite()) {
    r.reject = OdometryReject::kBadVelocity;
    return r;
  }
  const Eigen::Quaterniond q_unit(q_ned.coeffs() / qn);
  Eigen::Vector3d v_ned;
  switch (odom.velocity_frame) {
    case Px4Odometry::kVelocityFrameNed:
    case Px4Odometry::kVelocityFrameFrd:
      v_ned = v_raw;
      break;
    case Px4Odometry::kVelocityFrameBodyFrd:
      v_ned = q_unit * v_raw;
      break;
    default:
      r.reject = OdometryReject::kUnsupportedFrame;
      return r;
  }
  VehicleState& s = r.state;
  s.stamp = px4_us_to_time(odom.timestamp_sample, offset_s);
  s.p = frames::ned_to_enu(p_ned);
  s.v = frames::ned_to_enu(v_ned);
  s.q = frames::q_ned_frd_to_enu_flu(q_unit);
  const Eigen::Vector3d w_frd = frames::to_vec(odom.angular_velocity);
  s.omega = w_frd.allFinite() ? frames::frd_to_flu(w_frd) : Eigen::Vector3d::Zero();
  s.a.setZero();
  if (accel) {
    const Eigen::Vector3d a_ned = frames::to_vec(accel->a);
    const double age = std::abs(static_cast<double>(accel->timestamp_sample) -
                                static_cast<double>(odom.timestamp_sample)) * 1e-6;
    if (a_ned.allFinite() && age <= accel_max_age_s) s.a = frames::ned_to_enu(a_ned);
  }
  return r;
}

}  // namespace dynavoid::bridge
