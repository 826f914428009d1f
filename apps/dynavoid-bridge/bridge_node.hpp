// dynavoid-bridge node: the DDS wiring around the bridge core (components/bridge).
//
//   rt/<ns>/fmu/out/vehicle_odometry        --> core odometry.hpp --> dynavoid/vehicle_state
//   rt/<ns>/fmu/out/vehicle_local_position  --> acceleration for the next vehicle_state
//   rt/<ns>/fmu/out/vehicle_status          --> armed/offboard flags, state machine
//   rt/<ns>/fmu/out/vehicle_command_ack     --> state machine
//   dynavoid/trajectory                     --> state machine (setpoint source)
//   state machine (timer) --> rt/<ns>/fmu/in/{offboard_control_mode,trajectory_setpoint,vehicle_command}
//
// Everything runs on the node's loop thread (reader handlers and the timer).
#pragma once

#include <memory>
#include <string>

#include "dynavoid/bridge/params.hpp"
#include "dynavoid/runtime/config.hpp"

namespace dynavoid::runtime {
class NodeContext;
}

namespace dynavoid::bridge_node {

/// config/bridge.yaml: the core's keys (BridgeParams) plus the node-only keys below.
struct BridgeNodeParams {
  bridge::BridgeParams core;
  /// Topic the converted vehicle state is published on.
  std::string vehicle_state_topic = "dynavoid/vehicle_state";
  /// Topic the planner's motion primitives are read from.
  std::string trajectory_topic = "dynavoid/trajectory";
  /// State-machine update rate, Hz; 0 = 2 x max(setpoint_rate_hz, offboard_rate_hz).
  /// The core publishes each stream at its own rate; ticking it at exactly that
  /// rate would drop samples whenever the timer fires a little early relative to
  /// the core's schedule, so it is ticked faster.
  double update_rate_hz = 0;

  runtime::Validation validate() const;
  /// The timer rate actually used (resolves update_rate_hz = 0).
  double effective_update_rate_hz() const;
};

void read(runtime::ParamReader& r, BridgeNodeParams& p);

/// Creates the node's readers, writers and timer on ctx and runs ctx until stopped.
int run_bridge(runtime::NodeContext& ctx, const BridgeNodeParams& params);

}  // namespace dynavoid::bridge_node
