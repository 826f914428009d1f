# dynavoid-sim parameters (what a scenario does not say). Every key is optional;
# the values below are the defaults. Units SI. See components/sim/README.md.
physics_hz: 500             # fixed integration step 2 ms
oracle_keep_s: 0.7          # oracle keeps a track 0.7 s after it leaves the FOV (t_kf)
oracle_delay_s: 0.0         # s, a degraded oracle: an obstacle is reported once it has been in the FOV this long
oracle_velocity_scale: 1.0  # ... with its true velocity times this (what perception's shortfalls cost the planner)
controller:                 # PX4 mc_pos_control defaults (acceleration-based gains)
  xy_p: 0.95                # MPC_XY_P
  z_p: 1.0                  # MPC_Z_P
  xy_vel_p: 1.8             # MPC_XY_VEL_P_ACC
  xy_vel_i: 0.4             # MPC_XY_VEL_I_ACC
  z_vel_p: 4.0              # MPC_Z_VEL_P_ACC
  z_vel_i: 2.0              # MPC_Z_VEL_I_ACC
  vel_max_xy: 12.0          # MPC_XY_VEL_MAX, m/s
  vel_max_up: 3.0           # MPC_Z_VEL_MAX_UP, m/s
  vel_max_down: 1.5         # MPC_Z_VEL_MAX_DN, m/s
  acc_max: 6.0              # a_max (paper Table 2), m/s^2
  jerk_max: 50.0            # m/s^3
  tilt_max_deg: 35.0        # MPC_TILTMAX_AIR
  attitude_tau_s: 0.05      # attitude/thrust response lag, s
  delay_s: 0.01             # controller delay t_ct (paper Table 2), s
  yaw_p: 2.8                # MC_YAW_P
  yaw_rate_max_deg: 200.0   # MC_YAWRATE_MAX
px4:
  com_of_loss_t: 1.0        # COM_OF_LOSS_T, s
  offboard_min_rate_hz: 2.0 # OffboardControlMode must stream above this
  offboard_rate_window_s: 1.0
  system_id: 1              # MAV_SYS_ID
  start_armed: true         # starts in the air, armed, holding vehicle.start
  odometry_hz: 100
  local_position_hz: 50
  status_hz: 5
odometry:                   # estimate errors of rt/fmu/out/vehicle_odometry
  position_noise: 0.0       # m, sigma per axis
  velocity_noise: 0.0       # m/s, sigma per axis
  latency_s: 0.0            # publish - timestamp_sample
render:
  ground: false             # z = 0 ground plane (off: the paper's filters have no ground removal)
  ground_color: [110, 110, 100]
  threads: 1
  min_range: 0.1            # m, D435 minimum depth
