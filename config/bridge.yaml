# dynavoid-bridge: PX4 (v1.15 px4_msgs over uXRCE-DDS, or dynavoid-sim) <-> dynavoid.
# Every key is optional (the value shown is the default); unknown keys are an error.
# See components/bridge/README.md.
namespace: ""                 # "" -> rt/fmu/..., "uav1" -> rt/uav1/fmu/...
setpoint_rate_hz: 50.0        # TrajectorySetpoint rate while streaming, Hz (>= 10)
offboard_rate_hz: 20.0        # OffboardControlMode heartbeat, Hz (>= 10; PX4 needs > 2)
warmup_s: 1.0                 # heartbeat streamed this long before offboard is requested, s (>= 1)
auto_arm: false               # send offboard (176) + arm (400) ourselves; on hardware an operator does it
command_retries: 3            # retries of a rejected / unacknowledged command, then give up
ack_timeout_s: 0.5            # wait for VehicleCommandAck (and interval between retries), s
t_ct: 0.01                    # controller delay t_ct (paper eq. 9, Table 2): sample at now + t_ct, s
trajectory_timeout_s: 0.3     # older trajectory -> brake to hover, s
odometry_timeout_s: 0.5       # older odometry -> stop streaming (PX4 offboard-loss failsafe), s
a_max: 6.0                    # braking deceleration, m/s^2 (paper Table 2 a_max)
yaw_mode: velocity            # fixed | velocity
yaw_fixed: start              # fixed mode yaw, rad ENU (0 = east), or "start" = yaw at the first odometry
yaw_velocity_threshold: 0.5   # velocity mode: face the motion above this horizontal speed, m/s
max_yaw_rate: 1.2             # yaw setpoint rate limit, rad/s: under egomotion's angular-rate gate (omega_max 1.5, Table 2) with room for the controller's overshoot; at 1.5 the yaw scan had 56 % of the clouds gated
use_local_position_accel: true  # VehicleState.a from VehicleLocalPosition ax/ay/az
accel_max_age_s: 0.1          # ... when that sample is within this of the odometry sample, s
time_sync: none               # none (sim clock / uXRCE-DDS time sync) | estimate (offset from arrivals)
target_system: 1              # VehicleCommand target_system (PX4 MAV_SYS_ID)
target_component: 1           # VehicleCommand target_component
source_system: 1              # VehicleCommand source_system
source_component: 1           # VehicleCommand source_component

# --- node-only keys (apps/dynavoid-bridge) ---
vehicle_state_topic: dynavoid/vehicle_state   # converted odometry is published here (Qos kState)
trajectory_topic: dynavoid/trajectory         # motion primitives are read from here (Qos kCommand)
update_rate_hz: 0             # state-machine tick, Hz; 0 = 2 x max(setpoint_rate_hz, offboard_rate_hz)
