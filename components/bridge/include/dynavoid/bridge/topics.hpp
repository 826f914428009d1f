// PX4 topic names as PX4's uXRCE-DDS agent exposes them (DESIGN.md 4), with the optional
// namespace: "" -> "rt/fmu/in/trajectory_setpoint", "uav1" -> "rt/uav1/fmu/in/...".
#pragma once

#include <string>

namespace dynavoid::bridge {

struct Px4Topics {
  std::string trajectory_setpoint;     ///< rt/<ns>/fmu/in/trajectory_setpoint (we write)
  std::string offboard_control_mode;   ///< rt/<ns>/fmu/in/offboard_control_mode (we write)
  std::string vehicle_command;         ///< rt/<ns>/fmu/in/vehicle_command (we write)
  std::string vehicle_odometry;        ///< rt/<ns>/fmu/out/vehicle_odometry (we read)
  std::string vehicle_local_position;  ///< rt/<ns>/fmu/out/vehicle_local_position (we read)
  std::string vehicle_status;          ///< rt/<ns>/fmu/out/vehicle_status (we read)
  std::string vehicle_command_ack;     ///< rt/<ns>/fmu/out/vehicle_command_ack (we read)
};

/// Builds the topic names for namespace ns. Leading and trailing '/' of ns are ignored
/// ("/uav1/" == "uav1").
Px4Topics make_px4_topics(const std::string& ns);

}  // namespace dynavoid::bridge
