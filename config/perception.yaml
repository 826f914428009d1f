# dynavoid-perception: parameters of the perception core (components/perception).
# Defaults are the paper's Table 2 and section 5.1 where it gives a value.
# Unknown keys are an error. Units: m, s, m/s.
max_range: 8.0            # m, points deeper than this along the camera z are dropped (paper 5.1)
min_depth: 0.1            # m, points nearer than this are outside the camera view (FOV test)
dbscan:
  eps: 0.3                # m, DBSCAN neighbourhood radius (paper 5.1)
  min_pts: 18             # points within eps, itself included, for a core point (paper 5.1)
d_m: 0.9                  # m, matching gate around the Kalman-predicted position (Table 2)
t_kf: 0.7                 # s, a track unmatched for longer is deleted (Table 2)
n_c: 12                   # closest points averaged into the track point (Table 2)
alpha: 0.5                # shrink factor of the cluster's image AABB: the middle part (Table 2)
track_point_window_quantile: 0.05  # middle part from the 5-95 % quantiles of the image coordinates
                          # (widened to a uniform spread's AABB), not the AABB (a swinging hand) (extension); 0: AABB (paper)
d_t: 0.2                  # s, interval of the track-point displacement (velocity) (Table 2)
v_dy: 0.3                 # m/s, obstacles faster than this are dynamic (Table 2)
s_c: 3                    # consecutive static classifications that drop a track to the map (Table 2)
dynamic_confirm: 6        # consecutive dynamic classifications before a track is dynamic
early_velocity: true      # a new track's first velocity observations over >= early_velocity_min_window (as after a
                          # manoeuvre) until d_t has passed (extension); false: after 0.75 d_t
early_velocity_min_window: 0.03  # s, a new track's first velocity pair spans at least this (1 frame at 30 Hz; its
                          # noise is kf.r_diag's x (kf.maneuver_min_window / span)^2); 0.066: 2 frames, as before
static_map_veto: true     # a moving observation of a cluster mostly in the static map does not count
                          # towards dynamic_confirm (a mover merging with or occluding it), a dynamic track
                          # coasts through a merge with one (a cluster bigger than its own by max_count_change),
                          # and no lost dynamic track is continued on one; false: it counts
report_unconfirmed_velocity: true  # an unknown track whose last observation moved reports its filter velocity (class stays unknown) while it is confirmed (extension); false: zero
unconfirmed_coast: true     # such a track keeps that velocity without an observation and, unmatched, moves on with its filter as a dynamic one does (extension); false: reported still at its last cluster
dynamic_release: 3        # consecutive static classifications that make a dynamic track static
                          # again (then S_c applies); 0: dynamic while tracked
dynamic_hold_travel: 0.3  # m, no release while the track point moved more than this over its
                          # kept samples (~1 s): a mover slowing to turn; 0: off
reid_max_feature_distance: 0.2  # re-identification: an unmatched cluster this close (eq. 1
                          # feature distance) to a lost dynamic track (coasting, or deleted less
                          # than reid_time ago) within reid_gate continues it; 0: off
reid_gate: 2.0            # m, around the lost track's prediction or last observation
reid_moving_max_velocity_change: 1.5  # m/s, from a moving camera no re-identification on a cluster whose mean
                          # velocity since the loss differs from the track's by more than this (another mover
                          # entering where it left); 0: off
reid_time: 1.0            # s, how long a deleted dynamic track can be re-identified
reid_reversal: true       # a re-identified track whose way since its loss (mean over the gap) opposes its
                          # velocity turned round unseen: that mean instead, at most as fast (camera still)
reid_reversal_accel: true # ... the velocity of constant acceleration through the gap instead, 2 x mean - v at
                          # the loss (a turn ending where it began comes back as fast), |a| <= kf.accel_max
reid_reversal_carry: 0.4  # s, that acceleration is eq. 2's input this long, while no fit of its own is significant
reid_duplicate_color_distance: 0.1  # an unmatched dynamic track takes the cluster of an unconfirmed track
                          # born since its last match, within reid_gate, this close in colour mean (a mover
                          # split by an occluder comes back beside its own track), while the camera is slow
                          # (count_guard_max_camera_speed / _rate); 0: off
position_update_without_velocity: true  # a matched cluster without a velocity observation
                          # still corrects the filter's position; false: prediction (eq. 6)
use_feature_vector: true  # match by feature distance (eq. 1) inside the d_m gate; false: nearest
use_track_point: true     # velocity from the track point; false: from the cluster mean
track_point_bearing: cluster  # track point: depth = mean camera z of the n_c closest points of
                          # the middle part; bearing from: closest (their centre, the paper),
                          # middle (middle part's centroid), cluster (overlap points' centroid)
track_point_depth_fraction: 1.0  # track point depth = mean camera z of the closest
                          # max(n_c, this share) of the middle part's points; 0: n_c closest (paper)
track_point_band: 0.2     # a cluster at least track_point_band_min_height tall: its track point across the view
                          # and in depth is the centroid of its top 20 % (at least n_c points; a person's head and
                          # shoulders: the limbs swing below), its height the whole cluster's (extension); hover
                          # replay vel_err 0.190 -> 0.167 m/s, B 0.172 -> 0.155, C 0.215 -> 0.195, crossing-20
                          # pipeline flights -0.029 +- 0.057 collisions a world (seeds 2001-2240); 0: off
track_point_band_min_height: 1.0  # m
max_count_change: 0.15    # pairs whose cluster sizes differ by more than this share give no
                          # velocity observation (merge/split/occlusion); 0: off
count_guard_fallback: true  # a dynamic track whose d_t pair the guard voids takes the sample nearest d_t ago
                          # (>= d_t/2 old; after a manoeuvre the oldest since it) that the guard passes (extension)
merge_split: true         # a cluster holding two tracks' predictions (tracks apart in the previous frame,
                          # one dynamic) and bigger than either's by max_count_change is divided
                          # among them by nearest centre (horizontal k-means) (extension)
merge_split_min_separation: 0.4  # m, parts' centres at least this far apart, else not divided
merge_split_iterations: 3 # k-means rounds from the predicted positions
count_guard_max_camera_rate: 0.3   # rad/s, ... and turns slower than this (a turning camera clips clusters at the FOV edges); 0: no rate condition
count_guard_max_camera_speed: 0.5  # m/s, the count guard only while the camera is slower (a moving camera changes cluster sizes by range and FOV clipping); 0: always. crossing-20 pipeline collisions: guard always 15, 13, 12; gated 13, 7; guard off 7, 6 (but hover MOTA 0.69)
track_point_view_correction: true  # velocity of the point behind the track point on its ray where the cluster's
                          # outline lies (about the centre), not of the visible front (extension); false: the track point
edge_velocity: true       # an image edge of the cluster hidden at either end of the pair, the other free
                          # at both: velocity across the view from the free edge (extension); false: the track point
edge_occluders: false     # an edge is hidden by the image border; true: also by a nearer surface just beyond it
edge_occluder_margin: 0.3 # m, (edge_occluders, occlusion_velocity) a nearer surface is this much in front of the cluster
occlusion_velocity: true  # a pair the count guard rejects still gives a velocity when an occluder or the border hides
                          # one edge and the other is free (it went behind the occluder or came out): across from that edge
occlusion_velocity_noise: 9.0  # their velocity observation noise: kf.r_diag's velocity part times this (s.d. x3)
occlusion_velocity_max_camera_speed: 0.1  # m/s, occlusion pairs only while the camera is slower than this
max_observed_speed: 5.0   # m/s, a velocity observation faster than this is dropped (a merge, a swap, a jump of the
                          # visible part; the position is still observed) unless they come for 1.5 d_t in a row (a mover
                          # that fast) (extension); 0: no limit (the paper). crossing-20 pipeline loop, seeds 501-740:
                          # flight vel_err 0.448 -> 0.427 m/s, collisions 1.34 -> 1.30 a world (-0.05 +- 0.11); 141-260:
                          # 0.448 -> 0.428, 1.31 -> 1.38 (+0.07 +- 0.16)
gate_last_observation: true   # matching gate d_m also around the last observed position
match_position_weight: 0.4    # matching cost = eq. 1's feature distance + this x (distance / d_m) (extension); 0: the paper
coast_clear_misses: 3     # frames a coasting track is seen through (in view, nothing there)
                          # before it is deleted ahead of t_kf; 0: coast for t_kf (paper)
coast_clear_depth_margin: 0.5  # m, "nothing there": no return nearer than its depth + this
position_vertical_from_aabb: true   # observed position height = AABB mid-height (false: mean)
occlusion_completion: 0.35 # observed position moved back along its ray by this x half the
                          # cluster's horizontal extent (hidden back); 0: the mean (paper)
use_fov_overlap: false    # true: displacement only from points seen by both views (now and ~d_t ago; the paper).
                          # Off: from the moving vehicle it delays a mover's first velocity ~0.17 s (median) and
                          # cost crossing-20 1.2 collisions a world (planner_sim_loop --pipeline, 80 worlds)
min_overlap_fraction: 0.5 # share of a cluster inside the FOV overlap for a velocity sample
size_hold_time: 2.0       # s, a track reports the union of its clusters' boxes over this long (near
                          # the vehicle the view clips a person to a torso); 0: the current cluster's box
max_tracks: 128           # bound on live tracks; clusters beyond are reported untracked (id 0)
kf:                       # constant-velocity Kalman filter (eq. 2-7), order [px py pz vx vy vz]
  q_diag: [0.001, 0.001, 0.001, 0.002, 0.002, 0.0001]  # process noise per filter step, m^2, (m/s)^2;
                          # q_v = (sigma_a dt)^2 with sigma_a ~1.3 m/s^2 at 30 Hz (turnarounds 2-3 m/s^2)
  r_diag: [0.005, 0.005, 0.005, 0.04, 0.04, 0.2]     # observation noise, m^2, (m/s)^2 (vz: gait)
  p0_diag: [0.01, 0.01, 0.01, 1.0, 1.0, 0.01]      # initial covariance of a new track
  still_q_diag: [0.001, 0.001, 0.001, 0.032, 0.032, 0.0001]  # Q of a dynamic track while the camera is still
                          # (count_guard_max_camera_speed / _rate): velocity terms 16 x q_diag's (sigma_a ~5.4 m/s^2), to follow
                          # people turning round (extension); hover replay vel_err 0.216 -> 0.198 m/s, crossing-20 pipeline flights
                          # +0.017 +- 0.047 collisions a world (seeds 2001-2240, even); []: q_diag whatever the camera does (the paper)
  still_r_diag: [0.005, 0.005, 0.005, 0.32, 0.32, 0.2]  # R of a dynamic track while the camera is still: velocity
                          # terms 8 x r_diag's (s.d. 0.57 m/s); []: r_diag
  maneuver_nis: 16.0      # velocity innovation gate (NIS, 3 dof) beyond which P is reset to p0; 0: off
  maneuver_min_window: 0.066  # s, after a manoeuvre: velocity from samples since it, this old at least
  border_guard: true      # a pair whose cluster is clipped by the image border at either end (entering or leaving
                          # the view) resets no manoeuvre and feeds no acceleration fit: crossing-20 pipeline, seeds
                          # 141-380, 1.58 -> 1.34 collisions a world, vel_err 0.54 -> 0.45 m/s; false: as any pair
  border_velocity_noise: 1.0  # such a pair's velocity noise on a dynamic track, times kf.r_diag's; 1: as any pair. 9
                          # gave crossing-20 pipeline flights vel_err 0.428 -> 0.393 m/s but collisions 1.217 -> 1.483 a
                          # world (seeds 501-620, +0.27 +- 0.15; +0.15 +- 0.10 with 141-260): off (perception README, Accuracy)
  border_depth_velocity_noise: 0.0  # such a pair's velocity noise along the optical axis (horizontal), + this many times
                          # its own (every track): moving replay vel_err 0.299 -> 0.287, flights at 30 even in collisions
                          # (+0.029 +- 0.055) but v_mean -0.09 m/s, l_traj +0.9 m: off (perception README, Accuracy)
  hidden_edge_position_noise: 4.0  # a dynamic track's position noise, times r_diag's, for a cluster with an edge at the
                          # image border or beside a nearer surface (seen in part: its centroid is off the body's): hover
                          # replay MOTA 0.929 -> 0.945, C 0.874 -> 0.897, vel_err even frame for frame; 1: as any
  occlusion_guard: true   # while the count guard is off (camera moving or turning), a pair with an edge beside a nearer
                          # surface at either end resets no manoeuvre and feeds no acceleration fit: moving-camera replay
                          # vel_err 0.355 -> 0.275 / 0.308 -> 0.249 m/s, hover unchanged; crossing-20 pipeline flights
                          # vel_err 0.428 -> 0.373, collisions +0.10 +- 0.11 a world (seeds 501-620, 141-260); false: as any pair
  accel_input: true       # eq. 2's a_{t-1} from a quadratic fit of the track points (extension); false: 0 (paper)
  accel_window: 0.35      # s, track-point samples of that fit (at least 5, spanning half of it); 0.5 before the
                          # head-and-shoulders track point (track_point_band), whose smoother samples afford a shorter
                          # one: hover replay vel_err 0.167 -> 0.156 m/s, B 0.155 -> 0.147, C 0.195 -> 0.187
  accel_max: 4.0          # m/s^2, bound on the estimate
  accel_min_snr: 4.0      # the along-track estimate is used when above this many of its standard deviations; 0: always
                          # (residuals taken as independent, and a gait's are not: hover replay 0.194 -> 0.190 against 2)
  accel_horizontal: true  # the way travelled in the horizontal plane (ground movers; a gait's vertical jitter tilted a 3-D
                          # one upright near a turn's apex: hover vel_err 0.215 against 0.241 m/s); false: 3-D (fliers)
  accel_max_camera_speed: 0.5  # m/s, only while the camera is slower (a moving camera's track points drift with
                          # range and view, read as acceleration: crossing-20 at 2 m/s 0.32 against 0.26 m/s); 0: always
  accel_max_camera_rate: 0.3   # rad/s, ... and turns slower (a turning camera slides the track points over their
                          # surfaces too: crossing-20 pipeline, seeds 141-260, 1.52 against 1.73 collisions a world); 0: always
  coast_brake: false      # true: a dynamic track last seen decelerating keeps braking, to rest and no further, while no
                          # velocity fit comes (behind an occluder) (extension); hover replay vel_err 0.215 -> 0.210, but
                          # crossing-20 pipeline +0.07 +- 0.04 collisions a world (360 worlds); false: its last speed (paper 3.1)
shape:                    # velocity from the cluster's shape (extension): the translation laying its points of d_t ago
                          # on the current ones (translation-only ICP, then the centroids of the surface both share)
  velocity: false         # true: that translation is a velocity pair's observation (the track point's where it fails);
                          # hover replay vel_err 0.215 -> 0.203 m/s, but no fewer collisions in crossing-20 flights (README)
  max_camera_speed: 0.5   # m/s, only while the camera is slower; 0: always
  max_camera_rate: 0.3    # rad/s, ... and turns slower; 0: always
  view_correction: false  # true: the track point's view correction applies to the translation too
  max_points: 256         # points kept per cluster and frame (stride subsample)
  cell: 0.15              # m, neighbour-search cell = the widest pairing distance
  inlier_start: 0.15      # m, pairing distance of the first round ...
  inlier_end: 0.1         # m, ... shrinking geometrically to this in the last
  iterations: 8           # rounds at most (stops once a round moves < 1 mm)
  min_inlier_share: 0.5   # of the current points paired at the end, else no result
  common_radius: 0.1      # m, a point with a partner this near is on the common surface
feature:                  # normalisation of the feature vector (eq. 1) to 0-1
  max_points: 2000        # point count / max_points
  max_variance: 1.0       # m^2, position variance per axis / max_variance
  max_volume: 8.0         # m^3, AABB volume / max_volume
static_map:               # local voxel map of obstacles confirmed static
  enabled: true           # false: no map; static obstacles are reported only while in view
  voxel_size: 0.2         # m, voxel edge
  radius: 8.0             # m, voxels farther from the camera are dropped (max_range: a static object is mapped wherever it is seen)
  forget_time: 6.0        # s, voxels not seen for this long are dropped
  clear_misses: 3         # frames a voxel in view must be seen through before it is cleared
  max_voxels: 20000       # hard bound on the map size
  max_obstacles: 64       # map obstacles reported per frame at most (nearest first)
  depth_cell_px: 8        # px, cell of the coarse depth image used for clearing
