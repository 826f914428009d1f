// planner_sim_loop's escape check (escape.hpp) against hand-computed cases.
#include <cmath>

#include <gtest/gtest.h>

#include "dynavoid/sim/scenario.hpp"
#include "escape.hpp"

using dynavoid::diag::EscapeLimits;
using dynavoid::diag::Kinematics;
using dynavoid::diag::ObstaclePath;
using dynavoid::sim::Part;
using Eigen::Vector3d;

namespace {

// A sphere of radius r from c0 at velocity u, sampled every 0.01 s over [0, T].
ObstaclePath moving_sphere(const Vector3d& c0, const Vector3d& u, double r, double T) {
  ObstaclePath path;
  path.t0 = 0;
  path.dt = 0.01;
  for (int k = 0; k * path.dt <= T + 1e-9; ++k) path.parts.push_back({Part::sphere(c0 + u * (k * path.dt), r)});
  return path;
}

Kinematics at(const Vector3d& p, const Vector3d& v = Vector3d::Zero()) {
  Kinematics s;
  s.p = p;
  s.v = v;
  return s;
}

}  // namespace

// A ball coming head-on at 2 m/s from 6 m: 2.5 s to get 0.55 m aside, easy.
TEST(EscapeCheck, AFarMoverLeavesTimeToStepAside) {
  const auto path = moving_sphere({6, 0, 1.2}, {-2, 0, 0}, 0.3, 4.0);
  double best = 0;
  EXPECT_TRUE(dynavoid::diag::escape_exists(at({0, 0, 1.2}), 0.0, path, 0.25, EscapeLimits{}, &best));
  EXPECT_GT(best, 0.0);
}

// The same ball 0.1 m short of contact at 3 m/s: it closes the 0.1 m in 0.03 s, in which
// a jerk-limited vehicle from rest moves j t^3 / 6 = 0.06 mm.
TEST(EscapeCheck, AMoverAtContactCannotBeEscaped) {
  const auto path = moving_sphere({0.65, 0, 1.2}, {-3, 0, 0}, 0.3, 1.0);
  double best = 1;
  EXPECT_FALSE(dynavoid::diag::escape_exists(at({0, 0, 1.2}), 0.0, path, 0.25, EscapeLimits{}, &best));
  EXPECT_LE(best, 0.0);
}

// A wall too wide and tall to go round (half extents 0.1 x 50 x 50 m, face at c - 0.1)
// ahead of a vehicle at 4 m/s: only braking helps. By hand, with j 14 and a 6: the
// acceleration ramps for a/j = 0.4286 s (Delta v 1.286 m/s, 4 x 0.4286 - 14 x 0.4286^3 / 6
// = 1.530 m), then 2.714^2 / 12 = 0.614 m at full braking: 2.144 m. Clear when the
// sphere's front stops short of the face: c - 0.1 - 0.25 > 2.144, c > 2.494.
TEST(EscapeCheck, AWallAheadIsEscapedOnlyBeyondTheStoppingDistance) {
  auto wall = [](double c) {
    ObstaclePath path;
    path.dt = 0.01;
    path.parts.assign(301, {Part::box({c, 0, 1.2}, {0.1, 50, 50})});
    return path;
  };
  const Kinematics s = at({0, 0, 1.2}, {4, 0, 0});
  EXPECT_TRUE(dynavoid::diag::escape_exists(s, 0.0, wall(2.56), 0.25, EscapeLimits{}));
  EXPECT_FALSE(dynavoid::diag::escape_exists(s, 0.0, wall(2.43), 0.25, EscapeLimits{}));
  // A softer jerk limit lengthens the ramp: j 7 gives 0.857 s, 4 x 0.857 - 7 x 0.857^3 / 6
  // = 2.694 m and 1.43^2 / 12 = 0.170 m, 2.864 m in all: the near wall is now too near.
  EscapeLimits soft;
  soft.j_max = 7;
  EXPECT_FALSE(dynavoid::diag::escape_exists(s, 0.0, wall(2.56), 0.25, soft));
  EXPECT_TRUE(dynavoid::diag::escape_exists(s, 0.0, wall(3.30), 0.25, soft));
}

// The check starts at t_start: the same ball is escapable from t = 0 and not from
// 0.1 s before its contact with a vehicle that stayed put.
TEST(EscapeCheck, LaterStartsLeaveLessTime) {
  const auto path = moving_sphere({6, 0, 1.2}, {-2, 0, 0}, 0.3, 4.0);
  // Contact with a still vehicle when 6 - 2 t = 0.55: t = 2.725 s.
  EXPECT_TRUE(dynavoid::diag::escape_exists(at({0, 0, 1.2}), 0.0, path, 0.25, EscapeLimits{}));
  EXPECT_FALSE(dynavoid::diag::escape_exists(at({0, 0, 1.2}), 2.69, path, 0.25, EscapeLimits{}));
}

// The path samples the sim's world: the crosser's parts follow its motion law.
TEST(EscapeCheck, ObstaclePathFollowsTheWorld) {
  const auto scenario = dynavoid::sim::load_scenario_from_string(R"(
name: esc
duration_s: 10
obstacles:
  - {shape: sphere, radius: 0.3, center: [0, 0, 1], motion: {type: reciprocate, to: [4, 0, 1], speed: 2}}
)");
  dynavoid::sim::World world(scenario);
  const ObstaclePath path = dynavoid::diag::sample_obstacle_path(world, 1, 1.0, 3.0);
  ASSERT_EQ(path.parts.size(), 201u);
  ASSERT_EQ(path.parts[0].size(), 1u);
  EXPECT_NEAR(path.at(1.0)[0].c.x(), 2.0, 1e-9);
  EXPECT_NEAR(path.at(2.5)[0].c.x(), 3.0, 1e-9);  // out to 4 m at 2 s, back 1 m by 2.5 s
  EXPECT_NEAR(path.at(9.0)[0].c.x(), path.parts.back()[0].c.x(), 0);
  EXPECT_TRUE(dynavoid::diag::sample_obstacle_path(world, 2, 1.0, 3.0).parts.empty());
}
