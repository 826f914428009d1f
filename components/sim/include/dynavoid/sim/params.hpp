// The simulator's own parameters (config/sim.yaml): what a scenario does not say —
// physics rate, controller gains and limits (PX4 mc_pos_control defaults), the PX4
// offboard rules, output rates, odometry noise/latency, rendering options.
#pragma once

#include <array>

#include "dynavoid/runtime/config.hpp"

namespace dynavoid::sim {

/// Cascade position controller and vehicle limits (PX4 PositionControl defaults).
struct ControllerParams {
  double xy_p = 0.95;            ///< MPC_XY_P, 1/s
  double z_p = 1.0;              ///< MPC_Z_P, 1/s
  double xy_vel_p = 1.8;         ///< MPC_XY_VEL_P_ACC, 1/s (acceleration units)
  double xy_vel_i = 0.4;         ///< MPC_XY_VEL_I_ACC, 1/s^2
  double z_vel_p = 4.0;          ///< MPC_Z_VEL_P_ACC, 1/s
  double z_vel_i = 2.0;          ///< MPC_Z_VEL_I_ACC, 1/s^2
  double vel_max_xy = 12.0;      ///< MPC_XY_VEL_MAX, m/s
  double vel_max_up = 3.0;       ///< MPC_Z_VEL_MAX_UP, m/s
  double vel_max_down = 1.5;     ///< MPC_Z_VEL_MAX_DN, m/s
  double acc_max = 6.0;          ///< a_max (paper Table 2), m/s^2, per horizontal norm and vertical
  double jerk_max = 50.0;        ///< limit on d(acceleration)/dt, m/s^3
  double tilt_max_deg = 35.0;    ///< MPC_TILTMAX_AIR, deg
  double attitude_tau_s = 0.05;  ///< first-order lag of the attitude/thrust response, s
  double delay_s = 0.01;         ///< controller delay t_ct (paper Table 2), s
  double yaw_p = 2.8;            ///< MC_YAW_P, 1/s
  double yaw_rate_max_deg = 200.0;  ///< MC_YAWRATE_MAX, deg/s
};

/// PX4 commander stand-in: offboard rules and output rates.
struct Px4Params {
  double com_of_loss_t = 1.0;        ///< COM_OF_LOSS_T, s without OffboardControlMode -> hold
  double offboard_min_rate_hz = 2.0; ///< stream must be above this rate to enter offboard
  double offboard_rate_window_s = 1.0;  ///< window over which the rate is counted, s
  int system_id = 1;                 ///< MAV_SYS_ID; commands to other targets are ignored
  bool start_armed = true;           ///< the vehicle starts in the air, armed, in hold
  double odometry_hz = 100;          ///< vehicle_odometry rate
  double local_position_hz = 50;     ///< vehicle_local_position rate
  double status_hz = 5;              ///< vehicle_status rate
};

/// Estimate errors of the published odometry (0 = perfect).
struct OdometryParams {
  double position_noise = 0;   ///< sigma per axis, m
  double velocity_noise = 0;   ///< sigma per axis, m/s
  double latency_s = 0;        ///< publish time - timestamp_sample, s
};

struct RenderParams {
  bool ground = false;                    ///< render a z = 0 ground plane (off: the paper's filters have no ground removal)
  std::array<double, 3> ground_color{110, 110, 100};
  int threads = 1;                        ///< rows split over this many threads (1 = no threads)
  double min_range = 0.1;                 ///< m, nearer returns read as 0 (D435 min-Z)
};

struct SimParams {
  double physics_hz = 500;      ///< fixed integration rate, Hz (250-1000)
  double oracle_keep_s = 0.7;   ///< oracle keeps a track this long after it leaves the FOV (t_kf)
  /// s. A degraded oracle, to measure what perception's shortfalls cost the planner:
  /// an obstacle is reported only once it has been in the FOV this long (a detection
  /// and confirmation delay); 0: at once.
  double oracle_delay_s = 0.0;
  double oracle_velocity_scale = 1.0;  ///< reported velocities are the true ones times this
  ControllerParams controller;
  Px4Params px4;
  OdometryParams odometry;
  RenderParams render;

  runtime::Validation validate() const;
};

/// Reads every key of config/sim.yaml (sections controller, px4, odometry, render).
void read(runtime::ParamReader& r, SimParams& p);
/// Reads and validates a sim.yaml file; throws runtime::ConfigError.
SimParams load_sim_params(const std::string& path);

}  // namespace dynavoid::sim
