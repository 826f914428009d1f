// PX4 odometry (+ local-position acceleration) -> dynavoid VehicleState (frame E, ENU,
// body FLU, seconds). Pure functions, no allocation.
#pragma once

#include <optional>

#include "dynavoid/bridge/px4_types.hpp"
#include "dynavoid/common/types.hpp"

namespace dynavoid::bridge {

enum class OdometryReject : std::uint8_t {
  kNone = 0,
  kBadPosition,      ///< NaN/inf position
  kBadAttitude,      ///< NaN/inf or zero quaternion
  kBadVelocity,      ///< NaN/inf velocity
  kUnsupportedFrame, ///< pose_frame / velocity_frame unknown
};
const char* to_string(OdometryReject r);

struct OdometryResult {
  VehicleState state;
  OdometryReject reject = OdometryReject::kNone;
  bool ok() const { return reject == OdometryReject::kNone; }
};

/// Converts one VehicleOdometry into a VehicleState.
/// - stamp = timestamp_sample (us) * 1e-6 + offset_s (px4_time.hpp);
/// - p, v: NED -> ENU; a velocity in VELOCITY_FRAME_BODY_FRD is rotated to NED by q first;
///   POSE_FRAME_FRD (heading not aligned with north) is taken as NED: dynavoid only needs a
///   consistent local earth frame;
/// - q: FRD->NED -> FLU->ENU; omega: FRD -> FLU (NaN rates are replaced by 0);
/// - a: from `accel` (VehicleLocalPosition ax/ay/az, NED -> ENU) when given, finite and
///   within accel_max_age_s of the odometry sample; otherwise 0.
OdometryResult to_vehicle_state(const Px4Odometry& odom, const Px4LocalAcceleration* accel,
                                double offset_s, double accel_max_age_s);

}  // namespace dynavoid::bridge
