// The estimator switches this project adds to the paper's method (issue 8), each
// against hand-built clusters and with the switch off as the reference:
// track point bearing, observed-position completion, count guard, second gate,
// manoeuvre reset, dynamic release, seen-through coasting deletion, eq. 2's
// acceleration input, the extent hold, the duplicate take-over, occlusion velocity,
// the count guard's fallback, the merge veto, the merge split and the moving
// camera's re-identification check.
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "dynavoid/perception/perception.hpp"
#include "dynavoid/runtime/config.hpp"
#include "scene.hpp"

using namespace dynavoid;
using namespace dynavoid::perception;
using namespace perception_test;

namespace {
constexpr double kFrame = 1.0 / 30.0;

// Everything of this project off (the paper as written), no map; a track is dynamic
// after 2 dynamic classifications.
PerceptionParams paper() {
  PerceptionParams p = paper_method();
  p.dynamic_confirm = 2;
  return p;
}

// Deterministic jitter in [-a, a] (splitmix-style hash of frame and point index).
double jitter(std::uint64_t frame, std::uint64_t i, double a) {
  std::uint64_t z = frame * 0x9E3779B97F4A7C15ull + i * 0xBF58476D1CE4E5B9ull + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return a * (2.0 * static_cast<double>(z >> 11) / 9007199254740992.0 - 1.0);
}

// A flat 0.8 x 0.8 face 5 m ahead whose points carry +-2 cm depth noise per frame
// (what a depth camera gives): every point of it is a "closest" candidate.
Cloud noisy_wall(int k) {
  std::vector<PointRGB> pts;
  add_front_face(pts, 5.0, 0.0, 1.0, 0.4, 0.4, 0.05, 150, 120, 90);
  for (std::size_t i = 0; i < pts.size(); ++i)
    pts[i].x += static_cast<float>(jitter(static_cast<std::uint64_t>(k), i, 0.02));
  return cloud_at(k * kFrame, pts);
}

// A 0.5 x 0.5 face 4 m ahead at lateral position y.
Cloud face_at(double t, double y) {
  std::vector<PointRGB> pts;
  add_front_face(pts, 4.0, y, 1.0, 0.25, 0.25, 0.05, 200, 200, 40);
  return cloud_at(t, pts);
}

bool any_dynamic(const ObstacleSet& s) {
  for (const auto& o : s.obstacles)
    if (o.cls == ObstacleClass::kDynamic) return true;
  return false;
}
}  // namespace

TEST(PerceptionEstimator, TrackPointBearingFromACentroidIsStableOnANoisyFlatFace) {
  double spread[3] = {0, 0, 0};
  int fast_obs[3] = {0, 0, 0};
  const TrackPointBearing modes[3] = {TrackPointBearing::kClosest, TrackPointBearing::kMiddle,
                                      TrackPointBearing::kCluster};
  for (int m = 0; m < 3; ++m) {
    // GIVEN a static noisy wall observed for 2 s
    PerceptionParams p = paper();
    p.track_point_bearing = modes[m];
    p.s_c = 1000;  // keep the track, to watch its track point
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 60; ++k) {
      per.process(noisy_wall(k), cam, intrinsics());
      ASSERT_EQ(per.clusters().size(), 1u);
      ASSERT_EQ(per.tracker().tracks().size(), 1u);
      const auto& tr = per.tracker().tracks()[0];
      fast_obs[m] += tr.has_velocity_obs && tr.velocity_obs.norm() > p.v_dy ? 1 : 0;
      const double y = per.clusters()[0].track_point.y();
      lo = std::min(lo, y);
      hi = std::max(hi, y);
      // its depth is the closest points' depth in every mode
      EXPECT_LT(per.clusters()[0].track_point.x(), 4.99) << k;
    }
    spread[m] = hi - lo;
  }
  // THEN the closest points' centre wanders across the face (the paper's point) and
  // many of its displacements read faster than v_dy, while a centroid bearing stays
  // put and the wall reads static
  EXPECT_GT(spread[0], 0.1);
  EXPECT_GT(fast_obs[0], 10);
  EXPECT_LT(spread[1], 0.04);
  EXPECT_LT(spread[2], 0.01);
  EXPECT_EQ(fast_obs[1], 0);
  EXPECT_EQ(fast_obs[2], 0);
}

TEST(PerceptionEstimator, ObservedPositionCompletionAndAabbHeight) {
  // GIVEN a 0.4 m wide face 5 m ahead (camera at height 1), with a 0.2 m strip added
  // on top of its left half so that the mean height is above the box's mid-height
  std::vector<PointRGB> pts;
  add_front_face(pts, 5.0, 0.0, 1.0, 0.2, 0.2, 0.05, 100, 100, 100);
  add_front_face(pts, 5.0, 0.1, 1.3, 0.1, 0.05, 0.05, 100, 100, 100);
  const Pose cam = camera_pose({0, 0, 1});
  PerceptionParams p = paper();
  Perception off(p);
  off.process(cloud_at(0, pts), cam, intrinsics());
  ASSERT_EQ(off.clusters().size(), 1u);
  const ClusterObservation c0 = off.clusters()[0];
  // THEN off, the observed position is the mean
  EXPECT_NEAR((c0.position - c0.mean).norm(), 0.0, 1e-12);
  EXPECT_GT(c0.mean.z(), 1.01);
  // WHEN the AABB height is on THEN its height is the AABB mid-height (0.8 .. 1.35)
  p.position_vertical_from_aabb = true;
  Perception height(p);
  height.process(cloud_at(0, pts), cam, intrinsics());
  const double mid = 0.5 * (0.8 + 1.35);
  EXPECT_NEAR(height.clusters()[0].position.z(), mid, 1e-5);
  EXPECT_NEAR(height.clusters()[0].position.x(), c0.mean.x(), 1e-12);
  // WHEN a completion of 0.5 is on too
  p.occlusion_completion = 0.5;
  Perception on(p);
  on.process(cloud_at(0, pts), cam, intrinsics());
  const ClusterObservation c1 = on.clusters()[0];
  // THEN it moved away from the camera along its ray by 0.5 * half the horizontal
  // extent: the face spans y in [-0.2, 0.2] at depth 5, i.e. 0.2 m half width
  const Eigen::Vector3d start(c0.mean.x(), c0.mean.y(), mid);
  const Eigen::Vector3d ray = (start - Eigen::Vector3d(0, 0, 1)).normalized();
  EXPECT_NEAR((c1.position - start).dot(ray), 0.5 * 0.2, 2e-3);
  EXPECT_NEAR((c1.position - start).cross(ray).norm(), 0.0, 1e-6);
}

namespace {
// A static face that, from frame 20 on, touches a second static face to its side (one
// DBSCAN cluster, 50 % more points, centroid 0.15 m to the side).
std::vector<PointRGB> merging_faces(int k) {
  std::vector<PointRGB> pts;
  add_front_face(pts, 4.0, 0.0, 1.0, 0.3, 0.3, 0.05, 90, 90, 90, 0.5);
  if (k >= 20) add_front_face(pts, 4.0, 0.5, 1.0, 0.15, 0.3, 0.05, 90, 90, 90, 0.5);
  return pts;
}
}  // namespace

TEST(PerceptionEstimator, CountGuardIgnoresAMergeAsADisplacement) {
  bool dynamic[2] = {false, false};
  std::uint64_t rejected[2] = {0, 0};
  for (int guard = 0; guard < 2; ++guard) {
    // GIVEN a static face that, from frame 20 on, touches a second static face to its
    // side (one DBSCAN cluster, 50 % more points, centroid 0.15 m to the side)
    PerceptionParams p = paper();
    p.track_point_bearing = TrackPointBearing::kCluster;
    p.max_count_change = guard ? 0.15 : 0.0;
    p.s_c = 1000;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    for (int k = 0; k < 40; ++k) {
      const std::vector<PointRGB> pts = merging_faces(k);
      dynamic[guard] |= any_dynamic(per.process(cloud_at(k * kFrame, pts), cam, intrinsics()));
      ASSERT_EQ(per.clusters().size(), 1u) << k;
    }
    rejected[guard] = per.tracker().counters().count_change_rejected;
  }
  // THEN without the guard the merge reads as a motion; with it, those pairs are no
  // velocity observation and the obstacle stays static
  EXPECT_TRUE(dynamic[0]);
  EXPECT_EQ(rejected[0], 0u);
  EXPECT_FALSE(dynamic[1]);
  EXPECT_GT(rejected[1], 3u);
}

TEST(PerceptionEstimator, CountGuardHoldsOnlyWhileTheCameraIsSlow) {
  // GIVEN the merge above seen from a camera that approaches at 1 m/s (mode 0), that
  // turns in place at 0.4 rad/s (mode 1), or either with the guard always on (2, 3)
  std::uint64_t rejected[4] = {0, 0, 0, 0};
  for (int mode = 0; mode < 4; ++mode) {
    PerceptionParams p = paper();
    p.track_point_bearing = TrackPointBearing::kCluster;
    p.max_count_change = 0.15;
    p.count_guard_max_camera_speed = mode < 2 ? 0.5 : 0.0;
    p.count_guard_max_camera_rate = mode < 2 ? 0.3 : 0.0;
    p.s_c = 1000;
    Perception per(p);
    for (int k = 0; k < 40; ++k) {
      const std::vector<PointRGB> pts = merging_faces(k);
      const double t = k * kFrame;
      const bool turning = mode % 2 == 1;
      const Pose cam = turning ? camera_pose({0, 0, 1}, 0.4 * t) : camera_pose({1.0 * t, 0, 1});
      per.process(cloud_at(t, pts), cam, intrinsics());
      ASSERT_EQ(per.clusters().size(), 1u) << mode << " " << k;
    }
    rejected[mode] = per.tracker().counters().count_change_rejected;
  }
  // THEN above 0.5 m/s or 0.3 rad/s the size change voids nothing (it is expected from
  // a moving camera); with the guard always on, the merge's pairs are voided as before
  EXPECT_EQ(rejected[0], 0u);
  EXPECT_EQ(rejected[1], 0u);
  EXPECT_GT(rejected[2], 3u);
  EXPECT_GT(rejected[3], 3u);
}

namespace {
// A 0.5 m wide face 4 m ahead at 1 m/s along +y, dynamic by frame 20. At frame 30 it
// grows to 0.7 m tall (40 % more points, centred where it was) and speeds up to
// 1.5 m/s. Returns the filter's speed error at frame 35 and the pairs the count guard
// voided in frames 30-35.
struct GrowResult {
  double err = 0;
  std::uint64_t voided = 0;
  int observations = 0;  ///< velocity observations in frames 30-35
  double obs_err = 0;    ///< largest |observed vy - 1.5| of them
};
GrowResult run_grow(bool fallback, int confirm) {
  PerceptionParams p = paper();
  p.track_point_bearing = TrackPointBearing::kCluster;
  p.max_count_change = 0.15;
  p.count_guard_fallback = fallback;
  p.dynamic_confirm = confirm;
  Perception per(p);
  const Pose cam = camera_pose({0, 0, 1});
  GrowResult r;
  std::uint64_t before = 0;
  double y = -1.0;
  for (int k = 0; k <= 35; ++k) {
    const double t = k * kFrame;
    if (k > 0) y += (k <= 30 ? 1.0 : 1.5) * kFrame;
    std::vector<PointRGB> pts;
    add_front_face(pts, 4.0, y, 1.0, 0.25, k < 30 ? 0.25 : 0.35, 0.05, 200, 200, 40);
    if (k == 30) before = per.tracker().counters().count_change_rejected;
    per.process(cloud_at(t, pts), cam, intrinsics());
    EXPECT_EQ(per.tracker().tracks().size(), 1u) << k;
    if (per.tracker().tracks().empty()) return r;
    const Track& tr = per.tracker().tracks()[0];
    if (k >= 30 && tr.has_velocity_obs) {
      ++r.observations;
      r.obs_err = std::max(r.obs_err, std::abs(tr.velocity_obs.y() - 1.5));
    }
    if (k == 35) r.err = std::abs(tr.kf.velocity().y() - 1.5);
  }
  r.voided = per.tracker().counters().count_change_rejected - before;
  return r;
}
}  // namespace

TEST(PerceptionEstimator, CountGuardFallbackTakesTheNearerPairWhenTheFarEndChangedSize) {
  // GIVEN a dynamic face that grows by 40 % and speeds up at once: the pairs reaching
  // back over the growth are voided for d_t (the 6 frames until the sample d_t ago is
  // of the grown face)
  const GrowResult off = run_grow(false, 2);
  // WHEN the fallback takes the sample nearest d_t ago whose size the guard passes
  const GrowResult on = run_grow(true, 2);
  std::printf("grown and faster: voided %llu / %llu pairs, %d / %d observations, filter error %.3f / %.3f m/s "
              "(without / with the fallback)\n",
              static_cast<unsigned long long>(off.voided), static_cast<unsigned long long>(on.voided),
              off.observations, on.observations, off.err, on.err);
  // THEN from d_t / 2 after the growth its pairs are of the grown face alone: the new
  // speed, observed 3 frames earlier, and the filter nearer to it
  EXPECT_EQ(off.voided, 6u);
  EXPECT_EQ(off.observations, 0);
  EXPECT_EQ(on.voided, 3u);
  EXPECT_EQ(on.observations, 3);
  EXPECT_LT(on.obs_err, 0.05);
  EXPECT_LT(on.err, off.err - 0.1);
  // AND a track not yet dynamic is left to the guard (a fragment's new track is not
  // confirmed by it)
  const GrowResult young = run_grow(true, 1000);
  EXPECT_EQ(young.voided, off.voided);
}

namespace {
// A face moving at 2 m/s along +y from y = -1 for 0.9 s, then reversing instantly.
double reversing_y(double t) { return t < 0.9 ? -1.0 + 2.0 * t : 0.8 - 2.0 * (t - 0.9); }

struct ReversalResult {
  std::uint64_t created = 0;
  double vy_after = 0;  ///< filter velocity 0.3 s after the reversal
  std::uint64_t maneuvers = 0;
};

// hidden: the face is not seen from frame 28 to 36 (t = 0.93 .. 1.2 s), i.e. it
// reverses unseen, and the run goes on to frame 45.
ReversalResult run_reversal(bool gate_last, double nis, bool hidden = false) {
  PerceptionParams p = paper();
  p.gate_last_observation = gate_last;
  p.kf.maneuver_nis = nis;
  Perception per(p);
  const Pose cam = camera_pose({0, 0, 1});
  ReversalResult r;
  const int last = hidden ? 45 : 36;
  for (int k = 0; k <= last; ++k) {
    const double t = k * kFrame;
    if (hidden && k >= 28 && k <= 36)
      per.process(cloud_at(t, {}), cam, intrinsics());
    else
      per.process(face_at(t, reversing_y(t)), cam, intrinsics());
  }
  r.created = per.tracker().counters().created;
  r.maneuvers = per.tracker().counters().maneuvers;
  for (const auto& tr : per.tracker().tracks())
    if (tr.cluster >= 0) r.vy_after = tr.kf.velocity().y();
  return r;
}
}  // namespace

TEST(PerceptionEstimator, SecondGateKeepsTheTrackThroughAReversal) {
  // GIVEN a face at 2 m/s that reverses while unseen for 0.3 s, reappearing 0.67 m
  // from where it was last seen and 1.33 m from where its filter predicts it
  // WHEN matched on the prediction only
  const ReversalResult off = run_reversal(false, 0, true);
  // THEN the prediction is beyond the d_m gate and a second track starts
  EXPECT_EQ(off.created, 2u);
  // WHEN the gate also holds around the last observation THEN one track throughout
  const ReversalResult on = run_reversal(true, 0, true);
  EXPECT_EQ(on.created, 1u);
}

TEST(PerceptionEstimator, ManoeuvreResetLetsTheFilterFollowAReversal) {
  // GIVEN the reversal, one track (second gate on), 0.3 s after it
  const ReversalResult lag = run_reversal(true, 0);
  const ReversalResult fast = run_reversal(true, 16);
  // THEN without the reset the filter still lags (constant Q) and with it the
  // velocity is the new one within 0.3 m/s
  EXPECT_EQ(lag.maneuvers, 0u);
  EXPECT_GE(fast.maneuvers, 1u);
  EXPECT_GT(lag.vy_after, -1.5);
  EXPECT_NEAR(fast.vy_after, -2.0, 0.3);
}

TEST(PerceptionKalman, CovarianceResetKeepsTheLargerPositionUncertainty) {
  // GIVEN a filter with a hand-set P
  ConstantVelocityKf kf;
  Mat6 p = Mat6::Identity() * 0.5;
  p(0, 3) = p(3, 0) = 0.1;
  kf.init(Vec6::Zero(), p);
  Mat6 p0 = Mat6::Zero();
  p0.diagonal() << 0.01, 0.01, 0.01, 1.0, 1.0, 0.01;
  // WHEN reset
  kf.reset_covariance(p0);
  // THEN P = p0 with the position block old + p0's, no cross terms
  Mat6 want = p0;
  want.block<3, 3>(0, 0) = p.block<3, 3>(0, 0) + p0.block<3, 3>(0, 0);
  EXPECT_NEAR((kf.P() - want).norm(), 0.0, 1e-12);
}

TEST(PerceptionKalman, PositionOnlyUpdateByHand) {
  // GIVEN x = 0, P = diag(1, 1, 1, 2, 2, 2) with cov(px, vx) = 0.5, R_pp = I
  ConstantVelocityKf kf;
  Mat6 p = Mat6::Identity();
  p.diagonal() << 1, 1, 1, 2, 2, 2;
  p(0, 3) = p(3, 0) = 0.5;
  kf.init(Vec6::Zero(), p);
  Mat6 r = Mat6::Identity();
  r(3, 3) = r(4, 4) = r(5, 5) = 100;  // the velocity block is not used
  // WHEN the position (1, 0, 0) is observed
  kf.update_position(Eigen::Vector3d(1, 0, 0), r);
  // THEN S_x = 2: K_px = 1/2, K_vx = 0.5/2; x = (0.5, 0, 0, 0.25, 0, 0)
  Vec6 want;
  want << 0.5, 0, 0, 0.25, 0, 0;
  EXPECT_NEAR((kf.x() - want).norm(), 0.0, 1e-12);
  // and P_pxpx = 1 - 1/2, P_pxvx = 0.5 - 0.5/2, P_vxvx = 2 - 0.25 * 0.5, P_pypy = 1/2
  EXPECT_NEAR(kf.P()(0, 0), 0.5, 1e-12);
  EXPECT_NEAR(kf.P()(0, 3), 0.25, 1e-12);
  EXPECT_NEAR(kf.P()(3, 0), 0.25, 1e-12);
  EXPECT_NEAR(kf.P()(3, 3), 1.875, 1e-12);
  EXPECT_NEAR(kf.P()(1, 1), 0.5, 1e-12);
  EXPECT_NEAR(kf.P()(4, 4), 2.0, 1e-12);
}

TEST(PerceptionEstimator, PositionUpdateWithoutVelocityKeepsAMatchedTrackOnItsCluster) {
  double err[2] = {0, 0};
  for (const bool pu : {false, true}) {
    // GIVEN a dynamic face at 1 m/s that stops dead at frame 30 while every displacement
    // pair is voided (its size changes by 30 % every 6 frames, d_t, from then on)
    PerceptionParams p = paper();
    p.max_count_change = 0.15;
    p.count_guard_fallback = false;  // void the pairs inside a size block too
    p.position_update_without_velocity = pu;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    for (int k = 0; k <= 50; ++k) {
      const double t = k * kFrame;
      std::vector<PointRGB> pts;
      const double y = -0.5 + std::min(t, 1.0);
      const double h = k < 30 ? 0.25 : ((k / 6) % 2 ? 0.25 : 0.35);
      add_front_face(pts, 4.0, y, 1.0, 0.25, h, 0.05, 200, 200, 40);
      per.process(cloud_at(t, pts), cam, intrinsics());
    }
    ASSERT_EQ(per.tracker().tracks().size(), 1u) << pu;
    const auto& tr = per.tracker().tracks()[0];
    ASSERT_EQ(tr.cls, ObstacleClass::kDynamic) << pu;
    err[pu] = std::abs(tr.kf.position().y() - 0.5);
  }
  std::printf("filter position error 0.67 s after the stop: %.3f m without, %.3f m with\n", err[0], err[1]);
  // THEN without it the filter runs on with its velocity; with it, it stays near the
  // cluster
  EXPECT_GT(err[0], 0.3);
  EXPECT_LT(err[1], 0.15);
}

TEST(PerceptionEstimator, DynamicReleaseReturnsAStoppedObstacleToTheMap) {
  for (const int release : {0, 3}) {
    // GIVEN a face moving at 1 m/s for 1 s, then standing still for 1 s
    PerceptionParams p = paper();
    p.dynamic_release = release;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    bool was_dynamic = false;
    for (int k = 0; k <= 60; ++k) {
      const double t = k * kFrame;
      per.process(face_at(t, -0.5 + std::min(t, 1.0)), cam, intrinsics());
      if (k == 30) was_dynamic = any_dynamic(per.obstacles());
    }
    EXPECT_TRUE(was_dynamic) << release;
    if (release == 0) {
      // THEN without release it stays dynamic while tracked (sticky)
      EXPECT_TRUE(any_dynamic(per.obstacles()));
      EXPECT_EQ(per.tracker().counters().dropped_static, 0u);
    } else {
      // THEN with it, release static observations make it static, and the S_c rule
      // drops the filter (without a map the cluster then starts new tracks that are
      // dropped by S_c in turn)
      EXPECT_FALSE(any_dynamic(per.obstacles()));
      EXPECT_GE(per.tracker().counters().dropped_static, 1u);
    }
  }
}

TEST(PerceptionEstimator, DynamicHoldTravelKeepsAStoppingMoverDynamicForATurn) {
  for (const double hold : {0.0, 0.3}) {
    // GIVEN a face moving at 1 m/s for 1 s, then standing still (release 3)
    PerceptionParams p = paper();
    p.dynamic_release = 3;
    p.dynamic_hold_travel = hold;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    bool at_stop_plus_03 = false;
    for (int k = 0; k <= 66; ++k) {
      const double t = k * kFrame;
      per.process(face_at(t, -0.5 + std::min(t, 1.0)), cam, intrinsics());
      if (k == 30) {
        ASSERT_TRUE(any_dynamic(per.obstacles())) << hold;
      }
      if (k == 39) at_stop_plus_03 = any_dynamic(per.obstacles());
    }
    if (hold == 0) {
      // THEN without the hold it is static 0.3 s after it stopped (a turn, a pause)
      EXPECT_FALSE(at_stop_plus_03);
    } else {
      // THEN with it, it is still dynamic 0.3 s after it stopped (it moved 0.7 m over
      // its kept samples), and once its samples span the rest only, it is released
      EXPECT_TRUE(at_stop_plus_03);
    }
    EXPECT_FALSE(any_dynamic(per.obstacles())) << hold;
    EXPECT_GE(per.tracker().counters().dropped_static, 1u) << hold;
  }
}

TEST(PerceptionEstimator, TrackPointDepthFromAShareOfTheMiddlePartIgnoresASwingingLimb) {
  double spread[2] = {0, 0};
  int fast_obs[2] = {0, 0};
  const double fractions[2] = {0.0, 1.0};
  for (int m = 0; m < 2; ++m) {
    // GIVEN a static 0.6 x 0.6 face 5 m ahead with a small patch (9 points, a limb)
    // 0.2 m in front of its centre, there for 6 frames and away for 6 (d_t apart)
    PerceptionParams p = paper();
    p.track_point_bearing = TrackPointBearing::kCluster;
    p.track_point_depth_fraction = fractions[m];
    p.s_c = 1000;  // keep the track, to watch its track point
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 60; ++k) {
      std::vector<PointRGB> pts;
      add_front_face(pts, 5.0, 0.0, 1.0, 0.3, 0.3, 0.05, 150, 120, 90);
      if ((k / 6) % 2 == 0) add_front_face(pts, 4.8, 0.0, 1.0, 0.05, 0.05, 0.05, 150, 120, 90);
      per.process(cloud_at(k * kFrame, pts), cam, intrinsics());
      ASSERT_EQ(per.clusters().size(), 1u) << k;
      ASSERT_EQ(per.tracker().tracks().size(), 1u);
      const auto& tr = per.tracker().tracks()[0];
      fast_obs[m] += tr.has_velocity_obs && tr.velocity_obs.norm() > p.v_dy ? 1 : 0;
      const double x = per.clusters()[0].track_point.x();
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    spread[m] = hi - lo;
  }
  // THEN the n_c closest points' depth jumps with the limb (9 of the 12 at 0.2 m in
  // front: 0.15 m, 0.75 m/s over d_t)
  // and the face reads moving; the middle part's mean depth moves by 9/49 of it
  EXPECT_GT(spread[0], 0.12);
  EXPECT_GT(fast_obs[0], 10);
  EXPECT_LT(spread[1], 0.05);
  EXPECT_EQ(fast_obs[1], 0);
}

TEST(PerceptionEstimator, TrackPointBandHoldsStillWhileAPersonsLimbsSwing) {
  double spread_x[2] = {0, 0}, spread_y[2] = {0, 0};
  const double bands[2] = {0.0, 0.2};
  for (int m = 0; m < 2; ++m) {
    // GIVEN a still person-sized face (0.4 m wide, 1.7 m tall) 5 m ahead whose "limbs"
    // come into view for 6 frames and go behind it for 6 (d_t apart): a thigh 0.2 m in
    // front of its middle and a hand beside it, both below the shoulders
    PerceptionParams p = paper();
    p.track_point_bearing = TrackPointBearing::kCluster;
    p.track_point_depth_fraction = 1.0;
    p.track_point_band = bands[m];
    p.s_c = 1000;  // keep the track, to watch its track point
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
    for (int k = 0; k < 60; ++k) {
      std::vector<PointRGB> pts;
      add_front_face(pts, 5.0, 0.0, 0.9, 0.2, 0.85, 0.05, 150, 120, 90);
      if ((k / 6) % 2 == 0) {
        add_front_face(pts, 4.8, 0.0, 0.7, 0.05, 0.2, 0.05, 150, 120, 90);  // thigh
        add_front_face(pts, 5.0, 0.3, 0.9, 0.05, 0.1, 0.05, 150, 120, 90);  // hand
      }
      per.process(cloud_at(k * kFrame, pts), cam, intrinsics());
      ASSERT_EQ(per.clusters().size(), 1u) << k;
      const Eigen::Vector3d tp = per.clusters()[0].track_point;
      lo_x = std::min(lo_x, tp.x());
      hi_x = std::max(hi_x, tp.x());
      lo_y = std::min(lo_y, tp.y());
      hi_y = std::max(hi_y, tp.y());
      if (m == 1) {
        // THEN with the band it is the top's: at the face's depth, on its middle
        EXPECT_NEAR(tp.x(), 5.0, 1e-3) << k;
        EXPECT_NEAR(tp.y(), 0.0, 1e-3) << k;
      }
    }
    spread_x[m] = hi_x - lo_x;
    spread_y[m] = hi_y - lo_y;
  }
  // THEN without it the middle part's depth follows the thigh (a quarter of its
  // points 0.2 m nearer: 0.042 m) and the centroid's bearing the hand (15 of 357
  // points 0.3 m aside: 0.013 m), 0.2 m/s over d_t; with it neither moves
  EXPECT_GT(spread_x[0], 0.03);
  EXPECT_GT(spread_y[0], 0.008);
  EXPECT_LT(spread_x[1], 1e-3);
  EXPECT_LT(spread_y[1], 1e-3);
  std::printf("track point spread (x, y): whole cluster %.3f, %.3f m; top band %.4f, %.4f m\n",
              spread_x[0], spread_y[0], spread_x[1], spread_y[1]);
}

namespace {
// A yellow (or, with other_colour, blue) 0.5 x 0.5 face 4 m ahead at lateral y.
Cloud coloured_face_at(double t, double y, bool other_colour) {
  std::vector<PointRGB> pts;
  if (other_colour)
    add_front_face(pts, 4.0, y, 1.0, 0.25, 0.25, 0.05, 40, 60, 220);
  else
    add_front_face(pts, 4.0, y, 1.0, 0.25, 0.25, 0.05, 200, 200, 40);
  return cloud_at(t, pts);
}

struct ReidResult {
  bool dynamic_at_return = false;  ///< reported dynamic 2 frames after it reappeared
  std::uint32_t id_before = 0, id_after = 0;
  double vy_at_return = 0;
  std::uint64_t reidentified = 0;
};

// A face moving at 1 m/s along +y, seen for 1 s, unseen for 0.9 s (longer than t_kf:
// its track is deleted), seen again where it has moved to. With turn_at, it turns
// round at that time (unseen) and comes back along -y.
ReidResult run_reid(double max_feature_distance, bool other_colour, double turn_at = 1e9,
                    bool reversal = true, bool reversal_accel = true) {
  PerceptionParams p = paper();
  p.reid_max_feature_distance = max_feature_distance;
  p.reid_reversal = reversal;
  p.reid_reversal_accel = reversal_accel;
  p.dynamic_confirm = 6;
  Perception per(p);
  const Pose cam = camera_pose({0, 0, 1});
  ReidResult r;
  for (int k = 0; k <= 62; ++k) {
    const double t = k * kFrame;
    const double y = t < turn_at ? -1.0 + t : -1.0 + turn_at - (t - turn_at);
    if (k >= 30 && k < 57) {
      per.process(cloud_at(t, {}), cam, intrinsics());
      continue;
    }
    const ObstacleSet& s = per.process(coloured_face_at(t, y, k >= 57 && other_colour), cam, intrinsics());
    if (k == 29 && !s.obstacles.empty()) r.id_before = s.obstacles[0].id;
    if (k == 58) {
      r.dynamic_at_return = any_dynamic(s);
      for (const auto& o : s.obstacles)
        if (o.point_count > 0) r.id_after = o.id, r.vy_at_return = o.velocity.y();
    }
  }
  r.reidentified = per.tracker().counters().reidentified;
  return r;
}
}  // namespace

TEST(PerceptionEstimator, ReidentificationContinuesALostDynamicTrack) {
  // GIVEN a dynamic face lost for 0.9 s (deleted after t_kf) that reappears
  // WHEN re-identification is off THEN it is a new, unknown track for a while
  const ReidResult off = run_reid(0.0, false);
  ASSERT_NE(off.id_before, 0u);
  EXPECT_FALSE(off.dynamic_at_return);
  EXPECT_NE(off.id_after, off.id_before);
  EXPECT_EQ(off.reidentified, 0u);
  // WHEN on THEN the same face continues its track: same id, dynamic at once, with
  // the filter velocity it had
  const ReidResult on = run_reid(0.1, false);
  EXPECT_TRUE(on.dynamic_at_return);
  EXPECT_EQ(on.id_after, on.id_before);
  EXPECT_NEAR(on.vy_at_return, 1.0, 0.3);
  EXPECT_EQ(on.reidentified, 1u);
  // WHEN another obstacle (another colour) appears there THEN it is not taken for it
  const ReidResult other = run_reid(0.1, true);
  EXPECT_FALSE(other.dynamic_at_return);
  EXPECT_NE(other.id_after, other.id_before);
  EXPECT_EQ(other.reidentified, 0u);
}

TEST(PerceptionEstimator, ReidentificationAfterATurnUnseenTakesTheWaySinceTheLoss) {
  // GIVEN the dynamic face of the test above, turning round at t = 1.15 s while unseen
  // (its last observation at t = 0.97 s, y = -0.03; back at t = 1.9 s, y = -0.6: the
  // mean over the gap is -0.61 m/s against the +1 m/s it went)
  // WHEN re-identified with reid_reversal off THEN it continues at its old velocity,
  // the wrong way
  const ReidResult old_way = run_reid(0.1, false, 1.15, false);
  EXPECT_EQ(old_way.id_after, old_way.id_before);
  EXPECT_GT(old_way.vy_at_return, 0.7);
  // WHEN on, in its first form (reid_reversal_accel false), THEN it continues along
  // -y with the gap's mean (no velocity observed yet a frame after the return)
  const ReidResult mean = run_reid(0.1, false, 1.15, true, false);
  EXPECT_EQ(mean.id_after, mean.id_before);
  EXPECT_TRUE(mean.dynamic_at_return);
  EXPECT_LT(mean.vy_at_return, -0.4);
  EXPECT_GT(mean.vy_at_return, -0.8);
  // WHEN on (the default) THEN with the velocity of constant acceleration through the
  // gap, 2 x (-0.61) - 1 = -2.2 bounded by the speed it went: -1, the true velocity
  // (the instant turn of this face is the hardest case for it; the carried
  // acceleration stops at that speed)
  const ReidResult turned = run_reid(0.1, false, 1.15, true);
  EXPECT_EQ(turned.id_after, turned.id_before);
  EXPECT_TRUE(turned.dynamic_at_return);
  EXPECT_NEAR(turned.vy_at_return, -1.0, 0.1);
  // AND a face that went on straight keeps its velocity (test above: +1 within 0.3)
  EXPECT_NEAR(run_reid(0.1, false, 1e9, true).vy_at_return, 1.0, 0.3);
}

TEST(PerceptionEstimator, SeenThroughCoastingTrackIsDeletedAnOccludedOneCoasts) {
  for (const bool occluded : {false, true}) {
    // GIVEN a dynamic face that vanishes at frame 30, in plain view, or behind a
    // nearer wall that appears at the same time (it may still be there)
    PerceptionParams p = paper();
    p.coast_clear_misses = 3;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    for (int k = 0; k < 30; ++k) per.process(face_at(k * kFrame, -0.5 + k * kFrame), cam, intrinsics());
    ASSERT_TRUE(any_dynamic(per.obstacles()));
    for (int k = 30; k < 34; ++k) {
      std::vector<PointRGB> pts;
      if (occluded) add_front_face(pts, 2.5, 0.5, 1.0, 1.2, 0.8, 0.05, 60, 60, 60);
      per.process(cloud_at(k * kFrame, pts), cam, intrinsics());
    }
    if (!occluded) {
      // THEN after 3 frames of nothing where it should be, it is gone (before t_kf)
      EXPECT_FALSE(any_dynamic(per.obstacles()));
      EXPECT_EQ(per.tracker().counters().deleted_seen_through, 1u);
    } else {
      // THEN behind the wall it coasts on (t_kf applies)
      EXPECT_TRUE(any_dynamic(per.obstacles()));
      EXPECT_EQ(per.tracker().counters().deleted_seen_through, 0u);
    }
  }
}

TEST(PerceptionParams, TrackPointBearingIsReadAndABadValueNamesTheKey) {
  {
    auto r = runtime::ParamReader::from_string("track_point_bearing: middle\n", "t.yaml");
    PerceptionParams p;
    read(r, p);
    EXPECT_EQ(p.track_point_bearing, TrackPointBearing::kMiddle);
    EXPECT_STREQ(to_string(p.track_point_bearing), "middle");
  }
  auto r = runtime::ParamReader::from_string("track_point_bearing: sideways\n", "t.yaml");
  PerceptionParams p;
  try {
    read(r, p);
    FAIL() << "no error";
  } catch (const runtime::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("track_point_bearing"), std::string::npos) << e.what();
  }
}

TEST(PerceptionEstimator, UnconfirmedMoverReportsItsFilterVelocity) {
  // GIVEN a face moving at 1 m/s along +y before a still camera, dynamic_confirm 6
  // (the first velocity observation needs 0.75 d_t = 0.15 s of track, then six moving
  // observations in a row confirm it)
  const auto run = [](bool report) {
    PerceptionParams p = paper();
    p.dynamic_confirm = 6;
    p.report_unconfirmed_velocity = report;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    int first_moving_unknown = -1, first_dynamic = -1;
    double vy_unknown = 0;
    for (int k = 0; k <= 20; ++k) {
      const double t = k * kFrame;
      const ObstacleSet& s = per.process(face_at(t, -1.0 + t), cam, intrinsics());
      for (const auto& o : s.obstacles) {
        if (o.cls == ObstacleClass::kUnknown && o.velocity.norm() > 0 && first_moving_unknown < 0)
          first_moving_unknown = k, vy_unknown = o.velocity.y();
        if (o.cls == ObstacleClass::kDynamic && first_dynamic < 0) first_dynamic = k;
      }
    }
    return std::make_tuple(first_moving_unknown, first_dynamic, vy_unknown);
  };
  // THEN with the switch on, the still unknown track carries its filter velocity
  // (about 1 m/s along +y) frames before it is confirmed dynamic
  const auto [mu_on, dyn_on, vy_on] = run(true);
  ASSERT_GE(mu_on, 0);
  ASSERT_GE(dyn_on, 0);
  EXPECT_LE(mu_on + 5, dyn_on);
  EXPECT_NEAR(vy_on, 1.0, 0.15);
  // AND with it off an unknown track reports no velocity; confirmation is unchanged
  const auto off = run(false);
  EXPECT_EQ(std::get<0>(off), -1);
  EXPECT_EQ(std::get<1>(off), dyn_on);
}

TEST(PerceptionEstimator, UnconfirmedMoverCoastsWithItsFilterWhenItLeavesTheView) {
  // GIVEN a face moving at 1 m/s along +y before a still camera, seen for 0.5 s (its
  // velocity observed, dynamic_confirm 20 not reached: still unknown), then gone for
  // 0.3 s, as a crosser passing beside the vehicle leaves the view
  struct Seen {
    double y_last_seen = 0, y_gone = 0, vy_gone = 0;
    bool reported = false;
  };
  const auto run = [](bool coast) {
    PerceptionParams p = paper();
    p.dynamic_confirm = 20;
    p.report_unconfirmed_velocity = true;
    p.unconfirmed_coast = coast;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    Seen out;
    for (int k = 0; k <= 24; ++k) {
      const double t = k * kFrame;
      const bool seen = k <= 15;
      const ObstacleSet& s = per.process(seen ? face_at(t, -1.0 + t) : cloud_at(t, {}), cam, intrinsics());
      for (const auto& o : s.obstacles) {
        EXPECT_EQ(o.cls, ObstacleClass::kUnknown);
        if (seen) out.y_last_seen = o.position.y();
        if (k == 24) out.reported = true, out.y_gone = o.position.y(), out.vy_gone = o.velocity.y();
      }
    }
    return out;
  };
  // THEN with unconfirmed_coast the unknown track moves on with its filter, 0.3 m in
  // the 0.3 s, and keeps reporting about 1 m/s
  const Seen on = run(true);
  ASSERT_TRUE(on.reported);
  EXPECT_NEAR(on.y_gone - on.y_last_seen, 0.3, 0.06);
  EXPECT_NEAR(on.vy_gone, 1.0, 0.15);
  // AND without it the track stands still at its last cluster, with zero velocity
  const Seen off = run(false);
  ASSERT_TRUE(off.reported);
  EXPECT_NEAR(off.y_gone, off.y_last_seen, 1e-9);
  EXPECT_EQ(off.vy_gone, 0.0);
}

namespace {
// A face 4 m ahead moving along +y at 2 m/s for 0.6 s, then turning round at
// 3 m/s^2 (a shuttle-run turn: v = 2 - 3 (t - 0.6) down to -2 m/s).
double turning_vy(double t) { return t < 0.6 ? 2.0 : std::max(-2.0, 2.0 - 3.0 * (t - 0.6)); }
double turning_y(double t) {
  if (t < 0.6) return -1.0 + 2.0 * t;
  const double u = std::min(t - 0.6, 4.0 / 3.0);
  return 0.2 + 2.0 * u - 1.5 * u * u + turning_vy(t) * (t - 0.6 - u);
}

struct TurnResult {
  double mean_err = 0;      ///< mean |v_filter - v_true| over the turn (t in [0.9, 1.9] s)
  double max_accel_x = 0;   ///< largest |a_x| fed to the prediction
  double accel_y_mid = 0;   ///< a_y fed to the prediction at t = 1.2 s
  double mean_vx = 0;       ///< mean |v_x| of the filter over the turn (the truth: 0)
  double max_accel_z = 0;   ///< largest |a_z| fed to the prediction
  double mean_vz = 0;       ///< mean |v_z| of the filter over the turn (the truth: 0)
  double fed_frames = 0;    ///< frames of the turn (t in [0.9, 1.9] s) with an a_y fed
};

// camera_speed: the camera flies along -x (away from the face) at this speed.
// bob: its height bobs by +-bob at 2 Hz (a gait's vertical jitter); horizontal:
// kf.accel_horizontal; yaw_rate: the camera turns at this rate (rad/s) through
// heading 0 at the turn's middle. still_q / still_r: kf.still_q_diag / _r_diag.
TurnResult run_turn(bool accel, double camera_speed = 0.0, double swing = 0.0, double bob = 0.0,
                    bool horizontal = true, double yaw_rate = 0.0, std::vector<double> still_q = {},
                    std::vector<double> still_r = {}) {
  PerceptionParams p = paper();
  p.kf.accel_input = accel;
  p.kf.still_q_diag = std::move(still_q);
  p.kf.still_r_diag = std::move(still_r);
  p.kf.accel_horizontal = horizontal;
  p.kf.maneuver_nis = 0;
  Perception per(p);
  TurnResult r;
  int n = 0;
  for (int k = 0; k <= 57; ++k) {
    const double t = k * kFrame;
    // swing: the face's depth swings by +-swing at 2 Hz (a walker's gait, across its way).
    std::vector<PointRGB> pts;
    add_front_face(pts, 4.0 + swing * std::sin(2 * M_PI * 2.0 * t), turning_y(t),
                   1.0 + bob * std::sin(2 * M_PI * 2.0 * t), 0.25, 0.25, 0.05, 200, 200, 40);
    per.process(cloud_at(t, pts), camera_pose({-camera_speed * t, 0, 1}, yaw_rate * (t - 0.95)),
                intrinsics());
    for (const auto& tr : per.tracker().tracks()) {
      if (tr.cluster < 0) continue;
      r.max_accel_x = std::max(r.max_accel_x, std::abs(tr.accel.x()));
      r.max_accel_z = std::max(r.max_accel_z, std::abs(tr.accel.z()));
      if (k == 36) r.accel_y_mid = tr.accel.y();
      if (t >= 0.9 && t <= 1.9) {
        if (tr.accel.y() != 0) ++r.fed_frames;
        r.mean_err += std::abs(tr.kf.velocity().y() - turning_vy(t));
        r.mean_vx += std::abs(tr.kf.velocity().x());
        r.mean_vz += std::abs(tr.kf.velocity().z());
        ++n;
      }
    }
  }
  r.mean_err /= std::max(n, 1);
  r.mean_vx /= std::max(n, 1);
  r.mean_vz /= std::max(n, 1);
  return r;
}
}  // namespace

TEST(PerceptionKalman, PredictionWithTheControlInputByHand) {
  // GIVEN x = [0 0 0 1 0 0], P0 = I, Q = 0.01 I, a_{t-1} = (2, 0, -1), dt = 0.1
  ConstantVelocityKf kf;
  Vec6 x0;
  x0 << 0, 0, 0, 1, 0, 0;
  kf.init(x0, Mat6::Identity());
  kf.predict(0.1, 0.01 * Mat6::Identity(), Eigen::Vector3d(2, 0, -1));
  // THEN x^- = F x + B a (eq. 2, 7): p = 0.1 + 0.005 * 2, v = 1 + 0.1 * 2; z: -0.005, -0.1
  EXPECT_NEAR(kf.x()(0), 0.11, 1e-12);
  EXPECT_NEAR(kf.x()(3), 1.2, 1e-12);
  EXPECT_NEAR(kf.x()(2), -0.005, 1e-12);
  EXPECT_NEAR(kf.x()(5), -0.1, 1e-12);
  EXPECT_NEAR(kf.x()(1), 0.0, 1e-12);
  // and P^- does not depend on the input (eq. 3): as without it
  EXPECT_NEAR(kf.P()(0, 0), 1.02, 1e-12);
  EXPECT_NEAR(kf.P()(0, 3), 0.1, 1e-12);
}

TEST(PerceptionEstimator, AccelerationInputFollowsATurnaround) {
  // GIVEN a face turning round at 3 m/s^2, seen by a hovering camera
  const TurnResult off = run_turn(false);
  const TurnResult on = run_turn(true);
  // THEN the constant-velocity filter lags the turn (its observation is a difference
  // over d_t, d_t / 2 old, and its gain is low), the acceleration input does not
  EXPECT_GT(off.mean_err, 0.5);
  EXPECT_LT(on.mean_err, 0.5 * off.mean_err);
  EXPECT_LT(on.mean_err, 0.25);
  // and the input is the turn's deceleration
  EXPECT_NEAR(on.accel_y_mid, -3.0, 1.0);
}

TEST(PerceptionEstimator, AccelerationInputIgnoresASwingAcrossTheWayAndAMovingCamera) {
  // GIVEN the turn with the face's depth swinging +-3 cm at 2 Hz (across its way)
  const TurnResult swing_off = run_turn(false, 0.0, 0.03);
  const TurnResult swing = run_turn(true, 0.0, 0.03);
  // THEN only the part along the way travelled is fed: the turn is followed as
  // without the swing, the swing's own acceleration (0.03 (4 pi)^2 = 4.7 m/s^2) is
  // not, and its velocity across the way stays about what the filter alone gives
  EXPECT_LT(swing.mean_err, 0.5 * swing_off.mean_err);
  EXPECT_LT(swing.max_accel_x, 0.25 * 0.03 * std::pow(4 * M_PI, 2));
  EXPECT_LT(swing.mean_vx, 1.5 * swing_off.mean_vx);
  // GIVEN the turn seen from a camera receding at 1 m/s (above accel_max_camera_speed)
  const TurnResult moving = run_turn(true, 1.0);
  // THEN no input is fed (a = 0, the paper's filter)
  EXPECT_EQ(moving.accel_y_mid, 0.0);
  EXPECT_EQ(moving.max_accel_x, 0.0);
}

TEST(PerceptionEstimator, AccelerationInputIsOffWhileTheCameraTurns) {
  // GIVEN the turn seen from a hovering camera that yaws at 0.35 rad/s (above
  // kf.accel_max_camera_rate, 0.3: a vehicle turning round at a waypoint)
  const TurnResult turning = run_turn(true, 0.0, 0.0, 0.0, true, 0.35);
  // THEN no input is fed (the view of every obstacle turns: the track points slide
  // over their surfaces, which the fit reads as acceleration)
  EXPECT_EQ(turning.accel_y_mid, 0.0);
  EXPECT_EQ(turning.max_accel_x, 0.0);
  EXPECT_EQ(turning.fed_frames, 0);
  // GIVEN it yawing at 0.2 rad/s, below the gate: THEN the turn's deceleration is fed
  // where the fit finds it significant (kf.accel_min_snr 4: on 23 of the turn's
  // frames, against 31 from the still camera; the yaw's slide makes the fit noisier)
  const TurnResult slow = run_turn(true, 0.0, 0.0, 0.0, true, 0.2);
  EXPECT_GE(slow.fed_frames, 15);
  EXPECT_LT(slow.mean_err, 0.5 * run_turn(false, 0.0, 0.0, 0.0, true, 0.2).mean_err);
}

TEST(PerceptionEstimator, StillCameraNoiseFollowsATurnOnlyWhileTheCameraIsStill) {
  // GIVEN the turn at 3 m/s^2 with the paper's filter (no acceleration input), and
  // a Q and R for a still camera 16 and 8 times the horizontal velocity terms
  // (sigma_a ~5.4 m/s^2 at 30 Hz, above the people's own turns; an observation s.d. of
  // 0.57 m/s)
  const std::vector<double> q{1e-3, 1e-3, 1e-3, 0.032, 0.032, 1e-4};
  const std::vector<double> r{5e-3, 5e-3, 5e-3, 0.32, 0.32, 0.2};
  const TurnResult base = run_turn(false);
  const TurnResult still = run_turn(false, 0.0, 0.0, 0.0, true, 0.0, q, r);
  // THEN from a hovering camera the filter lags the turn less (0.51 against 0.67 m/s)
  EXPECT_LT(still.mean_err, 0.8 * base.mean_err);
  std::printf("turn, paper's filter: mean error %.2f m/s, still camera's noise %.2f\n", base.mean_err,
              still.mean_err);
  // AND from a camera receding at 1 m/s (above count_guard_max_camera_speed) or
  // yawing at 0.35 rad/s (above its _rate) they are not used: the same filter
  for (const auto& [speed, rate] : {std::pair{1.0, 0.0}, std::pair{0.0, 0.35}}) {
    const TurnResult moving = run_turn(false, speed, 0.0, 0.0, true, rate);
    const TurnResult moving_still = run_turn(false, speed, 0.0, 0.0, true, rate, q, r);
    EXPECT_DOUBLE_EQ(moving_still.mean_err, moving.mean_err);
  }
}

namespace {
// The turn with the face hidden from hide_from on (nothing in its place; a static
// face elsewhere keeps the cloud from being empty), to hide_to: the dynamic track's
// filter velocity along y then (NaN when there is none). From hide_from on the
// camera backs away along -x at camera_speed.
double hidden_turn_vy(bool brake, double hide_from, double hide_to, double camera_speed = 0.0) {
  PerceptionParams p = paper();
  p.kf.accel_input = true;
  p.kf.coast_brake = brake;
  Perception per(p);
  for (int k = 0; k * kFrame <= hide_to + 1e-9; ++k) {
    const double t = k * kFrame;
    std::vector<PointRGB> pts;
    if (t < hide_from) add_front_face(pts, 4.0, turning_y(t), 1.0, 0.25, 0.25, 0.05, 200, 200, 40);
    add_front_face(pts, 5.0, 3.0, 1.0, 0.25, 0.25, 0.05, 90, 90, 90);
    const double x = -camera_speed * std::max(0.0, t - hide_from);
    per.process(cloud_at(t, pts), camera_pose({x, 0, 1}), intrinsics());
  }
  double vy = std::nan("");
  for (const auto& tr : per.tracker().tracks())
    if (tr.cls == ObstacleClass::kDynamic) vy = tr.kf.velocity().y();
  return vy;
}
}  // namespace

TEST(PerceptionEstimator, CoastBrakeStopsAMoverThatSlowedOutOfSight) {
  // GIVEN the face decelerating at 3 m/s^2 and hidden from t = 1.0 s (v = 0.8 m/s;
  // rest at 1.27 s), the track coasting to t = 1.6 s
  const double off = hidden_turn_vy(false, 1.0, 1.6);
  const double on = hidden_turn_vy(true, 1.0, 1.6);
  ASSERT_FALSE(std::isnan(off));
  ASSERT_FALSE(std::isnan(on));
  // THEN without the brake the filter runs on at its speed when last seen (a = 0,
  // paper 3.1); with it, it brakes at its last deceleration's rate to rest, not beyond
  EXPECT_GT(off, 0.6);
  EXPECT_NEAR(on, 0.0, 0.05);
  // AND a track hidden before its deceleration showed keeps its speed either way
  const double cruise_on = hidden_turn_vy(true, 0.55, 1.1);
  EXPECT_NEAR(cruise_on, hidden_turn_vy(false, 0.55, 1.1), 1e-9);
  EXPECT_GT(cruise_on, 1.5);
  // AND, as the fit itself, the brake holds only while the camera is slow: from one
  // backing away at 1 m/s (above kf.accel_max_camera_speed) the filter runs on
  EXPECT_NEAR(hidden_turn_vy(true, 1.0, 1.6, 1.0), hidden_turn_vy(false, 1.0, 1.6, 1.0), 1e-9);
}

TEST(PerceptionEstimator, AccelerationInputStaysHorizontalUnderAVerticalBob) {
  // GIVEN the turn with the face bobbing +-4 cm at 2 Hz (a gait's vertical jitter),
  // the fit's way travelled taken in 3-D or in the horizontal plane (the default)
  const TurnResult tilted = run_turn(true, 0.0, 0.0, 0.04, false);
  const TurnResult level = run_turn(true, 0.0, 0.0, 0.04, true);
  // THEN in 3-D, near the apex (where the way in the window is short) the bob tilts
  // the way upright and a vertical acceleration is fed, which the filter integrates
  EXPECT_GT(tilted.max_accel_z, 1.0);
  // while in the plane none is, the filter's vertical velocity stays lower, and the
  // turn itself is followed as well
  EXPECT_EQ(level.max_accel_z, 0.0);
  EXPECT_LT(level.mean_vz, tilted.mean_vz);
  EXPECT_LT(level.mean_err, 0.25);
  EXPECT_NEAR(level.accel_y_mid, -3.0, 1.0);
}

namespace {
// A 0.5 m wide, 1.8 m tall face 3 m ahead, standing on the ground; from frame
// `clip_from` on only its top 0.6 m is seen (a near camera's FOV clips the rest).
Cloud person_face(int k, int clip_from) {
  std::vector<PointRGB> pts;
  if (k < clip_from)
    add_front_face(pts, 3.0, 0.0, 0.9, 0.25, 0.9, 0.05, 90, 140, 200);
  else
    add_front_face(pts, 3.0, 0.0, 1.5, 0.25, 0.3, 0.05, 90, 140, 200);
  return cloud_at(k * kFrame, pts);
}
double reported_height(const Perception& per) {
  double h = 0;
  for (const auto& o : per.obstacles().obstacles)
    if (o.id != 0 && !o.from_static_map) h = std::max(h, o.aabb_max.z() - o.aabb_min.z());
  return h;
}
}  // namespace

TEST(PerceptionEstimator, ExtentHoldKeepsAClippedObstaclesSize) {
  for (double hold : {0.0, 1.0}) {
    PerceptionParams p = paper();
    p.size_hold_time = hold;
    p.s_c = 1000;           // keep the track (no drop to the map)
    p.max_count_change = 0;
    Perception per(p);
    double h_before = 0, h_clipped = 0, h_late = 0;
    for (int k = 0; k < 90; ++k) {
      per.process(person_face(k, 30), camera_pose({0, 0, 1}), intrinsics());
      if (k == 29) h_before = reported_height(per);
      if (k == 45) h_clipped = reported_height(per);  // 0.5 s into the clipping
      if (k == 89) h_late = reported_height(per);     // 2 s into it
    }
    // THEN the box is the whole face before the clipping
    EXPECT_NEAR(h_before, 1.8, 0.06) << hold;
    if (hold == 0) {
      // and without the hold it is what is seen now
      EXPECT_NEAR(h_clipped, 0.6, 0.06);
    } else {
      // with it, the whole height is kept while the hold lasts, then forgotten
      EXPECT_NEAR(h_clipped, 1.8, 0.06);
      EXPECT_NEAR(h_late, 0.6, 0.06);
    }
    ASSERT_EQ(per.tracker().counters().created, 1u) << hold;
  }
}

namespace {
// A hand-made cluster at y on the 4 m line, its feature vector given.
ClusterObservation cluster_at(double y, const FeatureVector& f, std::uint32_t count) {
  ClusterObservation c;
  c.position = c.track_point = c.overlap_mean = Eigen::Vector3d(4.0, y, 1.0);
  c.has_track_point = c.observable = true;
  c.point_count = count;
  c.feature = f;
  return c;
}

namespace {
// A mover at 2 m/s along +y from y = -1, dynamic by frame 29, leaves the view after
// frame 29 (y = -0.03); at frame 55, 0.87 s on (its track deleted after t_kf, 0.7 s,
// and kept for re-identification), a cluster with its feature vector comes in at
// y_in. The camera moves at 2.5 m/s (moving) or hovers. Returns whether that cluster
// continued the mover's track, and the track's velocity along y then.
std::pair<bool, double> run_reenter(bool moving, double y_in, double max_change = 1.5) {
  PerceptionParams p;
  p.reid_moving_max_velocity_change = max_change;
  Tracker tracker(p);
  const FeatureVector f{0.15, 0.02, 0.1, 0.01, 0.05, 0.8, 0.8, 0.2, 0.01, 0.01, 0.01};
  std::uint32_t id = 0;
  for (int k = 0; k <= 55; ++k) {
    const double t = k * kFrame;
    tracker.set_camera_motion(moving ? 2.5 : 0.0, 0.0);
    std::vector<ClusterObservation> cs;
    if (k < 30) cs.push_back(cluster_at(-1.0 + 2.0 * t, f, 200));
    if (k == 55) cs.push_back(cluster_at(y_in, f, 200));
    tracker.step(t, cs);
    if (k == 29)
      for (const auto& tr : tracker.tracks())
        if (tr.cls == ObstacleClass::kDynamic) id = tr.id;
  }
  EXPECT_NE(id, 0u) << "the mover was dynamic before it left";
  for (const auto& tr : tracker.tracks())
    if (tr.cluster >= 0) return {tr.id == id, tr.kf.velocity().y()};
  return {false, NAN};
}
}  // namespace

TEST(PerceptionEstimator, AMovingCameraDoesNotContinueATrackOnAnotherMoverEnteringWhereItLeft) {
  // GIVEN a mover that left the view going +y at 2 m/s, and 0.87 s later a look-alike
  // coming in 0.2 m behind where it left (its way since: -0.23 m/s)
  const auto [moving_other, v_other] = run_reenter(true, -0.23);
  // THEN from a moving camera it is another mover: a track of its own
  EXPECT_FALSE(moving_other) << v_other;
  // (without the check it continued the track, still going +y)
  const auto [unchecked, v_unchecked] = run_reenter(true, -0.23, 0.0);
  EXPECT_TRUE(unchecked);
  EXPECT_GT(v_unchecked, 1.0);
  // AND the mover itself, back in view where it went (1.73 m on: 2 m/s), continues its
  // track and its velocity
  const auto [moving_same, v_same] = run_reenter(true, 1.70);
  EXPECT_TRUE(moving_same);
  EXPECT_NEAR(v_same, 2.0, 0.3);
  // AND from a hovering camera the look-alike is the mover turned round unseen
  // (reid_reversal): continued, coming back
  const auto [still_other, v_still] = run_reenter(false, -0.23);
  EXPECT_TRUE(still_other);
  EXPECT_LT(v_still, 0.0);
  std::printf("re-entering: moving camera, look-alike behind: %s (without the check: %s at %.2f m/s); the "
              "mover ahead: %s at %.2f m/s; hovering, look-alike behind: %s at %.2f m/s\n",
              moving_other ? "continued" : "new track", unchecked ? "continued" : "new track", v_unchecked,
              moving_same ? "continued" : "new track", v_same, still_other ? "continued" : "new track", v_still);
}

TEST(PerceptionEstimator, HiddenEdgePositionNoiseKeepsATrackOnABodySeenInPart) {
  // GIVEN a mover at 1 m/s along +y (dynamic after 6 frames) going behind a nearer
  // surface: for frames 16-20 it is seen in part, its leading edge beside that
  // surface (edge_occluded), the part in view shrinking by a tenth of its points a
  // frame (the count guard voids its pairs: position observations only), its centroid
  // 0.03 m a frame further behind the body's centre; then it is hidden
  auto run = [](double noise) {
    PerceptionParams p;
    p.kf.hidden_edge_position_noise = noise;
    Tracker tracker(p);
    const FeatureVector f{0.15, 0.02, 0.1, 0.01, 0.05, 0.8, 0.8, 0.2, 0.01, 0.01, 0.01};
    double err = NAN;
    for (int k = 0; k <= 24; ++k) {
      const double t = k * kFrame, y = -1.0 + t;
      std::vector<ClusterObservation> cs;
      if (k <= 20) {
        const int part = std::max(0, k - 15);
        cs.push_back(cluster_at(y - 0.03 * part, f, static_cast<std::uint32_t>(300 - 30 * part)));
        if (k >= 16) cs.back().edge_occluded[1] = true;
      }
      tracker.step(t, cs);
      EXPECT_EQ(tracker.tracks().size(), 1u);
      if (tracker.tracks().size() != 1) return err;
      if (k == 15) {
        EXPECT_EQ(tracker.tracks()[0].cls, ObstacleClass::kDynamic);
      }
      // Where the coasting filter is, 4 frames after the body went out of sight.
      if (k == 24) err = tracker.tracks()[0].kf.position().y() - y;
    }
    return err;
  };
  // THEN drawn to the part in view the filter coasts on behind the body (and slower);
  // with the part's position taken as the noisier observation it is, nearer the body
  // (measured: 0.153 and 0.106 m behind)
  const double plain = run(1.0), held = run(4.0);
  EXPECT_LT(plain, -0.13);
  EXPECT_LT(std::abs(held), 0.75 * std::abs(plain));
  std::printf("hidden edge: filter %.3f m from the body at 1, %.3f m at 4\n", plain, held);
}

struct DuplicateResult {
  std::uint32_t mover_id = 0;  ///< the dynamic track before the split
  std::uint32_t owner_id = 0;  ///< the track the re-joined cluster went to
  std::uint64_t taken_over = 0;
  std::size_t tracks = 0;
};

// A mover at 1 m/s (dynamic after 6 frames), hidden for 5 frames, comes back in two
// pieces for one frame (split by an occluder): its track takes the piece nearer its
// own features, a new track starts on the other. The next frame it is whole again,
// with the other piece's size features: the new track wins it by feature distance.
DuplicateResult run_duplicate(double color_distance, bool other_colour) {
  PerceptionParams p;
  p.reid_duplicate_color_distance = color_distance;
  p.max_count_change = 0;
  Tracker tracker(p);
  FeatureVector whole{0.15, 0.02, 0.1, 0.01, 0.05, 0.8, 0.8, 0.2, 0.01, 0.01, 0.01};
  FeatureVector piece_a = whole, piece_b = whole;
  piece_a[0] = 0.1, piece_a[1] = 0.01;   // the bigger piece: near the whole body's size
  piece_b[0] = 0.03, piece_b[1] = 0.002, piece_b[4] = 0.01;  // a sliver
  if (other_colour) piece_b[5] = 0.2, piece_b[7] = 0.8;       // ... of another obstacle
  DuplicateResult r;
  for (int k = 0; k <= 24; ++k) {
    const double t = k * kFrame, y = -1.0 + t;
    std::vector<ClusterObservation> cs;
    if (k < 16) {
      cs.push_back(cluster_at(y, whole, 300));
    } else if (k == 21) {
      cs.push_back(cluster_at(y - 0.2, piece_a, 200));
      cs.push_back(cluster_at(y + 0.25, piece_b, 60));
    } else if (k > 21) {
      FeatureVector rejoined = piece_b;
      rejoined[0] = 0.05;
      cs.push_back(cluster_at(y, rejoined, 260));
    }
    tracker.step(t, cs);
    if (k == 15) {
      for (const auto& tr : tracker.tracks())
        if (tr.cls == ObstacleClass::kDynamic) r.mover_id = tr.id;
    }
    if (k == 22 && !tracker.matches().empty()) r.owner_id = tracker.matches()[0];
  }
  r.taken_over = tracker.counters().duplicates_taken_over;
  r.tracks = tracker.tracks().size();
  return r;
}
}  // namespace

TEST(PerceptionEstimator, ADynamicTrackTakesBackItsMoverFromTheTrackItSplitInto) {
  // WHEN the take-over is off THEN the re-joined mover goes to the new track, and
  // the dynamic one coasts beside it (two tracks for one mover)
  const DuplicateResult off = run_duplicate(0.0, false);
  ASSERT_NE(off.mover_id, 0u);
  EXPECT_NE(off.owner_id, off.mover_id);
  EXPECT_EQ(off.taken_over, 0u);
  EXPECT_EQ(off.tracks, 2u);
  // WHEN on THEN the dynamic track takes it back and the new one is dropped
  const DuplicateResult on = run_duplicate(0.1, false);
  EXPECT_EQ(on.owner_id, on.mover_id);
  EXPECT_EQ(on.taken_over, 1u);
  EXPECT_EQ(on.tracks, 1u);
  // WHEN the piece has another colour (another obstacle) THEN it keeps its own track
  const DuplicateResult other = run_duplicate(0.1, true);
  EXPECT_NE(other.owner_id, other.mover_id);
  EXPECT_EQ(other.taken_over, 0u);
}

namespace {
struct EmergeResult {
  double t_dynamic = -1;  ///< first frame the mover is reported dynamic
  double vy = NAN;        ///< its reported velocity at t = 0.9 s
  std::uint64_t occlusion_observations = 0;
};

// A 1 m wide yellow face 4 m ahead comes out at 1 m/s (-y) from behind a green face
// 2.5 m ahead (y 0.3 to 1.3: its shadow at 4 m starts at y = 0.48). Its visible part
// grows from t = 0.12 s to 1.12 s, by more than the count guard's share over every
// d_t; its -y edge is free, its +y edge lies against the nearer face.
// still_noise: the still camera's Q and R (kf.still_q_diag / _r_diag, the default).
EmergeResult run_emerge(bool occlusion, bool still_noise = false, bool fallback = false) {
  PerceptionParams p;
  p.occlusion_velocity = occlusion;
  // The occlusion pairs' own effect. With count_guard_fallback the dynamic face's
  // later pairs are its visible part's once that is wide enough for the guard to
  // pass pairs d_t / 2 long (the fallback's own test is
  // CountGuardFallbackTakesTheNearerPairWhenTheFarEndChangedSize).
  p.count_guard_fallback = fallback;
  if (!still_noise) {  // one Q and R: the occlusion pairs' own effect
    p.kf.still_q_diag.clear();
    p.kf.still_r_diag.clear();
  }
  Perception per(p);
  const Pose cam = camera_pose({0, 0, 1});
  EmergeResult r;
  for (int k = 0; k <= 33; ++k) {
    const double t = k * kFrame, yc = 1.1 - 1.0 * t;
    std::vector<PointRGB> face, pts;
    add_front_face(pts, 2.5, 0.8, 1.0, 0.5, 0.6, 0.05, 90, 160, 90);
    add_front_face(face, 4.0, yc, 1.0, 0.5, 0.4, 0.05, 200, 200, 40);
    for (const auto& q : face)
      if (q.y * 2.5 / 4.0 < 0.3) pts.push_back(q);  // not behind the nearer face
    const auto& out = per.process(cloud_at(t, pts), cam, intrinsics());
    for (const auto& o : out.obstacles) {
      if (o.point_count == 0 || o.position.x() < 3.5) continue;
      if (o.cls == ObstacleClass::kDynamic && r.t_dynamic < 0) r.t_dynamic = t;
      if (k == 27) r.vy = o.velocity.y();
    }
  }
  r.occlusion_observations = per.tracker().counters().occlusion_observations;
  return r;
}
}  // namespace

TEST(PerceptionEstimator, OcclusionVelocityFollowsAMoverComingOutFromBehindAnOccluder) {
  // WHEN the count guard alone decides THEN every pair is rejected: no velocity
  // while it comes out, and it is not dynamic
  const EmergeResult guard = run_emerge(false);
  EXPECT_LT(guard.t_dynamic, 0);
  EXPECT_EQ(guard.occlusion_observations, 0u);
  // WHEN occlusion pairs count THEN it is dynamic within 0.6 s of appearing, at the
  // speed of its free edge, not of its visible part's centre (0.5 m/s)
  const EmergeResult occ = run_emerge(true);
  EXPECT_GT(occ.occlusion_observations, 0u);
  EXPECT_GT(occ.t_dynamic, 0.12);
  EXPECT_LT(occ.t_dynamic, 0.75);
  EXPECT_NEAR(occ.vy, -1.0, 0.2);
  std::printf("emerging: dynamic at %.3f s, vy %.2f m/s, %llu occlusion observations\n", occ.t_dynamic,
              occ.vy, static_cast<unsigned long long>(occ.occlusion_observations));
  // AND with the still camera's noise (the default) as soon, converging more slowly
  // (its R is 8 times, the occlusion pairs' 9 times that), still faster than the
  // visible part's centre
  const EmergeResult still = run_emerge(true, true);
  EXPECT_GT(still.t_dynamic, 0.12);
  EXPECT_LT(still.t_dynamic, 0.75);
  EXPECT_LT(still.vy, -0.6);
  std::printf("emerging, still camera's noise: dynamic at %.3f s, vy %.2f m/s\n", still.t_dynamic, still.vy);
  // AND with count_guard_fallback (the default) as soon, and still faster than the
  // visible part's centre (0.5 m/s). Once the visible part is wide, its pairs d_t / 2
  // long pass the guard and carry the part's centre's velocity, so it converges more
  // slowly than with the occlusion pairs alone (printed). A flat face is the
  // fallback's worst case; in the hover scenes a person's band track point moves
  // nearer the body's own (perception README).
  const EmergeResult fb = run_emerge(true, true, true);
  EXPECT_GT(fb.t_dynamic, 0.12);
  EXPECT_LT(fb.t_dynamic, 0.75);
  EXPECT_LT(fb.vy, -0.5);
  std::printf("emerging, with the fallback: dynamic at %.3f s, vy %.2f m/s\n", fb.t_dynamic, fb.vy);
}

namespace {
// A mover at 1 m/s (dynamic after 6 frames) merges for 10 frames with a mapped
// obstacle 0.4 m beside its way: one cluster, three times its size, centred between
// them and lying in the static map (static_prior). Returns the largest distance
// between the mover's reported position and its own centre during the merge, and
// whether its track was matched to the merged cluster.
std::pair<double, bool> run_merge(bool veto) {
  PerceptionParams p;
  p.static_map_veto = veto;  // with the default count guard: "much bigger" is its share
  Tracker tracker(p);
  FeatureVector mover{0.08, 0.02, 0.02, 0.01, 0.01, 0.8, 0.8, 0.2, 0.01, 0.01, 0.01};
  FeatureVector merged{0.24, 0.05, 0.1, 0.02, 0.05, 0.65, 0.65, 0.4, 0.02, 0.02, 0.02};
  std::uint32_t id = 0;
  double worst = 0;
  bool took = false;
  for (int k = 0; k < 30; ++k) {
    const double t = k * kFrame, y = -1.0 + t;
    const bool merging = k >= 15 && k < 25;
    std::vector<ClusterObservation> cs;
    if (merging) {
      ClusterObservation c = cluster_at(y + 0.4 * 2.0 / 3.0, merged, 480);
      c.static_prior = true;
      cs.push_back(c);
    } else {
      cs.push_back(cluster_at(y, mover, 160));
    }
    tracker.step(t, cs);
    if (k == 14)
      for (const auto& tr : tracker.tracks())
        if (tr.cls == ObstacleClass::kDynamic) id = tr.id;
    if (!merging) continue;
    took = took || (!tracker.matches().empty() && tracker.matches()[0] == id);
    std::vector<Obstacle> out;
    tracker.report(out);
    for (const auto& o : out)
      if (o.id == id) worst = std::max(worst, (o.position - Eigen::Vector3d(4.0, y, 1.0)).norm());
  }
  EXPECT_NE(id, 0u) << "the mover was dynamic before the merge";
  return {worst, took};
}
}  // namespace

TEST(PerceptionEstimator, ADynamicTrackCoastsThroughAMergeWithAMappedObstacle) {
  // WITHOUT the veto the mover's track takes the merged cluster and is pulled
  // towards the obstacle's side
  const auto [without, took_without] = run_merge(false);
  EXPECT_TRUE(took_without);
  EXPECT_GT(without, 0.15);
  // WITH it the track coasts through the merge on the mover's way
  const auto [with, took_with] = run_merge(true);
  EXPECT_FALSE(took_with);
  EXPECT_LT(with, 0.05);
}

namespace {
// A 0.5 x 0.5 face walking +y at 1 m/s 4 m ahead stops at y = -0.4 (t = 0.8 s) beside a
// static face of another colour 0.1 m deeper at y = 0.3: from y = -0.48 on (t = 0.72 s)
// they are one DBSCAN cluster. Returns the worst velocity error of the walker's track
// from 0.4 s after the stop, and whether its track lived on.
std::pair<double, bool> run_merge_split(bool split) {
  PerceptionParams p = paper();
  p.max_count_change = 0.15;
  p.s_c = 1000;
  p.merge_split = split;
  Perception per(p);
  const Pose cam = camera_pose({0, 0, 1});
  std::uint32_t id = 0;
  double worst = 0;
  bool alive = true;
  for (int k = 0; k < 50; ++k) {
    const double t = k * kFrame, y = -1.2 + std::min(t, 0.8);
    std::vector<PointRGB> pts;
    add_front_face(pts, 4.0, y, 1.0, 0.25, 0.25, 0.05, 200, 60, 60);
    add_front_face(pts, 4.1, 0.3, 1.0, 0.25, 0.25, 0.05, 60, 60, 200);
    const ObstacleSet& out = per.process(cloud_at(t, pts), cam, intrinsics());
    EXPECT_EQ(per.clusters().size(), t < 0.72 - 1e-9 || split ? 2u : 1u) << k;
    if (k == 20)
      for (const auto& o : out.obstacles)
        if (o.cls == ObstacleClass::kDynamic) id = o.id;
    if (k <= 20) continue;
    bool found = false;
    for (const auto& o : out.obstacles) {
      if (o.id != id) continue;
      found = true;
      if (t >= 1.2) worst = std::max(worst, o.velocity.norm());
    }
    alive = alive && found;
  }
  EXPECT_NE(id, 0u) << "the walker was dynamic before the merge";
  if (split) {
    EXPECT_GT(per.counters().merges_split, 10u);
  }
  return {worst, alive};
}
}  // namespace

TEST(PerceptionEstimator, MergeSplitKeepsTwoTouchingObstaclesApart) {
  // WITHOUT the split the merged cluster gives the walker no displacement (the count
  // guard) and its track coasts on at 1 m/s after it stopped
  const auto [without, alive_without] = run_merge_split(false);
  EXPECT_GT(without, 0.5);
  // WITH it the walker keeps its own part, and its track sees it stop
  const auto [with, alive_with] = run_merge_split(true);
  EXPECT_TRUE(alive_with);
  EXPECT_LT(with, 0.2);
  std::printf("walker velocity error after the stop: without %.3f (track %s), with %.3f m/s\n", without,
              alive_without ? "kept" : "lost", with);
}

TEST(PerceptionEstimator, MatchPositionWeightPrefersTheTrackOnItsPrediction) {
  // GIVEN two static tracks 0.7 m apart (both within d_m of the next cluster), and a
  // cluster 0.05 m from the first whose feature vector is 0.02 nearer the second's
  // (a partial view of the first obstacle)
  const FeatureVector fa{0.10, 0.02, 0.02, 0.01, 0.01, 0.50, 0.50, 0.50, 0.01, 0.01, 0.01};
  const FeatureVector fb{0.14, 0.02, 0.02, 0.01, 0.01, 0.50, 0.50, 0.50, 0.01, 0.01, 0.01};
  const FeatureVector fc{0.13, 0.02, 0.02, 0.01, 0.01, 0.50, 0.50, 0.50, 0.01, 0.01, 0.01};
  ASSERT_LT(feature_distance(fc, fb) + 0.02 - 1e-9, feature_distance(fc, fa));
  std::uint32_t owner[2] = {0, 0}, id_a[2] = {0, 0};
  for (int on = 0; on < 2; ++on) {
    PerceptionParams p;
    p.match_position_weight = on ? 0.4 : 0.0;
    Tracker tracker(p);
    tracker.step(0.0, {cluster_at(0.0, fa, 100), cluster_at(0.7, fb, 140)});
    for (const auto& tr : tracker.tracks())
      if (std::abs(tr.position.y()) < 0.01) id_a[on] = tr.id;
    ASSERT_NE(id_a[on], 0u);
    tracker.step(kFrame, {cluster_at(0.05, fc, 130)});
    owner[on] = tracker.matches()[0];
  }
  // THEN by the feature distance alone (the paper) the far track takes it; with the
  // position term (0.4 x 0.05 / 0.9 against 0.4 x 0.65 / 0.9) the near one does
  EXPECT_NE(owner[0], id_a[0]);
  EXPECT_EQ(owner[1], id_a[1]);
}

TEST(PerceptionEstimator, TrackPointWindowFromQuantilesIgnoresALimbAtTheEdge) {
  double spread[2] = {0, 0};
  const double quantiles[2] = {0.0, 0.05};
  for (int m = 0; m < 2; ++m) {
    // GIVEN a static rounded 0.6 x 0.6 face 5 m ahead (a torso: 9 cm deeper at its
    // sides) with a thin arm (a row of points) held out 0.45 m to its side for 6
    // frames and down for 6: the arm moves the image AABB's edge, not the body
    PerceptionParams p = paper();
    p.track_point_bearing = TrackPointBearing::kCluster;
    p.track_point_depth_fraction = 1.0;
    p.track_point_window_quantile = quantiles[m];
    p.s_c = 1000;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 48; ++k) {
      std::vector<PointRGB> pts;
      add_front_face(pts, 5.0, 0.0, 1.0, 0.3, 0.3, 0.05, 150, 120, 90, 1.0);
      if ((k / 6) % 2 == 0)
        for (int i = 1; i <= 9; ++i) pts.push_back({5.1f, static_cast<float>(0.3 + 0.05 * i), 1.0f, 150, 120, 90});
      per.process(cloud_at(k * kFrame, pts), cam, intrinsics());
      ASSERT_EQ(per.clusters().size(), 1u) << k;
      const double x = per.clusters()[0].track_point.x();
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    spread[m] = hi - lo;
  }
  std::printf("track point depth spread: AABB window %.4f m, quantile window %.4f m\n", spread[0], spread[1]);
  // THEN the AABB's window slides with the arm onto the deeper side of the body and
  // the depth jumps; the quantiles' window stays on the body's front
  EXPECT_GT(spread[0], 0.01);
  EXPECT_LT(spread[1], 0.25 * spread[0]);
}

namespace {
struct SpeedLimitResult {
  double max_speed = 0;  ///< largest filter speed of the track over the run
  double final_speed = 0;
  std::uint64_t rejected = 0;
  std::uint64_t created = 0;
};

// A face crossing at `speed` m/s for 1 s; from frame 20 on its cluster lies `step` m further
// along (the visible part jumped: a merge, a swap), and stays there.
SpeedLimitResult run_speed_limit(double speed, double step, double limit) {
  PerceptionParams p = paper();
  // The paper's track moves only with a velocity observation, the first d_t after
  // birth: faster than d_m / d_t (4.5 m/s) it is lost before that. Gated at its last
  // observation too and kept on its cluster (the defaults) it is not.
  p.gate_last_observation = true;
  p.position_update_without_velocity = true;
  p.max_observed_speed = limit;
  Perception per(p);
  const Pose cam = camera_pose({0, 0, 1});
  SpeedLimitResult r;
  for (int k = 0; k <= 30; ++k) {  // 1 s, centred in front of the camera
    const double t = k * kFrame;
    per.process(face_at(t, speed * (t - 0.5) + (k >= 20 ? step : 0.0)), cam, intrinsics());
    for (const auto& tr : per.tracker().tracks()) {
      r.max_speed = std::max(r.max_speed, tr.kf.velocity().norm());
      r.final_speed = tr.kf.velocity().norm();
    }
  }
  r.rejected = per.tracker().counters().speed_rejected;
  r.created = per.tracker().counters().created;
  return r;
}
}  // namespace

TEST(PerceptionEstimator, MaxObservedSpeedDropsAJumpAndKeepsFastMovers) {
  // GIVEN a face crossing at 1.5 m/s whose cluster jumps 0.8 m along its way and
  // stays there: the pairs spanning the jump read 1.5 + 0.8 / 0.2 = 5.5 m/s
  const SpeedLimitResult off = run_speed_limit(1.5, 0.8, 0.0);
  const SpeedLimitResult on = run_speed_limit(1.5, 0.8, 5.0);
  // THEN without a limit the filter takes the jump for speed; with 5 m/s those pairs
  // are dropped and the filter keeps the face's speed
  EXPECT_GT(off.max_speed, 3.5);
  EXPECT_EQ(off.rejected, 0u);
  EXPECT_GE(on.rejected, 5u);
  EXPECT_LT(on.max_speed, 2.2);
  EXPECT_NEAR(on.final_speed, 1.5, 0.3);
  // AND a face truly crossing at 4.5 m/s, under the limit, is followed as before
  const SpeedLimitResult fast = run_speed_limit(4.5, 0.0, 5.0);
  EXPECT_EQ(fast.rejected, 0u);
  EXPECT_NEAR(fast.final_speed, 4.5, 0.3);
  // AND one crossing at 6.5 m/s, over it, is taken after 1.5 d_t of such observations
  // (a jump's pairs span d_t): dropped for 0.3 s, then followed
  const SpeedLimitResult faster = run_speed_limit(6.5, 0.0, 5.0);
  EXPECT_EQ(faster.created, 1u);
  EXPECT_GE(faster.rejected, 8u);
  EXPECT_LE(faster.rejected, 10u);
  EXPECT_NEAR(faster.final_speed, 6.5, 0.3);
  std::printf("filter speed max: no limit %.2f, limit 5 m/s %.2f (%llu dropped); 4.5 m/s face %.2f; "
              "6.5 m/s face %.2f (%llu dropped)\n",
              off.max_speed, on.max_speed, static_cast<unsigned long long>(on.rejected), fast.final_speed,
              faster.final_speed, static_cast<unsigned long long>(faster.rejected));
}
