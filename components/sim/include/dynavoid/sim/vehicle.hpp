// The PX4 stand-in vehicle: a PX4 mc_pos_control-style cascade controller
// (PositionController, a pure class like PX4's PositionControl) driving a
// quadrotor point-mass whose attitude is implied by its acceleration. ENU inside.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynavoid/sim/params.hpp"

namespace dynavoid::sim {

inline constexpr double kGravity = 9.80665;

/// A trajectory setpoint in E (ENU). NaN components are not controlled
/// (TrajectorySetpoint semantics): position NaN -> velocity control; velocity NaN
/// too -> acceleration only. yaw NaN with yawspeed NaN holds the current heading.
struct SetpointEnu {
  Eigen::Vector3d position = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d velocity = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d acceleration = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double yaw = std::numeric_limits<double>::quiet_NaN();       ///< rad, ENU
  double yawspeed = std::numeric_limits<double>::quiet_NaN();  ///< rad/s, about +z (ENU)

  /// Hold: position p, zero velocity feed-forward, heading yaw.
  static SetpointEnu hold(const Eigen::Vector3d& p, double yaw);
};

/// Cascade P (position) -> PI (velocity) -> acceleration, per axis, as PX4's
/// PositionControl: v_sp = K_p (p_sp - p) + v_ff (limited to the velocity limits),
/// a_sp = a_ff + K_v (v_sp - v) + K_i int(v_sp - v); then a_sp is limited to
/// acc_max (horizontal norm and vertical) and to the tilt limit
/// |a_xy| <= (g + a_z) tan(tilt_max). The integral stops while saturated.
class PositionController {
 public:
  explicit PositionController(const ControllerParams& params) : p_(params) {}
  void set_state(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) {
    pos_ = position;
    vel_ = velocity;
  }
  void set_setpoint(const SetpointEnu& sp) { sp_ = sp; }
  /// Computes the acceleration setpoint. Returns false when the setpoint controls
  /// no axis at all (acceleration setpoint zero then: hover).
  bool update(double dt);
  const Eigen::Vector3d& acceleration_setpoint() const { return acc_sp_; }
  const Eigen::Vector3d& velocity_setpoint() const { return vel_sp_; }
  void reset_integral() { vel_int_.setZero(); }

 private:
  ControllerParams p_;
  Eigen::Vector3d pos_ = Eigen::Vector3d::Zero(), vel_ = Eigen::Vector3d::Zero();
  SetpointEnu sp_;
  Eigen::Vector3d vel_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_int_ = Eigen::Vector3d::Zero();
};

/// The vehicle's true state, E / body FLU.
struct VehicleTruth {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< body FLU -> E
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();        ///< body rates, FLU, rad/s
  double yaw = 0;                                         ///< ENU rad
};

/// Point-mass quadrotor. Each step(): the controller's acceleration setpoint goes
/// through the controller delay (t_ct), the actual acceleration follows it with a
/// first-order lag (attitude_tau_s) rate-limited by jerk_max, then semi-implicit
/// Euler integration. Attitude = thrust direction (a + g e_z) with the yaw, as PX4's
/// bodyzToAttitude. Yaw follows the yaw setpoint: rate = yaw_p * error (+ yawspeed),
/// limited to yaw_rate_max. Disarmed: no thrust (falls to the ground z = 0).
class VehicleModel {
 public:
  VehicleModel(const ControllerParams& params, double dt, const Eigen::Vector3d& p0, double yaw0);

  void set_setpoint(const SetpointEnu& sp) { sp_ = sp; }
  void set_armed(bool armed) { armed_ = armed; }
  bool armed() const { return armed_; }
  /// Advances by dt.
  void step();
  const VehicleTruth& truth() const { return x_; }
  const PositionController& controller() const { return ctrl_; }
  double dt() const { return dt_; }

 private:
  ControllerParams p_;
  double dt_;
  PositionController ctrl_;
  SetpointEnu sp_;
  bool armed_ = true;
  VehicleTruth x_;
  std::vector<Eigen::Vector3d> delay_line_;  // ring buffer of acceleration setpoints
  std::size_t delay_head_ = 0;
};

}  // namespace dynavoid::sim
