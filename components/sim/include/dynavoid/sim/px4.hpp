// Plain C++ mirrors of the px4_msgs (PX4 v1.15) messages the simulator exchanges,
// field names and units as in the .msg files: NED / body FRD, timestamps in
// microseconds of (sim) time, float32 arrays as std::array<float, N>. The DDS node
// copies them field for field into the generated px4_msgs types. Only the fields
// the sim fills are here; the node leaves the others at their defaults.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace dynavoid::sim::px4 {

inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// px4_msgs/TrajectorySetpoint: NED, NaN = not controlled.
struct TrajectorySetpoint {
  std::uint64_t timestamp = 0;
  std::array<float, 3> position{kNaN, kNaN, kNaN};      ///< m, NED
  std::array<float, 3> velocity{kNaN, kNaN, kNaN};      ///< m/s, NED
  std::array<float, 3> acceleration{kNaN, kNaN, kNaN};  ///< m/s^2, NED
  std::array<float, 3> jerk{kNaN, kNaN, kNaN};          ///< m/s^3 (ignored, as PX4 does)
  float yaw = kNaN;                                     ///< rad, NED (0 = north, CW)
  float yawspeed = kNaN;                                ///< rad/s about NED down
};

/// px4_msgs/OffboardControlMode (v1.15 field set).
struct OffboardControlMode {
  std::uint64_t timestamp = 0;
  bool position = false;
  bool velocity = false;
  bool acceleration = false;
  bool attitude = false;
  bool body_rate = false;
  bool thrust_and_torque = false;
  bool direct_actuator = false;
};

/// px4_msgs/VehicleCommand (v1.15).
struct VehicleCommand {
  static constexpr std::uint32_t VEHICLE_CMD_DO_SET_MODE = 176;
  static constexpr std::uint32_t VEHICLE_CMD_COMPONENT_ARM_DISARM = 400;
  std::uint64_t timestamp = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  double param5 = 0, param6 = 0;
  float param7 = 0;
  std::uint32_t command = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t source_system = 0;
  std::uint16_t source_component = 0;
  std::uint8_t confirmation = 0;
  bool from_external = true;
};

/// px4_msgs/VehicleCommandAck (v1.15).
struct VehicleCommandAck {
  static constexpr std::uint8_t VEHICLE_CMD_RESULT_ACCEPTED = 0;
  static constexpr std::uint8_t VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED = 1;
  static constexpr std::uint8_t VEHICLE_CMD_RESULT_DENIED = 2;
  static constexpr std::uint8_t VEHICLE_CMD_RESULT_UNSUPPORTED = 3;
  static constexpr std::uint8_t VEHICLE_CMD_RESULT_FAILED = 4;
  std::uint64_t timestamp = 0;
  std::uint32_t command = 0;
  std::uint8_t result = 0;
  std::uint8_t result_param1 = 0;
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0;     ///< the command's source_system
  std::uint16_t target_component = 0; ///< the command's source_component
  bool from_external = false;
};

/// px4_msgs/VehicleOdometry (v1.15): pose NED, attitude FRD -> NED, velocity NED,
/// body rates FRD.
struct VehicleOdometry {
  static constexpr std::uint8_t POSE_FRAME_NED = 1;
  static constexpr std::uint8_t VELOCITY_FRAME_NED = 1;
  std::uint64_t timestamp = 0;         ///< publication time, us
  std::uint64_t timestamp_sample = 0;  ///< time of the state, us
  std::uint8_t pose_frame = POSE_FRAME_NED;
  std::array<float, 3> position{0, 0, 0};
  std::array<float, 4> q{1, 0, 0, 0};  ///< w, x, y, z
  std::uint8_t velocity_frame = VELOCITY_FRAME_NED;
  std::array<float, 3> velocity{0, 0, 0};
  std::array<float, 3> angular_velocity{0, 0, 0};
  std::array<float, 3> position_variance{0, 0, 0};
  std::array<float, 3> orientation_variance{0, 0, 0};
  std::array<float, 3> velocity_variance{0, 0, 0};
  std::uint8_t reset_counter = 0;
  std::int8_t quality = 100;
};

/// px4_msgs/VehicleLocalPosition (v1.15), the fields a consumer uses.
struct VehicleLocalPosition {
  std::uint64_t timestamp = 0;
  std::uint64_t timestamp_sample = 0;
  bool xy_valid = true, z_valid = true, v_xy_valid = true, v_z_valid = true;
  float x = 0, y = 0, z = 0;           ///< m, NED
  float vx = 0, vy = 0, vz = 0;        ///< m/s, NED
  float z_deriv = 0;
  float ax = 0, ay = 0, az = 0;        ///< m/s^2, NED
  float heading = 0;                   ///< rad, NED
  bool heading_good_for_control = true;
  bool xy_global = true, z_global = true;
  std::uint64_t ref_timestamp = 0;
  double ref_lat = 47.397742, ref_lon = 8.545594;  ///< PX4 SITL default origin
  float ref_alt = 488.0f;
  float dist_bottom = 0;               ///< m above the ground
  bool dist_bottom_valid = true;
  float eph = 0, epv = 0, evh = 0, evv = 0;
  bool dead_reckoning = false;
  float vxy_max = std::numeric_limits<float>::infinity();
  float vz_max = std::numeric_limits<float>::infinity();
  float hagl_min = std::numeric_limits<float>::infinity();
  float hagl_max = std::numeric_limits<float>::infinity();
};

/// px4_msgs/VehicleStatus (v1.15), the fields a consumer uses.
struct VehicleStatus {
  static constexpr std::uint8_t ARMING_STATE_DISARMED = 1;
  static constexpr std::uint8_t ARMING_STATE_ARMED = 2;
  static constexpr std::uint8_t NAVIGATION_STATE_POSCTL = 2;
  static constexpr std::uint8_t NAVIGATION_STATE_AUTO_LOITER = 4;
  static constexpr std::uint8_t NAVIGATION_STATE_OFFBOARD = 14;
  static constexpr std::uint8_t VEHICLE_TYPE_ROTARY_WING = 1;
  std::uint64_t timestamp = 0;
  std::uint64_t armed_time = 0;
  std::uint64_t takeoff_time = 0;
  std::uint8_t arming_state = ARMING_STATE_DISARMED;
  std::uint64_t nav_state_timestamp = 0;
  std::uint8_t nav_state_user_intention = NAVIGATION_STATE_AUTO_LOITER;
  std::uint8_t nav_state = NAVIGATION_STATE_AUTO_LOITER;
  bool failsafe = false;
  std::uint8_t vehicle_type = VEHICLE_TYPE_ROTARY_WING;
  std::uint8_t system_id = 1;
  std::uint8_t component_id = 1;
  bool pre_flight_checks_pass = true;
};

}  // namespace dynavoid::sim::px4
