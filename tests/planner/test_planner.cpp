// Planner step behaviours: latency terms, stale inputs, goal, modes, bad data.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "dynavoid/planner/planner.hpp"

using namespace dynavoid;
using namespace dynavoid::planner;
using Eigen::Vector3d;

namespace {
VehicleState state_at(const Vector3d& p, const Vector3d& v, double stamp) {
  VehicleState s;
  s.p = p;
  s.v = v;
  s.stamp = stamp;
  return s;
}
Obstacle obstacle(const Vector3d& c, const Vector3d& half, const Vector3d& v) {
  Obstacle o;
  o.cls = v.norm() > 0 ? ObstacleClass::kDynamic : ObstacleClass::kStatic;
  o.position = c;
  o.velocity = v;
  o.aabb_min = c - half;
  o.aabb_max = c + half;
  return o;
}
Obstacle with_covariance(Obstacle o, double diagonal) {
  o.covariance.diagonal().setConstant(diagonal);
  return o;
}
// One step from (0, 0, 1.2) at 2 m/s along x toward (20, 0, 1.2), obstacles of now.
void step_from_origin(Planner& planner, const ObstacleSet& obs) {
  planner.step(state_at(Vector3d(0, 0, 1.2), Vector3d(2, 0, 0), 9.95), obs, Vector3d(20, 0, 1.2), 10.0,
               0.0);
}
PlannerParams fixed_params() {
  PlannerParams p;
  p.t_pl_fixed_s = 0.0;
  return p;
}
}  // namespace

TEST(PlannerStep, LatencyTermsAndCompensatedStart) {
  // GIVEN a state stamped 0.05 s before now and obstacles 0.1 s older than the state
  Planner planner(fixed_params());
  ObstacleSet obs;
  obs.stamp = 9.85;
  const auto r = planner.step(state_at(Vector3d(0, 0, 1.2), Vector3d(2, 0, 0), 9.95), obs,
                              Vector3d(20, 0, 1.2), 10.0, 0.004);
  EXPECT_NEAR(r.t_pm, 0.05, 1e-12);
  EXPECT_NEAR(r.t_dp, 0.10, 1e-12);
  EXPECT_NEAR(r.t_pl, 0.004, 1e-12);
  EXPECT_NEAR(r.t_ct, 0.01, 1e-12);
  // eq. 9: p̂ = p + (t_pl + t_ct + t_pm) v = 2 * 0.064
  EXPECT_NEAR(r.p_hat.x(), 0.128, 1e-12);
  EXPECT_NEAR(r.primitive.p0.x(), 0.128, 1e-12);
  EXPECT_NEAR(r.primitive.t0, 9.95 + 0.064, 1e-12);
  EXPECT_EQ(r.status, PlanStatus::kFree);
  EXPECT_TRUE(r.safe);
}

TEST(PlannerStep, ObstaclePredictionUsesAllLatencyTerms) {
  // GIVEN a dynamic obstacle with v = (0,1,0): eq. 10 shifts it by
  // (t_pl + t_ct + t_pm + t_dp) v = (0 + 0.01 + 0.05 + 0.1) = 0.16 m
  Planner planner(fixed_params());
  ObstacleSet obs;
  obs.stamp = 9.85;
  obs.obstacles.push_back(obstacle(Vector3d(5, 3, 1), Vector3d(0.25, 0.25, 0.9), Vector3d(0, 1, 0)));
  planner.step(state_at(Vector3d(0, 0, 1.2), Vector3d(2, 0, 0), 9.95), obs, Vector3d(20, 0, 1.2),
               10.0, 0.0);
  ASSERT_EQ(planner.prepared_obstacles().size(), 1u);
  EXPECT_NEAR(planner.prepared_obstacles()[0].box_min.y(), 3 - 0.25 + 0.16, 1e-12);
}

TEST(PlannerStep, DynamicMarginWidensOnlyPerceivedMovers) {
  // GIVEN the same mover (v = (0,1,0)) three times: as the oracle reports it (no
  // covariance), as perception reports it (with one), and static with a covariance
  PlannerParams p = fixed_params();
  p.dynamic_margin_m = 0.15;
  Planner planner(p);
  ObstacleSet obs;
  obs.stamp = 9.95;
  obs.obstacles.push_back(obstacle(Vector3d(5, 3, 1), Vector3d(0.25, 0.25, 0.9), Vector3d(0, 1, 0)));
  obs.obstacles.push_back(
      with_covariance(obstacle(Vector3d(5, -3, 1), Vector3d(0.25, 0.25, 0.9), Vector3d(0, 1, 0)), 0.01));
  obs.obstacles.push_back(
      with_covariance(obstacle(Vector3d(6, 4, 1), Vector3d(0.25, 0.25, 0.9), Vector3d::Zero()), 0.01));
  step_from_origin(planner, obs);
  ASSERT_EQ(planner.prepared_obstacles().size(), 3u);
  const auto width = [&](int i) {
    return planner.prepared_obstacles()[static_cast<std::size_t>(i)].box_max -
           planner.prepared_obstacles()[static_cast<std::size_t>(i)].box_min;
  };
  // THEN only the perceived mover is wider, by the margin on each side, horizontally
  EXPECT_NEAR(width(0).x(), 0.5, 1e-12);
  EXPECT_NEAR(width(1).x(), 0.8, 1e-12);
  EXPECT_NEAR(width(1).y(), 0.8, 1e-12);
  EXPECT_NEAR(width(1).z(), 1.8, 1e-12);
  EXPECT_NEAR(width(2).x(), 0.5, 1e-12);
}

TEST(PlannerStep, VelocityMarginFromTheMoversHorizontalVelocityCovariance) {
  // GIVEN perceived movers whose [vx vy] covariance is [[0.04, 0.03], [0.03, 0.04]]
  // (largest eigenvalue 0.07) and diag(0.25, 0.25) (a young track), the oracle's mover
  // (no covariance) and a static obstacle with one; 2 standard deviations, at most 0.8
  PlannerParams p = fixed_params();
  p.velocity_margin_sigmas = 2;
  p.velocity_margin_max = 0.8;
  Planner planner(p);
  ObstacleSet obs;
  obs.stamp = 9.95;
  Obstacle settled =
      with_covariance(obstacle(Vector3d(5, -3, 1), Vector3d(0.25, 0.25, 0.9), Vector3d(0, 1, 0)), 0.01);
  settled.covariance(3, 3) = settled.covariance(4, 4) = 0.04;
  settled.covariance(3, 4) = settled.covariance(4, 3) = 0.03;
  settled.covariance(5, 5) = 1.0;  // vertical: not counted
  obs.obstacles.push_back(settled);
  obs.obstacles.push_back(
      with_covariance(obstacle(Vector3d(5, 3, 1), Vector3d(0.25, 0.25, 0.9), Vector3d(0, -1, 0)), 0.25));
  obs.obstacles.push_back(obstacle(Vector3d(6, 0, 1), Vector3d(0.25, 0.25, 0.9), Vector3d(1, 0, 0)));
  obs.obstacles.push_back(
      with_covariance(obstacle(Vector3d(6, 4, 1), Vector3d(0.25, 0.25, 0.9), Vector3d::Zero()), 0.25));
  step_from_origin(planner, obs);
  ASSERT_EQ(planner.prepared_obstacles().size(), 4u);
  const auto margin = [&](int i) {
    return planner.prepared_obstacles()[static_cast<std::size_t>(i)].velocity_margin;
  };
  // THEN the settled mover's margin is 2 sqrt(0.07), the young one's 2 x 0.5 = 1 bounded
  // to 0.8, and neither the oracle's mover nor the static obstacle has one
  EXPECT_NEAR(margin(0), 2 * std::sqrt(0.07), 1e-12);
  EXPECT_NEAR(margin(1), 0.8, 1e-12);
  EXPECT_EQ(margin(2), 0.0);
  EXPECT_EQ(margin(3), 0.0);
  // AND off (0 sigmas, the paper) none has one
  PlannerParams off = fixed_params();
  off.velocity_margin_sigmas = 0;
  Planner paper(off);
  step_from_origin(paper, obs);
  for (const auto& o : paper.prepared_obstacles()) EXPECT_EQ(o.velocity_margin, 0.0);
}

TEST(PlannerStep, UnknownVelocityMarginForATrackNotYetMeasured) {
  // GIVEN a perceived obstacle of class unknown without a velocity (a new track, its
  // filter's velocity variance 0.25 on the diagonal), the same from the static map,
  // and a static one with the same covariance; 2 standard deviations, at most 0.8
  PlannerParams p = fixed_params();
  p.velocity_margin_sigmas = 2;
  p.velocity_margin_max = 0.8;
  ObstacleSet obs;
  obs.stamp = 9.95;
  Obstacle fresh = with_covariance(obstacle(Vector3d(5, 3, 1), Vector3d(0.25, 0.25, 0.9), Vector3d::Zero()), 0.25);
  fresh.cls = ObstacleClass::kUnknown;
  Obstacle mapped = fresh;
  mapped.aabb_min.y() -= 6;
  mapped.aabb_max.y() -= 6;
  mapped.from_static_map = true;
  obs.obstacles = {fresh, mapped,
                   with_covariance(obstacle(Vector3d(6, 4, 1), Vector3d(0.25, 0.25, 0.9), Vector3d::Zero()), 0.25)};
  const auto margins = [&](const PlannerParams& params) {
    Planner planner(params);
    step_from_origin(planner, obs);
    std::vector<double> m;
    for (const auto& o : planner.prepared_obstacles()) m.push_back(o.velocity_margin);
    return m;
  };
  // WHEN unknown_velocity_margin is off (the default), none has a margin
  p.unknown_velocity_margin = false;
  const auto off = margins(p);
  ASSERT_EQ(off.size(), 3u);
  for (double m : off) EXPECT_EQ(m, 0.0);
  // THEN on, the unknown track's is 2 x 0.5 bounded to 0.8; the mapped and the static
  // obstacle have none, and the unknown one still moves at zero
  p.unknown_velocity_margin = true;
  Planner planner(p);
  step_from_origin(planner, obs);
  const auto& prepared = planner.prepared_obstacles();
  ASSERT_EQ(prepared.size(), 3u);
  EXPECT_NEAR(prepared[0].velocity_margin, 0.8, 1e-12);
  EXPECT_EQ(prepared[0].velocity, Vector3d::Zero());
  EXPECT_FALSE(prepared[0].dynamic);
  EXPECT_EQ(prepared[1].velocity_margin, 0.0);
  EXPECT_EQ(prepared[2].velocity_margin, 0.0);
}

TEST(PlannerStep, NoSafeVelocityBrakesTowardTheEvasiveTarget) {
  // GIVEN PlannerVelocity.ReachabilityRejectsProposalsAboveVmax's scene: a box coming
  // head-on at 4 m/s 5 m ahead of the vehicle flying at it at 3 m/s, v_max 3: no
  // proposal is reachable
  PlannerParams p = fixed_params();
  p.v_max = 3.0;
  p.max_lag_iterations = 0;
  p.second_level_proposals = false;
  p.evasive_when_avoiding = false;
  ObstacleSet obs;
  obs.stamp = 9.95;
  obs.obstacles.push_back(obstacle(Vector3d(5, 0, 1.5), Vector3d(0.5, 0.4, 1.1), Vector3d(-4, 0, 0)));
  const auto step = [&](bool evasive) {
    p.evasive_when_no_safe = evasive;
    Planner planner(p);
    return planner.step(state_at(Vector3d(0, 0, 1.5), Vector3d(3, 0, 0), 9.95), obs, Vector3d(20, 0, 1.5),
                        10.0, 0.0);
  };
  // WHEN the brake is the paper's, THEN it aims at the box's velocity, capped at v_max
  const PlanResult r0 = step(false);
  ASSERT_EQ(r0.status, PlanStatus::kNoSafeVelocity);
  EXPECT_FALSE(r0.evaded);
  EXPECT_NEAR((r0.v_des - Vector3d(-3, 0, 0)).norm(), 0, 1e-9);
  // AND with the evasive check (the default) it is still a no-safe brake, toward a side
  // step whose way the check found better, with the primitive ending at that velocity
  const PlanResult r1 = step(true);
  ASSERT_EQ(r1.status, PlanStatus::kNoSafeVelocity);
  EXPECT_FALSE(r1.safe);
  EXPECT_TRUE(r1.evaded);
  EXPECT_GT(std::abs(r1.v_des.y()) + std::abs(r1.v_des.z()), 1.0);
  EXPECT_LE(r1.v_des.norm(), p.v_max + 1e-9);
  EXPECT_NEAR((r1.primitive.v_des - r1.v_des).norm(), 0, 1e-9);
}

TEST(PlannerStep, StaleObstaclesBrakeToHover) {
  // GIVEN obstacles 2 s old (timeout 0.5 s), vehicle at 3 m/s, j_max 20
  PlannerParams p = fixed_params();
  p.j_max = 20;
  Planner planner(p);
  ObstacleSet obs;
  obs.stamp = 8.0;
  const auto r = planner.step(state_at(Vector3d(0, 0, 1.2), Vector3d(3, 0, 0), 10.0), obs,
                              Vector3d(20, 0, 1.2), 10.0);
  EXPECT_EQ(r.status, PlanStatus::kStale);
  EXPECT_FALSE(r.safe);
  EXPECT_NEAR(r.v_des.norm(), 0, 1e-12);
  // THEN the primitive ends at rest, braking at <= a_max with the settle segment: jerk
  // to -a_max in 0.3 s, hold 3 / 6 - 0.3 = 0.2 s, settle 0.3 s (the paper's single
  // segment: t_v = 3 / (a_max / 2) = 1 s)
  const KinematicState end = sample(r.primitive, r.primitive.t0 + r.primitive.duration());
  EXPECT_NEAR(end.v.norm(), 0, 1e-9);
  EXPECT_NEAR(end.a.norm(), 0, 1e-9);
  EXPECT_NEAR(r.primitive.t_v, 0.3, 1e-3);
  EXPECT_NEAR(r.primitive.duration(), 0.8, 1e-3);
  EXPECT_EQ(planner.counters().stale, 1u);
}

TEST(PlannerStep, StaleStateBrakes) {
  Planner planner(fixed_params());
  ObstacleSet obs;
  obs.stamp = 10.0;
  const auto r = planner.step(state_at(Vector3d(0, 0, 1.2), Vector3d(1, 0, 0), 9.0), obs,
                              Vector3d(20, 0, 1.2), 10.0);
  EXPECT_EQ(r.status, PlanStatus::kStale);
}

TEST(PlannerStep, GoalReachedHovers) {
  Planner planner(fixed_params());
  ObstacleSet obs;
  obs.stamp = 10.0;
  const auto r = planner.step(state_at(Vector3d(19.8, 0.1, 1.2), Vector3d(0.2, 0, 0), 10.0), obs,
                              Vector3d(20, 0, 1.2), 10.0);
  EXPECT_EQ(r.status, PlanStatus::kGoalReached);
  EXPECT_TRUE(r.safe);
  EXPECT_NEAR(r.v_des.norm(), 0, 1e-12);
  const KinematicState end = sample(r.primitive, r.primitive.t0 + r.primitive.duration());
  EXPECT_NEAR(end.v.norm(), 0, 1e-9);
  EXPECT_NEAR(end.a.norm(), 0, 1e-9);
}

TEST(PlannerStep, YawScanSweepsAboutTheMotion) {
  // GIVEN free space, flying +x at 3 m/s, a 20 deg scan of period 1.2 s
  PlannerParams p = fixed_params();
  p.yaw_scan_deg = 20;
  p.yaw_scan_period_s = 1.2;
  ObstacleSet obs;
  const Vector3d goal(20, 0, 1.2);
  // THEN the heading is v_des's direction plus a triangle wave: 0 at the period's start,
  // +20 deg at a quarter, 0 at half, -20 deg at three quarters, +10 deg at an eighth.
  const double t0 = 12.0;  // a whole number of periods
  for (const auto& [frac, deg] : std::vector<std::pair<double, double>>{
           {0.0, 0.0}, {0.125, 10.0}, {0.25, 20.0}, {0.5, 0.0}, {0.75, -20.0}, {0.875, -10.0}}) {
    Planner planner(p);
    const double t = t0 + frac * 1.2;
    obs.stamp = t;
    const auto r = planner.step(state_at(Vector3d(2, 0, 1.2), Vector3d(3, 0, 0), t), obs, goal, t);
    ASSERT_EQ(r.status, PlanStatus::kFree);
    const double base = std::atan2(r.v_des.y(), r.v_des.x());
    EXPECT_NEAR(std::remainder(r.primitive.yaw - base, 2 * M_PI), deg * M_PI / 180, 1e-9) << frac;
  }
  // AND with the scan off the heading is v_des's direction.
  p.yaw_scan_deg = 0;
  Planner off(p);
  obs.stamp = t0 + 0.3;
  const auto r = off.step(state_at(Vector3d(2, 0, 1.2), Vector3d(3, 0, 0), t0 + 0.3), obs, goal, t0 + 0.3);
  EXPECT_NEAR(r.primitive.yaw, std::atan2(r.v_des.y(), r.v_des.x()), 1e-12);
}

TEST(PlannerStep, StaticModeDiffersFromDynamicOnACrosser) {
  // GIVEN a crosser at (6,-3) moving +y at 2 m/s: it meets the vehicle flying v'_des
  // (v_max, 4 m/s along x) at (6, 0) after 1.5 s. Treated as static it is off the path.
  ObstacleSet obs;
  obs.stamp = 10.0;
  obs.obstacles.push_back(obstacle(Vector3d(6, -3, 0.9), Vector3d(0.25, 0.25, 0.9), Vector3d(0, 2, 0)));
  const auto st = state_at(Vector3d(0, 0, 1.2), Vector3d(3, 0, 0), 10.0);
  PlannerParams pd = fixed_params();
  pd.v_max = 4.0;
  PlannerParams ps = pd;
  ps.mode = "static";
  Planner dyn(pd), stat(ps);
  const auto rd = dyn.step(st, obs, Vector3d(20, 0, 1.2), 10.0);
  const auto rs = stat.step(st, obs, Vector3d(20, 0, 1.2), 10.0);
  EXPECT_EQ(rs.status, PlanStatus::kFree);
  EXPECT_NE(rd.status, PlanStatus::kFree);
  EXPECT_GT((rd.v_des - rs.v_des).norm(), 0.1);
}

TEST(PlannerStep, AnUnknownObstacleWithAVelocityIsDynamic) {
  // GIVEN the crosser of the test above, reported with class unknown and its velocity
  // (a mover perception has not confirmed yet)
  ObstacleSet obs;
  obs.stamp = 10.0;
  obs.obstacles.push_back(obstacle(Vector3d(6, -3, 0.9), Vector3d(0.25, 0.25, 0.9), Vector3d(0, 2, 0)));
  obs.obstacles[0].cls = ObstacleClass::kUnknown;
  const auto st = state_at(Vector3d(0, 0, 1.2), Vector3d(3, 0, 0), 10.0);
  PlannerParams p = fixed_params();
  p.v_max = 4.0;  // v'_des meets the crosser
  Planner on(p);
  p.unknown_with_velocity_dynamic = false;
  Planner off(p);
  // THEN it is avoided as the dynamic crosser it is; with the switch off it is a static
  // box 3 m off the path, and the way is free
  const auto r_on = on.step(st, obs, Vector3d(20, 0, 1.2), 10.0);
  const auto r_off = off.step(st, obs, Vector3d(20, 0, 1.2), 10.0);
  EXPECT_NE(r_on.status, PlanStatus::kFree);
  EXPECT_EQ(r_off.status, PlanStatus::kFree);
  // AND an unknown obstacle without a velocity stays static
  obs.obstacles[0].velocity.setZero();
  EXPECT_EQ(on.step(st, obs, Vector3d(20, 0, 1.2), 10.0).status, PlanStatus::kFree);
}

TEST(PlannerStep, BadObstaclesAreCountedAndSkipped) {
  Planner planner(fixed_params());
  ObstacleSet obs;
  obs.stamp = 10.0;
  Obstacle bad = obstacle(Vector3d(5, 0, 1.2), Vector3d(0.5, 0.5, 0.5), Vector3d::Zero());
  bad.aabb_min.x() = NAN;
  obs.obstacles.push_back(bad);
  obs.obstacles.push_back(obstacle(Vector3d(50, 0, 1.2), Vector3d(0.5, 0.5, 0.5), Vector3d::Zero()));
  const auto r = planner.step(state_at(Vector3d(0, 0, 1.2), Vector3d(3, 0, 0), 10.0), obs,
                              Vector3d(20, 0, 1.2), 10.0);
  EXPECT_EQ(r.obstacles_invalid, 1);
  EXPECT_EQ(r.obstacles_out_of_range, 1);
  EXPECT_EQ(r.obstacles_considered, 0);
  EXPECT_EQ(r.status, PlanStatus::kFree);
}

TEST(PlannerStep, NonFiniteStateIsRejectedWithoutCrash) {
  Planner planner(fixed_params());
  ObstacleSet obs;
  obs.stamp = 10.0;
  auto st = state_at(Vector3d(0, 0, 1.2), Vector3d(3, 0, 0), 10.0);
  planner.step(st, obs, Vector3d(20, 0, 1.2), 10.0);
  st.v.x() = NAN;
  const auto r = planner.step(st, obs, Vector3d(20, 0, 1.2), 10.0);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_FALSE(r.safe);
  EXPECT_TRUE(r.primitive.p0.allFinite());
  EXPECT_NEAR(r.primitive.p0.z(), 1.2, 1e-12);
}

TEST(PlannerStep, FrontEndRoutesAroundAStaticWall) {
  // GIVEN a wide static wall across the path 4 m ahead
  Planner planner(fixed_params());
  ObstacleSet obs;
  obs.stamp = 10.0;
  obs.obstacles.push_back(obstacle(Vector3d(4, 0.5, 1.5), Vector3d(0.2, 2.0, 1.5), Vector3d::Zero()));
  const auto r = planner.step(state_at(Vector3d(0, 0, 1.2), Vector3d(0, 0, 0), 10.0), obs,
                              Vector3d(20, 0, 1.2), 10.0);
  EXPECT_FALSE(r.waypoint_direct);
  // THEN w_p is off the straight line, on the shorter (-y) side
  EXPECT_LT(r.waypoint.y(), -1.0);
  EXPECT_TRUE(r.safe);
}

TEST(PlannerStep, BlindCapHoldsTheSpeedUntilTheWayIsInView) {
  // GIVEN a vehicle at rest facing +x (identity attitude), no obstacle
  Planner planner(fixed_params());  // blind_speed 0.15, view_half_angle_deg 42.6
  const double v_max = fixed_params().v_max;
  ObstacleSet none;
  const auto v_prime = [&](double now, const Vector3d& goal) {
    none.stamp = now;
    return planner.step(state_at(Vector3d(0, 0, 1.2), Vector3d::Zero(), now), none, goal, now, 0.0)
        .v_des_prime;
  };
  // THEN with the goal 20 m behind, or 45 deg off the heading, |v'_des| is the cap, aimed at the goal
  const Vector3d behind = v_prime(10.0, Vector3d(-20, 0, 1.2));
  EXPECT_NEAR(behind.norm(), 0.15, 1e-12);
  EXPECT_NEAR(behind.x(), -0.15, 1e-12);
  EXPECT_NEAR(v_prime(10.02, Vector3d(10, 10, 1.2)).norm(), 0.15, 1e-12);
  // AND at 40 deg off (inside the 42.6 deg half-FOV) or ahead, v_max
  EXPECT_NEAR(v_prime(10.04, Vector3d(20 * std::cos(0.698), 20 * std::sin(0.698), 1.2)).norm(), v_max, 1e-12);
  EXPECT_NEAR(v_prime(10.06, Vector3d(20, 0, 1.2)).norm(), v_max, 1e-12);
  // AND with the cap off, v_max behind too
  PlannerParams off = fixed_params();
  off.blind_speed = 0;
  Planner uncapped(off);
  none.stamp = 10.0;
  EXPECT_NEAR(uncapped.step(state_at(Vector3d(0, 0, 1.2), Vector3d::Zero(), 10.0), none, Vector3d(-20, 0, 1.2), 10.0, 0.0)
                  .v_des_prime.norm(),
              v_max, 1e-12);
}

TEST(PlannerStep, AfterATurnaroundTheHeadingLooksPastTheWayAndBack) {
  // GIVEN a vehicle at rest with its goal behind it, a little to the left (+y): the
  // blind turn is commanded counter-clockwise, through the left side
  PlannerParams p = fixed_params();  // blind_speed 0.15
  p.look_deg = 30;                   // look_rate 1 rad/s: 0.5236 s out, as long back
  p.look_min_blind_s = 1.0;
  p.yaw_scan_deg = 0;
  ObstacleSet none;
  // One step of `pl` at `now`, the vehicle at rest at the origin facing `heading`.
  const auto step = [&](Planner& pl, double now, double heading, const Vector3d& goal) {
    none.stamp = now;
    VehicleState s = state_at(Vector3d(0, 0, 1.2), Vector3d::Zero(), now);
    s.q = Eigen::Quaterniond(Eigen::AngleAxisd(heading, Vector3d::UnitZ()));
    return pl.step(s, none, goal, now, 0.0);
  };
  const auto off_way = [](const PlanResult& r, double way) { return std::remainder(r.primitive.yaw - way, 2 * M_PI); };
  const double deg30 = 30 * M_PI / 180.0;
  const double t_look = 2 * deg30;  // 1.047 s at 1 rad/s
  Planner planner(p);
  const Vector3d left(-20, 1, 1.2);
  const double way = std::atan2(1.0, -20.0);  // 177.1 deg
  EXPECT_NEAR(step(planner, 10.0, 0.0, left).v_des_prime.norm(), 0.15, 1e-12);  // blind
  EXPECT_NEAR(step(planner, 10.8, 1.6, left).v_des_prime.norm(), 0.15, 1e-12);  // still blind
  // WHEN the way comes into view 1.5 s later
  const PlanResult first = step(planner, 11.5, way - 0.1, left);
  // THEN the look starts: speed held at the blind cap, the heading aimed at the way
  EXPECT_NEAR(first.v_des_prime.norm(), 0.15, 1e-12);
  EXPECT_NEAR(off_way(first, way), 0, 1e-9);
  // AND halfway it is 30 deg past the way, on the other side (counter-clockwise on)
  const PlanResult half = step(planner, 11.5 + t_look / 2, way, left);
  EXPECT_NEAR(half.v_des_prime.norm(), 0.15, 1e-12);
  EXPECT_NEAR(off_way(half, way), deg30, 1e-9);
  // AND three quarters of the way it is coming back: 15 deg
  EXPECT_NEAR(off_way(step(planner, 11.5 + 0.75 * t_look, way, left), way), deg30 / 2, 1e-9);
  // AND once done the speed is free
  EXPECT_NEAR(step(planner, 11.5 + t_look + 0.01, way, left).v_des_prime.norm(), p.v_max, 1e-12);

  // GIVEN the same turned clockwise (goal a little to the right)
  Planner cw(p);
  const Vector3d right(-20, -1, 1.2);
  const double way_r = std::atan2(-1.0, -20.0);
  step(cw, 20.0, 0.0, right);
  step(cw, 21.5, way_r, right);
  // THEN the look goes the other way (clockwise past the way)
  EXPECT_NEAR(off_way(step(cw, 21.5 + t_look / 2, way_r, right), way_r), -deg30, 1e-9);
  // AND a blind phase shorter than look_min_blind_s is no turnaround: no look
  Planner brief(p);
  step(brief, 20.0, 0.0, right);
  EXPECT_NEAR(step(brief, 20.5, way_r, right).v_des_prime.norm(), p.v_max, 1e-12);
}

TEST(PlannerStep, KeepsTheSideItChoseWhenTheEstimateShifts) {
  // GIVEN a static box 5 m ahead, tall enough that only its sides can be passed, seen
  // 0.05 m right of the path (the left side is the cheaper way round), then, one frame
  // later, 0.05 m left of it (the right side is cheaper by as little)
  PlannerParams p = fixed_params();
  p.frontend.enabled = false;  // w_p is the goal: only the velocity planner chooses
  p.previous_choice_weight = 2.0;
  const Vector3d half(0.5, 0.4, 3.0), goal(20, 0, 1.2);
  auto seen_at = [&](double y, double stamp) {
    ObstacleSet obs;
    obs.stamp = stamp;
    obs.obstacles.push_back(obstacle(Vector3d(5, y, 1.2), half, Vector3d::Zero()));
    return obs;
  };
  auto step_at = [&](Planner& pl, double y, double now) {
    return pl.step(state_at(Vector3d(0, 0, 1.2), Vector3d(2, 0, 0), now), seen_at(y, now), goal, now, 0.0);
  };
  Planner keeps(p);
  p.previous_choice_weight = 0.0;
  Planner paper(p);
  // WHEN both plan the first frame
  const auto k1 = step_at(keeps, -0.05, 10.0);
  const auto p1 = step_at(paper, -0.05, 10.0);
  // THEN both go left of it (+y), as neither has a previous choice
  EXPECT_EQ(k1.status, PlanStatus::kAvoiding);
  EXPECT_GT(k1.v_des.y(), 0.1);
  EXPECT_GT(p1.v_des.y(), 0.1);
  // WHEN the box is seen on the other side of the path one frame later
  const auto k2 = step_at(keeps, 0.05, 10.033);
  const auto p2 = step_at(paper, 0.05, 10.033);
  // THEN the paper's rule changes side, and the weighted one keeps to the left, safely
  EXPECT_LT(p2.v_des.y(), -0.1);
  EXPECT_GT(k2.v_des.y(), 0.1);
  EXPECT_TRUE(k2.safe);
  EXPECT_EQ(k2.status, PlanStatus::kAvoiding);
  // AND a previous choice older than state_timeout_s is not kept
  const auto k3 = step_at(keeps, 0.05, 10.033 + 2 * p.state_timeout_s);
  EXPECT_LT(k3.v_des.y(), -0.1);
}

TEST(PlannerStep, AnEscapeKeepsTheHeading) {
  // GIVEN a vehicle facing +x and moving on at 0.5 m/s, 0.2 m inside the inflated -x face of a
  // wide, tall static box (its nearest way out is back, along -x)
  PlannerParams p = fixed_params();
  p.frontend.enabled = false;
  ObstacleSet obs;
  obs.stamp = 10.0;
  obs.obstacles.push_back(obstacle(Vector3d(0.6, 0, 1.2), Vector3d(0.5, 2.0, 3.0), Vector3d::Zero()));
  const auto st = state_at(Vector3d(0, 0, 1.2), Vector3d(0.5, 0, 0), 10.0);
  p.escape_hold_yaw = true;
  Planner holds(p);
  p.escape_hold_yaw = false;
  Planner turns(p);
  const auto h = holds.step(st, obs, Vector3d(20, 0, 1.2), 10.0, 0.0);
  const auto t = turns.step(st, obs, Vector3d(20, 0, 1.2), 10.0, 0.0);
  // THEN both back out, and only the one with escape_hold_yaw off turns the camera round
  // toward that motion, away from the box it backs off from
  ASSERT_EQ(h.status, PlanStatus::kEscaping);
  ASSERT_EQ(t.status, PlanStatus::kEscaping);
  EXPECT_LT(h.v_des.x(), -0.5);
  EXPECT_NEAR(h.primitive.yaw, 0.0, 1e-9);
  EXPECT_GT(std::abs(t.primitive.yaw), 2.0);
  // AND out of a mover's box (the same box coming at 0.2 m/s) the heading turns toward
  // the way out as before: what lies that way matters more than the mover itself
  ObstacleSet mover = obs;
  mover.obstacles[0] = obstacle(Vector3d(0.6, 0, 1.2), Vector3d(0.5, 2.0, 3.0), Vector3d(-0.2, 0, 0));
  const auto m = holds.step(st, mover, Vector3d(20, 0, 1.2), 10.0, 0.0);
  ASSERT_EQ(m.status, PlanStatus::kEscaping);
  EXPECT_LT(m.v_des.x(), -0.5);
  EXPECT_GT(std::abs(m.primitive.yaw), 2.0);
}
