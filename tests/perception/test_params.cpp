// PerceptionParams: defaults, validation, YAML reading.
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "dynavoid/perception/params.hpp"

using dynavoid::perception::PerceptionParams;
using dynavoid::runtime::ConfigError;
using dynavoid::runtime::ParamReader;

namespace {
PerceptionParams read_text(const std::string& yaml) {
  auto r = ParamReader::from_string(yaml, "test.yaml");
  PerceptionParams p;
  dynavoid::perception::read(r, p);
  return p;
}
std::string error_of(const std::string& yaml) {
  try {
    read_text(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(PerceptionParams, DefaultsAreValidAndArePaperTable2) {
  // GIVEN the defaults
  const PerceptionParams p;
  // THEN they validate and equal Table 2 / section 5.1
  EXPECT_FALSE(p.validate().has_value());
  EXPECT_DOUBLE_EQ(p.dbscan.eps, 0.3);
  EXPECT_EQ(p.dbscan.min_pts, 18);
  EXPECT_DOUBLE_EQ(p.d_m, 0.9);
  EXPECT_DOUBLE_EQ(p.t_kf, 0.7);
  EXPECT_EQ(p.n_c, 12);
  EXPECT_DOUBLE_EQ(p.alpha, 0.5);
  EXPECT_DOUBLE_EQ(p.d_t, 0.2);
  EXPECT_DOUBLE_EQ(p.v_dy, 0.3);
  EXPECT_EQ(p.s_c, 3);
  EXPECT_DOUBLE_EQ(p.max_range, 8.0);
  EXPECT_TRUE(p.use_feature_vector && p.use_track_point);
  EXPECT_FALSE(p.use_fov_overlap);  // the paper's FOV overlap is a switch, off by default
}

TEST(PerceptionParams, ConfigFileHoldsTheDefaults) {
  // GIVEN config/perception.yaml WHEN loaded THEN every value equals the default
  const auto p = dynavoid::perception::load_params(DYNAVOID_SOURCE_DIR "/config/perception.yaml");
  const PerceptionParams d;
  EXPECT_EQ(p.max_range, d.max_range);
  EXPECT_EQ(p.min_depth, d.min_depth);
  EXPECT_EQ(p.dbscan.eps, d.dbscan.eps);
  EXPECT_EQ(p.dbscan.min_pts, d.dbscan.min_pts);
  EXPECT_EQ(p.d_m, d.d_m);
  EXPECT_EQ(p.t_kf, d.t_kf);
  EXPECT_EQ(p.n_c, d.n_c);
  EXPECT_EQ(p.alpha, d.alpha);
  EXPECT_EQ(p.d_t, d.d_t);
  EXPECT_EQ(p.v_dy, d.v_dy);
  EXPECT_EQ(p.s_c, d.s_c);
  EXPECT_EQ(p.dynamic_confirm, d.dynamic_confirm);
  EXPECT_EQ(p.dynamic_release, d.dynamic_release);
  EXPECT_EQ(p.dynamic_hold_travel, d.dynamic_hold_travel);
  EXPECT_EQ(p.reid_max_feature_distance, d.reid_max_feature_distance);
  EXPECT_EQ(p.reid_gate, d.reid_gate);
  EXPECT_EQ(p.reid_moving_max_velocity_change, d.reid_moving_max_velocity_change);
  EXPECT_EQ(p.reid_time, d.reid_time);
  EXPECT_EQ(p.reid_reversal, d.reid_reversal);
  EXPECT_EQ(p.reid_reversal_accel, d.reid_reversal_accel);
  EXPECT_EQ(p.reid_reversal_carry, d.reid_reversal_carry);
  EXPECT_EQ(p.position_update_without_velocity, d.position_update_without_velocity);
  EXPECT_EQ(p.track_point_depth_fraction, d.track_point_depth_fraction);
  EXPECT_EQ(p.track_point_band, d.track_point_band);
  EXPECT_EQ(p.track_point_band_min_height, d.track_point_band_min_height);
  EXPECT_EQ(p.track_point_bearing, d.track_point_bearing);
  EXPECT_EQ(p.max_count_change, d.max_count_change);
  EXPECT_EQ(p.count_guard_fallback, d.count_guard_fallback);
  EXPECT_EQ(p.count_guard_max_camera_speed, d.count_guard_max_camera_speed);
  EXPECT_EQ(p.count_guard_max_camera_rate, d.count_guard_max_camera_rate);
  EXPECT_EQ(p.gate_last_observation, d.gate_last_observation);
  EXPECT_EQ(p.coast_clear_misses, d.coast_clear_misses);
  EXPECT_EQ(p.coast_clear_depth_margin, d.coast_clear_depth_margin);
  EXPECT_EQ(p.position_vertical_from_aabb, d.position_vertical_from_aabb);
  EXPECT_EQ(p.occlusion_completion, d.occlusion_completion);
  EXPECT_EQ(p.kf.maneuver_nis, d.kf.maneuver_nis);
  EXPECT_EQ(p.kf.maneuver_min_window, d.kf.maneuver_min_window);
  EXPECT_EQ(p.kf.border_guard, d.kf.border_guard);
  EXPECT_EQ(p.kf.border_velocity_noise, d.kf.border_velocity_noise);
  EXPECT_EQ(p.kf.hidden_edge_position_noise, d.kf.hidden_edge_position_noise);
  EXPECT_EQ(p.kf.border_depth_velocity_noise, d.kf.border_depth_velocity_noise);
  EXPECT_EQ(p.kf.occlusion_guard, d.kf.occlusion_guard);
  EXPECT_EQ(p.kf.accel_input, d.kf.accel_input);
  EXPECT_EQ(p.kf.accel_window, d.kf.accel_window);
  EXPECT_EQ(p.kf.accel_max, d.kf.accel_max);
  EXPECT_EQ(p.kf.accel_min_snr, d.kf.accel_min_snr);
  EXPECT_EQ(p.kf.accel_horizontal, d.kf.accel_horizontal);
  EXPECT_EQ(p.kf.accel_max_camera_speed, d.kf.accel_max_camera_speed);
  EXPECT_EQ(p.kf.accel_max_camera_rate, d.kf.accel_max_camera_rate);
  EXPECT_EQ(p.kf.coast_brake, d.kf.coast_brake);
  EXPECT_EQ(p.max_observed_speed, d.max_observed_speed);
  EXPECT_EQ(p.shape.velocity, d.shape.velocity);
  EXPECT_EQ(p.shape.max_camera_speed, d.shape.max_camera_speed);
  EXPECT_EQ(p.shape.max_camera_rate, d.shape.max_camera_rate);
  EXPECT_EQ(p.shape.view_correction, d.shape.view_correction);
  EXPECT_EQ(p.shape.max_points, d.shape.max_points);
  EXPECT_EQ(p.shape.cell, d.shape.cell);
  EXPECT_EQ(p.shape.inlier_start, d.shape.inlier_start);
  EXPECT_EQ(p.shape.inlier_end, d.shape.inlier_end);
  EXPECT_EQ(p.shape.iterations, d.shape.iterations);
  EXPECT_EQ(p.shape.min_inlier_share, d.shape.min_inlier_share);
  EXPECT_EQ(p.shape.common_radius, d.shape.common_radius);
  EXPECT_EQ(p.size_hold_time, d.size_hold_time);
  EXPECT_EQ(p.static_map_veto, d.static_map_veto);
  EXPECT_EQ(p.early_velocity, d.early_velocity);
  EXPECT_EQ(p.early_velocity_min_window, d.early_velocity_min_window);
  EXPECT_EQ(p.edge_velocity, d.edge_velocity);
  EXPECT_EQ(p.track_point_view_correction, d.track_point_view_correction);
  EXPECT_EQ(p.edge_occluders, d.edge_occluders);
  EXPECT_EQ(p.edge_occluder_margin, d.edge_occluder_margin);
  EXPECT_EQ(p.use_feature_vector, d.use_feature_vector);
  EXPECT_EQ(p.use_track_point, d.use_track_point);
  EXPECT_EQ(p.use_fov_overlap, d.use_fov_overlap);
  EXPECT_EQ(p.min_overlap_fraction, d.min_overlap_fraction);
  EXPECT_EQ(p.max_tracks, d.max_tracks);
  EXPECT_EQ(p.kf.q_diag, d.kf.q_diag);
  EXPECT_EQ(p.kf.r_diag, d.kf.r_diag);
  EXPECT_EQ(p.kf.p0_diag, d.kf.p0_diag);
  EXPECT_EQ(p.kf.still_q_diag, d.kf.still_q_diag);
  EXPECT_EQ(p.kf.still_r_diag, d.kf.still_r_diag);
  EXPECT_EQ(p.feature.max_points, d.feature.max_points);
  EXPECT_EQ(p.feature.max_variance, d.feature.max_variance);
  EXPECT_EQ(p.feature.max_volume, d.feature.max_volume);
  EXPECT_EQ(p.static_map.enabled, d.static_map.enabled);
  EXPECT_EQ(p.static_map.voxel_size, d.static_map.voxel_size);
  EXPECT_EQ(p.static_map.radius, d.static_map.radius);
  EXPECT_EQ(p.static_map.forget_time, d.static_map.forget_time);
  EXPECT_EQ(p.static_map.clear_misses, d.static_map.clear_misses);
  EXPECT_EQ(p.static_map.max_voxels, d.static_map.max_voxels);
  EXPECT_EQ(p.static_map.max_obstacles, d.static_map.max_obstacles);
  EXPECT_EQ(p.static_map.depth_cell_px, d.static_map.depth_cell_px);
}

TEST(PerceptionParams, InvalidValuesNameTheKey) {
  struct Case {
    const char* key;
    std::function<void(PerceptionParams&)> mutate;
  };
  const Case cases[] = {
      {"max_range", [](PerceptionParams& p) { p.max_range = 0; }},
      {"min_depth", [](PerceptionParams& p) { p.min_depth = -1; }},
      {"dbscan.eps", [](PerceptionParams& p) { p.dbscan.eps = 0; }},
      {"dbscan.min_pts", [](PerceptionParams& p) { p.dbscan.min_pts = 0; }},
      {"d_m", [](PerceptionParams& p) { p.d_m = -0.1; }},
      {"t_kf", [](PerceptionParams& p) { p.t_kf = 0; }},
      {"n_c", [](PerceptionParams& p) { p.n_c = 0; }},
      {"alpha", [](PerceptionParams& p) { p.alpha = 1.5; }},
      {"alpha", [](PerceptionParams& p) { p.alpha = 0; }},
      {"d_t", [](PerceptionParams& p) { p.d_t = 0; }},
      {"v_dy", [](PerceptionParams& p) { p.v_dy = -1; }},
      {"s_c", [](PerceptionParams& p) { p.s_c = 0; }},
      {"dynamic_confirm", [](PerceptionParams& p) { p.dynamic_confirm = 0; }},
      {"dynamic_hold_travel", [](PerceptionParams& p) { p.dynamic_hold_travel = -0.1; }},
      {"reid_max_feature_distance", [](PerceptionParams& p) { p.reid_max_feature_distance = -1; }},
      {"reid_gate", [](PerceptionParams& p) { p.reid_gate = 0; }},
      {"reid_moving_max_velocity_change", [](PerceptionParams& p) { p.reid_moving_max_velocity_change = -1; }},
      {"reid_time", [](PerceptionParams& p) { p.reid_time = 0; }},
      {"track_point_depth_fraction", [](PerceptionParams& p) { p.track_point_depth_fraction = 1.5; }},
      {"track_point_depth_fraction", [](PerceptionParams& p) { p.track_point_depth_fraction = -0.1; }},
      {"track_point_band", [](PerceptionParams& p) { p.track_point_band = 1.5; }},
      {"track_point_band", [](PerceptionParams& p) { p.track_point_band = -0.1; }},
      {"track_point_band_min_height", [](PerceptionParams& p) { p.track_point_band_min_height = -1; }},
      {"min_overlap_fraction", [](PerceptionParams& p) { p.min_overlap_fraction = 1.1; }},
      {"max_tracks", [](PerceptionParams& p) { p.max_tracks = 0; }},
      {"kf.q_diag", [](PerceptionParams& p) { p.kf.q_diag = {1, 1, 1, 1, 1}; }},
      {"kf.q_diag", [](PerceptionParams& p) { p.kf.q_diag[3] = -1; }},
      {"kf.r_diag", [](PerceptionParams& p) { p.kf.r_diag[0] = 0; }},
      {"kf.p0_diag", [](PerceptionParams& p) { p.kf.p0_diag = {}; }},
      {"kf.still_q_diag", [](PerceptionParams& p) { p.kf.still_q_diag = {1, 1, 1}; }},
      {"kf.still_r_diag", [](PerceptionParams& p) { p.kf.still_r_diag = {1, 1, 1, 1, 1, 0}; }},
      {"kf.border_velocity_noise", [](PerceptionParams& p) { p.kf.border_velocity_noise = 0.5; }},
      {"kf.hidden_edge_position_noise", [](PerceptionParams& p) { p.kf.hidden_edge_position_noise = 0.5; }},
      {"kf.border_depth_velocity_noise", [](PerceptionParams& p) { p.kf.border_depth_velocity_noise = -1; }},
      {"feature.max_points", [](PerceptionParams& p) { p.feature.max_points = 0; }},
      {"feature.max_variance", [](PerceptionParams& p) { p.feature.max_variance = 0; }},
      {"feature.max_volume", [](PerceptionParams& p) { p.feature.max_volume = -2; }},
      {"shape.max_camera_speed", [](PerceptionParams& p) { p.shape.max_camera_speed = -1; }},
      {"shape.max_points", [](PerceptionParams& p) { p.shape.max_points = 4; }},
      {"shape.cell", [](PerceptionParams& p) { p.shape.cell = 0; }},
      {"shape.inlier_start", [](PerceptionParams& p) { p.shape.inlier_start = 0.2; }},  // wider than a cell
      {"shape.inlier_end", [](PerceptionParams& p) { p.shape.inlier_end = 0.14; p.shape.inlier_start = 0.12; }},
      {"shape.iterations", [](PerceptionParams& p) { p.shape.iterations = 0; }},
      {"shape.min_inlier_share", [](PerceptionParams& p) { p.shape.min_inlier_share = 1.5; }},
      {"shape.common_radius", [](PerceptionParams& p) { p.shape.common_radius = 0.5; }},
      {"static_map.voxel_size", [](PerceptionParams& p) { p.static_map.voxel_size = 0; }},
      {"static_map.radius", [](PerceptionParams& p) { p.static_map.radius = 0; }},
      {"static_map.forget_time", [](PerceptionParams& p) { p.static_map.forget_time = 0; }},
      {"static_map.clear_misses", [](PerceptionParams& p) { p.static_map.clear_misses = 0; }},
      {"static_map.max_voxels", [](PerceptionParams& p) { p.static_map.max_voxels = 0; }},
      {"static_map.max_obstacles", [](PerceptionParams& p) { p.static_map.max_obstacles = -1; }},
      {"static_map.depth_cell_px", [](PerceptionParams& p) { p.static_map.depth_cell_px = 0; }},
  };
  for (const auto& c : cases) {
    // GIVEN valid defaults WHEN one value is made invalid THEN validate names it
    PerceptionParams p;
    c.mutate(p);
    const auto v = p.validate();
    ASSERT_TRUE(v.has_value()) << c.key;
    EXPECT_EQ(v->key, c.key);
    EXPECT_FALSE(v->reason.empty());
  }
}

TEST(PerceptionParams, YamlOverridesAreRead) {
  const auto p = read_text(
      "d_m: 1.2\nn_c: 7\nuse_track_point: false\ndbscan: {eps: 0.25, min_pts: 10}\n"
      "dynamic_hold_travel: 0.5\ntrack_point_depth_fraction: 0.25\ntrack_point_band: 0.3\n"
      "reid_max_feature_distance: 0.3\nreid_gate: 1.5\nreid_time: 0.5\n"
      "position_update_without_velocity: false\n"
      "max_observed_speed: 6.5\n"
      "kf: {q_diag: [1, 2, 3, 4, 5, 6], coast_brake: true, border_velocity_noise: 4, occlusion_guard: false}\nstatic_map: {voxel_size: 0.1, enabled: false}\n"
      "shape: {velocity: true, max_points: 64, common_radius: 0.08}\n");
  EXPECT_TRUE(p.shape.velocity);
  EXPECT_EQ(p.shape.max_points, 64);
  EXPECT_DOUBLE_EQ(p.shape.common_radius, 0.08);
  EXPECT_DOUBLE_EQ(p.d_m, 1.2);
  EXPECT_EQ(p.n_c, 7);
  EXPECT_FALSE(p.use_track_point);
  EXPECT_DOUBLE_EQ(p.dbscan.eps, 0.25);
  EXPECT_EQ(p.dbscan.min_pts, 10);
  EXPECT_DOUBLE_EQ(p.kf.q_diag[5], 6.0);
  EXPECT_TRUE(p.kf.coast_brake);
  EXPECT_DOUBLE_EQ(p.kf.border_velocity_noise, 4.0);
  EXPECT_FALSE(p.kf.occlusion_guard);
  EXPECT_DOUBLE_EQ(p.max_observed_speed, 6.5);
  EXPECT_DOUBLE_EQ(p.static_map.voxel_size, 0.1);
  EXPECT_FALSE(p.static_map.enabled);
  EXPECT_DOUBLE_EQ(p.dynamic_hold_travel, 0.5);
  EXPECT_DOUBLE_EQ(p.track_point_depth_fraction, 0.25);
  EXPECT_DOUBLE_EQ(p.track_point_band, 0.3);
  EXPECT_DOUBLE_EQ(p.reid_max_feature_distance, 0.3);
  EXPECT_DOUBLE_EQ(p.reid_gate, 1.5);
  EXPECT_DOUBLE_EQ(p.reid_time, 0.5);
  EXPECT_FALSE(p.position_update_without_velocity);
  EXPECT_DOUBLE_EQ(p.t_kf, 0.7);  // untouched default
}

TEST(PerceptionParams, WrongTypesAreErrorsNamingTheKey) {
  EXPECT_NE(error_of("d_m: fast").find("test.yaml:d_m"), std::string::npos);
  EXPECT_NE(error_of("n_c: 1.5").find("test.yaml:n_c"), std::string::npos);
  EXPECT_NE(error_of("use_fov_overlap: maybe").find("use_fov_overlap"), std::string::npos);
  EXPECT_NE(error_of("dbscan: {min_pts: many}").find("dbscan.min_pts"), std::string::npos);
  EXPECT_NE(error_of("kf: {r_diag: 3}").find("kf.r_diag"), std::string::npos);
  EXPECT_NE(error_of("static_map: 5").find("static_map"), std::string::npos);
}

TEST(PerceptionParams, UnknownKeysAreErrors) {
  EXPECT_NE(error_of("dm: 0.9").find("test.yaml:dm: unknown key"), std::string::npos);
  EXPECT_NE(error_of("dbscan: {eps: 0.3, minpts: 3}").find("dbscan.minpts: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("static_map: {voxel: 0.3}").find("static_map.voxel: unknown key"),
            std::string::npos);
  EXPECT_EQ(error_of("d_m: 0.8"), "");
}
