// Camera field of view (pinhole frustum) and the FOV overlap of two camera poses
// (paper 3.1: "Pcl_t2 is filtered, only keeping the points in the overlapped area
// of the camera's FOVs at t1 and t2").
#pragma once

#include <cstdint>
#include <vector>

#include "dynavoid/common/types.hpp"

namespace dynavoid::perception {

/// One camera view: optical frame (z forward, x right, y down) to E, intrinsics and
/// the depth range that the view covers.
struct CameraView {
  Pose camera_to_world = Pose::Identity();
  Intrinsics intr;
  double max_range = 8.0;  ///< m, along the optical axis
  double min_depth = 0.1;  ///< m
};

/// True when intrinsics are usable (size and focal lengths > 0, all finite), the
/// pose is finite and max_range > min_depth >= 0.
bool valid_view(const CameraView& v);

/// A view prepared for hot loops (float world->camera transform).
class ViewProjector {
 public:
  ViewProjector() = default;
  explicit ViewProjector(const CameraView& v);

  /// World point (E) to the optical frame.
  Eigen::Vector3f to_camera(const Eigen::Vector3f& pw) const { return r_ * pw + t_; }
  /// Pixel coordinates (u, v) of a camera-frame point with z > 0.
  Eigen::Vector2f project(const Eigen::Vector3f& pc) const {
    return {fx_ * pc.x() / pc.z() + cx_, fy_ * pc.y() / pc.z() + cy_};
  }
  /// Frustum test of a camera-frame point: min_depth <= z <= max_range and the
  /// projection inside [0, width) x [0, height).
  bool contains_camera(const Eigen::Vector3f& pc) const {
    if (!(pc.z() >= zmin_ && pc.z() <= zmax_)) return false;
    const float u = fx_ * pc.x() / pc.z() + cx_, v = fy_ * pc.y() / pc.z() + cy_;
    return u >= 0 && u < w_ && v >= 0 && v < h_;
  }
  bool contains_world(const Eigen::Vector3f& pw) const { return contains_camera(to_camera(pw)); }

  float width() const { return w_; }
  float height() const { return h_; }
  float max_range() const { return zmax_; }

 private:
  Eigen::Matrix3f r_ = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t_ = Eigen::Vector3f::Zero();
  float fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0, w_ = 0, h_ = 0, zmin_ = 0, zmax_ = 0;
};

/// mask[i] = 1 when points[i] is inside both views (the FOV overlap), else 0.
/// mask is resized to points.size() (its capacity is reused).
void fov_overlap_mask(const std::vector<PointRGB>& points, const CameraView& current,
                      const CameraView& previous, std::vector<std::uint8_t>& mask);

}  // namespace dynavoid::perception
