#include "dynavoid/perception/params.hpp"

#include <string>

namespace dynavoid::perception {

using runtime::first_invalid;
using runtime::Invalid;
using runtime::require_non_negative;
using runtime::require_positive;
using runtime::require_range;
using runtime::Validation;

namespace {
Validation require_diag6(const char* key, const std::vector<double>& d, bool allow_zero) {
  if (d.size() != 6)
    return Invalid{key, "must hold 6 values [px py pz vx vy vz] (got " + std::to_string(d.size()) +
                            ")"};
  for (double v : d)
    if (!(allow_zero ? v >= 0 : v > 0))
      return Invalid{key, std::string("values must be ") + (allow_zero ? ">= 0" : "> 0") +
                              " (got " + std::to_string(v) + ")"};
  return std::nullopt;
}

// Empty (not set) or as require_diag6.
Validation require_diag6_or_empty(const char* key, const std::vector<double>& d, bool allow_zero) {
  return d.empty() ? std::nullopt : require_diag6(key, d, allow_zero);
}
}  // namespace

const char* to_string(TrackPointBearing b) {
  switch (b) {
    case TrackPointBearing::kClosest: return "closest";
    case TrackPointBearing::kMiddle: return "middle";
    case TrackPointBearing::kCluster: return "cluster";
  }
  return "invalid";
}

Validation PerceptionParams::validate() const {
  return first_invalid({
      require_positive("max_range", max_range),
      require_range("min_depth", min_depth, 0.0, max_range),
      require_positive("dbscan.eps", dbscan.eps),
      require_range("dbscan.min_pts", dbscan.min_pts, 1, 1e6),
      require_positive("d_m", d_m),
      require_positive("t_kf", t_kf),
      require_range("n_c", n_c, 1, 1e6),
      (alpha > 0 && alpha <= 1) ? Validation{} : Invalid{"alpha", "must be in (0, 1] (got " +
                                                                     std::to_string(alpha) + ")"},
      require_positive("d_t", d_t),
      require_non_negative("v_dy", v_dy),
      require_range("s_c", s_c, 1, 1e6),
      require_range("dynamic_confirm", dynamic_confirm, 1, 1e6),
      require_range("dynamic_release", dynamic_release, 0, 1e6),
      require_non_negative("dynamic_hold_travel", dynamic_hold_travel),
      require_non_negative("reid_max_feature_distance", reid_max_feature_distance),
      require_positive("reid_gate", reid_gate),
      require_non_negative("reid_moving_max_velocity_change", reid_moving_max_velocity_change),
      require_positive("reid_time", reid_time),
      require_non_negative("reid_reversal_carry", reid_reversal_carry),
      require_positive("occlusion_velocity_noise", occlusion_velocity_noise),
      require_non_negative("occlusion_velocity_max_camera_speed", occlusion_velocity_max_camera_speed),
      require_non_negative("max_observed_speed", max_observed_speed),
      require_range("kf.border_velocity_noise", kf.border_velocity_noise, 1.0, 1e6),
      require_range("kf.hidden_edge_position_noise", kf.hidden_edge_position_noise, 1.0, 1e6),
      require_range("kf.border_depth_velocity_noise", kf.border_depth_velocity_noise, 0.0, 1e6),
      require_range("reid_duplicate_color_distance", reid_duplicate_color_distance, 0.0, 1.0),
      require_range("track_point_depth_fraction", track_point_depth_fraction, 0.0, 1.0),
      require_range("track_point_band", track_point_band, 0.0, 1.0),
      require_non_negative("track_point_band_min_height", track_point_band_min_height),
      require_non_negative("shape.max_camera_speed", shape.max_camera_speed),
      require_non_negative("shape.max_camera_rate", shape.max_camera_rate),
      require_range("shape.max_points", shape.max_points, 8, 100000),
      require_positive("shape.cell", shape.cell),
      require_range("shape.inlier_start", shape.inlier_start, 1e-3, shape.cell),
      require_range("shape.inlier_end", shape.inlier_end, 1e-3, shape.inlier_start),
      require_range("shape.iterations", shape.iterations, 1, 100),
      require_range("shape.min_inlier_share", shape.min_inlier_share, 0.0, 1.0),
      require_range("shape.common_radius", shape.common_radius, 1e-3, shape.cell),
      require_range("track_point_window_quantile", track_point_window_quantile, 0.0, 0.45),
      require_range("max_count_change", max_count_change, 0.0, 1.0),
      require_non_negative("match_position_weight", match_position_weight),
      require_non_negative("merge_split_min_separation", merge_split_min_separation),
      require_range("merge_split_iterations", merge_split_iterations, 0, 100),
      require_non_negative("edge_occluder_margin", edge_occluder_margin),
      require_non_negative("count_guard_max_camera_speed", count_guard_max_camera_speed),
      require_non_negative("count_guard_max_camera_rate", count_guard_max_camera_rate),
      require_range("coast_clear_misses", coast_clear_misses, 0, 1e6),
      require_non_negative("coast_clear_depth_margin", coast_clear_depth_margin),
      require_range("occlusion_completion", occlusion_completion, 0.0, 4.0),
      require_range("min_overlap_fraction", min_overlap_fraction, 0.0, 1.0),
      require_range("max_tracks", max_tracks, 1, 1e6),
      require_diag6("kf.q_diag", kf.q_diag, true),
      require_diag6("kf.r_diag", kf.r_diag, false),
      require_diag6("kf.p0_diag", kf.p0_diag, false),
      require_diag6_or_empty("kf.still_q_diag", kf.still_q_diag, true),
      require_diag6_or_empty("kf.still_r_diag", kf.still_r_diag, false),
      require_non_negative("kf.maneuver_nis", kf.maneuver_nis),
      require_positive("kf.maneuver_min_window", kf.maneuver_min_window),
      require_positive("early_velocity_min_window", early_velocity_min_window),
      require_positive("kf.accel_window", kf.accel_window),
      require_non_negative("size_hold_time", size_hold_time),
      require_non_negative("kf.accel_max", kf.accel_max),
      require_non_negative("kf.accel_min_snr", kf.accel_min_snr),
      require_non_negative("kf.accel_max_camera_speed", kf.accel_max_camera_speed),
      require_non_negative("kf.accel_max_camera_rate", kf.accel_max_camera_rate),
      require_positive("feature.max_points", feature.max_points),
      require_positive("feature.max_variance", feature.max_variance),
      require_positive("feature.max_volume", feature.max_volume),
      require_positive("static_map.voxel_size", static_map.voxel_size),
      require_positive("static_map.radius", static_map.radius),
      require_positive("static_map.forget_time", static_map.forget_time),
      require_range("static_map.clear_misses", static_map.clear_misses, 1, 1e6),
      require_range("static_map.max_voxels", static_map.max_voxels, 1, 1e8),
      require_range("static_map.max_obstacles", static_map.max_obstacles, 0, 1e6),
      require_range("static_map.depth_cell_px", static_map.depth_cell_px, 1, 1e4),
  });
}

void read(runtime::ParamReader& r, PerceptionParams& p) {
  r.get("max_range", p.max_range);
  r.get("min_depth", p.min_depth);
  {
    auto c = r.child("dbscan");
    c.get("eps", p.dbscan.eps);
    c.get("min_pts", p.dbscan.min_pts);
    c.finish();
  }
  r.get("d_m", p.d_m);
  r.get("t_kf", p.t_kf);
  r.get("n_c", p.n_c);
  r.get("alpha", p.alpha);
  r.get("track_point_window_quantile", p.track_point_window_quantile);
  r.get("d_t", p.d_t);
  r.get("v_dy", p.v_dy);
  r.get("s_c", p.s_c);
  r.get("dynamic_confirm", p.dynamic_confirm);
  r.get("static_map_veto", p.static_map_veto);
  r.get("early_velocity", p.early_velocity);
  r.get("early_velocity_min_window", p.early_velocity_min_window);
  r.get("report_unconfirmed_velocity", p.report_unconfirmed_velocity);
  r.get("unconfirmed_coast", p.unconfirmed_coast);
  r.get("dynamic_release", p.dynamic_release);
  r.get("dynamic_hold_travel", p.dynamic_hold_travel);
  r.get("reid_max_feature_distance", p.reid_max_feature_distance);
  r.get("reid_gate", p.reid_gate);
  r.get("reid_moving_max_velocity_change", p.reid_moving_max_velocity_change);
  r.get("position_update_without_velocity", p.position_update_without_velocity);
  r.get("reid_time", p.reid_time);
  r.get("reid_reversal", p.reid_reversal);
  r.get("reid_reversal_accel", p.reid_reversal_accel);
  r.get("reid_reversal_carry", p.reid_reversal_carry);
  r.get("reid_duplicate_color_distance", p.reid_duplicate_color_distance);
  r.get("use_feature_vector", p.use_feature_vector);
  r.get("use_track_point", p.use_track_point);
  if (r.has("track_point_bearing")) {
    std::string b;
    r.get("track_point_bearing", b);
    if (b == "closest") p.track_point_bearing = TrackPointBearing::kClosest;
    else if (b == "middle") p.track_point_bearing = TrackPointBearing::kMiddle;
    else if (b == "cluster") p.track_point_bearing = TrackPointBearing::kCluster;
    else
      throw runtime::ConfigError(r.file(), r.key_path("track_point_bearing"),
                                 "must be closest, middle or cluster (got '" + b + "')");
  }
  r.get("track_point_depth_fraction", p.track_point_depth_fraction);
  r.get("track_point_band", p.track_point_band);
  r.get("track_point_band_min_height", p.track_point_band_min_height);
  r.get("max_count_change", p.max_count_change);
  r.get("count_guard_fallback", p.count_guard_fallback);
  r.get("merge_split", p.merge_split);
  r.get("merge_split_min_separation", p.merge_split_min_separation);
  r.get("merge_split_iterations", p.merge_split_iterations);
  r.get("edge_velocity", p.edge_velocity);
  r.get("track_point_view_correction", p.track_point_view_correction);
  r.get("edge_occluders", p.edge_occluders);
  r.get("edge_occluder_margin", p.edge_occluder_margin);
  r.get("occlusion_velocity", p.occlusion_velocity);
  r.get("occlusion_velocity_noise", p.occlusion_velocity_noise);
  r.get("max_observed_speed", p.max_observed_speed);
  r.get("occlusion_velocity_max_camera_speed", p.occlusion_velocity_max_camera_speed);
  r.get("count_guard_max_camera_speed", p.count_guard_max_camera_speed);
  r.get("count_guard_max_camera_rate", p.count_guard_max_camera_rate);
  r.get("gate_last_observation", p.gate_last_observation);
  r.get("match_position_weight", p.match_position_weight);
  r.get("coast_clear_misses", p.coast_clear_misses);
  r.get("coast_clear_depth_margin", p.coast_clear_depth_margin);
  r.get("position_vertical_from_aabb", p.position_vertical_from_aabb);
  r.get("occlusion_completion", p.occlusion_completion);
  r.get("use_fov_overlap", p.use_fov_overlap);
  r.get("min_overlap_fraction", p.min_overlap_fraction);
  r.get("max_tracks", p.max_tracks);
  r.get("size_hold_time", p.size_hold_time);
  {
    auto c = r.child("kf");
    c.get("q_diag", p.kf.q_diag);
    c.get("r_diag", p.kf.r_diag);
    c.get("p0_diag", p.kf.p0_diag);
    c.get("still_q_diag", p.kf.still_q_diag);
    c.get("still_r_diag", p.kf.still_r_diag);
    c.get("maneuver_nis", p.kf.maneuver_nis);
    c.get("maneuver_min_window", p.kf.maneuver_min_window);
    c.get("border_guard", p.kf.border_guard);
    c.get("border_velocity_noise", p.kf.border_velocity_noise);
    c.get("hidden_edge_position_noise", p.kf.hidden_edge_position_noise);
    c.get("border_depth_velocity_noise", p.kf.border_depth_velocity_noise);
    c.get("occlusion_guard", p.kf.occlusion_guard);
    c.get("accel_input", p.kf.accel_input);
    c.get("accel_window", p.kf.accel_window);
    c.get("accel_max", p.kf.accel_max);
    c.get("accel_min_snr", p.kf.accel_min_snr);
    c.get("accel_horizontal", p.kf.accel_horizontal);
    c.get("accel_max_camera_speed", p.kf.accel_max_camera_speed);
    c.get("accel_max_camera_rate", p.kf.accel_max_camera_rate);
    c.get("coast_brake", p.kf.coast_brake);
    c.finish();
  }
  {
    auto c = r.child("shape");
    auto& m = p.shape;
    c.get("velocity", m.velocity);
    c.get("max_camera_speed", m.max_camera_speed);
    c.get("max_camera_rate", m.max_camera_rate);
    c.get("view_correction", m.view_correction);
    c.get("max_points", m.max_points);
    c.get("cell", m.cell);
    c.get("inlier_start", m.inlier_start);
    c.get("inlier_end", m.inlier_end);
    c.get("iterations", m.iterations);
    c.get("min_inlier_share", m.min_inlier_share);
    c.get("common_radius", m.common_radius);
    c.finish();
  }
  {
    auto c = r.child("feature");
    c.get("max_points", p.feature.max_points);
    c.get("max_variance", p.feature.max_variance);
    c.get("max_volume", p.feature.max_volume);
    c.finish();
  }
  {
    auto c = r.child("static_map");
    auto& m = p.static_map;
    c.get("enabled", m.enabled);
    c.get("voxel_size", m.voxel_size);
    c.get("radius", m.radius);
    c.get("forget_time", m.forget_time);
    c.get("clear_misses", m.clear_misses);
    c.get("max_voxels", m.max_voxels);
    c.get("max_obstacles", m.max_obstacles);
    c.get("depth_cell_px", m.depth_cell_px);
    c.finish();
  }
  r.finish();
}

PerceptionParams load_params(const std::string& file) {
  auto r = runtime::ParamReader::from_file(file);
  PerceptionParams p;
  read(r, p);
  runtime::throw_if_invalid(p.validate(), file);
  return p;
}

}  // namespace dynavoid::perception
