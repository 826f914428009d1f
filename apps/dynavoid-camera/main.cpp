// dynavoid-camera: camera/rgbd (RgbdFrame) -> distance, voxel and radius outlier
// filters (paper 5.1, components/camera) -> dynavoid/cloud_camera (PointCloud).
#include "camera_node.hpp"

using namespace dynavoid;

int main(int argc, char** argv) {
  runtime::CommonOptions o;
  CLI::App app{"dynavoid-camera: RGB-D frames (camera/rgbd) -> filtered camera-frame point "
               "clouds (dynavoid/cloud_camera)"};
  runtime::add_common_options(app, o);
  if (int rc = runtime::parse_command_line(app, argc, argv); rc >= 0) return rc;
  return runtime::run_node("dynavoid-camera", o, [&](runtime::NodeContext& ctx) {
    const auto params = runtime::load_params<camera_node::CameraNodeParams>(
        o, [](runtime::ParamReader& r, camera_node::CameraNodeParams& p) { camera_node::read(r, p); },
        [](const camera_node::CameraNodeParams& p) { return camera_node::validate(p); });
    camera_node::CameraNode node(ctx, params);
    camera_node::DdsFrameSource source(ctx.participant(), params.topic_rgbd);
    source.set_handler([&](const camera::DepthFrameView& view) {
      node.on_frame(view, &source.last_sample().header().stamp());
    });
    ctx.loop().add(source);
    spdlog::info("{} -> {}: voxel {} m, distance [{}, {}) m, outlier r {} m / {} neighbours",
                 params.topic_rgbd, params.topic_cloud, params.core.voxel_size,
                 params.core.min_distance, params.core.max_distance, params.core.outlier_radius,
                 params.core.outlier_min_neighbours);
    return ctx.run();
  });
}
