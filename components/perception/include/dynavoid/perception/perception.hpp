// The perception core: one call per world cloud runs the paper's Algorithm 1
// (dynamic environment perception) and returns the obstacle set.
//
//   FOV overlap (3.1) -> DBSCAN (3.1) -> cluster features, track point (eq. 1, 3.2)
//   -> Kalman predict (eq. 2, 3) -> matching (3.1) -> velocity observation,
//   classification, Kalman update (eq. 4-7), S_c rule (3.2) -> static map fusion.
//
// No DDS, no exceptions in process(): bad data is counted and skipped.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dynavoid/common/types.hpp"
#include "dynavoid/perception/cluster_features.hpp"
#include "dynavoid/perception/dbscan.hpp"
#include "dynavoid/perception/fov.hpp"
#include "dynavoid/perception/params.hpp"
#include "dynavoid/perception/static_map.hpp"
#include "dynavoid/perception/tracker.hpp"

namespace dynavoid::perception {

/// Wall-clock time of each stage of the last process() call, milliseconds.
struct PerceptionTimings {
  double fov_ms = 0;       ///< range/NaN filter, camera projection, FOV overlap mask, depth image
  double dbscan_ms = 0;
  double features_ms = 0;  ///< cluster statistics, feature vectors, track points, map prior
  double matching_ms = 0;  ///< gating + one-to-one assignment
  double kf_ms = 0;        ///< predict + velocity observation + classification + update
  double map_ms = 0;       ///< map fusion, clearing, map obstacle extraction
  double total_ms = 0;
};

/// Cumulative counters since construction (or reset()).
struct PerceptionCounters {
  std::uint64_t frames = 0;             ///< process() calls
  std::uint64_t invalid_frames = 0;     ///< bad pose / intrinsics / stamp: frame skipped
  std::uint64_t out_of_order_frames = 0;  ///< stamp not after the previous one: skipped
  std::uint64_t empty_clouds = 0;
  std::uint64_t nan_points = 0;         ///< non-finite points dropped
  std::uint64_t out_of_range_points = 0;  ///< deeper than max_range, dropped
  std::uint64_t points_used = 0;
  std::uint64_t points_in_overlap = 0;
  std::uint64_t clusters = 0;
  std::uint64_t noise_points = 0;       ///< DBSCAN noise
  std::uint64_t merges_split = 0;       ///< clusters divided among the tracks they merged (merge_split)
};

class Perception {
 public:
  /// p must be valid (PerceptionParams::validate()); throws std::invalid_argument
  /// naming the key otherwise (construction time only).
  explicit Perception(const PerceptionParams& p);

  /// Processes one world cloud (frame E, stamp = exposure time) taken by the camera
  /// at camera_pose (optical frame -> E) with intr; points deeper than max_range
  /// (camera z) are dropped. The previous views are kept internally (the FOV
  /// overlap uses the view closest to d_t ago). Returns the obstacle set stamped
  /// with the cloud stamp: every tracked obstacle (matched or coasting for up to
  /// t_kf), clusters that left tracking this frame, and static-map obstacles not
  /// observed in this frame. An invalid or out-of-order frame is counted and the
  /// previous set is returned unchanged.
  const ObstacleSet& process(const Cloud& world_cloud, const Pose& camera_pose,
                             const Intrinsics& intr, double max_range);
  /// Same, with params.max_range.
  const ObstacleSet& process(const Cloud& world_cloud, const Pose& camera_pose,
                             const Intrinsics& intr) {
    return process(world_cloud, camera_pose, intr, p_.max_range);
  }

  const ObstacleSet& obstacles() const { return out_; }
  const PerceptionTimings& timings() const { return timings_; }
  const PerceptionCounters& counters() const { return counters_; }
  const Tracker& tracker() const { return tracker_; }
  const StaticMap& static_map() const { return map_; }
  /// Clusters of the last frame (the cloud after filtering, in cluster order).
  const std::vector<ClusterObservation>& clusters() const { return clusters_; }
  const PerceptionParams& params() const { return p_; }

 private:
  struct StampedView {
    TimeS t = 0;
    CameraView view;
  };
  const CameraView& previous_view(TimeS t, const CameraView& current) const;
  /// merge_split: divides the clusters of labels_ (nc of them) that merged tracks
  /// matched apart in the previous frame; returns the new cluster count.
  int split_merged_clusters(TimeS t, int nc);

  PerceptionParams p_;
  Dbscan dbscan_;
  ClusterFeatureExtractor features_;
  Tracker tracker_;
  StaticMap map_;
  DepthImage depth_;
  // per-frame buffers, reused
  std::vector<PointRGB> points_;
  std::vector<Eigen::Vector3f> cam_;
  std::vector<std::uint8_t> overlap_;
  std::vector<std::uint32_t> cluster_start_, cluster_idx_, cursor_;
  std::vector<int> labels_;  ///< DBSCAN's labels, with merge_split's divisions
  struct SplitSeed {
    Eigen::Vector2f xy;  ///< predicted horizontal position of a track's cluster mean
    std::uint32_t count; ///< its last cluster's size
    bool dynamic;
  };
  std::vector<SplitSeed> seeds_, members_;
  std::vector<Eigen::Vector2f> box_lo_, box_hi_;
  std::vector<std::uint32_t> box_count_;
  std::vector<Eigen::Vector2d> centre_sum_;
  std::vector<std::uint32_t> centre_n_, split_idx_;
  std::vector<ClusterObservation> clusters_;
  static constexpr int kViews = 64;
  std::array<StampedView, kViews> views_{};
  int views_head_ = 0, views_size_ = 0;
  bool have_last_ = false;
  TimeS last_stamp_ = 0;
  ObstacleSet out_;
  PerceptionTimings timings_;
  PerceptionCounters counters_;
};

}  // namespace dynavoid::perception
