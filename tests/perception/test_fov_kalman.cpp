// FOV frustum and overlap mask; Kalman filter step against hand computation.
#include <vector>

#include <gtest/gtest.h>

#include "dynavoid/perception/fov.hpp"
#include "dynavoid/perception/kalman.hpp"
#include "scene.hpp"

using namespace dynavoid;
using namespace dynavoid::perception;
using namespace perception_test;

TEST(PerceptionFov, FrustumOfALevelCameraLookingAlongX) {
  // GIVEN a camera at (0, 0, 1) looking along +x, 8 m range
  const CameraView v{camera_pose({0, 0, 1}), intrinsics(), 8.0, 0.1};
  ASSERT_TRUE(valid_view(v));
  const ViewProjector view(v);
  // optical frame: a point 5 m ahead, 1 m to the left (E +y) and 0.5 m up
  const Eigen::Vector3f pc = view.to_camera({5, 1, 1.5});
  EXPECT_NEAR(pc.z(), 5, 1e-5);
  EXPECT_NEAR(pc.x(), -1, 1e-5);  // left = -x optical
  EXPECT_NEAR(pc.y(), -0.5, 1e-5);  // up = -y optical
  // THEN: ahead inside; too far; behind; outside the 85 deg hfov; above the vfov
  EXPECT_TRUE(view.contains_world({5, 1, 1.5}));
  EXPECT_FALSE(view.contains_world({8.5, 0, 1}));
  EXPECT_FALSE(view.contains_world({-1, 0, 1}));
  EXPECT_FALSE(view.contains_world({2, 2.5, 1}));   // bearing 51 deg > 42.7 deg
  EXPECT_TRUE(view.contains_world({2, 1.7, 1}));    // bearing 40 deg
  EXPECT_FALSE(view.contains_world({2, 0, 2.2}));   // elevation 31 deg > 27.6 deg
  // invalid views
  CameraView bad = v;
  bad.intr.fx = 0;
  EXPECT_FALSE(valid_view(bad));
  bad = v;
  bad.camera_to_world.translation().x() = std::nan("");
  EXPECT_FALSE(valid_view(bad));
}

TEST(PerceptionFov, OverlapKeepsOnlyPointsSeenByBothViews) {
  // GIVEN the previous view yawed 60 deg left of the current one
  const CameraView cur{camera_pose({0, 0, 1}, 0.0), intrinsics(), 8.0, 0.1};
  const CameraView prev{camera_pose({0, 0, 1}, 60.0 * M_PI / 180.0), intrinsics(), 8.0, 0.1};
  const std::vector<PointRGB> pts = {
      {5, 2, 1},    // bearing 21.8 deg: in both (prev: -38.2 deg)
      {5, -3, 1},   // bearing -31 deg: current only (prev: -91 deg)
      {1, 3, 1},    // bearing 71.6 deg: previous only
      {20, 2, 1},   // too far for both
  };
  std::vector<std::uint8_t> mask;
  fov_overlap_mask(pts, cur, prev, mask);
  ASSERT_EQ(mask.size(), 4u);
  EXPECT_EQ(mask[0], 1);
  EXPECT_EQ(mask[1], 0);
  EXPECT_EQ(mask[2], 0);
  EXPECT_EQ(mask[3], 0);
}

TEST(PerceptionKalman, OneStepMatchesHandComputation) {
  // GIVEN x = [0 0 0 1 0 0], P0 = I, Q = 0.01 I, R = 0.1 I, dt = 0.1
  ConstantVelocityKf kf;
  Vec6 x0;
  x0 << 0, 0, 0, 1, 0, 0;
  kf.init(x0, Mat6::Identity());
  const Mat6 q = 0.01 * Mat6::Identity(), r = 0.1 * Mat6::Identity();
  // WHEN predicted (eq. 2, 3)
  kf.predict(0.1, q);
  // THEN x^- = [0.1 0 0 1 0 0], P^- per axis = [[1.02 0.1] [0.1 1.01]]
  EXPECT_NEAR(kf.x()(0), 0.1, 1e-12);
  EXPECT_NEAR(kf.x()(3), 1.0, 1e-12);
  EXPECT_NEAR(kf.P()(0, 0), 1.02, 1e-12);
  EXPECT_NEAR(kf.P()(0, 3), 0.1, 1e-12);
  EXPECT_NEAR(kf.P()(3, 3), 1.01, 1e-12);
  EXPECT_NEAR(kf.P()(0, 1), 0.0, 1e-12);
  // WHEN corrected with z = [0.12 0 0 1.1 0 0] (eq. 4-6)
  Vec6 z;
  z << 0.12, 0, 0, 1.1, 0, 0;
  kf.update(z, r);
  // THEN, by hand per axis: S = P^- + R = [[1.12 .1] [.1 1.11]], det 1.2332,
  // K = P^- S^-1 = [[0.90999027 0.00810898] [0.00810898 0.90917937]],
  // x = x^- + K (z - x^-) = [0.11901070, 1.09108012], P = (I - K) P^-.
  EXPECT_NEAR(kf.x()(0), 0.11901070385987673, 1e-9);
  EXPECT_NEAR(kf.x()(3), 1.0910801167693804, 1e-9);
  EXPECT_NEAR(kf.x()(1), 0.0, 1e-12);
  EXPECT_NEAR(kf.P()(0, 0), 0.09099902692182953, 1e-9);
  EXPECT_NEAR(kf.P()(0, 3), 0.0008108984755108711, 1e-9);
  EXPECT_NEAR(kf.P()(3, 3), 0.09091793707427853, 1e-9);
  EXPECT_NEAR(kf.P()(1, 1), 0.09099902692182953, 1e-9);  // y axis: same P, zero state
  EXPECT_NEAR(kf.P()(0, 4), 0.0, 1e-12);                 // axes stay uncoupled
}

TEST(PerceptionKalman, PredictionWithoutObservationMovesAtConstantVelocity) {
  ConstantVelocityKf kf;
  Vec6 x0;
  x0 << 1, 2, 3, 0.5, -1, 0;
  kf.init(x0, 0.1 * Mat6::Identity());
  for (int i = 0; i < 10; ++i) kf.predict(0.05, Mat6::Zero());
  EXPECT_NEAR(kf.position().x(), 1.25, 1e-12);
  EXPECT_NEAR(kf.position().y(), 1.5, 1e-12);
  EXPECT_NEAR(kf.velocity().x(), 0.5, 1e-12);
  // P grows: P_pp = 0.1 + 0.5^2 * 0.1 after 0.5 s with Q = 0
  EXPECT_NEAR(kf.P()(0, 0), 0.1 + 0.25 * 0.1, 1e-12);
}
