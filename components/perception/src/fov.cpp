#include "dynavoid/perception/fov.hpp"

#include <cmath>

namespace dynavoid::perception {

bool valid_view(const CameraView& v) {
  const auto& k = v.intr;
  if (!(k.width > 0 && k.height > 0 && k.fx > 0 && k.fy > 0 && std::isfinite(k.fx) &&
        std::isfinite(k.fy) && std::isfinite(k.cx) && std::isfinite(k.cy)))
    return false;
  if (!v.camera_to_world.matrix().allFinite()) return false;
  return std::isfinite(v.max_range) && v.min_depth >= 0 && v.max_range > v.min_depth;
}

ViewProjector::ViewProjector(const CameraView& v) {
  const Pose w2c = v.camera_to_world.inverse(Eigen::Isometry);
  r_ = w2c.linear().cast<float>();
  t_ = w2c.translation().cast<float>();
  fx_ = static_cast<float>(v.intr.fx);
  fy_ = static_cast<float>(v.intr.fy);
  cx_ = static_cast<float>(v.intr.cx);
  cy_ = static_cast<float>(v.intr.cy);
  w_ = static_cast<float>(v.intr.width);
  h_ = static_cast<float>(v.intr.height);
  zmin_ = static_cast<float>(v.min_depth);
  zmax_ = static_cast<float>(v.max_range);
}

void fov_overlap_mask(const std::vector<PointRGB>& points, const CameraView& current,
                      const CameraView& previous, std::vector<std::uint8_t>& mask) {
  mask.resize(points.size());
  const ViewProjector cur(current), prev(previous);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f p(points[i].x, points[i].y, points[i].z);
    mask[i] = (cur.contains_world(p) && prev.contains_world(p)) ? 1 : 0;
  }
}

}  // namespace dynavoid::perception
