// Parameters of dynavoid-bridge (config/bridge.yaml). One struct, in-class defaults
// (the paper's Table 2 where it has the value), validate() names the failing key.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "dynavoid/runtime/config.hpp"

namespace dynavoid::bridge {

enum class YawMode : std::uint8_t {
  kFixed,     ///< hold yaw_fixed (or the yaw at the first odometry when yaw_fixed is NaN)
  kVelocity,  ///< face the horizontal velocity when faster than yaw_velocity_threshold, else hold
};

enum class TimeSync : std::uint8_t {
  kNone,      ///< PX4 stamps are already on the dynavoid clock (sim clock or uXRCE-DDS time sync)
  kEstimate,  ///< estimate the offset from arrival times (Px4ClockOffset)
};

struct BridgeParams {
  /// Topic namespace: "" -> rt/fmu/..., "uav1" -> rt/uav1/fmu/... (letters, digits, _ and /).
  std::string ns = "";                       // YAML key: namespace
  /// Rate of TrajectorySetpoint while streaming, Hz.
  double setpoint_rate_hz = 50.0;
  /// Rate of the OffboardControlMode heartbeat, Hz (PX4 needs > 2 Hz; dynavoid requires >= 10).
  double offboard_rate_hz = 20.0;
  /// Heartbeat streamed for at least this long before offboard is requested / accepted, s.
  double warmup_s = 1.0;
  /// Send the offboard-mode (176) and arm (400) commands ourselves. Off by default: on
  /// real hardware an operator arms and switches to offboard.
  bool auto_arm = false;
  /// Bounded retries of a rejected or unacknowledged command (after the first attempt).
  int command_retries = 3;
  /// Time to wait for a VehicleCommandAck before retrying, s.
  double ack_timeout_s = 0.5;
  /// t_ct: fixed controller delay (paper eq. 9, Table 2): setpoints are sampled at now + t_ct, s.
  double t_ct = 0.01;
  /// A trajectory older than this (since it arrived) makes the bridge brake to a hover, s.
  double trajectory_timeout_s = 0.3;
  /// Odometry older than this stops all streaming (PX4's offboard-loss failsafe takes over), s.
  double odometry_timeout_s = 0.5;
  /// Braking deceleration on a stale trajectory, m/s^2 (paper Table 2 a_max).
  double a_max = 6.0;
  /// Yaw setpoint mode: "fixed" | "velocity".
  YawMode yaw_mode = YawMode::kVelocity;
  /// Yaw held in fixed mode, rad, ENU (0 = east). NaN = the yaw at the first odometry
  /// (YAML: yaw_fixed: start).
  double yaw_fixed = std::numeric_limits<double>::quiet_NaN();
  /// Horizontal speed above which velocity mode turns to face the motion, m/s.
  double yaw_velocity_threshold = 0.5;
  /// Yaw rate limit of the setpoint, rad/s. Below the paper's omega_max (1.5 rad/s, the
  /// egomotion gate) with room for the controller's overshoot, so that perception keeps
  /// accepting clouds while the vehicle turns (at 1.5, crossing-20 had up to half of
  /// its clouds gated).
  double max_yaw_rate = 1.2;
  /// Use VehicleLocalPosition ax/ay/az as VehicleState.a when newer than accel_max_age_s.
  bool use_local_position_accel = true;
  double accel_max_age_s = 0.1;
  /// Time base of PX4 stamps: "none" (offset 0) | "estimate".
  TimeSync time_sync = TimeSync::kNone;
  /// MAVLink ids put in VehicleCommand.
  std::uint32_t target_system = 1;
  std::uint32_t target_component = 1;
  std::uint32_t source_system = 1;
  std::uint32_t source_component = 1;

  /// nullopt when valid, else {key, reason}.
  runtime::Validation validate() const;
};

/// Reads every key of BridgeParams from r (unknown keys are then rejected by r.finish()).
/// Throws runtime::ConfigError on wrong types or unknown enum strings.
void read(runtime::ParamReader& r, BridgeParams& p);

const char* to_string(YawMode m);
const char* to_string(TimeSync t);

}  // namespace dynavoid::bridge
