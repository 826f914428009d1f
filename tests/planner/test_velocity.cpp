// Velocity planning, Algorithm 2 (hand-computed scenes).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dynavoid/planner/velocity_planner.hpp"

using namespace dynavoid::planner;
using dynavoid::MotionPrimitive;
using dynavoid::sample;
using Eigen::Vector3d;

namespace {
PlannerObstacle box(const Vector3d& c, const Vector3d& half, const Vector3d& v = Vector3d::Zero()) {
  PlannerObstacle o;
  o.box_min = c - half;
  o.box_max = c + half;
  o.velocity = v;
  o.dynamic = v.norm() > 0;
  return o;
}
VelocityPlanInput input(const std::vector<PlannerObstacle>& obs, const Vector3d& p = Vector3d(0, 0, 1.5)) {
  VelocityPlanInput in;
  in.p_hat = p;
  in.v_n = Vector3d(3, 0, 0);
  in.waypoint = p + Vector3d(20, 0, 0);
  in.speed = 3.0;
  in.obstacles = obs;
  return in;
}
// Distance from point q to box [lo, hi].
double box_dist(const Vector3d& q, const Vector3d& lo, const Vector3d& hi) {
  return (q.cwiseMax(lo).cwiseMin(hi) - q).norm();
}
}  // namespace

TEST(PlannerVelocity, FreePathKeepsDesiredVelocity) {
  PlannerParams params;
  VelocityPlanner vp(params);
  std::vector<PlannerObstacle> obs{box(Vector3d(5, 3, 1.5), Vector3d(0.5, 0.5, 0.5))};
  const auto r = vp.plan(input(obs));
  EXPECT_EQ(r.status, VelocityStatus::kFree);
  EXPECT_NEAR((r.v_des - Vector3d(3, 0, 0)).norm(), 0, 1e-12);
}

TEST(PlannerVelocity, SingleStaticBoxChoosesMinimalCostSide) {
  // GIVEN the box of PlannerPyramid.FourProposals at (5,0,1.5) and no lag iteration
  PlannerParams params;
  params.evasive_when_avoiding = false;  // the paper's selection (the extension: EvasiveCheck*)
  params.max_lag_iterations = 0;
  VelocityPlanner vp(params);
  std::vector<PlannerObstacle> obs{box(Vector3d(5, 0, 1.5), Vector3d(0.5, 0.4, 1.1))};
  const auto r = vp.plan(input(obs));
  // THEN the choice is a y-side proposal, (108/37, +-18/37, 0), cost 3/sqrt(37)
  EXPECT_EQ(r.status, VelocityStatus::kAvoiding);
  EXPECT_TRUE(r.safe);
  EXPECT_NEAR(r.v_des.x(), 108.0 / 37.0, 1e-5);
  EXPECT_NEAR(std::abs(r.v_des.y()), 18.0 / 37.0, 1e-5);
  EXPECT_NEAR(r.v_des.z(), 0, 1e-9);
  EXPECT_NEAR(r.cost, 3.0 / std::sqrt(37.0), 1e-5);
}

TEST(PlannerVelocity, HeadOnDynamicObstacleIsCleared) {
  // GIVEN an obstacle 6 m ahead coming at 2 m/s, vehicle cruising at 3 m/s
  PlannerParams params;
  VelocityPlanner vp(params);
  const Vector3d c(6, 0, 0.9), half(0.25, 0.25, 0.9), v_obs(-2, 0, 0);
  std::vector<PlannerObstacle> obs{box(c, half, v_obs)};
  auto in = input(obs, Vector3d(0, 0, 1.2));
  const auto r = vp.plan(in);
  ASSERT_TRUE(r.safe);
  EXPECT_NE(r.status, VelocityStatus::kFree);
  EXPECT_LE(r.v_des.norm(), params.v_max + 1e-9);
  // WHEN the relative motion is simulated forward at the planned velocity
  double min_d = 1e9;
  for (double t = 0; t < 10; t += 0.001) {
    const Vector3d q = in.p_hat + (r.v_des - v_obs) * t;
    min_d = std::min(min_d, box_dist(q, c - half, c + half));
  }
  // THEN it never comes closer than r_uav
  EXPECT_GT(min_d, params.r_uav);
}

TEST(PlannerVelocity, ReachabilityRejectsProposalsAboveVmax) {
  // GIVEN the box of SingleStaticBox coming head-on at 4 m/s: v_rel = (7,0,0). Every
  // proposal is v_des = v'_des + |s| n (n the plane's unit normal, s = n.v_rel), so
  // |v_des|^2 = 9 + (n.v'_des)^2 (c^2 - 1) with c = 4/3: y sides 9 + 7/37 > 9,
  // z sides 9 + 0.7 > 9. With v_max = 3 none is reachable.
  PlannerParams params;
  params.evasive_when_avoiding = false;  // the paper's selection (the extension: EvasiveCheck*)
  params.v_max = 3.0;
  params.max_lag_iterations = 0;
  params.second_level_proposals = false;
  const Vector3d c(5, 0, 1.5), half(0.5, 0.4, 1.1), v_obs(-4, 0, 0);
  std::vector<PlannerObstacle> obs{box(c, half, v_obs)};
  {
    VelocityPlanner vp(params);
    const auto r = vp.plan(input(obs));
    EXPECT_EQ(r.status, VelocityStatus::kNoSafeVelocity);
    EXPECT_FALSE(r.safe);
  }
  // WHEN v_max = 3.05 (speed of v'_des still 3): the y sides, |v| = sqrt(9 + 7/37) = 3.0313,
  // are reachable, the z sides, |v| = sqrt(9.7) = 3.1145, are not.
  params.v_max = 3.05;
  VelocityPlanner vp(params);
  const auto r = vp.plan(input(obs));
  ASSERT_TRUE(r.safe);
  // v_des = (3,0,0) + 7/37 (-1, +-6, 0)
  EXPECT_NEAR(r.v_des.x(), 3 - 7.0 / 37.0, 1e-5);
  EXPECT_NEAR(std::abs(r.v_des.y()), 42.0 / 37.0, 1e-5);
  EXPECT_NEAR(r.v_des.norm(), std::sqrt(9 + 7.0 / 37.0), 1e-5);
}

namespace {
// The dense scene's parameters: no lag iterations or second-level proposals, a long
// horizon, no altitude band, the paper's selection.
PlannerParams dense_params() {
  PlannerParams params;
  params.max_lag_iterations = 0;
  params.second_level_proposals = false;
  params.collision_horizon_s = 20;
  params.z_min = -100;
  params.evasive_when_avoiding = false;
  return params;
}
// Box A ahead (SingleStaticBox's) and four 0.4 m boxes on the rays of A's proposals
// (slopes y = +-x/6, z - 1.5 = +-x/3) at these distances along x.
std::vector<PlannerObstacle> dense_scene(double z_plus, double y_plus, double y_minus, double z_minus) {
  const Vector3d small(0.2, 0.2, 0.2);
  return {box(Vector3d(5, 0, 1.5), Vector3d(0.5, 0.4, 1.1)),
          box(Vector3d(z_plus, 0, 1.5 + z_plus / 3), small),
          box(Vector3d(y_plus, y_plus / 6, 1.5), small),
          box(Vector3d(y_minus, -y_minus / 6, 1.5), small),
          box(Vector3d(z_minus, 0, 1.5 - z_minus / 3), small)};
}
}  // namespace

TEST(PlannerVelocity, DenseCaseDropsTheFarthestObstacle) {
  // GIVEN obstacle A ahead (the box of SingleStaticBox) and four small boxes farther
  // away, each centred on the ray of one of A's proposals (slopes y = +-x/6,
  // z - 1.5 = +-x/3), at increasing distances 8, 8.5, 9, 9.5 m (the z+ one farthest)
  PlannerParams params = dense_params();
  const std::vector<PlannerObstacle> obs = dense_scene(9.5, 8.0, 8.5, 9.0);
  VelocityPlanner vp(params);
  const auto r = vp.plan(input(obs));
  // THEN every proposal is blocked until the farthest box is dropped; the z+ proposal
  // (2.7, 0, 0.9) is chosen with one obstacle dropped
  EXPECT_EQ(r.status, VelocityStatus::kDroppedObstacles);
  EXPECT_EQ(r.dropped, 1);
  EXPECT_EQ(r.chosen_obstacle, 0);
  EXPECT_NEAR((r.v_des - Vector3d(2.7, 0, 0.9)).norm(), 0, 1e-4);
}

TEST(PlannerVelocity, LagIterationAccountsForTheTransition) {
  // GIVEN a vehicle at rest and a crosser that v'_des only misses when ignoring the
  // time the vehicle needs to reach v_des
  PlannerParams params;
  VelocityPlanner vp(params);
  const Vector3d c(6, -4, 1.2), half(0.25, 0.25, 0.9), v_obs(0, 2, 0);
  std::vector<PlannerObstacle> obs{box(c, half, v_obs)};
  VelocityPlanInput in = input(obs, Vector3d(0, 0, 1.2));
  in.v_n = Vector3d(3, 0, 0);
  const auto r = vp.plan(in);
  ASSERT_TRUE(r.safe);
  EXPECT_GE(r.lag_iterations, 1);
  EXPECT_GT(r.t_v_estimate, 0);
  // THEN the relative motion including the transition (eq. 17 / 18 model) keeps clear:
  // vehicle reaches v_des after t_v along the jerk primitive, then flies straight.
  double min_d = 1e9;
  const double tv = r.t_v_estimate;
  const Vector3d J = 2.0 * (r.v_des - in.v_n) / (tv * tv);
  for (double t = 0; t < 6; t += 0.001) {
    const double tj = std::min(t, tv);
    Vector3d p = in.p_hat + in.v_n * tj + J * tj * tj * tj / 6.0;
    if (t > tv) p += r.v_des * (t - tv);
    const Vector3d oc = c + v_obs * t;
    min_d = std::min(min_d, box_dist(p, oc - half, oc + half));
  }
  EXPECT_GT(min_d, params.r_uav);
}

TEST(PlannerVelocity, InsideInflatedBoxPushesOut) {
  // GIVEN the vehicle 0.1 m from the +y face of a static box (inside its inflation)
  PlannerParams params;
  VelocityPlanner vp(params);
  std::vector<PlannerObstacle> obs{box(Vector3d(3, 0, 1.5), Vector3d(0.5, 0.5, 1.0))};
  const auto r = vp.plan(input(obs, Vector3d(3, 0.6, 1.5)));
  // THEN it escapes along +y at >= escape_speed
  EXPECT_EQ(r.status, VelocityStatus::kEscaping);
  EXPECT_GE(r.v_des.y(), params.escape_speed - 1e-6);
}

TEST(PlannerVelocity, AltitudeBandRejectsProposalsThatLeaveIt) {
  // GIVEN a wide, low slab ahead (z 1.0-2.0, inflated 0.7-2.3) and the vehicle slightly
  // below its centre: going under it is the cheapest proposal
  PlannerParams params;
  params.evasive_when_avoiding = false;  // the paper's selection (the extension: EvasiveCheck*)
  params.max_lag_iterations = 0;
  params.z_min = -100;
  std::vector<PlannerObstacle> obs{box(Vector3d(5, 0, 1.5), Vector3d(0.5, 3.0, 0.5))};
  VelocityPlanner free_band(params);
  const auto r0 = free_band.plan(input(obs, Vector3d(0, 0, 1.4)));
  ASSERT_TRUE(r0.safe);
  EXPECT_LT(r0.v_des.z(), 0);
  // WHEN the band starts at 1.0 m: the dive would end below it within the horizon
  params.z_min = 1.0;
  VelocityPlanner band(params);
  const auto r1 = band.plan(input(obs, Vector3d(0, 0, 1.4)));
  // THEN the vehicle goes over instead
  ASSERT_TRUE(r1.safe);
  EXPECT_GT(r1.v_des.z(), 0);
  // AND a ceiling below the slab's top leaves no vertical way: a side proposal
  params.z_max = 2.0;
  VelocityPlanner both(params);
  const auto r2 = both.plan(input(obs, Vector3d(0, 0, 1.4)));
  ASSERT_TRUE(r2.safe);
  EXPECT_GT(std::abs(r2.v_des.y()), 0.3);
}

TEST(PlannerVelocity, VerticalCostWeightTradesTheWayOverForTheWayRound) {
  // GIVEN a box ahead (inflated by r_safe 0.3: y -0.9-0.9, z 0.7-2.3) and the vehicle
  // 0.4 m under its top, 0.9 m from either side: over the top is the cheapest way
  PlannerParams params;
  params.evasive_when_avoiding = false;
  params.max_lag_iterations = 0;
  params.vertical_cost_weight = 1.0;
  std::vector<PlannerObstacle> obs{box(Vector3d(5, 0, 1.5), Vector3d(0.5, 0.6, 0.5))};
  VelocityPlanner iso(params);
  const auto r1 = iso.plan(input(obs, Vector3d(0, 0, 1.9)));
  ASSERT_TRUE(r1.safe);
  EXPECT_GT(r1.v_des.z(), 0.1);
  EXPECT_NEAR(r1.v_des.y(), 0, 1e-9);
  // WHEN a change of the vertical velocity counts three times
  params.vertical_cost_weight = 3.0;
  VelocityPlanner round(params);
  const auto r3 = round.plan(input(obs, Vector3d(0, 0, 1.9)));
  // THEN the vehicle goes round a side, nearly level (the side plane leans: the apex is
  // above the box's centre)
  ASSERT_TRUE(r3.safe);
  EXPECT_GT(std::abs(r3.v_des.y()), 0.1);
  EXPECT_LT(std::abs(r3.v_des.z()), 0.05);
  // AND at 0.5 (the default) a box whose inflated top is 0.85 m above the vehicle and
  // sides 0.7 m beside it, passed by a side at 1, is passed over (under it would leave
  // the altitude band)
  params.vertical_cost_weight = 0.5;
  const std::vector<PlannerObstacle> tall{box(Vector3d(5, 0, 1.5), Vector3d(0.5, 0.4, 0.55))};
  VelocityPlanner over(params);
  params.vertical_cost_weight = 1.0;
  VelocityPlanner paper(params);
  const auto rp = paper.plan(input(tall)), rh = over.plan(input(tall));
  ASSERT_TRUE(rp.safe && rh.safe);
  EXPECT_NEAR(rp.v_des.z(), 0, 1e-9);
  EXPECT_GT(rh.v_des.z(), 0.3);
  EXPECT_NEAR(rh.v_des.y(), 0, 1e-9);
}

TEST(PlannerVelocity, EscapeMayLeaveByAnotherNearFace) {
  // GIVEN the vehicle inside the inflated box of a crosser moving +y at 3.2 m/s, 0.15 m
  // from the +y face (ahead of the crosser) and 0.25 m from the +x face; box inflated by
  // r_safe = 0.3: x 2.45-3.55, y -0.55-0.55
  PlannerParams params;
  params.max_lag_iterations = 0;
  params.v_max = 4.0;
  const Vector3d c(3, 0, 1.2), half(0.25, 0.25, 0.9), v_obs(0, 3.2, 0);
  std::vector<PlannerObstacle> obs{box(c, half, v_obs)};
  // WHEN only the least-penetration face (+y) may be used: v.y >= 3.2 + 1 > v_max (4)
  params.escape_faces = 1;
  VelocityPlanner one(params);
  const auto r1 = one.plan(input(obs, Vector3d(3.3, 0.4, 1.2)));
  EXPECT_FALSE(r1.safe);
  EXPECT_EQ(r1.status, VelocityStatus::kNoSafeVelocity);
  // THEN with the near faces (+y 0.15 m, +x 0.25 m <= 2 * 0.15 + 0.1) the vehicle leaves
  // by +x at >= 1 m/s relative, within v_max: here v'_des = (3, 0, 0) itself does
  params.escape_faces = 4;
  VelocityPlanner four(params);
  const auto r4 = four.plan(input(obs, Vector3d(3.3, 0.4, 1.2)));
  ASSERT_TRUE(r4.safe);
  EXPECT_EQ(r4.status, VelocityStatus::kFree);
  EXPECT_GE(r4.v_des.x(), params.escape_speed - 1e-6);
  EXPECT_LE(r4.v_des.norm(), params.v_max + 1e-9);
}

TEST(PlannerVelocity, DesiredVelocityIsLiftedWhenItsTransitionLeavesTheBand) {
  // GIVEN a vehicle at 1.8 m descending at 1 m/s and flying +x at 3 m/s, whose
  // waypoint is now behind it at the same altitude (a turnaround): v'_des = (-3, 0, 0)
  // (the paper's single-segment primitive, whose one t_v is shared with the reversal)
  PlannerParams params;  // z_min 0.6
  params.j_max = 20;     // the |dv| = 6.1 below is for j_max 20
  params.solver.settle_segment = false;
  VelocityPlanInput in;
  in.p_hat = Vector3d(20, 0, 1.8);
  in.v_n = Vector3d(3, 0, -1.0);
  in.waypoint = Vector3d(0, 0, 1.8);
  in.speed = 3.0;
  // the transition to (-3, 0, 0) is long (|dv| = 6.1 with the end-acceleration bound),
  // and along it the descent goes on below 0.6 m
  params.band_desired_velocity = false;
  VelocityPlanner off(params);
  const auto r0 = off.plan(in);
  EXPECT_NEAR((r0.v_des - Vector3d(-3, 0, 0)).norm(), 0, 1e-12);
  auto lowest = [&](const VelocityPlanner& vp, const Vector3d& v) {
    const MotionPrimitive tr = vp.transition(in.v_n, in.a_n, v);
    const double tv = vp.estimate_t_v(in.v_n, in.a_n, v);
    EXPECT_NEAR(tr.t_v, tv, 1e-12);  // single segment: t_v of eq. 16 and the a_end bound
    const Vector3d J = 2.0 * (v - in.v_n) / (tv * tv);
    double z = in.p_hat.z();
    for (double t = 0; t <= tv; t += tv / 200) {
      z = std::min(z, in.p_hat.z() + in.v_n.z() * t + J.z() * t * t * t / 6.0);
      EXPECT_NEAR(sample(tr, t).p.z(), in.v_n.z() * t + J.z() * t * t * t / 6.0, 1e-9);
    }
    return z;
  };
  EXPECT_LT(lowest(off, r0.v_des), params.z_min);
  // THEN with the band applied to v'_des it is lifted (same speed, upward) so that the
  // transition stays above z_min
  params.band_desired_velocity = true;
  VelocityPlanner on(params);
  const auto r1 = on.plan(in);
  EXPECT_TRUE(r1.band_lifted);
  EXPECT_GT(r1.v_des_prime.z(), 0.5);
  EXPECT_NEAR(r1.v_des_prime.norm(), 3.0, 1e-9);
  EXPECT_LE(r1.v_des_prime.x(), 0);  // never away from the waypoint (here: straight up)
  EXPECT_EQ(r1.status, VelocityStatus::kFree);
  // the lifted transition's lowest point (eq. 17 closed form) is above z_min
  EXPECT_GE(lowest(on, r1.v_des), params.z_min - 0.02);
}

TEST(PlannerVelocity, TransitionCheckAvoidsCuttingThroughABox) {
  // GIVEN the vehicle at 2 m/s along +x with its waypoint to the side (-y), and a static
  // box ahead and to the right, beside the straight ray of v'_des = (0, -3, 0).
  PlannerParams params;
  params.z_min = -1e9;  // no altitude band in this scene
  const Vector3d p(0, 0, 1.5);
  std::vector<PlannerObstacle> obs{box(Vector3d(1.4, -0.5, 1.5), Vector3d(0.3, 0.3, 1.0))};
  VelocityPlanInput in = input(obs, p);
  in.v_n = Vector3d(2, 0, 0);
  in.waypoint = p + Vector3d(0, -20, 0);
  const Vector3d v_prime(0, -3, 0);
  const Vector3d lo = obs[0].box_min - Vector3d::Constant(params.r_safe());
  const Vector3d hi = obs[0].box_max + Vector3d::Constant(params.r_safe());
  auto enters = [&](const MotionPrimitive& tr) {
    for (double t = 0; t <= tr.duration(); t += 0.005)
      if (box_dist(p + sample(tr, t).p, lo, hi) == 0) return true;
    return false;
  };
  // The ray of v'_des misses the inflated box, but the way to v'_des (the transition of
  // the lag compensation, eq. 16-17) runs through it: x keeps growing while vx decays.
  params.transition_check = false;
  VelocityPlanner without(params);
  const auto r0 = without.plan(in);
  EXPECT_EQ(r0.status, VelocityStatus::kFree);
  EXPECT_NEAR((r0.v_des - v_prime).norm(), 0, 1e-12);
  ASSERT_TRUE(enters(without.transition(in.v_n, in.a_n, v_prime)));
  // WHEN the transition is checked
  params.transition_check = true;
  VelocityPlanner with(params);
  const auto r = with.plan(in);
  // THEN a proposal is chosen whose own transition stays out of the box: it passes the
  // box on its far (+y) side and keeps going
  EXPECT_EQ(r.status, VelocityStatus::kAvoiding);
  EXPECT_GT(r.v_des.x(), 1.0);
  EXPECT_GT(r.v_des.y(), 0.0);
  EXPECT_TRUE(r.safe);
  EXPECT_TRUE(r.transition_clear);
  EXPECT_GE(r.transition_rejected, 0);
  EXPECT_FALSE(enters(with.transition(in.v_n, in.a_n, r.v_des)));
  EXPECT_LE(r.v_des.norm(), params.v_max + 1e-9);
}

TEST(PlannerVelocity, TransitionCheckKeepsDesiredVelocityWhenItsWayIsClear) {
  // GIVEN the scene of FreePathKeepsDesiredVelocity (a box well beside the path)
  PlannerParams params;
  VelocityPlanner vp(params);
  std::vector<PlannerObstacle> obs{box(Vector3d(5, 3, 1.5), Vector3d(0.5, 0.5, 0.5))};
  const auto r = vp.plan(input(obs));
  // THEN v'_des is kept and nothing was passed over
  EXPECT_EQ(r.status, VelocityStatus::kFree);
  EXPECT_TRUE(r.transition_clear);
  EXPECT_EQ(r.transition_rejected, 0);
}

TEST(PlannerVelocity, VelocityMarginKeepsClearOfAMoverWhoseVelocityIsUncertain) {
  // GIVEN the box of SingleStaticBoxChoosesMinimalCostSide made a mover of (near) zero
  // velocity, and no lag iteration
  PlannerParams params;
  params.evasive_when_avoiding = false;  // the paper's selection (the extension: EvasiveCheck*)
  params.max_lag_iterations = 0;
  params.transition_check = false;
  params.vertical_cost_weight = 1.0;  // the paper's isotropic cost (with 0.5 the top is the cheaper way)
  VelocityPlanner vp(params);
  std::vector<PlannerObstacle> obs{box(Vector3d(5, 0, 1.5), Vector3d(0.5, 0.4, 1.1), Vector3d(0, 1e-9, 0))};
  const auto exact = vp.plan(input(obs));
  ASSERT_EQ(exact.status, VelocityStatus::kAvoiding);
  // WHEN its velocity is known only to within 0.5 m/s
  obs[0].velocity_margin = 0.5;
  const auto r = vp.plan(input(obs));
  // THEN the chosen velocity is the y-side plane's projection moved out by 0.5 (cost
  // 3/sqrt(37) + 0.5): 0.5 m/s farther from the exact pyramid's side
  EXPECT_EQ(r.status, VelocityStatus::kAvoiding);
  EXPECT_NEAR(r.cost, 3.0 / std::sqrt(37.0) + 0.5, 1e-5);
  const Vector3d n = Vector3d(-1, r.v_des.y() > 0 ? 6 : -6, 0).normalized();
  EXPECT_NEAR(n.dot(r.v_des) - n.dot(exact.v_des), 0.5, 1e-5);
}

namespace {
// Signed distance from q to box [lo, hi] (negative inside).
double box_signed(const Vector3d& q, const Vector3d& lo, const Vector3d& hi) {
  const Vector3d out = (lo - q).cwiseMax(q - hi);
  return out.maxCoeff() > 0 ? out.cwiseMax(0.0).norm() : out.maxCoeff();
}
// The worst clearance over [0, H] of a plan's way (transition, then v_des) from the
// vehicle's sphere of radius r to a raw box moving at v_obs (flown here, not by the planner).
double way_worst(const VelocityPlanner& vp, const VelocityPlanInput& in, const Vector3d& v_des, const Vector3d& c,
                 const Vector3d& half, const Vector3d& v_obs, double r, double H) {
  const MotionPrimitive tr = vp.transition(in.v_n, in.a_n, v_des);
  const double T = tr.duration();
  double worst = 1e9;
  for (double t = 0; t <= H + 1e-9; t += 0.01) {
    const Vector3d p = in.p_hat + (t < T ? sample(tr, t).p : Vector3d(sample(tr, T).p + v_des * (t - T)));
    const Vector3d oc = c + v_obs * t;
    worst = std::min(worst, box_signed(p, oc - half, oc + half) - r);
  }
  return worst;
}
}  // namespace

TEST(PlannerVelocity, EvasiveCheckReplacesAFaceEscapeThatGoesDeeper) {
  // GIVEN a crosser 0.5 x 0.5 x 1.8 m at (1, 0) crossing +y at 1 m/s (inflated by r_safe
  // 0.3: x 0.45-1.55, y -0.55-0.55) and the vehicle at (0.47, 0.30), 0.02 m inside the
  // -x face, flying +x at 2 m/s into the box
  PlannerParams params;
  const Vector3d c(1.0, 0, 1.2), half(0.25, 0.25, 0.9), v_obs(0, 1.0, 0);
  std::vector<PlannerObstacle> obs{box(c, half, v_obs)};
  VelocityPlanInput in = input(obs, Vector3d(0.47, 0.30, 1.2));
  in.v_n = Vector3d(2, 0, 0);
  params.evasive_when_avoiding = false;
  params.evasive_check = false;
  VelocityPlanner face(params);
  const auto r0 = face.plan(in);
  // THEN the face escape backs out by -x at escape_speed, which the jerk limit makes
  // a way on into the box first
  ASSERT_EQ(r0.status, VelocityStatus::kEscaping);
  EXPECT_NEAR(r0.v_des.x(), -params.escape_speed, 1e-5);
  params.evasive_check = true;
  VelocityPlanner evasive(params);
  const auto r1 = evasive.plan(in);
  EXPECT_EQ(r1.status, VelocityStatus::kEscaping);
  EXPECT_TRUE(r1.evaded);
  EXPECT_TRUE(std::isfinite(r1.way_clearance));
  // AND the way the check takes instead keeps farther from the crosser's own box
  // (flown here: the raw box, the vehicle's sphere) than the face escape's
  const double H = params.evasive_horizon_s;
  const double w0 = way_worst(face, in, r0.v_des, c, half, v_obs, params.r_uav, H);
  const double w1 = way_worst(evasive, in, r1.v_des, c, half, v_obs, params.r_uav, H);
  EXPECT_GT(w1, w0 + 0.03) << "face " << w0 << " evasive " << w1;
  EXPECT_LE(r1.v_des.norm(), params.v_max + 1e-9);
}

TEST(PlannerVelocity, EvasiveCheckKeepsAFaceEscapeThatGoesNoDeeper) {
  // GIVEN the same crosser and a hovering vehicle 0.02 m inside its -x face: backing
  // out by -x goes no deeper
  PlannerParams params;
  const Vector3d c(1.0, 0, 1.2), half(0.25, 0.25, 0.9), v_obs(0, 1.0, 0);
  std::vector<PlannerObstacle> obs{box(c, half, v_obs)};
  VelocityPlanInput in = input(obs, Vector3d(0.47, 0.30, 1.2));
  in.v_n = Vector3d::Zero();
  params.evasive_check = true;
  VelocityPlanner vp(params);
  const auto r = vp.plan(in);
  // THEN the face escape stands
  ASSERT_EQ(r.status, VelocityStatus::kEscaping);
  EXPECT_FALSE(r.evaded);
  EXPECT_NEAR(r.v_des.x(), -params.escape_speed, 1e-5);
  EXPECT_GE(r.way_clearance, params.evasive_clearance_m - 1e-9);
}

TEST(PlannerVelocity, EvasiveCheckWhenAvoidingKeepsOffADroppedObstaclesBox) {
  // GIVEN DenseCaseDropsTheFarthestObstacle's scene with the four small boxes nearer
  // (5.5, 6, 6.5, 7 m along the rays of the proposals of box A; the z+ one farthest),
  // so that the choice after dropping the farthest flies into that box within 3 s
  PlannerParams params = dense_params();
  params.evasive_horizon_s = 3.0;
  const Vector3d small(0.2, 0.2, 0.2);
  const Vector3d zc(7.0, 0, 1.5 + 7.0 / 3);  // the z+ box
  const std::vector<PlannerObstacle> obs = dense_scene(7.0, 5.5, 6.0, 6.5);
  params.evasive_when_avoiding = false;
  const VelocityPlanInput in = input(obs);
  VelocityPlanner off(params);
  const auto r0 = off.plan(in);
  ASSERT_EQ(r0.status, VelocityStatus::kDroppedObstacles);
  // (the chosen way, flown here against the dropped box: into it)
  const double w0 = way_worst(off, in, r0.v_des, zc, small, Vector3d::Zero(), params.r_uav, 3.0);
  EXPECT_LT(w0, 0.0);
  // WHEN the way of the choice is checked on avoiding steps too
  params.evasive_when_avoiding = true;
  VelocityPlanner on(params);
  const auto r1 = on.plan(in);
  // THEN another is taken whose way keeps out of every inflated box, the dropped one's too
  EXPECT_TRUE(r1.evaded);
  EXPECT_GE(r1.way_clearance, 0.0);
  const double w1 = way_worst(on, in, r1.v_des, zc, small, Vector3d::Zero(), params.r_uav, 3.0);
  EXPECT_GT(w1, 0.0);
  EXPECT_LE(r1.v_des.norm(), params.v_max + 1e-9);
}

TEST(PlannerVelocity, EvasiveCheckWhenNoVelocityIsSafeSidestepsInsteadOfBraking) {
  // GIVEN ReachabilityRejectsProposalsAboveVmax's scene: the box coming head-on at
  // 4 m/s, the vehicle flying at it at 3 m/s, v_max 3: no proposal is reachable
  PlannerParams params;
  params.evasive_when_avoiding = false;
  params.evasive_when_no_safe = false;  // the paper's brake first
  params.v_max = 3.0;
  params.max_lag_iterations = 0;
  params.second_level_proposals = false;
  const Vector3d c(5, 0, 1.5), half(0.5, 0.4, 1.1), v_obs(-4, 0, 0);
  const std::vector<PlannerObstacle> obs{box(c, half, v_obs)};
  const VelocityPlanInput in = input(obs);
  const double H = params.evasive_horizon_s;
  VelocityPlanner paper(params);
  const auto r0 = paper.plan(in);
  ASSERT_EQ(r0.status, VelocityStatus::kNoSafeVelocity);
  EXPECT_FALSE(r0.evaded);
  // (the planner's brake, toward the box's velocity capped at v_max: into the box)
  const double w0 = way_worst(paper, in, Vector3d(-3, 0, 0), c, half, v_obs, params.r_uav, H);
  EXPECT_LT(w0, 0.0);
  // WHEN the brake's way is checked too (the default)
  params.evasive_when_no_safe = true;
  VelocityPlanner evasive(params);
  const auto r1 = evasive.plan(in);
  // THEN it is still a no-safe step, with a side step as the target whose way goes far
  // less deep (here 0.08 m within r_uav of the box against the brake's 0.65: no way of
  // the ring keeps clear at this range)
  EXPECT_EQ(r1.status, VelocityStatus::kNoSafeVelocity);
  EXPECT_FALSE(r1.safe);
  ASSERT_TRUE(r1.evaded);
  const double w1 = way_worst(evasive, in, r1.v_des, c, half, v_obs, params.r_uav, H);
  EXPECT_GT(w1, w0 + 0.5) << "brake " << w0 << " evasive " << w1;
  EXPECT_GT(std::abs(r1.v_des.y()) + std::abs(r1.v_des.z()), 1.0);  // a side step, not a brake
  EXPECT_LE(r1.v_des.norm(), params.v_max + 1e-9);
}
