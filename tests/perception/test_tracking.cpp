// Perception end to end on hand-built scenes: matching with the feature vector
// (paper Fig. 3), the track point (Fig. 4), S_c rule, t_kf deletion, FOV overlap,
// static map, bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "dynavoid/perception/perception.hpp"
#include "scene.hpp"

using namespace dynavoid;
using namespace dynavoid::perception;
using namespace perception_test;

namespace {
constexpr double kFrame = 1.0 / 30.0;

PerceptionParams no_map() {
  PerceptionParams p;
  p.static_map.enabled = false;
  return p;
}

const Obstacle* find_id(const ObstacleSet& s, std::uint32_t id) {
  for (const auto& o : s.obstacles)
    if (o.id == id) return &o;
  return nullptr;
}

int count_map(const ObstacleSet& s) {
  int n = 0;
  for (const auto& o : s.obstacles) n += o.from_static_map ? 1 : 0;
  return n;
}

// Two faces at different depths: A red 0.4 x 0.4 m (81 points) at x = 5, B blue
// 0.6 x 0.6 m (169 points) at x = 5.5, lateral positions yA, yB.
Cloud crossing_scene(double t, double ya, double yb) {
  std::vector<PointRGB> pts;
  add_front_face(pts, 5.0, ya, 1.0, 0.2, 0.2, 0.05, 220, 30, 30);
  add_front_face(pts, 5.5, yb, 1.0, 0.3, 0.3, 0.05, 30, 30, 220);
  return cloud_at(t, pts);
}

// A receding box (1 m/s along the optical axis) seen on its slightly bulged front
// face and on a side face whose visible length grows (self-occlusion changes).
Cloud receding_scene(double t) {
  std::vector<PointRGB> pts;
  const double xf = 3.0 + 1.0 * t;
  add_front_face(pts, xf, 0.8, 1.0, 0.3, 0.3, 0.05, 120, 120, 120, 0.5);
  add_side_face(pts, 0.5, xf, 0.2 + 2.0 * t, 1.0, 0.3, 0.05, 120, 120, 120);
  return cloud_at(t, pts);
}

// A walker-like body crossing the view at 1 m/s, 4 m ahead: a torso face (z 0.9-1.7)
// and, below it, a leg strip whose offset along the way swings by +-0.25 m once a
// second, so the cluster's centroid (and the track point's bearing) swings with it.
Cloud walker_scene(double t) {
  std::vector<PointRGB> pts;
  const double y = -0.5 + 1.0 * t;
  add_front_face(pts, 4.0, y, 1.3, 0.2, 0.4, 0.05, 60, 110, 200);
  add_front_face(pts, 4.05, y + 0.25 * std::sin(2 * M_PI * t), 0.45, 0.05, 0.4, 0.05, 60, 110, 200);
  return cloud_at(t, pts);
}
}  // namespace

TEST(PerceptionMatching, CrossingObstaclesStayMatchedWithFeatureVector) {
  // GIVEN two tracks created at t = 0 (A at y = 0, B at y = 1), whose obstacles have
  // crossed by t = 0.1 (A at y = 0.8, B at y = 0.2) before any velocity is known, so
  // each cluster is nearer (0.54 m) to the other's predicted position than to its
  // own (0.8 m), both inside d_m = 0.9 m
  for (const bool use_fv : {true, false}) {
    PerceptionParams p = paper_method();
    p.use_feature_vector = use_fv;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    per.process(crossing_scene(0.0, 0.0, 1.0), cam, intrinsics());
    ASSERT_EQ(per.tracker().tracks().size(), 2u);
    const std::uint32_t id_a = per.tracker().tracks()[0].id, id_b = per.tracker().tracks()[1].id;
    ASSERT_EQ(per.tracker().tracks()[0].point_count, 81u);
    // WHEN the crossed frame arrives
    const auto& out = per.process(crossing_scene(0.1, 0.8, 0.2), cam, intrinsics());
    const Obstacle* a = find_id(out, id_a);
    const Obstacle* b = find_id(out, id_b);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(per.tracker().tracks().size(), 2u);
    if (use_fv) {
      // THEN with the feature vector each track keeps its obstacle
      EXPECT_NEAR(a->position.y(), 0.8, 1e-5);
      EXPECT_NEAR(a->position.x(), 5.0, 1e-5);
      EXPECT_EQ(a->point_count, 81u);
      EXPECT_NEAR(b->position.y(), 0.2, 1e-5);
      EXPECT_EQ(b->point_count, 169u);
    } else {
      // THEN matching by position alone swaps them
      EXPECT_NEAR(a->position.y(), 0.2, 1e-5);
      EXPECT_EQ(a->point_count, 169u);
      EXPECT_NEAR(b->position.y(), 0.8, 1e-5);
      EXPECT_EQ(b->point_count, 81u);
    }
  }
}

TEST(PerceptionMatching, FeatureVectorIsNormalised) {
  // GIVEN a red 0.4 x 0.4 face WHEN clustered THEN eq. 1's elements are in [0, 1]
  // with the documented scales: count / 2000, volume 0 (flat), RGB mean / 255.
  Perception per(no_map());
  per.process(crossing_scene(0.0, 0.0, 1.0), camera_pose({0, 0, 1}), intrinsics());
  ASSERT_EQ(per.clusters().size(), 2u);
  const auto& f = per.clusters()[0].feature;
  EXPECT_NEAR(f[0], 81.0 / 2000.0, 1e-12);
  EXPECT_NEAR(f[1], 0.0, 1e-9);                       // no spread along x
  // var of the 9 values -0.2, -0.15, ..., 0.2: 2 (0.05^2 + 0.1^2 + 0.15^2 + 0.2^2) / 9
  EXPECT_NEAR(f[2], 2 * (0.0025 + 0.01 + 0.0225 + 0.04) / 9.0, 1e-6);
  EXPECT_NEAR(f[4], 0.0, 1e-9);
  EXPECT_NEAR(f[5], 220.0 / 255.0, 1e-12);
  EXPECT_NEAR(f[7], 30.0 / 255.0, 1e-12);
  EXPECT_NEAR(f[8], 0.0, 1e-12);
}

TEST(PerceptionTrackPoint, RecedingObstacleVelocityFromTrackPointNotMean) {
  double vx_tp = 0, vx_mean = 0;
  for (const bool use_tp : {true, false}) {
    // GIVEN a box receding at 1 m/s whose visible side grows (Fig. 4)
    PerceptionParams p = paper_method();
    p.use_track_point = use_tp;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    // WHEN observed for 0.5 s at 30 Hz
    for (int k = 0; k <= 15; ++k) per.process(receding_scene(k * kFrame), cam, intrinsics());
    ASSERT_EQ(per.tracker().tracks().size(), 1u);
    const Track& tr = per.tracker().tracks()[0];
    ASSERT_TRUE(tr.has_velocity_obs);
    (use_tp ? vx_tp : vx_mean) = tr.velocity_obs.x();
    if (use_tp) {
      // THEN the track point's displacement gives the true velocity
      EXPECT_NEAR(tr.velocity_obs.x(), 1.0, 0.02);
      EXPECT_NEAR(tr.velocity_obs.y(), 0.0, 0.02);
      EXPECT_NEAR(tr.velocity_obs.z(), 0.0, 0.02);
      EXPECT_EQ(tr.cls, ObstacleClass::kDynamic);
      const auto& o = per.obstacles().obstacles.at(0);
      EXPECT_NEAR(o.velocity.x(), 1.0, 0.1);
      // and the track point lies on the front face, at its closest part
      EXPECT_NEAR(o.track_point.x(), 3.5, 0.01);
      EXPECT_NEAR(o.track_point.y(), 0.8, 0.06);
    }
  }
  // while the cluster mean drifts with the growing side face
  EXPECT_GT(std::abs(vx_mean - 1.0), 0.3) << "mean velocity " << vx_mean;
}

TEST(PerceptionTrackPoint, RecedingObstacleVelocityWithTheProjectDefaults) {
  // GIVEN the receding box of Fig. 4 WHEN tracked with the shipped track point
  // (cluster bearing, middle part's depth) THEN its velocity along the view is the
  // true one
  // (the count guard off: the growing side face changes the size by more than 15 %
  // over d_t, which voids the pair)
  PerceptionParams p;
  p.static_map.enabled = false;
  p.max_count_change = 0;
  Perception per(p);
  const Pose cam = camera_pose({0, 0, 1});
  for (int k = 0; k <= 15; ++k) per.process(receding_scene(k * kFrame), cam, intrinsics());
  ASSERT_EQ(per.tracker().tracks().size(), 1u);
  const Track& tr = per.tracker().tracks()[0];
  ASSERT_TRUE(tr.has_velocity_obs);
  EXPECT_NEAR(tr.velocity_obs.x(), 1.0, 0.05);
  // while its bearing, the centroid of all overlap points, follows the growing side
  // face sideways (about 0.25 m/s here): the price of a steady bearing (README)
  EXPECT_LT(std::abs(tr.velocity_obs.y()), 0.35);
  EXPECT_GT(std::abs(tr.velocity_obs.y()), 0.1);
}

TEST(PerceptionShapeVelocity, ASwingingLegDoesNotSwingTheVelocity) {
  // GIVEN the walker-like body crossing at 1 m/s with its leg swinging, a hovering
  // camera, and the velocity observation from the shape registration, from the track
  // point of the whole cluster (track_point_band 0), or from the shipped track point
  // (the top 20 % of the body's height), the same samples, d_t apart
  enum Mode { kShape, kTrackPoint, kBand };
  double err[3] = {0, 0, 0};
  for (const Mode mode : {kShape, kTrackPoint, kBand}) {
    PerceptionParams p;
    p.static_map.enabled = false;
    p.shape.velocity = mode == kShape;
    if (mode != kBand) p.track_point_band = 0;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    // WHEN observed for 1 s at 30 Hz
    double sum = 0;
    int n = 0;
    for (int k = 0; k <= 30; ++k) {
      per.process(walker_scene(k * kFrame), cam, intrinsics());
      ASSERT_EQ(per.tracker().tracks().size(), 1u);
      const Track& tr = per.tracker().tracks()[0];
      if (k * kFrame < 0.25 || !tr.has_velocity_obs) continue;
      sum += (tr.velocity_obs - Eigen::Vector3d(0, 1, 0)).norm();
      ++n;
    }
    ASSERT_GT(n, 15);
    err[mode] = sum / n;
    EXPECT_EQ(per.tracker().counters().shape_observations > 0, mode == kShape);
  }
  // THEN while the leg moves more than common_radius (0.1 m) against the torso over
  // d_t, the registration lays the torso on itself and its velocity is the body's;
  // while it moves less, the leg is on the common surface and both follow it as the
  // whole cluster's track point does: about 0.21 against 0.33 m/s here
  EXPECT_LT(err[kShape], 0.25);
  EXPECT_LT(err[kShape], 0.7 * err[kTrackPoint]);
  // and the top of the body, above the swinging leg, moves with the body alone
  EXPECT_LT(err[kBand], 0.05);
  std::printf("mean velocity error: shape %.3f m/s, track point %.3f m/s, top band %.3f m/s\n",
              err[kShape], err[kTrackPoint], err[kBand]);
}

TEST(PerceptionShapeVelocity, OffWhileTheCameraMovesFasterThanItsGate) {
  // GIVEN shape.velocity with its default camera gate (0.5 m/s), the walker-like body
  for (const double cam_speed : {0.0, 1.0}) {
    PerceptionParams p;
    p.static_map.enabled = false;
    p.shape.velocity = true;
    Perception per(p);
    // WHEN the camera hovers / flies towards it at 1 m/s for 1 s
    for (int k = 0; k <= 30; ++k)
      per.process(walker_scene(k * kFrame), camera_pose({cam_speed * k * kFrame, 0, 1}), intrinsics());
    ASSERT_EQ(per.tracker().tracks().size(), 1u);
    // THEN the registration gives the velocity observations only from the hovering one
    EXPECT_EQ(per.tracker().counters().shape_observations > 0, cam_speed == 0.0) << cam_speed;
    EXPECT_TRUE(per.tracker().tracks()[0].has_velocity_obs);
  }
}

TEST(PerceptionClassification, StaticObstacleIsDroppedAfterScStaticClassifications) {
  // GIVEN a static 0.6 x 0.6 face 4 m ahead, frames at 30 Hz, map on, velocity
  // observations over the paper's d_t window from the start (no early_velocity)
  PerceptionParams p;
  p.early_velocity = false;
  Perception per(p);
  const Pose cam = camera_pose({0, 0, 1});
  auto frame = [&](int k) {
    std::vector<PointRGB> pts;
    add_front_face(pts, 4.0, 0.0, 1.0, 0.3, 0.3, 0.05, 90, 160, 90);
    return per.process(cloud_at(k * kFrame, pts), cam, intrinsics());
  };
  // The first velocity observation needs a sample >= 0.75 d_t = 0.15 s old: frame 5
  // (0.167 s). Static observations at frames 5, 6, 7 -> dropped at frame 7 (S_c = 3).
  for (int k = 0; k <= 4; ++k) {
    const auto& out = frame(k);
    ASSERT_EQ(out.obstacles.size(), 1u);
    EXPECT_EQ(out.obstacles[0].cls, ObstacleClass::kUnknown) << k;
  }
  frame(5);
  ASSERT_EQ(per.tracker().tracks().size(), 1u);
  EXPECT_EQ(per.tracker().tracks()[0].cls, ObstacleClass::kStatic);
  EXPECT_EQ(per.tracker().tracks()[0].static_count, 1);
  frame(6);
  ASSERT_EQ(per.tracker().tracks().size(), 1u);
  EXPECT_EQ(per.tracker().tracks()[0].static_count, 2);
  EXPECT_EQ(per.static_map().size(), 0u);
  // WHEN the third static classification arrives
  const auto& out7 = frame(7);
  // THEN the filter is dropped and the cluster is in the map, still reported once
  EXPECT_TRUE(per.tracker().tracks().empty());
  EXPECT_EQ(per.tracker().counters().dropped_static, 1u);
  EXPECT_GE(per.static_map().size(), 9u);
  ASSERT_EQ(out7.obstacles.size(), 1u);
  EXPECT_EQ(out7.obstacles[0].cls, ObstacleClass::kStatic);
  EXPECT_EQ(out7.obstacles[0].id, 1u);
  EXPECT_FALSE(out7.obstacles[0].from_static_map);
  // and the next frame's cluster starts a new track that is static from the map
  const auto& out8 = frame(8);
  ASSERT_EQ(out8.obstacles.size(), 1u);
  EXPECT_EQ(out8.obstacles[0].cls, ObstacleClass::kStatic);
  EXPECT_EQ(out8.obstacles[0].id, 2u);

  // WHEN the camera turns away (90 deg left): the box is out of the FOV
  const Pose away = camera_pose({0, 0, 1}, M_PI / 2);
  const auto& out9 = per.process(cloud_at(9 * kFrame, {}), away, intrinsics());
  // THEN it is still reported, from the static map, with its box
  bool found = false;
  for (const auto& o : out9.obstacles) {
    if (!o.from_static_map) continue;
    found = true;
    EXPECT_EQ(o.cls, ObstacleClass::kStatic);
    EXPECT_EQ(o.id, 0u);
    EXPECT_LE(o.aabb_min.x(), 4.0 + 1e-6);
    EXPECT_GE(o.aabb_max.x(), 4.0);
    EXPECT_LE(o.aabb_min.y(), -0.3 + 1e-6);
    EXPECT_GE(o.aabb_max.y(), 0.3 - 1e-6);
    EXPECT_LE(o.aabb_min.z(), 0.7 + 1e-6);
    EXPECT_GE(o.aabb_max.z(), 1.3 - 1e-6);
  }
  EXPECT_TRUE(found);

  // WHEN the camera looks back and the box is gone (nothing seen there)
  for (int k = 10; k <= 11; ++k) per.process(cloud_at(k * kFrame, {}), cam, intrinsics());
  EXPECT_GT(per.static_map().size(), 0u);  // 2 misses < clear_misses = 3
  const auto& out12 = per.process(cloud_at(12 * kFrame, {}), cam, intrinsics());
  // THEN after clear_misses frames seen-through the voxels are cleared
  EXPECT_EQ(per.static_map().size(), 0u);
  EXPECT_EQ(count_map(out12), 0);
}

TEST(PerceptionClassification, MovingObstacleIsDynamicThenCoastsForTkf) {
  // GIVEN a 0.5 x 0.5 face 4 m ahead moving left at 1 m/s for ~1 s
  Perception per(paper_method());
  const Pose cam = camera_pose({0, 0, 1});
  const int last = 29;
  for (int k = 0; k <= last; ++k) {
    const double t = k * kFrame;
    std::vector<PointRGB> pts;
    add_front_face(pts, 4.0, -0.5 + 1.0 * t, 1.0, 0.25, 0.25, 0.05, 200, 200, 40);
    per.process(cloud_at(t, pts), cam, intrinsics());
  }
  // THEN it is dynamic with the true velocity
  ASSERT_EQ(per.obstacles().obstacles.size(), 1u);
  const Obstacle seen = per.obstacles().obstacles[0];
  EXPECT_EQ(seen.cls, ObstacleClass::kDynamic);
  EXPECT_NEAR(seen.velocity.y(), 1.0, 0.1);
  EXPECT_NEAR(seen.velocity.x(), 0.0, 0.05);
  EXPECT_NEAR(seen.position.y(), -0.5 + last * kFrame, 0.05);
  EXPECT_GT(seen.covariance(0, 0), 0.0);
  EXPECT_GT(seen.point_count, 0u);
  // WHEN it disappears, it coasts on its filter for t_kf = 0.7 s
  const ObstacleSet* out = nullptr;
  for (int k = last + 1; k <= last + 20; ++k)
    out = &per.process(cloud_at(k * kFrame, {}), cam, intrinsics());
  ASSERT_EQ(out->obstacles.size(), 1u);  // 0.667 s unmatched: still reported
  const Obstacle& coast = out->obstacles[0];
  EXPECT_EQ(coast.id, seen.id);
  EXPECT_EQ(coast.cls, ObstacleClass::kDynamic);
  EXPECT_NEAR(coast.position.y(), seen.position.y() + seen.velocity.y() * 20 * kFrame, 1e-6);
  EXPECT_NEAR(coast.aabb_max.y() - coast.aabb_min.y(), seen.aabb_max.y() - seen.aabb_min.y(), 1e-9);
  EXPECT_EQ(coast.point_count, 0u);  // predicted (ObstacleArray.idl)
  per.process(cloud_at((last + 21) * kFrame + 0.01, {}), cam, intrinsics());
  // THEN after more than t_kf it is deleted
  EXPECT_TRUE(per.obstacles().obstacles.empty());
  EXPECT_EQ(per.tracker().counters().deleted_unmatched, 1u);
}

TEST(PerceptionClassification, StaticMapVetoKeepsAMergedStaticObstacleStatic) {
  // GIVEN a static 0.6 x 0.6 face F 4 m ahead, mapped (S_c) after 8 frames, then a
  // smaller face M that swings +-0.15 m beside it (1 Hz), within the DBSCAN radius:
  // one cluster, two thirds of it in the map; its centroid moves at up to 0.3 m/s
  // (v_dy 0.1 here so that this is motion)
  auto run = [](bool veto) {
    PerceptionParams p;
    p.v_dy = 0.1;
    p.static_map_veto = veto;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    bool dynamic = false;
    for (int k = 0; k < 90; ++k) {
      const double t = k * kFrame;
      std::vector<PointRGB> pts;
      add_front_face(pts, 4.0, 0.0, 1.0, 0.3, 0.3, 0.05, 90, 160, 90);
      if (k >= 10) add_front_face(pts, 4.0, 0.6 + 0.15 * std::sin(2 * M_PI * (t - 10 * kFrame)), 1.0, 0.2, 0.2, 0.05, 90, 160, 90);
      const auto& out = per.process(cloud_at(t, pts), cam, intrinsics());
      if (k == 9) {
        EXPECT_GT(per.static_map().size(), 0u);
      }
      for (const auto& o : out.obstacles) dynamic = dynamic || o.cls == ObstacleClass::kDynamic;
    }
    return dynamic;
  };
  // THEN with the veto it is never dynamic; without it, it is (the test can fail)
  EXPECT_FALSE(run(true));
  EXPECT_TRUE(run(false));
}

TEST(PerceptionClassification, StaticMapVetoLetsAMappedObstacleThatWalksAwayBecomeDynamic) {
  // GIVEN a 0.5 x 0.5 face that stands 4 m ahead for 0.5 s (mapped static), then
  // walks left at 1 m/s
  Perception per(PerceptionParams{});
  const Pose cam = camera_pose({0, 0, 1});
  double t_dynamic = -1;
  for (int k = 0; k < 60 && t_dynamic < 0; ++k) {
    const double t = k * kFrame;
    const double y = t < 0.5 ? 0.0 : 1.0 * (t - 0.5);
    std::vector<PointRGB> pts;
    add_front_face(pts, 4.0, y, 1.0, 0.25, 0.25, 0.05, 200, 200, 40);
    const auto& out = per.process(cloud_at(t, pts), cam, intrinsics());
    if (k == 14) {
      EXPECT_GT(per.static_map().size(), 0u);
    }
    for (const auto& o : out.obstacles)
      if (o.cls == ObstacleClass::kDynamic && t_dynamic < 0) t_dynamic = t;
  }
  // THEN it is dynamic within a second of starting to move: the veto holds only
  // while most of its points lie in the voxels it stood in
  EXPECT_GT(t_dynamic, 0.5);
  EXPECT_LT(t_dynamic, 1.5);
}

TEST(PerceptionEdgeVelocity, AnObstacleEnteringAtTheImageBorderMovesWithItsFreeEdge) {
  // GIVEN a 1 m wide face 4 m ahead entering the view from its left border (at
  // y = 212 / 230 * 4 = 3.69 m) at 1 m/s to the right (-y): from y = 4.1 to 3.47,
  // its far side is beyond the border the whole time, so the visible part's centroid
  // moves at half the speed
  auto run = [](bool edge) {
    PerceptionParams p;
    p.edge_velocity = edge;
    p.max_count_change = 0;  // the visible part grows: the count guard would void every pair
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    Eigen::Vector3d v = Eigen::Vector3d::Constant(NAN);
    for (int k = 0; k < 20; ++k) {
      const double t = k * kFrame;
      std::vector<PointRGB> face, pts;
      add_front_face(face, 4.0, 4.1 - 1.0 * t, 1.0, 0.5, 0.3, 0.05, 200, 200, 40);
      for (const auto& q : face)  // the camera sees only the part inside its image
        if (q.y < 4.0 * 212.0 / 230.0) pts.push_back(q);
      per.process(cloud_at(t, pts), cam, intrinsics());
      const auto& tracks = per.tracker().tracks();
      if (tracks.size() == 1 && tracks[0].has_velocity_obs) v = tracks[0].velocity_obs;
    }
    EXPECT_EQ(per.tracker().tracks().size(), 1u);
    return v;
  };
  // THEN the track point alone observes about half the speed; with the free (leading)
  // edge the velocity across the view is the true one
  const Eigen::Vector3d v_tp = run(false), v_edge = run(true);
  EXPECT_NEAR(v_tp.y(), -0.5, 0.15);
  EXPECT_NEAR(v_edge.y(), -1.0, 0.1);
  EXPECT_NEAR(v_edge.x(), 0.0, 0.1);
}

TEST(PerceptionEdgeVelocity, BorderDepthNoiseKeepsTheDepthOfAnEnteringBodyOutOfItsVelocity) {
  // GIVEN the face entering from the left border of the test above, rounded (its
  // depth grows by 2 (dy^2 + dz^2) away from its centre: 0.5 m at its sides), so
  // that the visible part's depth falls as more of it comes into view while the body
  // moves only across the view (v_x = 0), from a camera whose count guard is off
  auto run = [](double depth_noise) {
    PerceptionParams p;
    p.max_count_change = 0;
    p.kf.border_depth_velocity_noise = depth_noise;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    double sum_vx = 0;
    int n = 0;
    Eigen::Vector3d v = Eigen::Vector3d::Constant(NAN);
    for (int k = 0; k < 20; ++k) {
      const double t = k * kFrame;
      std::vector<PointRGB> face, pts;
      add_front_face(face, 4.0, 4.1 - 1.0 * t, 1.0, 0.5, 0.3, 0.05, 200, 200, 40, 2.0);
      for (const auto& q : face)  // inside the left border at the point's own depth
        if (q.y < q.x * 212.0 / 230.0) pts.push_back(q);
      per.process(cloud_at(t, pts), cam, intrinsics());
      const auto& tracks = per.tracker().tracks();
      if (tracks.size() != 1 || !tracks[0].has_velocity_obs) continue;
      EXPECT_TRUE(tracks[0].border_obs);
      v = tracks[0].kf.velocity();
      sum_vx += std::abs(v.x());
      ++n;
    }
    EXPECT_EQ(per.tracker().tracks().size(), 1u);
    EXPECT_GE(n, 15);
    return std::make_pair(sum_vx / std::max(n, 1), v);
  };
  const auto [mean_vx_off, v_off] = run(0.0);
  const auto [mean_vx_on, v_on] = run(30.0);
  // THEN without the depth noise the filter takes the falling depth for motion
  // towards the camera (0.27 m/s on the mean, 0.28 at the end); with it the velocity
  // along the view stays nearer the truth (0.15, 0.06), and across the view both
  // follow the free edge
  EXPECT_GT(mean_vx_off, 0.2);
  EXPECT_LT(mean_vx_on, 0.6 * mean_vx_off);
  EXPECT_GT(std::abs(v_off.x()), 0.2);
  EXPECT_LT(std::abs(v_on.x()), 0.1);
  EXPECT_NEAR(v_on.y(), -1.0, 0.1);
  EXPECT_NEAR(v_off.y(), -1.0, 0.1);
}

// Frame k of a 0.6 m wide face 4 m ahead moving left (+y) at 1 m/s from y = 2.4,
// leaving the view by its left border (y = 4 * 212 / 230 = 3.69 m) from frame 30, its
// points 0.3 m back along its way at frame 38: the points the camera sees.
static std::vector<PointRGB> leaving_face(int k) {
  std::vector<PointRGB> face, pts;
  add_front_face(face, 4.0, 2.4 + 1.0 * k * kFrame - (k == 38 ? 0.3 : 0.0), 1.0, 0.3, 0.3, 0.05, 200, 200, 40);
  for (const auto& q : face)
    if (q.y < 4.0 * 212.0 / 230.0) pts.push_back(q);
  return pts;
}

TEST(PerceptionEdgeVelocity, APairClippedByTheBorderIsNoManoeuvreAndNoAcceleration) {
  // GIVEN a 0.6 m wide face 4 m ahead moving left (+y) at 1 m/s, confirmed dynamic in
  // the clear, then leaving the view by its left border (y = 4 * 212 / 230 = 3.69 m)
  // from frame 30; at frame 38, half out, its points lie 0.3 m back for one frame (the
  // outline of a body leaving the view beside a moving vehicle jumps like this): the
  // pairs ending and starting there observe -0.5 and +2.5 m/s, beyond the manoeuvre gate
  struct Run {
    double v_before = NAN;  // filter velocity at frame 37, clipped, before the glitch
    double worst = 0;       // largest filter error from frame 38 on
  };
  auto run = [](bool guard) {
    PerceptionParams p;
    p.max_count_change = 0;  // the visible part shrinks: keep the count guard out of it
    p.kf.border_guard = guard;
    // The filter of a moving camera, as beside the passing vehicle this stands for
    // (the still camera's Q and R, kf.still_*, follow the clipped part more).
    p.kf.still_q_diag.clear();
    p.kf.still_r_diag.clear();
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    Run r;
    for (int k = 0; k <= 45; ++k) {
      const double t = k * kFrame;
      per.process(cloud_at(t, leaving_face(k)), cam, intrinsics());
      const auto& tracks = per.tracker().tracks();
      EXPECT_EQ(tracks.size(), 1u);
      if (tracks.size() != 1) return r;
      if (k == 37) {
        EXPECT_EQ(tracks[0].cls, ObstacleClass::kDynamic);
        EXPECT_TRUE(tracks[0].border_obs);
        r.v_before = tracks[0].kf.velocity().y();
      }
      if (k >= 38) r.worst = std::max(r.worst, std::abs(tracks[0].kf.velocity().y() - 1.0));
    }
    return r;
  };
  // THEN unguarded, the acceleration fit reads the visible part's slowing centroid
  // (its track point) and the filter slows before the glitch; then a manoeuvre reset
  // on each glitched pair hands the filter the glitch
  const Run open = run(false), guarded = run(true);
  EXPECT_LT(open.v_before, 0.85);
  EXPECT_GT(open.worst, 1.0);
  // AND guarded (the default) the filter keeps the velocity it had in the clear
  EXPECT_NEAR(guarded.v_before, 1.0, 0.03);
  EXPECT_LT(guarded.worst, 0.4);
}

TEST(PerceptionEdgeVelocity, BorderVelocityNoiseKeepsAConvergedVelocityThroughClippedPairs) {
  // GIVEN the face of the test above: 0.6 m wide, 4 m ahead, +y at 1 m/s, confirmed
  // dynamic in the clear, leaving the view by its left border from frame 30, its
  // points 0.3 m back along its way for one frame while half out (frame 38)
  auto run = [](double noise, std::vector<double>* v_unconfirmed) {
    PerceptionParams p;
    p.max_count_change = 0;
    p.kf.border_velocity_noise = noise;
    // The filter of a moving camera, as beside the passing vehicle this stands for
    // (the still camera's Q and R, kf.still_*, follow the clipped part more).
    p.kf.still_q_diag.clear();
    p.kf.still_r_diag.clear();
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    double worst = 0;
    for (int k = 0; k <= 45; ++k) {
      const double t = k * kFrame;
      per.process(cloud_at(t, leaving_face(k)), cam, intrinsics());
      const auto& tracks = per.tracker().tracks();
      EXPECT_EQ(tracks.size(), 1u);
      if (tracks.size() != 1) return worst;
      if (tracks[0].cls != ObstacleClass::kDynamic && v_unconfirmed)
        v_unconfirmed->push_back(tracks[0].kf.velocity().y());
      if (k >= 38) worst = std::max(worst, std::abs(tracks[0].kf.velocity().y() - 1.0));
    }
    return worst;
  };
  std::vector<double> v1, v9;
  const double worst1 = run(1.0, &v1), worst9 = run(9.0, &v9);
  // THEN with the clipped pairs' velocity noise at 9 times (s.d. 3 times) the filter
  // stays nearer the velocity it had in the clear than with them taken as any pair
  // (0.32 and 0.16 m/s)
  EXPECT_GT(worst1, 0.25);
  EXPECT_LT(worst9, 0.2);
  EXPECT_LT(worst9, 0.6 * worst1);
  // AND before the track is confirmed dynamic nothing changes (an obstacle entering
  // the view by the border is followed as fast as before)
  ASSERT_FALSE(v1.empty());
  ASSERT_EQ(v1.size(), v9.size());
  for (std::size_t i = 0; i < v1.size(); ++i) EXPECT_DOUBLE_EQ(v1[i], v9[i]) << i;
}

TEST(PerceptionEdgeVelocity, APairBesideAnOccluderIsNoManoeuvreWhileTheCameraMoves) {
  // GIVEN a camera flying +x at 0.6 m/s (over the count guard's 0.5 m/s: every pair is
  // taken), a 0.6 m wide face 4 m ahead of it crossing +y at 1 m/s, and a nearer face
  // 2.5 m ahead (y 0.3 to 1.3; its shadow at 4 m starts at y = 0.48), both carried
  // with the camera: the mover is confirmed dynamic in the clear, goes behind the
  // nearer face from frame 35, and at frame 40, partly hidden, its points lie 0.3 m
  // back along its way for one frame (a visible part jumping as an occluder uncovers
  // or covers it): pairs beyond the manoeuvre gate
  auto run = [](bool guard) {
    PerceptionParams p;
    p.kf.occlusion_guard = guard;
    Perception per(p);
    double worst = 0;
    for (int k = 0; k <= 48; ++k) {
      const double t = k * kFrame, x = 0.6 * t;
      std::vector<PointRGB> face, pts;
      add_front_face(pts, x + 2.5, 0.8, 1.0, 0.5, 0.6, 0.05, 90, 160, 90);
      add_front_face(face, x + 4.0, -1.0 + 1.0 * t - (k == 40 ? 0.3 : 0.0), 1.0, 0.3, 0.4, 0.05, 200, 200, 40);
      for (const auto& q : face)
        if (q.y * 2.5 / 4.0 < 0.3) pts.push_back(q);  // not behind the nearer face
      per.process(cloud_at(t, pts), camera_pose({x, 0, 1}), intrinsics());
      const Track* mover = nullptr;
      for (const auto& tr : per.tracker().tracks())
        if (tr.kf.position().x() > x + 3.5) mover = &tr;
      EXPECT_NE(mover, nullptr) << k;
      if (!mover) return worst;
      if (k == 34) {
        EXPECT_EQ(mover->cls, ObstacleClass::kDynamic);
      }
      if (k == 39) {
        EXPECT_TRUE(mover->occluded_obs);
      }
      if (k >= 40) worst = std::max(worst, std::abs(mover->kf.velocity().y() - 1.0));
    }
    return worst;
  };
  // THEN unguarded, a manoeuvre reset on a glitched pair hands the filter the glitch;
  // guarded, the glitch is filtered as any observation (2.47 and 0.48 m/s)
  const double open = run(false), guarded = run(true);
  EXPECT_GT(open, 1.5);
  EXPECT_LT(guarded, 0.6);
  EXPECT_LT(guarded, 0.3 * open);
  std::printf("occlusion guard: worst filter error %.2f m/s off, %.2f m/s on\n", open, guarded);
}

TEST(PerceptionTrackPoint, ViewCorrectionGivesACrossingSpheresVelocityNotItsSlidingFronts) {
  // GIVEN a sphere (r 0.3 m) 3 m ahead crossing the view at 1 m/s, seen as a depth
  // camera sees it: only its half facing the camera, which slides round the sphere as
  // the bearing turns (a body's visible front does)
  auto run = [](bool correction) {
    PerceptionParams p;
    p.track_point_view_correction = correction;
    Perception per(p);
    const Eigen::Vector3d eye(0, 0, 1);
    const Pose cam = camera_pose(eye);
    const double r = 0.3;
    Eigen::Vector3d v = Eigen::Vector3d::Constant(NAN);
    for (int k = 0; k < 16; ++k) {
      const double t = k * kFrame;
      const Eigen::Vector3d c(3.0, -0.25 + 1.0 * t, 1.0);
      const Eigen::Vector3d ray = (c - eye).normalized();
      const Eigen::Vector3d e1 = Eigen::Vector3d::UnitZ().cross(ray).normalized(), e2 = ray.cross(e1);
      std::vector<PointRGB> pts;
      for (double a = -r; a <= r; a += 0.0125)  // a pixel at 3 m
        for (double b = -r; b <= r; b += 0.0125) {
          if (a * a + b * b >= r * r) continue;
          const Eigen::Vector3d q = c + a * e1 + b * e2 - std::sqrt(r * r - a * a - b * b) * ray;
          pts.push_back({static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()), 200, 60, 60});
        }
      per.process(cloud_at(t, pts), cam, intrinsics());
      const auto& tracks = per.tracker().tracks();
      if (tracks.size() == 1 && tracks[0].has_velocity_obs) v = tracks[0].velocity_obs;
    }
    return v;
  };
  // THEN the visible front's displacement under-reads the speed by about its offset
  // from the centre over the range (the middle part's front is ~0.28 m ahead of the
  // centre: 1 - 0.28 / 3 = 0.91 m/s); the point as far behind it as the outline is
  // (about the centre) moves at the sphere's speed
  const Eigen::Vector3d v_front = run(false), v_centre = run(true);
  EXPECT_NEAR(v_front.y(), 0.91, 0.03);
  EXPECT_NEAR(v_centre.y(), 1.0, 0.03);
  EXPECT_NEAR(v_centre.x(), 0.0, 0.05);
}

TEST(PerceptionClassification, EarlyVelocityGivesANewMoverItsVelocityAfterOneOrTwoFrames) {
  // GIVEN a 0.5 x 0.5 face 4 m ahead moving left at 1 m/s from the first frame
  double gain = 0;  // filter velocity / observed velocity at the first observation
  auto first_obs = [&gain](bool early, Eigen::Vector3d& v, double min_window = 0.066) {
    PerceptionParams p;
    p.early_velocity = early;
    p.early_velocity_min_window = min_window;
    Perception per(p);
    const Pose cam = camera_pose({0, 0, 1});
    for (int k = 0; k < 10; ++k) {
      const double t = k * kFrame;
      std::vector<PointRGB> pts;
      add_front_face(pts, 4.0, -0.5 + 1.0 * t, 1.0, 0.25, 0.25, 0.05, 200, 200, 40);
      per.process(cloud_at(t, pts), cam, intrinsics());
      const auto& tracks = per.tracker().tracks();
      if (tracks.size() == 1 && tracks[0].has_velocity_obs) {
        v = tracks[0].velocity_obs;
        gain = tracks[0].kf.velocity().y() / v.y();
        return k;
      }
    }
    return -1;
  };
  // THEN with early_velocity_min_window at two frames (0.066, kf.maneuver_min_window's
  // value) its first velocity observation comes at frame 2 instead of frame 5
  // (0.167 s >= 0.75 d_t), and is right, and the filter takes it nearly whole (p0 1
  // against R 0.04: gain 0.96)
  Eigen::Vector3d v_early, v_late;
  EXPECT_EQ(first_obs(false, v_late), 5);
  EXPECT_EQ(first_obs(true, v_early), 2);
  EXPECT_NEAR(v_early.y(), 1.0, 0.05);
  EXPECT_NEAR(v_late.y(), 1.0, 0.05);
  EXPECT_NEAR(gain, 1.0 / (1.0 + 0.04), 0.01);
  // AND with early_velocity_min_window at one frame it comes at frame 1, right too,
  // with the noise of a pair half as long: R x (0.066 / 0.033)^2, gain 1 / (1 + 0.157)
  Eigen::Vector3d v_one;
  EXPECT_EQ(first_obs(true, v_one, 0.03), 1);
  EXPECT_NEAR(v_one.y(), 1.0, 0.05);
  const double r_one = 0.04 * std::pow(0.066 / kFrame, 2);
  EXPECT_NEAR(gain, 1.0 / (1.0 + r_one), 0.01);
}

TEST(PerceptionFovOverlap, NewlyAppearedObstacleIsReportedButNotAnalysed) {
  // GIVEN a camera that moves 2 m to the right between t = 0 and t = 0.2, an
  // obstacle seen by both views (bearing -14 deg, then +14 deg) and one that only
  // the new view sees (bearing -54 deg from the old pose, -31 deg from the new);
  // both are curved (bulged) fronts like a torso; the FOV overlap on (the paper)
  PerceptionParams p = no_map();
  p.use_fov_overlap = true;
  Perception per(p);
  auto face_at = [](std::vector<PointRGB>& pts, double x, double y) {
    add_front_face(pts, x, y, 1.0, 0.25, 0.25, 0.05, 100, 100, 100, 0.5);
  };
  std::vector<PointRGB> f0, f1;
  face_at(f0, 4.0, -1.0);
  face_at(f1, 4.0, -1.0);
  face_at(f1, 2.5, -3.5);
  per.process(cloud_at(0.0, f0), camera_pose({0, 0, 1}), intrinsics());
  const auto& out = per.process(cloud_at(0.2, f1), camera_pose({0, -2, 1}), intrinsics());
  // THEN both are clusters and both are reported
  ASSERT_EQ(per.clusters().size(), 2u);
  ASSERT_EQ(out.obstacles.size(), 2u);
  for (const auto& c : per.clusters()) {
    const bool old_one = c.mean.y() > -2.0;
    EXPECT_NEAR(c.overlap_fraction, old_one ? 1.0 : 0.0, 1e-12);
    EXPECT_EQ(c.observable, old_one);
  }
  for (const auto& o : out.obstacles) {
    if (o.position.y() > -2.0)
      EXPECT_EQ(o.cls, ObstacleClass::kStatic);  // analysed: a 0.2 s displacement of 0
    else
      EXPECT_EQ(o.cls, ObstacleClass::kUnknown);  // new: left out of the analysis
  }
}

TEST(PerceptionRobustness, EmptySingleNanAndInvalidInput) {
  Perception per(paper_method(true));
  const Pose cam = camera_pose({0, 0, 1});
  // GIVEN an empty cloud THEN nothing is reported and it is counted
  EXPECT_TRUE(per.process(cloud_at(0.0, {}), cam, intrinsics()).obstacles.empty());
  EXPECT_EQ(per.counters().empty_clouds, 1u);
  // GIVEN a single point THEN it is noise, not an obstacle
  EXPECT_TRUE(per.process(cloud_at(0.1, {{3, 0, 1}}), cam, intrinsics()).obstacles.empty());
  EXPECT_EQ(per.counters().noise_points, 1u);
  // GIVEN an obstacle with NaN points and points beyond max_range
  std::vector<PointRGB> pts;
  add_front_face(pts, 4.0, 0.0, 1.0, 0.25, 0.25, 0.05, 50, 50, 50);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 10; ++i) pts.push_back({nan, 0, 1});
  pts.push_back({1, std::numeric_limits<float>::infinity(), 1});
  pts.push_back({9.0f, 0, 1});
  const auto& out = per.process(cloud_at(0.2, pts), cam, intrinsics());
  // THEN they are dropped and counted, the obstacle is intact
  EXPECT_EQ(per.counters().nan_points, 11u);
  EXPECT_EQ(per.counters().out_of_range_points, 1u);
  ASSERT_EQ(out.obstacles.size(), 1u);
  EXPECT_EQ(out.obstacles[0].point_count, 121u);
  EXPECT_NEAR(out.obstacles[0].position.x(), 4.0, 1e-6);
  EXPECT_DOUBLE_EQ(out.stamp, 0.2);
  // GIVEN a NaN pose, bad intrinsics or an old stamp THEN the frame is skipped and
  // the previous set is returned
  Pose bad = cam;
  bad.translation().x() = std::nan("");
  EXPECT_EQ(per.process(cloud_at(0.3, pts), bad, intrinsics()).stamp, 0.2);
  Intrinsics k = intrinsics();
  k.width = 0;
  EXPECT_EQ(per.process(cloud_at(0.3, pts), cam, k).stamp, 0.2);
  EXPECT_EQ(per.counters().invalid_frames, 2u);
  EXPECT_EQ(per.process(cloud_at(0.1, pts), cam, intrinsics()).stamp, 0.2);
  EXPECT_EQ(per.counters().out_of_order_frames, 1u);
  EXPECT_EQ(per.obstacles().obstacles.size(), 1u);
}

TEST(PerceptionRobustness, InvalidParamsAreRejectedAtConstruction) {
  PerceptionParams p;
  p.d_m = 0;
  EXPECT_THROW(Perception{p}, std::invalid_argument);
}
