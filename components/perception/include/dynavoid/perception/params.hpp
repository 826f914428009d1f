// Parameters of the perception core: one struct, defaults from the paper's Table 2
// and section 5.1, loaded from YAML (config/perception.yaml), validated with a
// message that names the failing key.
#pragma once

#include <cstdint>
#include <vector>

#include "dynavoid/runtime/config.hpp"

namespace dynavoid::perception {

/// DBSCAN density threshold (paper 5.1: "at least 18 points in the radius of 0.3 m").
struct DbscanParams {
  double eps = 0.3;  ///< m, neighbourhood radius
  int min_pts = 18;  ///< points within eps (the point itself included) to be a core point
};

/// Velocity from the cluster's shape (extension): the translation that lays the
/// cluster's points of ~d_t ago on its current ones, found by ShapeRegistration (a
/// translation-only ICP, then the centroids of the surface both views share).
struct ShapeParams {
  /// true: a velocity pair's observation is that translation over the pair's time;
  /// the track point's displacement (with its view correction and edge velocity) is
  /// kept where the registration fails. false: the track point's (the paper).
  bool velocity = false;
  /// m/s, only while the camera moves slower than this (from a moving camera the
  /// surface seen changes faster than it moves); 0: always.
  double max_camera_speed = 0.5;
  double max_camera_rate = 0.3;  ///< rad/s, ... and turns slower than this; 0: always
  /// true: the track point's view correction (track_point_view_correction) applies to
  /// the registration's translation as well (the common surface's centroid lies on
  /// the visible front as the track point does); false: the translation as it is.
  bool view_correction = false;
  int max_points = 256;          ///< points kept per cluster and frame (a stride subsample)
  double cell = 0.15;            ///< m, neighbour-search cell = the widest pairing distance
  double inlier_start = 0.15;    ///< m, pairing distance of the first round
  double inlier_end = 0.1;       ///< m, ... shrinking geometrically to this in the last round
  int iterations = 8;            ///< rounds at most (stops once a round moves < 1 mm)
  double min_inlier_share = 0.5; ///< of the current points paired at the end, else no result
  double common_radius = 0.1;    ///< m, a point with a partner this near is on the common surface
};

/// Kalman filter noise (eq. 3, 4). Diagonals, order [px py pz vx vy vz]; Q is per
/// filter step (the paper's constant "error matrix"), R per observation.
struct KalmanParams {
  std::vector<double> q_diag{1e-3, 1e-3, 1e-3, 2e-3, 2e-3, 1e-4};   ///< m^2, (m/s)^2
  std::vector<double> r_diag{5e-3, 5e-3, 5e-3, 4e-2, 4e-2, 0.2};    ///< m^2, (m/s)^2
  std::vector<double> p0_diag{1e-2, 1e-2, 1e-2, 1.0, 1.0, 1e-2};    ///< initial P
  /// Q and R while the camera is still (slower than count_guard_max_camera_speed and
  /// turning slower than count_guard_max_camera_rate) (extension): a hovering camera
  /// watches people turn round and stop, and its filter follows them with the
  /// velocity terms 16 and 8 times q_diag's and r_diag's (sigma_a ~5.4 m/s^2 at
  /// 30 Hz, an observation s.d. of 0.57 m/s; perception README, Accuracy). Empty:
  /// q_diag and r_diag whatever the camera does (the paper).
  std::vector<double> still_q_diag{1e-3, 1e-3, 1e-3, 0.032, 0.032, 1e-4};
  std::vector<double> still_r_diag{5e-3, 5e-3, 5e-3, 0.32, 0.32, 0.2};
  /// Manoeuvre gate on a dynamic track's velocity innovation (normalised innovation
  /// squared, 3 dof): beyond it P is reset to p0 (position block: + p0); 0 = off.
  double maneuver_nis = 16.0;
  /// s. For d_t after a manoeuvre the velocity observation uses the oldest sample
  /// taken since the manoeuvre, once it is at least this old (not one across it).
  double maneuver_min_window = 0.066;
  /// A displacement pair whose cluster is clipped by the image border at either end
  /// (an edge hidden by the border: the obstacle is entering or leaving the view)
  /// resets no manoeuvre and feeds no acceleration fit (its track points are the
  /// visible part's, not the body's). A mover leaving the view beside a passing
  /// vehicle gives such pairs, and a reset on each of them replaced a converged
  /// velocity by the last noisy one. false: such pairs are treated as any other.
  bool border_guard = true;
  /// A dynamic track's velocity observation from such a pair has this many times
  /// kf.r_diag's velocity noise: the visible part's track point slows as the body
  /// leaves the view, and the converged velocity is the better one. 1: as any pair.
  double border_velocity_noise = 1.0;
  /// A velocity observation from such a pair (any track) has its noise along the
  /// camera's optical axis (horizontal) grown by this many times its own horizontal
  /// velocity term (extension): along the view's depth the pair is the visible
  /// part's nearest depth changing as the body enters or leaves the view, not its
  /// motion, while across the view the free edge gives the motion (edge_velocity). A
  /// mover entering beside a flying camera had its first velocity far off along the
  /// view. 0: as any pair.
  double border_depth_velocity_noise = 0.0;
  /// A dynamic track's position observation from a cluster with an edge hidden by
  /// the image border or beside a nearer surface (edge_occluded) has this many times
  /// kf.r_diag's position noise (extension): the part in view is not the body, and its
  /// centroid lies off the body's, toward the free side, by up to half its width;
  /// drawn to it, the filter left the body and a new track took the rest. 1: as any.
  double hidden_edge_position_noise = 4.0;
  /// While the count guard is off (the camera faster or turning faster than its
  /// count_guard_max_camera_speed / _rate), a displacement pair with a silhouette edge
  /// beside a nearer surface at either end (an occluder covers part of the obstacle)
  /// resets no manoeuvre and feeds no acceleration fit: the visible part's track point
  /// jumps as the occluder uncovers or covers it, and a reset on each such pair handed
  /// the filter the jump. false: such pairs are treated as any other.
  bool occlusion_guard = true;
  /// Eq. 2's control input a_{t-1} (extension; the paper sets it to 0): a matched
  /// track's acceleration from a quadratic fit of its track points over
  /// accel_window, fed to the prediction (B a) and used to refer the velocity
  /// observation, a difference over ~d_t centred d_t/2 ago, to now. false: a = 0.
  bool accel_input = true;
  double accel_window = 0.35;  ///< s, track-point samples of the fit (at least 5, spanning half)
  double accel_max = 4.0;     ///< m/s^2, bound on the estimate's magnitude
  /// The along-track estimate is used only when it exceeds this many of its standard
  /// deviations (from the fit's residuals, taken as independent: a gait's swing makes
  /// them anything but, and at 2 it passed as acceleration); 0: always.
  double accel_min_snr = 4.0;
  /// The way travelled (the fit's principal direction) in the horizontal plane: the
  /// obstacles walk, run and roll on the ground, and near a turn's apex, where the
  /// way in the window is short, the track point's vertical jitter with the gait
  /// tilted a 3-D direction upright and fed a vertical acceleration (perception-hover
  /// vel_err 0.215 against 0.241 m/s (replay)). false: the 3-D principal direction (fliers).
  bool accel_horizontal = true;
  /// m/s. Only while the camera is slower than this (hovering): from a moving camera
  /// the track point's offset on the surface changes with range and view, which the
  /// fit reads as acceleration (crossing-20 at 2 m/s: 0.32 against 0.26 m/s). 0: always.
  double accel_max_camera_speed = 0.5;
  /// rad/s, ... and turns slower than this: a turning camera slides the track points
  /// over their surfaces as well (a vehicle turning round at a waypoint). 0: always.
  double accel_max_camera_rate = 0.3;
  /// A dynamic track whose last acceleration estimate opposed its velocity keeps
  /// braking at that rate, against its filter velocity, while no velocity observation
  /// comes (coasting, or pairs voided by the count guard), down to rest and not
  /// beyond (extension): a mover slowing as it goes behind an occluder is not run on
  /// at its speed of then. Dropped at a velocity observation without a fit, and
  /// while the camera is faster than accel_max_camera_speed or turns faster than
  /// accel_max_camera_rate (as the fit). false (the default): a = 0 without a fit
  /// (paper 3.1). On, the hover replay gains 0.005 m/s and crossing-20 flights lose
  /// (+0.07 +- 0.04 collisions a world over 360 worlds, perception README).
  bool coast_brake = false;
};

/// Normalisation of the feature vector (eq. 1) to 0-1; every element is clipped.
struct FeatureParams {
  double max_points = 2000;   ///< len(ob) / max_points
  double max_variance = 1.0;  ///< m^2, V_P(ob) per axis / max_variance
  double max_volume = 8.0;    ///< m^3, V(ob) / max_volume
  // RGB mean / 255 and RGB variance / (255^2 / 4) (the largest variance of values
  // in [0, 255]) are fixed and not configurable.
};

/// Local static voxel map (map fusion of clusters confirmed static).
struct StaticMapParams {
  bool enabled = true;
  double voxel_size = 0.2;     ///< m, voxel edge
  double radius = 8.0;         ///< m, voxels farther than this from the camera are dropped (max_range)
  double forget_time = 6.0;    ///< s, voxels not seen for this long are dropped
  int clear_misses = 3;        ///< frames a voxel must be seen through (in FOV, free) to be cleared
  int max_voxels = 20000;      ///< hard bound on the map size (inserts beyond are counted, skipped)
  int max_obstacles = 64;      ///< at most this many map obstacles are reported (nearest first)
  int depth_cell_px = 8;       ///< px, cell of the coarse depth image used for clearing
};

enum class TrackPointBearing : std::uint8_t { kClosest, kMiddle, kCluster };
/// "closest", "middle", "cluster".
const char* to_string(TrackPointBearing b);

struct PerceptionParams {
  double max_range = 8.0;       ///< m, points deeper than this (camera z) are dropped (paper 5.1)
  double min_depth = 0.1;       ///< m, FOV test: points closer than this are outside the view
  DbscanParams dbscan;
  double d_m = 0.9;             ///< m, matching gate on the Kalman-predicted position (Table 2)
  double t_kf = 0.7;            ///< s, a track unmatched for longer is deleted (Table 2)
  int n_c = 12;                 ///< closest points averaged into the track point (Table 2)
  double alpha = 0.5;           ///< shrink factor of the cluster's image AABB, middle part (Table 2)
  /// The middle part's window (extension): the cluster's image extent from the q and
  /// 1 - q quantiles of its points' image coordinates, widened by 1 / (1 - 2q), then
  /// shrunk by alpha; 0: the image AABB (the paper). A walker's AABB ends at a swinging
  /// hand or foot, and the window jumping with it changes the points of the depth.
  double track_point_window_quantile = 0.05;
  double d_t = 0.2;             ///< s, displacement interval of the velocity observation (Table 2)
  double v_dy = 0.3;            ///< m/s, speed above which an obstacle is dynamic (Table 2)
  int s_c = 3;                  ///< consecutive static classifications that drop a track (Table 2)
  int dynamic_confirm = 6;      ///< consecutive dynamic classifications to become dynamic
  /// A new track's velocity observations start as after a manoeuvre: from its oldest
  /// sample once that is early_velocity_min_window old, until d_t has passed
  /// (extension): a mover's first velocity comes ~0.1 s earlier (with 2 frames at 30
  /// Hz: crossing-20 detection delay p50 0.34 -> 0.23 s, 0.66 fewer collisions a
  /// world). false: the first after 0.75 d_t.
  bool early_velocity = true;
  /// s, with early_velocity: a new track's first velocity observation comes from a
  /// sample at least this old (kf.maneuver_min_window governs the manoeuvres' own):
  /// one frame at 30 Hz, whose stamps jitter by 2 ms. A pair shorter than
  /// kf.maneuver_min_window has its velocity noise scaled by (maneuver_min_window /
  /// span)^2 (the same position noise over less time). Against 0.066: crossing-20
  /// detection delay 0.22 -> 0.19 s, collisions -0.21 +- 0.12 a world (240 worlds).
  double early_velocity_min_window = 0.03;
  /// A moving observation of a cluster that lies mostly in the static map's occupied
  /// voxels (its static prior) does not count towards dynamic_confirm: it is a mover
  /// merging with a static obstacle or occluding part of it (extension). With it, a
  /// dynamic track does not take such a cluster bigger than its own by more than
  /// max_count_change (it is the mover merged with the obstacle, centred between
  /// them: the track coasts through), and re-identification and the duplicate
  /// take-over do not continue a dynamic track on one. false: it counts.
  bool static_map_veto = true;
  /// s. A track reports the union of its clusters' boxes over this long (horizontal
  /// extents about its position, the height range in place), not only the current
  /// cluster's: near the vehicle the camera sees a part of a person (the FOV clips
  /// legs and head) and the box shrinks just when the planner needs it (extension).
  /// 0 = the current cluster's box.
  double size_hold_time = 2.0;
  /// A track not yet classified (kUnknown) whose last velocity observation was moving
  /// reports its filter velocity while dynamic_confirm counts (extension): the planner
  /// can act on a mover before it is confirmed. Its class stays unknown. false: zero.
  bool report_unconfirmed_velocity = true;
  /// Such an unconfirmed mover keeps reporting its filter velocity in frames without
  /// a velocity observation, and while it coasts (no cluster matched) it moves on with
  /// its filter, as a dynamic track does (extension). Near the vehicle a crosser
  /// often leaves the view before dynamic_confirm is reached; false: it is then
  /// reported still, at its last cluster, with zero velocity.
  bool unconfirmed_coast = true;
  /// Consecutive static classifications that turn a dynamic track static again
  /// (then the S_c rule applies); 0 = a dynamic track stays dynamic while tracked.
  int dynamic_release = 3;
  /// A dynamic track whose track point moved more than this (m) between its oldest
  /// kept displacement sample (about 1 s ago) and now is not released by
  /// dynamic_release: a mover slowing down to turn has travelled, a static obstacle
  /// with a jittering track point has not. 0 = off.
  double dynamic_hold_travel = 0.3;
  /// Re-identification: an unmatched cluster whose feature distance (eq. 1) to a lost
  /// dynamic track (coasting this frame, or deleted less than reid_time ago) is below
  /// this, and whose position is within reid_gate of that track's prediction or last
  /// observation, continues it (its id, dynamic class and filter velocity; the
  /// covariance reset to p0) instead of starting an unknown track. 0 = off; off too
  /// when use_feature_vector is false (it is the feature vector's job).
  double reid_max_feature_distance = 0.2;
  double reid_gate = 2.0;  ///< m
  /// From a moving or turning camera (outside the count guard's limits), a lost or
  /// coasting track is not continued on a cluster whose way since the loss (the
  /// horizontal mean velocity over a gap of more than 0.1 s, from its last observed
  /// position) differs from the track's filter velocity by more than this (m/s): a
  /// cluster entering the view where the track left it, far short of where it went,
  /// is another mover (it starts a track of its own). A still camera's movers that
  /// turned unseen are reid_reversal's. 0 = off.
  double reid_moving_max_velocity_change = 1.5;
  /// A matched cluster without a velocity observation (count change, newly
  /// appeared, no sample d_t old) still corrects the filter's position (H = [I 0]);
  /// false: the filter keeps its prediction (eq. 6, second branch).
  bool position_update_without_velocity = true;
  double reid_time = 1.0;  ///< s
  /// A re-identified track whose way since its loss (the mean velocity over the gap,
  /// from its last observed position to the cluster's, horizontal) opposes its filter
  /// velocity turned round unseen (behind an occluder): it continues with that mean,
  /// at most as fast as it went, not with the old velocity (extension). Only while
  /// the camera is still (count_guard_max_camera_speed / _rate) and after a gap of at
  /// least d_t / 2. false: the filter velocity of before the gap.
  bool reid_reversal = true;
  /// With reid_reversal: the velocity of constant acceleration through the gap from
  /// the velocity at the loss, 2 x the mean - that velocity (a turn that ends where it
  /// began comes back at the speed it went), no faster than it went, the acceleration
  /// bounded by kf.accel_max (extension). false: the mean over the gap, at most as
  /// fast as it went.
  bool reid_reversal_accel = true;
  /// s, ... and that acceleration is eq. 2's input (and refers its velocity pairs to
  /// now) for this long after the re-identification while no fit of the track's own
  /// samples is significant (kf.accel_input's fit needs accel_window / 2 of them); 0: none.
  double reid_reversal_carry = 0.4;
  /// A dynamic track left unmatched takes the cluster of an unconfirmed track born
  /// since its last match, within reid_gate of it and whose colour mean (M_C of eq. 1,
  /// 0-1) is closer than this to its own: a mover coming out from behind an occluder,
  /// split by it, starts a new track beside its own, which then wins the cluster by
  /// its fresher feature vector. The new track is dropped; the dynamic one keeps its
  /// id and class, takes the new one's samples and gets its velocity from them, as
  /// after a re-identification. Only while the camera is slow (the count guard's
  /// count_guard_max_camera_speed / _rate). 0 = off; off too when use_feature_vector
  /// is false.
  double reid_duplicate_color_distance = 0.1;
  bool use_feature_vector = true;  ///< match on feature distance (eq. 1) inside the d_m gate
  bool use_track_point = true;     ///< velocity from the track point, else from the cluster mean
  /// Where the track point's bearing (its position across the view) comes from; its
  /// depth is always the n_c closest points' mean camera z. kClosest: the centre of
  /// the n_c closest points (the paper, literally); kMiddle: the centroid of the
  /// middle part; kCluster: the centroid of the cluster's overlap points.
  TrackPointBearing track_point_bearing = TrackPointBearing::kCluster;
  /// Track point depth (camera z): the mean of the closest max(n_c, this share of the
  /// middle part's candidates); 0 = the n_c closest only (the paper). A share of the
  /// front surface is a steadier depth than the n_c closest voxels (a swinging limb).
  double track_point_depth_fraction = 1.0;
  /// Track point band (extension): the track point of a cluster at least
  /// track_point_band_min_height tall is, across the view and in depth, the centroid of
  /// its points in the top track_point_band share of its height (with at least n_c of
  /// them), at their own mean depth: a person's head and shoulders, which the limbs
  /// swing below; its height stays the whole cluster's. 0: off.
  double track_point_band = 0.2;
  double track_point_band_min_height = 1.0;  ///< m
  /// Merge split (extension): a cluster that holds the predicted positions of two or
  /// more tracks matched to separate clusters in the previous frame (at least one of
  /// them dynamic), and is bigger than the largest of their clusters by
  /// max_count_change, is two obstacles that touched (within DBSCAN's eps). Its
  /// points are divided among those tracks by nearest centre in the horizontal plane
  /// (k-means from the predictions, merge_split_iterations rounds); the division is
  /// kept when every part has at least dbscan.min_pts points and the parts' centres
  /// lie at least merge_split_min_separation apart. false: the merged cluster goes
  /// to one track and the other coasts (the paper).
  bool merge_split = true;
  double merge_split_min_separation = 0.4;  ///< m
  int merge_split_iterations = 3;
  /// Displacement pairs whose cluster sizes differ by more than this fraction of
  /// the larger are no velocity observation (merge, split, occlusion); 0 = off.
  double max_count_change = 0.15;
  /// A dynamic track whose displacement pair the count guard voids takes, instead of
  /// none, the sample nearest d_t ago (at least d_t / 2 old, at most 2 d_t; after a
  /// manoeuvre the oldest since it, at least kf.maneuver_min_window old) whose count
  /// the guard passes (extension). The cluster's size changed after the older sample
  /// (a limb split off, more of it came out from behind an occluder), not since the
  /// nearer one. Only for dynamic tracks: a fragment's new track is not confirmed by
  /// it. Before occlusion_velocity, which takes a voided pair only when no such
  /// sample exists.
  bool count_guard_fallback = true;
  /// Silhouette-edge velocity (extension): when a cluster's left or right image edge
  /// is hidden at either end of the displacement pair and the other edge is free at
  /// both, the velocity across the view comes from the free edge's displacement, not
  /// the track point's, whose bearing shifts as the hidden side of the obstacle comes
  /// into view or leaves it. An edge is hidden by the image border (within one depth
  /// cell), and with edge_occluders also by a surface nearer than the cluster by
  /// edge_occluder_margin just beyond it. false: the track point only (the paper).
  /// The velocity observation is that of a point silhouette_offset behind the track
  /// point on its viewing ray (about the body's centre), not of the visible front,
  /// which slides round a body as the view turns (extension). false: the track point.
  bool track_point_view_correction = true;
  bool edge_velocity = true;
  bool edge_occluders = false;
  double edge_occluder_margin = 0.3;  ///< m, "nearer surface": this much in front of the cluster
  /// With edge_velocity: a displacement pair the count guard (max_count_change)
  /// rejects still gives a velocity observation when one edge is hidden (by the
  /// border or a nearer surface) at either end and the other free at both: the count
  /// changed as the obstacle went behind an occluder or came out from it; across the
  /// view it moves with the free edge. false: such pairs give none (the guard alone).
  bool occlusion_velocity = true;
  /// Their observation noise: the velocity block of kf.r_diag times this.
  double occlusion_velocity_noise = 9.0;
  /// m/s, occlusion pairs only while the camera is slower than this (the count guard
  /// itself holds below count_guard_max_camera_speed).
  double occlusion_velocity_max_camera_speed = 0.1;
  /// m/s, a velocity observation faster than this is dropped (the pair was a merge, an
  /// identity swap or a jump of the visible part; the position is still observed),
  /// unless such observations have come for 1.5 d_t in a row (a mover that fast);
  /// 0 = no limit (the paper).
  double max_observed_speed = 5.0;
  /// The count guard applies only while the camera moves slower than this (m/s):
  /// from a moving camera a cluster's size changes with range, view and FOV clipping,
  /// so a size change no longer tells a merge from a motion. 0 = always.
  double count_guard_max_camera_speed = 0.5;
  /// ... and turns slower than this (rad/s): a turning camera clips clusters at the
  /// FOV's edges. 0 = no rate condition.
  double count_guard_max_camera_rate = 0.3;
  /// Matching gate d_m also around the track's last observed position, not only its
  /// Kalman prediction (keeps a track through a sudden reversal).
  bool gate_last_observation = true;
  /// Matching cost (extension): the feature distance of eq. 1 plus this times the
  /// gated distance over d_m (a track on its prediction beats one at the gate's edge
  /// whose feature vector is as close); 0: the feature distance alone (the paper).
  double match_position_weight = 0.4;
  /// Consecutive frames a coasting track's predicted position is seen through (in
  /// view, nothing within coast_clear_depth_margin in front of or behind it) before
  /// it is deleted, before t_kf; 0 = coast for t_kf (the paper).
  int coast_clear_misses = 3;
  double coast_clear_depth_margin = 0.5;  ///< m
  /// Observed position p^m_2: height from the AABB's mid-height instead of the mean.
  bool position_vertical_from_aabb = true;
  /// Observed position p^m_2 moved back along its viewing ray by this times half the
  /// cluster's horizontal extent (the occluded back of the body); 0 = the mean (paper).
  double occlusion_completion = 0.35;
  /// Displacement analysis only on points seen by both views (now and ~d_t ago; the
  /// paper, 3.1). Off by default: from the moving vehicle a mover entering the view is
  /// not "observable" until half of it was also in the view d_t ago, which delayed its
  /// first velocity by ~0.17 s (median) and cost crossing-20 1.2 collisions a world;
  /// edge_velocity handles the clusters clipped at the image border it guarded against.
  bool use_fov_overlap = false;
  double min_overlap_fraction = 0.5;  ///< cluster share inside the FOV overlap to be analysed
  int max_tracks = 128;         ///< bound on live tracks (clusters beyond are reported untracked)
  KalmanParams kf;
  ShapeParams shape;
  FeatureParams feature;
  StaticMapParams static_map;

  /// nullopt when valid; else the first failing key (dotted path) and why.
  runtime::Validation validate() const;
};

/// Reads every key of PerceptionParams from r (nested mappings dbscan, kf, feature,
/// static_map) and calls finish() on each level, so unknown keys throw ConfigError.
void read(runtime::ParamReader& r, PerceptionParams& p);

/// Loads a YAML file, reads and validates it; throws ConfigError naming file and key.
PerceptionParams load_params(const std::string& file);

}  // namespace dynavoid::perception
