// dynavoid-bridge: PX4 (uXRCE-DDS, px4_msgs v1.15) or dynavoid-sim <-> dynavoid.
// Thin: parse flags, load config/bridge.yaml, run the node (bridge_node.cpp).
#include "bridge_node.hpp"
#include "dynavoid/runtime/node.hpp"

int main(int argc, char** argv) {
  using namespace dynavoid;
  runtime::CommonOptions o;
  CLI::App app{
      "dynavoid-bridge: PX4 odometry -> dynavoid/vehicle_state (ENU), dynavoid/trajectory -> "
      "PX4 offboard setpoints (NED), heartbeat, arm/offboard commands"};
  runtime::add_common_options(app, o);
  if (int rc = runtime::parse_command_line(app, argc, argv); rc >= 0) return rc;
  return runtime::run_node("dynavoid-bridge", o, [&](runtime::NodeContext& ctx) {
    const auto params = runtime::load_params<bridge_node::BridgeNodeParams>(
        o, [](runtime::ParamReader& r, bridge_node::BridgeNodeParams& p) { bridge_node::read(r, p); },
        [](const bridge_node::BridgeNodeParams& p) { return p.validate(); });
    return bridge_node::run_bridge(ctx, params);
  });
}
