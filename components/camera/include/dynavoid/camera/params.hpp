// Parameters of the camera-ingest core (paper section 5.1, "Point cloud filters").
#pragma once

#include "dynavoid/runtime/config.hpp"

namespace dynavoid::camera {

/// All parameters of FrameProcessor. Defaults are the paper's section 5.1 values.
/// YAML keys are the field names (config/camera.yaml).
struct CameraParams {
  // --- distance filter (applied on the Euclidean range |p| from the optical centre) ---
  bool enable_distance_filter = true;  ///< false: only depth 0 (no data) is dropped
  double min_distance = 0.2;           ///< m, points with range < min_distance are dropped
  double max_distance = 8.0;           ///< m, points with range >= max_distance are dropped

  // --- voxel filter: one point (centroid, mean colour) per cubic voxel ---
  bool enable_voxel_filter = true;
  double voxel_size = 0.1;  ///< m, edge of the voxel; grid aligned with the camera origin

  // --- radius outlier filter, on the voxelised cloud ---
  bool enable_outlier_filter = true;
  double outlier_radius = 0.25;  ///< m, neighbourhood radius (inclusive: d <= radius)
  /// A point is KEPT when at least this many OTHER points of the (voxelised) cloud
  /// lie within outlier_radius of it. The paper drops points with <= 13 neighbours,
  /// i.e. keeps >= 14. Same meaning as PCL's RadiusOutlierRemoval::setMinNeighborsInRadius.
  int outlier_min_neighbours = 14;

  // --- frame limits: frames larger than this are rejected (kBadSize) ---
  int max_width = 1280;   ///< px
  int max_height = 720;   ///< px

  /// nullopt when every field is usable, else the first failing key and why.
  runtime::Validation validate() const;
};

/// Reads every CameraParams key present in r (absent keys keep their defaults).
/// Throws runtime::ConfigError on a wrong type. Does not call r.finish(): the caller
/// does, after reading any keys of its own, so unknown keys are rejected there.
void read(runtime::ParamReader& r, CameraParams& p);

}  // namespace dynavoid::camera
