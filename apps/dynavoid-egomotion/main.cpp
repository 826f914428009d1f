// dynavoid-egomotion: dynavoid/cloud_camera + dynavoid/vehicle_state -> camera pose
// compensated to the cloud stamp (paper eq. 8), cloud in E overlapped with the
// previous frame (paper 3.3, components/egomotion) -> dynavoid/cloud_world.
#include "egomotion_node.hpp"

using namespace dynavoid;

int main(int argc, char** argv) {
  runtime::CommonOptions o;
  CLI::App app{"dynavoid-egomotion: camera-frame clouds + vehicle states -> ego-motion "
               "compensated clouds in E (dynavoid/cloud_world)"};
  runtime::add_common_options(app, o);
  if (int rc = runtime::parse_command_line(app, argc, argv); rc >= 0) return rc;
  return runtime::run_node("dynavoid-egomotion", o, [&](runtime::NodeContext& ctx) {
    using egomotion_node::EgomotionNodeParams;
    const auto params = runtime::load_params<EgomotionNodeParams>(
        o, [](runtime::ParamReader& r, EgomotionNodeParams& p) { egomotion_node::read(r, p); },
        [](const EgomotionNodeParams& p) { return egomotion_node::validate(p); });
    egomotion_node::EgomotionNode node(ctx, params);
    runtime::Reader<msg::VehicleStatePubSubType> states(
        ctx.participant(), params.topic_state, runtime::Qos::kState,
        [&](const msg::VehicleState& m, const auto&) { node.on_state(m); });
    runtime::Reader<msg::PointCloudPubSubType> clouds(
        ctx.participant(), params.topic_cloud_camera, runtime::Qos::kSensor,
        [&](const msg::PointCloud& m, const auto&) { node.on_cloud(m); });
    // States first on every pass: a cloud then sees the newest state that arrived.
    ctx.loop().add(states);
    ctx.loop().add(clouds);
    const auto& m = params.core.mount;
    const Intrinsics k = params.camera.intrinsics();
    spdlog::info("{} + {} -> {}: mount xyz [{}, {}, {}] m rpy [{}, {}, {}] deg, camera {}x{} "
                 "fx {:.2f} fy {:.2f}, compensation {}, overlap {}",
                 params.topic_cloud_camera, params.topic_state, params.topic_cloud_world,
                 m.xyz[0], m.xyz[1], m.xyz[2], m.rpy_deg[0], m.rpy_deg[1], m.rpy_deg[2], k.width,
                 k.height, k.fx, k.fy, params.core.compensation, params.core.overlap);
    return ctx.run();
  });
}
