// Setpoint generation: dynavoid MotionPrimitive (frame E) -> PX4 TrajectorySetpoint (NED).
//
// The planner's primitive (paper eq. 20: constant jerk for t_v, then constant velocity) is
// sampled at now + t_ct (t_ct: fixed flight-controller delay, paper eq. 9 / Table 2), so
// that PX4's cascade PID, which needs t_ct to act, tracks the state the primitive has
// when the command takes effect. Position, velocity, acceleration (feed-forward) and
// jerk (logged by PX4 only) are all sent; PX4 v1.15 tracks the three first ones.
//
// Yaw (yaw_mode): "fixed" holds yaw_fixed (or the yaw at the first odometry);
// "velocity" faces the horizontal velocity of the sampled state when it is faster than
// yaw_velocity_threshold (a finite MotionPrimitive::yaw takes precedence), else holds.
// The commanded yaw moves toward its target by at most max_yaw_rate * dt per update.
//
// One instance per bridge; each call overwrites and returns a reference to the member
// setpoint (no allocation).
#pragma once

#include <Eigen/Core>

#include "dynavoid/bridge/params.hpp"
#include "dynavoid/bridge/px4_types.hpp"
#include "dynavoid/common/types.hpp"

namespace dynavoid::bridge {

class SetpointGenerator {
 public:
  explicit SetpointGenerator(const BridgeParams& params) : params_(params) {}

  /// Starts from yaw_enu (the vehicle's yaw, rad ENU) at time now: the held yaw and the
  /// fixed-mode target when yaw_fixed is NaN.
  void reset(double yaw_enu, TimeS now);

  /// Setpoint that tracks primitive m: sample(m, now + t_ct), ENU -> NED, yaw per yaw_mode.
  /// timestamp = now in PX4 microseconds (offset_s: px4_time.hpp).
  const Px4TrajectorySetpoint& track(const MotionPrimitive& m, TimeS now, double offset_s);

  /// Position hold at p_enu (velocity 0, acceleration not controlled), yaw held.
  const Px4TrajectorySetpoint& hold(const Eigen::Vector3d& p_enu, TimeS now, double offset_s);

  /// Starts braking from velocity v_enu at now: the velocity setpoint ramps linearly to 0
  /// with deceleration a_max (duration |v|/a_max), position not controlled.
  void start_brake(const Eigen::Vector3d& v_enu, TimeS now);
  /// True while the brake ramp of start_brake() is still running at now.
  bool braking(TimeS now) const { return now < brake_t0_ + brake_duration_; }
  /// The brake-ramp setpoint at now (velocity 0 once the ramp is over).
  const Px4TrajectorySetpoint& brake(TimeS now, double offset_s);

  /// Commanded yaw, rad ENU.
  double yaw() const { return yaw_; }
  const Px4TrajectorySetpoint& last() const { return sp_; }

 private:
  /// Moves yaw_ toward target (rate-limited) and writes sp_.yaw / sp_.yawspeed.
  void step_yaw(double target_enu, TimeS now);
  double hold_target() const;

  const BridgeParams& params_;
  Px4TrajectorySetpoint sp_;
  double yaw_ = 0;           // commanded yaw, ENU
  double yaw_initial_ = 0;   // yaw at reset()
  TimeS last_t_ = 0;
  bool has_time_ = false;
  Eigen::Vector3d brake_v0_ = Eigen::Vector3d::Zero();
  TimeS brake_t0_ = 0;
  double brake_duration_ = 0;
};

}  // namespace dynavoid::bridge
