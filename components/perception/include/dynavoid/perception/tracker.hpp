// Multi-obstacle tracker: matching of current clusters to Kalman-predicted tracks,
// velocity observation from the track point, static/dynamic classification and the
// S_c rule (paper 3.1-3.2, Algorithm 1). Plain data in, data out.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "dynavoid/common/types.hpp"
#include "dynavoid/perception/cluster_features.hpp"
#include "dynavoid/perception/kalman.hpp"
#include "dynavoid/perception/params.hpp"
#include "dynavoid/perception/shape_registration.hpp"

namespace dynavoid::perception {

/// One displacement sample of a track: the track point and the overlap mean at t.
struct TrackSample {
  TimeS t = 0;
  Eigen::Vector3d track_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::uint32_t point_count = 0;  ///< cluster size (max_count_change)
  std::array<Eigen::Vector3d, 2> edge{};  ///< silhouette edges (edge_velocity)
  std::array<bool, 2> edge_hidden{true, true};
  Eigen::Vector3d ray = Eigen::Vector3d::UnitX();  ///< viewing ray of the track point
  std::array<bool, 2> edge_occluded{false, false};  ///< a nearer surface beyond the edge (occlusion_velocity)
  std::shared_ptr<const std::vector<Eigen::Vector3f>> shape;  ///< the cluster's points (shape.velocity)
};

struct Track {
  static constexpr int kHistory = 32;  ///< displacement samples kept (>= 2 d_t at 60 Hz)

  std::uint32_t id = 0;
  ConstantVelocityKf kf;
  ObstacleClass cls = ObstacleClass::kUnknown;
  int static_count = 0;   ///< consecutive static classifications (S_c rule)
  int dynamic_count = 0;  ///< consecutive dynamic classifications (dynamic_confirm)
  TimeS t_filter = 0;     ///< time the filter state refers to
  TimeS last_matched = 0;
  TimeS born = 0;         ///< time the track was created
  TimeS t_fast_since = -1;  ///< first of the current run of observations over max_observed_speed; < 0: none
  TimeS t_fast_last = -1;   ///< the latest of them
  TimeS t_maneuver = -1e300;  ///< last manoeuvre (kf.maneuver_nis), re-identification or birth (early_velocity)
  int coast_misses = 0;       ///< consecutive coasting frames seen through (coast_clear_misses)
  int cluster = -1;       ///< index of the cluster matched this frame, -1 when coasting
  bool has_velocity_obs = false;             ///< a velocity observation this frame
  bool occlusion_obs = false;                ///< ... from a count-rejected pair (occlusion_velocity)
  bool border_obs = false;                   ///< ... from a pair clipped by the image border at either end
  bool occluded_obs = false;                 ///< ... from a pair with an edge beside a nearer surface at either end, while the count guard is off (kf.occlusion_guard)
  /// Eq. 2's a_{t-1} for the next prediction (kf.accel_input), zero when unknown.
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  /// kf.coast_brake: the last fitted acceleration, when it opposed the observed
  /// velocity (else zero); its magnitude brakes the filter while no fit follows,
  /// down to rest.
  Eigen::Vector3d brake = Eigen::Vector3d::Zero();
  /// reid_reversal_carry: the acceleration of a turn seen back, eq. 2's input (while
  /// no fit is significant) until carry_until, while the filter is slower than
  /// carry_speed.
  Eigen::Vector3d carry_accel = Eigen::Vector3d::Zero();
  TimeS carry_until = -1e300;
  double carry_speed = 0;
  Eigen::Vector3d velocity_obs = Eigen::Vector3d::Zero();  ///< \hat{v}^m_2 this frame
  // Last observation, relative to the reported position (for coasting output).
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< reported position
  Eigen::Vector3d last_observed = Eigen::Vector3d::Zero();  ///< p^m_2 of the last matched cluster
  Eigen::Vector3d aabb_min_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_max_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d track_point_offset = Eigen::Vector3d::Zero();
  std::uint32_t point_count = 0;
  FeatureVector feature{};  ///< fte of the last matched cluster (ob_1j)
  /// Extent hold (size_hold_time): the union of the matched clusters' boxes per time
  /// bin of size_hold_time / kExtentBins. Horizontal: offsets from the reported
  /// position; vertical: absolute z (a mover's height range stays where it is while
  /// a near camera's view clips its legs or head).
  struct ExtentBin {
    std::int64_t key = INT64_MIN;  ///< floor(t / bin width); INT64_MIN: empty
    Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();
    double z_lo = 0, z_hi = 0;
  };
  static constexpr int kExtentBins = 8;
  std::array<ExtentBin, kExtentBins> extent{};
  std::int64_t extent_key = INT64_MIN;  ///< bin of the last matched frame
  // Ring buffer of displacement samples, oldest first at head.
  std::array<TrackSample, kHistory> history{};
  int hist_head = 0, hist_size = 0;

  void push(const TrackSample& s);
  const TrackSample& sample(int i) const { return history[(hist_head + i) % kHistory]; }
};

struct TrackerCounters {
  std::uint64_t created = 0;
  std::uint64_t deleted_unmatched = 0;  ///< unmatched for longer than t_kf
  std::uint64_t dropped_static = 0;     ///< S_c rule: filter dropped, cluster to the map
  std::uint64_t overflow = 0;           ///< clusters not tracked because of max_tracks
  std::uint64_t count_change_rejected = 0;  ///< displacement pairs rejected by max_count_change
  std::uint64_t maneuvers = 0;          ///< velocity covariance resets (kf.maneuver_nis)
  std::uint64_t deleted_seen_through = 0;  ///< coasting tracks deleted by coast_clear_misses
  std::uint64_t reidentified = 0;       ///< clusters that continued a lost dynamic track
  std::uint64_t reid_reversals = 0;     ///< ... of which came back turned round (reid_reversal)
  std::uint64_t duplicates_taken_over = 0;  ///< new tracks replaced by the dynamic track they split from (reid_duplicate_color_distance)
  std::uint64_t edge_observations = 0;  ///< velocity observations across the view from a free edge
  std::uint64_t shape_observations = 0;  ///< velocity observations from the shape registration (shape.velocity)
  std::uint64_t occlusion_observations = 0;  ///< of them, pairs the count guard rejected (occlusion_velocity)
  std::uint64_t speed_rejected = 0;  ///< velocity observations faster than max_observed_speed, dropped
};

class Tracker {
 public:
  explicit Tracker(const PerceptionParams& p);

  /// Algorithm 1 line 6: deletes tracks unmatched for more than t_kf, then
  /// propagates every filter to t (eq. 2, 3).
  void predict(TimeS t);
  /// Speed (m/s) and turn rate (rad/s) of the camera at this frame, for the count
  /// guard's count_guard_max_camera_speed / _rate.
  void set_camera_motion(double speed, double rate) {
    camera_speed_ = speed;
    camera_rate_ = rate;
  }
  /// The camera's optical axis in E at this frame (kf.border_depth_velocity_noise).
  void set_camera_axis(const Eigen::Vector3d& axis) { camera_axis_ = axis; }
  /// Algorithm 1 line 8: one-to-one matching. Pairs with ||pos(ob_2k) - pos(ob_1j)||
  /// < d_m (pos(ob_1j) = the track's predicted position) are sorted by cost, the
  /// feature distance d_fte (eq. 1) or, without use_feature_vector, the position
  /// distance; then assigned greedily (lowest cost first, each track and cluster
  /// at most once; ties by track id then cluster index).
  void associate(const std::vector<ClusterObservation>& clusters);
  /// Algorithm 1 lines 9-16 for matched tracks, new tracks for unmatched clusters.
  /// Velocity observation \hat{v}^m_2 = (track point now - track point ~d_t ago) /
  /// elapsed (sample closest to d_t with age in [0.75 d_t, 2 d_t]). Classification per
  /// observation: static when |\hat{v}| <= v_dy; dynamic when |\hat{v}| > v_dy and the
  /// filtered speed |v| > v_dy. The filter is updated (eq. 4-6) with every velocity
  /// observation (updating only on |\hat{v}| > v_dy would feed it only the noise
  /// outliers of static obstacles); without one it keeps its prediction (eq. 6,
  /// second branch).
  /// Hysteresis: a track becomes dynamic after dynamic_confirm consecutive dynamic
  /// classifications and then stays dynamic while tracked; a non-dynamic track with
  /// s_c consecutive static classifications is dropped and its cluster is listed in
  /// to_static_map().
  void update(TimeS t, const std::vector<ClusterObservation>& clusters);
  /// Convenience: predict + associate + update.
  void step(TimeS t, const std::vector<ClusterObservation>& clusters) {
    predict(t);
    associate(clusters);
    update(t, clusters);
  }

  /// Coasting tracks (unmatched this frame) for which seen_through(predicted
  /// position) is true count a miss; coast_clear_misses misses in a row delete the
  /// track before t_kf (the camera sees where it should be, and it is not there).
  /// A matched frame resets the count. No-op when coast_clear_misses is 0.
  template <class SeenThrough>
  void clear_seen_through(SeenThrough&& seen_through) {
    if (p_.coast_clear_misses <= 0) return;
    for (auto& tr : tracks_) {
      if (tr.cluster >= 0) {
        tr.coast_misses = 0;
        continue;
      }
      tr.coast_misses = seen_through(tr.kf.position()) ? tr.coast_misses + 1 : 0;
    }
    const auto before = tracks_.size();
    std::erase_if(tracks_, [&](const Track& tr) {
      if (tr.coast_misses < p_.coast_clear_misses) return false;
      remember_lost(tr);
      return true;
    });
    counters_.deleted_seen_through += before - tracks_.size();
  }

  /// Appends one obstacle per live track (matched or coasting), then the clusters
  /// that left tracking this frame (S_c drops, max_tracks overflow).
  void report(std::vector<Obstacle>& out) const;

  const std::vector<Track>& tracks() const { return tracks_; }
  /// Indices of the clusters confirmed static this frame (for map fusion).
  const std::vector<int>& to_static_map() const { return to_map_; }
  /// match()[k] = id of the track cluster k was matched to (0 = none) after associate().
  const std::vector<std::uint32_t>& matches() const { return match_id_; }
  const TrackerCounters& counters() const { return counters_; }

 private:
  double camera_speed_ = 0, camera_rate_ = 0;  // m/s, rad/s: set_camera_motion()
  Eigen::Vector3d camera_axis_ = Eigen::Vector3d::UnitX();  // set_camera_axis()
  /// The camera moves no faster than max_speed and turns no faster than max_rate
  /// (each bound off at 0).
  bool camera_within(double max_speed, double max_rate) const {
    return (max_speed <= 0 || camera_speed_ <= max_speed) &&
           (max_rate <= 0 || camera_rate_ <= max_rate);
  }
  struct Pair {
    double cost;
    int track;
    int cluster;
  };
  Obstacle make_obstacle(const Track& tr) const;
  /// An unknown track reporting its filter velocity (report_unconfirmed_velocity,
  /// unconfirmed_coast).
  bool unconfirmed_mover(const Track& tr) const;
  /// R for tr's observation from cluster c (the still camera's or the moving one's;
  /// kf.hidden_edge_position_noise).
  Mat6 observation_noise(const Track& tr, const ClusterObservation& c) const;
  /// reid_reversal_carry: tr's carried acceleration applies at t (no fit of its own,
  /// within the carry's time, slower than it went).
  bool carrying(const Track& tr, TimeS t) const;
  /// Eq. 2's a for tr's next prediction over dt: its fitted acceleration, else its
  /// brake against the filter's velocity (kf.coast_brake, while the camera is slow),
  /// dropped once the filter is at rest or the camera is not slow.
  Eigen::Vector3d control_input(Track& tr, double dt) const;
  /// Keeps a deleted dynamic track for re-identification (reid_max_feature_distance).
  void remember_lost(const Track& tr);
  /// reid_reversal: the velocity (and with reid_reversal_accel the acceleration) of
  /// dynamic track tr seen again at `seen` after a gap in which its way opposes its
  /// velocity (it turned round unseen); nullopt otherwise.
  struct Turn {
    Eigen::Vector3d v, a;
    double speed;  ///< |v| at the loss (horizontal): the carried acceleration's limit
  };
  std::optional<Turn> turned_unseen(const Track& tr, TimeS t, const Eigen::Vector3d& seen) const;
  /// Re-identification of unmatched cluster k: continues a coasting dynamic track or
  /// re-creates a recently deleted one. True when it did.
  bool reidentify(TimeS t, int k, const ClusterObservation& c);
  // reid_duplicate_color_distance: an unmatched dynamic track takes the cluster of a young
  // unconfirmed track born since it was last matched, near it and like it.
  void take_over_duplicates(TimeS t, const std::vector<ClusterObservation>& clusters);

  const PerceptionParams& p_;
  Mat6 q_ = Mat6::Zero(), r_ = Mat6::Zero(), p0_ = Mat6::Zero();
  Mat6 still_q_ = Mat6::Zero(), still_r_ = Mat6::Zero();  // kf.still_q_diag / _r_diag (q_, r_ without)
  // The camera still: slower than the count guard's limits (the count guard, the
  // duplicate take-over, the occlusion guard's gate, kf.still_*).
  bool camera_still() const {
    return camera_within(p_.count_guard_max_camera_speed, p_.count_guard_max_camera_rate);
  }
  // kf.still_q_diag / _r_diag for a dynamic track while the camera is still; a new
  // or static track keeps Q and R (a new mover's first velocity is taken as before).
  bool still_noise(const Track& tr) const { return camera_still() && tr.cls == ObstacleClass::kDynamic; }
  const Mat6& q(const Track& tr) const { return still_noise(tr) ? still_q_ : q_; }
  const Mat6& r(const Track& tr) const { return still_noise(tr) ? still_r_ : r_; }
  std::vector<Track> tracks_;
  std::vector<Pair> pairs_;
  std::vector<int> cluster_track_;          // cluster -> track index or -1
  std::vector<std::uint32_t> match_id_;
  std::vector<int> to_map_;
  std::vector<Obstacle> retired_;
  ShapeRegistration registration_;  // shape.velocity
  std::vector<Track> lost_;                 // deleted dynamic tracks, last_matched = loss time
  std::uint32_t next_id_ = 1;
  TrackerCounters counters_;
};

}  // namespace dynavoid::perception
