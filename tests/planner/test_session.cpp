// planner::Session: the dynavoid-planner node's logic without DDS (mission, inputs,
// held and remembered obstacles).
#include <gtest/gtest.h>

#include <cmath>

#include "dynavoid/planner/session.hpp"

using namespace dynavoid;
using namespace dynavoid::planner;
using Eigen::Vector3d;

namespace {
VehicleState state_at(const Vector3d& p, double t) {
  VehicleState s;
  s.p = p;
  s.stamp = t;
  return s;
}
Obstacle crosser(std::uint32_t id, const Vector3d& c, const Vector3d& v) {
  Obstacle o;
  o.id = id;
  o.cls = ObstacleClass::kDynamic;
  o.position = o.track_point = c;
  o.velocity = v;
  o.aabb_min = c - Vector3d(0.25, 0.25, 0.9);
  o.aabb_max = c + Vector3d(0.25, 0.25, 0.9);
  return o;
}
ObstacleSet set_of(double t, std::vector<Obstacle> obs) {
  ObstacleSet s;
  s.stamp = t;
  s.obstacles = std::move(obs);
  return s;
}
}  // namespace

TEST(PlannerSession, NotReadyUntilMissionStateAndObstacles) {
  SessionParams p;
  Session s(p);
  EXPECT_FALSE(s.plan(0.0).has_value());
  s.set_mission({Vector3d(5, 0, 1.2)}, 1, 0.3);
  EXPECT_EQ(s.on_state(state_at(Vector3d(0, 0, 1.2), 0.0)), InputStatus::kAccepted);
  EXPECT_FALSE(s.ready());
  EXPECT_EQ(s.on_obstacles(set_of(0.0, {})), InputStatus::kAccepted);
  ASSERT_TRUE(s.ready());
  const auto step = s.plan(0.0);
  ASSERT_TRUE(step.has_value());
  EXPECT_EQ(step->result.status, PlanStatus::kFree);
  EXPECT_FALSE(s.due(0.0));
  EXPECT_TRUE(s.due(0.9 / p.rate_hz + 1e-9));
}

TEST(PlannerSession, MissionAdvancesWithinToleranceAndRepeats) {
  SessionParams p;
  Session s(p);
  s.set_mission({Vector3d(2, 0, 1.2), Vector3d(0, 0, 1.2)}, 2, 0.3);
  ASSERT_EQ(s.waypoints().size(), 4u);
  s.on_obstacles(set_of(0.0, {}));
  s.on_state(state_at(Vector3d(1.85, 0.1, 1.2), 0.0));  // 0.18 m from the first
  const auto step = s.plan(0.0);
  ASSERT_TRUE(step.has_value());
  EXPECT_EQ(step->waypoints_reached, 1);
  EXPECT_EQ(step->current_waypoint, 1u);
  EXPECT_EQ(s.counters().waypoints_reached, 1u);
}

TEST(PlannerSession, AWaypointIsReachedWithAMarginInsideTheTolerance) {
  // GIVEN a mission of tolerance 0.3 m, judged on the true position, and
  // waypoint_margin_m 0.05: the estimate must come within 0.25 m
  const auto reached = [](double margin, double d, bool last) {
    SessionParams p;
    p.waypoint_margin_m = margin;
    Session s(p);
    if (last)
      s.set_mission({Vector3d(2, 0, 1.2)}, 1, 0.3);
    else
      s.set_mission({Vector3d(2, 0, 1.2), Vector3d(0, 0, 1.2)}, 1, 0.3);
    s.on_obstacles(set_of(0.0, {}));
    s.on_state(state_at(Vector3d(2 - d, 0, 1.2), 0.0));
    const auto step = s.plan(0.0);
    EXPECT_TRUE(step.has_value());
    if (!step) return false;
    return last ? step->result.status == PlanStatus::kGoalReached : step->waypoints_reached == 1;
  };
  // THEN 0.28 m from it (0.02 m inside the tolerance) is not yet a waypoint reached,
  // nor the hover at the last one; 0.24 m is
  EXPECT_FALSE(reached(0.05, 0.28, false));
  EXPECT_TRUE(reached(0.05, 0.24, false));
  EXPECT_FALSE(reached(0.05, 0.28, true));
  EXPECT_TRUE(reached(0.05, 0.24, true));
  // AND with no margin the tolerance itself counts, as the paper's mission does
  EXPECT_TRUE(reached(0.0, 0.28, false));
  EXPECT_TRUE(reached(0.0, 0.28, true));
  // AND the margin is at most half the tolerance
  EXPECT_TRUE(reached(1.0, 0.14, false));
  EXPECT_FALSE(reached(1.0, 0.16, false));
}

TEST(PlannerSession, BadAndOutOfOrderInputsAreCountedAndSkipped) {
  SessionParams p;
  Session s(p);
  EXPECT_EQ(s.on_state(state_at(Vector3d(0, 0, 1), 1.0)), InputStatus::kAccepted);
  EXPECT_EQ(s.on_state(state_at(Vector3d(0, 0, 1), 0.5)), InputStatus::kOutOfOrder);
  EXPECT_EQ(s.on_state(state_at(Vector3d(NAN, 0, 1), 2.0)), InputStatus::kInvalid);
  EXPECT_DOUBLE_EQ(s.state()->stamp, 1.0);
  EXPECT_EQ(s.on_obstacles(set_of(1.0, {})), InputStatus::kAccepted);
  EXPECT_EQ(s.on_obstacles(set_of(0.9, {})), InputStatus::kOutOfOrder);
  EXPECT_EQ(s.on_obstacles(set_of(NAN, {})), InputStatus::kInvalid);
  EXPECT_EQ(s.counters().out_of_order_state, 1u);
  EXPECT_EQ(s.counters().invalid_state, 1u);
  EXPECT_EQ(s.counters().out_of_order_obstacles, 1u);
  EXPECT_EQ(s.counters().invalid_obstacles, 1u);
}

TEST(PlannerSession, HeldStateIsMovedOnFromItsFirstStamp) {
  // GIVEN perception repeating a track's state unchanged (held out of the FOV)
  SessionParams p;
  p.obstacle_memory_s = 0;
  Session s(p);
  const Obstacle o = crosser(7, Vector3d(5, 0, 0.9), Vector3d(0, 2, 0));
  s.on_obstacles(set_of(1.0, {o}));
  s.on_obstacles(set_of(1.5, {o}));
  // THEN the second copy is moved on by v * 0.5 s
  ASSERT_EQ(s.obstacles().obstacles.size(), 1u);
  EXPECT_NEAR((s.obstacles().obstacles[0].position - Vector3d(5, 1, 0.9)).norm(), 0, 1e-12);
  EXPECT_EQ(s.counters().held_obstacles_extrapolated, 1u);
}

TEST(PlannerSession, RememberedObstacleStaysForMemoryThenGoes) {
  // GIVEN a memory of 1 s
  SessionParams p;
  p.obstacle_memory_s = 1.0;
  Session s(p);
  s.on_obstacles(set_of(1.0, {crosser(3, Vector3d(4, -2, 0.9), Vector3d(0, 2, 0))}));
  // WHEN the crosser drops out of the input (left the FOV)
  s.on_obstacles(set_of(1.6, {}));
  // THEN it is still there, 1.2 m further on
  ASSERT_EQ(s.obstacles().obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles().obstacles[0].id, 3u);
  EXPECT_NEAR((s.obstacles().obstacles[0].position - Vector3d(4, -0.8, 0.9)).norm(), 0, 1e-12);
  EXPECT_NEAR(s.obstacles().obstacles[0].aabb_min.y(), -0.8 - 0.25, 1e-12);
  // AND gone once older than the memory
  s.on_obstacles(set_of(2.1, {}));
  EXPECT_TRUE(s.obstacles().obstacles.empty());
  // AND with the memory off it is never kept
  SessionParams off;
  off.obstacle_memory_s = 0;
  Session t(off);
  t.on_obstacles(set_of(1.0, {crosser(3, Vector3d(4, -2, 0.9), Vector3d(0, 2, 0))}));
  t.on_obstacles(set_of(1.1, {}));
  EXPECT_TRUE(t.obstacles().obstacles.empty());
}

TEST(PlannerSession, TplIsTheMeasuredStepTimeOrTheConfiguredConstant) {
  // GIVEN two sessions, one with t_pl_fixed_s (eq. 9's t_pl as a constant)
  for (double fixed : {-1.0, 0.005}) {
    SessionParams p;
    p.core.t_pl_fixed_s = fixed;
    Session s(p);
    s.set_mission({Vector3d(5, 0, 1.2)}, 1, 0.3);
    s.on_state(state_at(Vector3d(0, 0, 1.2), 0.0));
    s.on_obstacles(set_of(0.0, {crosser(1, Vector3d(3, 1, 1.2), Vector3d(0, -1, 0))}));
    const auto first = s.plan(0.0);
    ASSERT_TRUE(first.has_value());
    s.on_state(state_at(Vector3d(0, 0, 1.2), 0.05));
    const auto second = s.plan(0.05);
    ASSERT_TRUE(second.has_value());
    if (fixed < 0) {
      // THEN without it the next step uses this step's measured time
      EXPECT_EQ(second->result.t_pl, first->result.step_time_s);
    } else {
      // THEN with it every step uses the constant (runs repeat exactly)
      EXPECT_EQ(first->result.t_pl, fixed);
      EXPECT_EQ(second->result.t_pl, fixed);
    }
  }
}
