// Camera intrinsics, projection and rendered depth against hand-computed values.
#include <cmath>

#include <gtest/gtest.h>

#include "dynavoid/sim/simulator.hpp"

using namespace dynavoid::sim;
using Eigen::Vector3d;

namespace {
// A hovering vehicle at (0, 0, 1.2) with the camera 0.1 m ahead on the body, no noise.
Scenario one_box(double yaw_deg, const std::string& box_center) {
  return load_scenario_from_string(
      "name: cam\nduration_s: 5\nvehicle: {start: [0, 0, 1.2], yaw_deg: " + std::to_string(yaw_deg) +
      "}\ncamera: {width: 424, height: 240, hfov_deg: 90, vfov_deg: 60, depth_noise: 0,\n"
      "         mount: {xyz: [0.1, 0, 0], rpy_deg: [0, 0, 0]}}\n"
      "obstacles:\n  - {shape: box, size: [2, 2, 2], center: " + box_center +
      ", color: [200, 100, 50]}\n");
}
}  // namespace

TEST(SimCamera, IntrinsicsFromFov) {
  const auto k = intrinsics_from_fov(424, 240, 90, 60);
  EXPECT_NEAR(k.fx, 212.0, 1e-9);                     // 212 / tan(45 deg)
  EXPECT_NEAR(k.fy, 120.0 / std::tan(M_PI / 6), 1e-9);  // 207.846
  EXPECT_DOUBLE_EQ(k.cx, 212.0);
  EXPECT_DOUBLE_EQ(k.cy, 120.0);
  // D435i at 424x240: 85.2 x 58 deg gives fx ~ 230.
  const auto d = intrinsics_from_fov(424, 240, 85.2, 58);
  EXPECT_NEAR(d.fx, 212.0 / std::tan(42.6 * M_PI / 180), 1e-9);
}

TEST(SimCamera, PointProjectsToItsPixelAndDepthIsTheZDistance) {
  // GIVEN a 2 m box whose front face is at x = 5.1, i.e. 5.0 m ahead of the camera
  Simulator sim(one_box(0, "[6.1, -1, 1.2]"), SimParams{});
  StepOutputs out;
  do out = sim.step(); while (!out.frame);
  const RgbdFrame& f = sim.frame();
  // WHEN the world point (5.1, -1, 1.2) on that face is projected by hand: camera frame
  // (x right = -y_world, y down = -(z - 1.2), z forward = x - 0.1) = (1, 0, 5)
  // THEN u = 212 * 1/5 + 212 = 254.4 -> pixel 254, v = 120
  const int u = 254, v = 120, W = f.intrinsics.width;
  EXPECT_NEAR(f.intrinsics.fx * 1.0 / 5.0 + f.intrinsics.cx, 254.4, 1e-9);
  // AND the rendered depth there is 5000 mm
  EXPECT_EQ(f.depth_mm[v * W + u], 5000);
  // AND the face spans x_c in [0, 2] at z = 5: pixels 212..296 hit, 300 misses
  EXPECT_EQ(f.depth_mm[v * W + 213], 5000);
  EXPECT_EQ(f.depth_mm[v * W + 296], 5000);
  EXPECT_EQ(f.depth_mm[v * W + 300], 0);
  EXPECT_EQ(f.depth_mm[v * W + 100], 0);  // sky
  // AND the colour there is the box colour shaded (same hue ratios), sky elsewhere
  const std::uint8_t* c = &f.rgb[3 * (v * W + u)];
  EXPECT_GT(c[0], c[1]);
  EXPECT_GT(c[1], c[2]);
  EXPECT_NEAR(c[0] / 200.0, c[1] / 100.0, 0.02);
  // AND the ground truth sees the box, with its pixels counted
  ASSERT_EQ(sim.ground_truth().obstacles.size(), 1u);
  EXPECT_TRUE(sim.ground_truth().obstacles[0].in_fov);
  EXPECT_TRUE(sim.ground_truth().obstacles[0].visible);
  EXPECT_GT(sim.ground_truth().obstacles[0].visible_pixels, 1000u);
}

TEST(SimCamera, YawedVehicleLooksAlongItsHeading) {
  // GIVEN the vehicle facing north (+y): camera at (0, 0.1, 1.2), box face at y = 5.1
  Simulator sim(one_box(90, "[0, 6.1, 1.2]"), SimParams{});
  StepOutputs out;
  do out = sim.step(); while (!out.frame);
  const RgbdFrame& f = sim.frame();
  // THEN the centre pixel reads 5.0 m
  EXPECT_EQ(f.depth_mm[120 * f.intrinsics.width + 212], 5000);
  // AND the camera pose is at (0, 0.1, 1.2) with optical z along +y
  EXPECT_TRUE(f.T_world_camera.translation().isApprox(Vector3d(0, 0.1, 1.2), 1e-9));
  EXPECT_TRUE((f.T_world_camera.linear() * Vector3d::UnitZ()).isApprox(Vector3d::UnitY(), 1e-9));
}

TEST(SimCamera, BeyondMaxRangeIsZeroAndBehindIsNotSeen) {
  Simulator far(one_box(0, "[10.1, 0, 1.2]"), SimParams{});  // face at 9 m > 8 m
  StepOutputs out;
  do out = far.step(); while (!out.frame);
  EXPECT_EQ(far.frame().depth_mm[120 * 424 + 212], 0);
  EXPECT_FALSE(far.ground_truth().obstacles[0].in_fov);
  Simulator behind(one_box(0, "[-4, 0, 1.2]"), SimParams{});
  do out = behind.step(); while (!out.frame);
  EXPECT_FALSE(behind.ground_truth().obstacles[0].in_fov);
  EXPECT_EQ(behind.ground_truth().obstacles[0].visible_pixels, 0u);
}

TEST(SimCamera, OccludedObstacleIsNotVisible) {
  // GIVEN a small sphere hidden right behind the box
  Scenario s = one_box(0, "[6.1, 0, 1.2]");
  ObstacleSpec hidden;
  hidden.shape = ShapeKind::kSphere;
  hidden.radius = 0.3;
  hidden.center = {8.0, 0, 1.2};
  s.obstacles.push_back(hidden);
  Simulator sim(s, SimParams{});
  StepOutputs out;
  do out = sim.step(); while (!out.frame);
  // THEN it is in the FOV but not visible
  EXPECT_TRUE(sim.ground_truth().obstacles[1].in_fov);
  EXPECT_EQ(sim.ground_truth().obstacles[1].visible_pixels, 0u);
  EXPECT_FALSE(sim.ground_truth().obstacles[1].visible);
}

TEST(SimCamera, DepthNoiseHasTheConfiguredSigma) {
  // GIVEN depth_noise 0.004: sigma at 5 m = 0.004 * 25 = 0.1 m
  Scenario s = one_box(0, "[6.1, 0, 1.2]");
  s.camera.depth_noise = 0.004;
  s.obstacles[0].size = {2, 6, 6};
  Simulator sim(s, SimParams{});
  StepOutputs out;
  do out = sim.step(); while (!out.frame);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int v = 100; v < 140; ++v)
    for (int u = 180; u < 244; ++u) {
      const double z = sim.frame().depth_mm[v * 424 + u] * 1e-3;
      sum += z, sum2 += z * z, ++n;
    }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 5.0, 0.01);
  EXPECT_NEAR(sd, 0.1, 0.01);
}

TEST(SimCamera, GroundIsOffByDefaultAndRenderedWhenEnabled) {
  Scenario s = one_box(0, "[6.1, 0, 1.2]");
  Simulator off(s, SimParams{});
  StepOutputs out;
  do out = off.step(); while (!out.frame);
  // Bottom row centre looks down 30 deg: ground at 1.2 / tan(30 deg) = 2.078 m ahead.
  EXPECT_EQ(off.frame().depth_mm[239 * 424 + 212], 0);
  SimParams p;
  p.render.ground = true;
  Simulator on(s, p);
  do out = on.step(); while (!out.frame);
  const double slope = (239 - 120) / (120 / std::tan(M_PI / 6));  // y/z of that ray
  EXPECT_NEAR(on.frame().depth_mm[239 * 424 + 212] * 1e-3, 1.2 / slope, 0.002);
}

TEST(SimCamera, GroundCheckerIsFixedToTheWorld) {
  // GIVEN the ground on and the vehicle at (x0, 0.5, 1.2) facing +x: the bottom row's
  // centre pixel sees the ground about 2.08 m ahead of the camera (x0 + 0.1), at y 0.5
  auto bottom_centre = [](double x0) {
    Scenario s = one_box(0, "[30, 0, 1.2]");
    s.vehicle_start = {x0, 0.5, 1.2};
    SimParams p;
    p.render.ground = true;
    Simulator sim(s, p);
    StepOutputs out;
    do out = sim.step(); while (!out.frame);
    return std::array<int, 3>{sim.frame().rgb[3 * (239 * 424 + 212)], sim.frame().rgb[3 * (239 * 424 + 212) + 1],
                              sim.frame().rgb[3 * (239 * 424 + 212) + 2]};
  };
  // WHEN the vehicle moves 1 m along x: the point goes from x 2.18 (cell 2 + 0, even)
  // to 3.18 (cell 3 + 0, odd), the same orientation and so the same shading
  const auto even = bottom_centre(0.0), odd = bottom_centre(1.0);
  // THEN the odd cell is 0.85 of the even one, channel by channel
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(odd[c], 0.85 * even[c], 1.0) << "channel " << c;
}

TEST(SimCamera, ThreadedRenderEqualsSingleThreaded) {
  Scenario s = load_scenario_from_string(
      "name: t\nseed: 3\nobstacles:\n  - {shape: human, center: [4, 0, 0.875],\n"
      "     motion: {type: reciprocate, to: [4, 3, 0.875], speed: 1.2}}\n"
      "crossers: {count: 10, speed: [1, 2], shape: {shape: ellipsoid, size: [0.5, 0.5, 1.8]},\n"
      "           region: {min: [2, -5, 0.9], max: [8, 5, 0.9]}}\n");
  SimParams p1, p3;
  p3.render.threads = 3;
  Simulator a(s, p1), b(s, p3);
  for (int i = 0; i < 100; ++i) {
    const bool fa = a.step().frame, fb = b.step().frame;
    ASSERT_EQ(fa, fb);
    if (fa) {
      ASSERT_EQ(a.frame().depth_mm, b.frame().depth_mm);
      ASSERT_EQ(a.frame().rgb, b.frame().rgb);
    }
  }
}
