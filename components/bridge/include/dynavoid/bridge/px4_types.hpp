// Plain C++ mirrors of the px4_msgs fields the bridge core reads or writes (PX4 v1.15,
// idl/px4/*.idl). No DDS here: the node copies between these and the generated types.
// Frames and units are PX4's: NED earth frame, FRD body frame, microseconds.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

namespace dynavoid::bridge {

inline constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

/// px4_msgs VehicleOdometry (rt/fmu/out/vehicle_odometry).
struct Px4Odometry {
  static constexpr std::uint8_t kPoseFrameNed = 1;
  static constexpr std::uint8_t kPoseFrameFrd = 2;
  static constexpr std::uint8_t kVelocityFrameNed = 1;
  static constexpr std::uint8_t kVelocityFrameFrd = 2;
  static constexpr std::uint8_t kVelocityFrameBodyFrd = 3;

  std::uint64_t timestamp = 0;                   ///< us, publication
  std::uint64_t timestamp_sample = 0;            ///< us, time of the estimate
  std::uint8_t pose_frame = kPoseFrameNed;
  std::array<float, 3> position{kNaNf, kNaNf, kNaNf};  ///< m, NED
  std::array<float, 4> q{kNaNf, kNaNf, kNaNf, kNaNf};  ///< w x y z, FRD -> NED
  std::uint8_t velocity_frame = kVelocityFrameNed;
  std::array<float, 3> velocity{kNaNf, kNaNf, kNaNf};  ///< m/s
  std::array<float, 3> angular_velocity{kNaNf, kNaNf, kNaNf};  ///< rad/s, FRD
  std::uint8_t reset_counter = 0;
};

/// The acceleration part of px4_msgs VehicleLocalPosition (rt/fmu/out/vehicle_local_position).
struct Px4LocalAcceleration {
  std::uint64_t timestamp_sample = 0;  ///< us
  std::array<float, 3> a{kNaNf, kNaNf, kNaNf};  ///< ax, ay, az, m/s^2, NED
};

/// The part of px4_msgs VehicleStatus the state machine needs (rt/fmu/out/vehicle_status).
struct Px4Status {
  static constexpr std::uint8_t kArmingStateArmed = 2;
  static constexpr std::uint8_t kNavStateOffboard = 14;
  std::uint64_t timestamp = 0;
  std::uint8_t arming_state = 1;
  std::uint8_t nav_state = 0;
  bool armed() const { return arming_state == kArmingStateArmed; }
  bool offboard() const { return nav_state == kNavStateOffboard; }
};

/// px4_msgs VehicleCommandAck (rt/fmu/out/vehicle_command_ack).
struct Px4CommandAck {
  static constexpr std::uint8_t kAccepted = 0;
  static constexpr std::uint8_t kTemporarilyRejected = 1;
  static constexpr std::uint8_t kDenied = 2;
  static constexpr std::uint8_t kUnsupported = 3;
  static constexpr std::uint8_t kFailed = 4;
  static constexpr std::uint8_t kInProgress = 5;
  static constexpr std::uint8_t kCancelled = 6;
  std::uint64_t timestamp = 0;
  std::uint32_t command = 0;
  std::uint8_t result = 0;
  std::uint8_t result_param1 = 0;
  std::int32_t result_param2 = 0;
};

/// px4_msgs TrajectorySetpoint (rt/fmu/in/trajectory_setpoint). NaN = not controlled.
struct Px4TrajectorySetpoint {
  std::uint64_t timestamp = 0;  ///< us
  std::array<float, 3> position{kNaNf, kNaNf, kNaNf};      ///< m, NED
  std::array<float, 3> velocity{kNaNf, kNaNf, kNaNf};      ///< m/s, NED
  std::array<float, 3> acceleration{kNaNf, kNaNf, kNaNf};  ///< m/s^2, NED
  std::array<float, 3> jerk{kNaNf, kNaNf, kNaNf};          ///< m/s^3, NED (logging only)
  float yaw = kNaNf;       ///< rad, NED
  float yawspeed = kNaNf;  ///< rad/s about NED z (down)
};

/// px4_msgs OffboardControlMode (rt/fmu/in/offboard_control_mode), the heartbeat.
struct Px4OffboardControlMode {
  std::uint64_t timestamp = 0;
  bool position = true;
  bool velocity = true;
  bool acceleration = true;
  bool attitude = false;
  bool body_rate = false;
  bool thrust_and_torque = false;
  bool direct_actuator = false;
};

/// px4_msgs VehicleCommand (rt/fmu/in/vehicle_command).
struct Px4VehicleCommand {
  static constexpr std::uint32_t kDoSetMode = 176;          ///< param1 1 (custom), param2 6 (offboard)
  static constexpr std::uint32_t kComponentArmDisarm = 400; ///< param1 1 = arm
  std::uint64_t timestamp = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  double param5 = 0, param6 = 0;
  float param7 = 0;
  std::uint32_t command = 0;
  std::uint8_t target_system = 1;
  std::uint8_t target_component = 1;
  std::uint8_t source_system = 1;
  std::uint16_t source_component = 1;
  std::uint8_t confirmation = 0;
  bool from_external = true;
};

}  // namespace dynavoid::bridge
