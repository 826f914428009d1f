// Hand-built scenes for the perception tests: a camera in E and sampled surfaces, and
// the parameters of the paper's method as written.
#pragma once

#include <cmath>
#include <vector>

#include "dynavoid/common/types.hpp"
#include "dynavoid/perception/params.hpp"

namespace perception_test {

using dynavoid::Cloud;
using dynavoid::Intrinsics;
using dynavoid::PointRGB;
using dynavoid::Pose;

/// D435-like 424x240, fx = fy = 230 px (hfov ~85 deg).
inline Intrinsics intrinsics() {
  Intrinsics k;
  k.width = 424;
  k.height = 240;
  k.fx = k.fy = 230;
  k.cx = 212;
  k.cy = 120;
  return k;
}

/// Optical frame -> E for a level camera at `pos` looking along E heading `yaw`
/// (0 = +x): optical z = heading, optical x = right, optical y = down.
inline Pose camera_pose(const Eigen::Vector3d& pos, double yaw = 0) {
  const Eigen::Vector3d z(std::cos(yaw), std::sin(yaw), 0);
  const Eigen::Vector3d x(std::sin(yaw), -std::cos(yaw), 0);
  const Eigen::Vector3d y(0, 0, -1);
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = pos;
  return T;
}

/// A face facing the camera on -x: plane x = x0, y in [yc-hy, yc+hy], z in
/// [zc-hz, zc+hz], sampled every `step` m, with an optional bulge towards the
/// camera: x = x0 + bulge * ((y-yc)^2 + (z-zc)^2).
inline void add_front_face(std::vector<PointRGB>& out, double x0, double yc, double zc, double hy,
                           double hz, double step, std::uint8_t r, std::uint8_t g, std::uint8_t b,
                           double bulge = 0) {
  const int ny = static_cast<int>(std::lround(2 * hy / step)), nz = static_cast<int>(std::lround(2 * hz / step));
  for (int i = 0; i <= ny; ++i)
    for (int j = 0; j <= nz; ++j) {
      const double y = yc - hy + i * step, z = zc - hz + j * step;
      const double x = x0 + bulge * ((y - yc) * (y - yc) + (z - zc) * (z - zc));
      out.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), r, g, b});
    }
}

/// A side face y = y0 from x in [x0, x0 + len], z in [zc-hz, zc+hz].
inline void add_side_face(std::vector<PointRGB>& out, double y0, double x0, double len, double zc,
                          double hz, double step, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const int nx = static_cast<int>(std::lround(len / step)), nz = static_cast<int>(std::lround(2 * hz / step));
  for (int i = 1; i <= nx; ++i)  // i = 0 is the front face's edge
    for (int j = 0; j <= nz; ++j)
      out.push_back({static_cast<float>(x0 + i * step), static_cast<float>(y0),
                     static_cast<float>(zc - hz + j * step), r, g, b});
}

inline Cloud cloud_at(double t, std::vector<PointRGB> pts) {
  Cloud c;
  c.stamp = t;
  c.points = std::move(pts);
  return c;
}

/// The paper's method as written, without this project's additions (each is a
/// switch, tested on its own in test_estimator.cpp): observed position = cluster
/// mean, track point = centre of the n_c closest points, no count guard, no second
/// gate, coasting for t_kf, no manoeuvre reset, no release of a dynamic track, one
/// Q and R, the paper's FOV overlap; the static map only with `map`.
inline dynavoid::perception::PerceptionParams paper_method(bool map = false) {
  dynavoid::perception::PerceptionParams p;
  p.static_map.enabled = map;
  p.occlusion_completion = 0;
  p.position_vertical_from_aabb = false;
  p.track_point_bearing = dynavoid::perception::TrackPointBearing::kClosest;
  p.max_count_change = 0;
  p.count_guard_fallback = false;
  p.gate_last_observation = false;
  p.coast_clear_misses = 0;
  p.kf.maneuver_nis = 0;
  p.dynamic_release = 0;
  p.dynamic_hold_travel = 0;
  p.reid_max_feature_distance = 0;
  p.reid_moving_max_velocity_change = 0;
  p.position_update_without_velocity = false;
  p.track_point_depth_fraction = 0;
  p.kf.accel_input = false;
  p.kf.coast_brake = false;
  p.kf.still_q_diag.clear();  // one Q and R whatever the camera does
  p.kf.still_r_diag.clear();
  p.max_observed_speed = 0.0;
  p.size_hold_time = 0;
  p.edge_velocity = false;
  p.track_point_view_correction = false;
  p.use_fov_overlap = true;
  p.early_velocity = false;
  p.static_map_veto = false;
  p.merge_split = false;
  p.match_position_weight = 0;
  p.track_point_window_quantile = 0;
  p.track_point_band = 0;
  return p;
}

}  // namespace perception_test
