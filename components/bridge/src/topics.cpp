#include "dynavoid/bridge/topics.hpp"

namespace dynavoid::bridge {

Px4Topics make_px4_topics(const std::string& ns) {
  std::size_t b = 0, e = ns.size();
  while (b < e && ns[b] == '/') ++b;
  while (e > b && ns[e - 1] == '/') --e;
  const std::string prefix = b == e ? std::string("rt/fmu/") : "rt/" + ns.substr(b, e - b) + "/fmu/";
  Px4Topics t;
  t.trajectory_setpoint = prefix + "in/trajectory_setpoint";
  t.offboard_control_mode = prefix + "in/offboard_control_mode";
  t.vehicle_command = prefix + "in/vehicle_command";
  t.vehicle_odometry = prefix + "out/vehicle_odometry";
  t.vehicle_local_position = prefix + "out/vehicle_local_position";
  t.vehicle_status = prefix + "out/vehicle_status";
  t.vehicle_command_ack = prefix + "out/vehicle_command_ack";
  return t;
}

}  // namespace dynavoid::bridge
