// Motion primitive, eq. 20.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dynavoid/common/types.hpp"
#include "dynavoid/planner/kinematics.hpp"
#include "dynavoid/planner/primitive_solver.hpp"

using namespace dynavoid;
using namespace dynavoid::planner;
using Eigen::Vector3d;

namespace {
// The paper's eq. 20 without this project's extensions (settle segment, settle bound,
// speed bound).
// The hand computations of this file use j_max = 20 m/s^3 (the default is 14).
PlannerParams paper_params() {
  PlannerParams p;
  p.j_max = 20;
  p.solver.settle_segment = false;
  p.solver.settle_dv = 0;
  p.solver.speed_margin = 1.0;
  return p;
}
void expect_within_limits(const MotionPrimitive& m, const PlannerParams& p) {
  EXPECT_LE(m.jerk.norm(), p.j_max * (1 + 1e-6));
  for (double t = 0; t <= m.t_v; t += m.t_v / 50) {
    const KinematicState s = sample(m, m.t0 + t);
    EXPECT_LE(s.a.norm(), p.a_max * (1 + 1e-6)) << "t=" << t;
  }
  const KinematicState end = sample(m, m.t0 + m.t_v);
  EXPECT_NEAR((end.v - m.v_des).norm(), 0, 1e-9);
}
// A settle-segment primitive: within a_max along all three segments, jerk phase within
// j_max, settle at exactly j_max, and at rest in acceleration at v_des at its end.
void expect_settles_within_limits(const MotionPrimitive& m, const PlannerParams& p) {
  EXPECT_LE(m.jerk.norm(), p.j_max * (1 + 1e-6));
  if (m.t_settle > 0) {
    EXPECT_NEAR(m.settle_jerk.norm(), p.j_max, 1e-9);
  }
  const double T = m.duration();
  for (double t = 0; t <= T; t += T / 100) {
    const KinematicState s = sample(m, m.t0 + t);
    EXPECT_LE(s.a.norm(), p.a_max * (1 + 1e-6)) << "t=" << t;
  }
  const KinematicState end = sample(m, m.t0 + T);
  EXPECT_NEAR((end.v - m.v_des).norm(), 0, 1e-9);
  EXPECT_NEAR(end.a.norm(), 0, 1e-9);
  const KinematicState later = sample(m, m.t0 + T + 1.0);
  EXPECT_NEAR((later.v - m.v_des).norm(), 0, 1e-9);
  EXPECT_NEAR((later.p - end.p - m.v_des).norm(), 0, 1e-9);
}
}  // namespace

TEST(PlannerPrimitive, FromRestOnTheLineIsTimeOptimal) {
  // GIVEN rest, v_des = (3,0,0), waypoint on the x axis: p_end stays on the path line,
  // d_trj = 0, so the objective is eta1 t_v and the optimum is the smallest feasible
  // t_v = max(|dv|/(a_max/2), sqrt(2|dv|/j_max)) = max(1.0, 0.548) = 1.0 s, J = 6.
  const PlannerParams params = paper_params();
  PrimitiveSolver solver(params);
  PrimitiveStart s;
  s.p = Vector3d(0, 0, 1.2);
  const auto sol = solver.solve(s, Vector3d(3, 0, 0), Vector3d(20, 0, 1.2));
  EXPECT_FALSE(sol.fallback);
  EXPECT_TRUE(sol.feasible);
  EXPECT_NEAR(sol.primitive.t_v, 1.0, 2e-3);
  EXPECT_NEAR(sol.primitive.jerk.x(), 6.0, 0.02);
  EXPECT_NEAR(sol.d_trj, 0.0, 1e-9);
  expect_within_limits(sol.primitive, params);
}

TEST(PlannerPrimitive, ReachesVdesWithinLimitsFromAManoeuvre) {
  // GIVEN a vehicle at 3 m/s along x accelerating sideways, asked to turn to +y
  const PlannerParams params = paper_params();
  PrimitiveSolver solver(params);
  PrimitiveStart s;
  s.t0 = 10;
  s.p = Vector3d(0, 0, 1.2);
  s.v = Vector3d(3, 0, 0);
  s.a = Vector3d(0, -2, 0);
  const auto sol = solver.solve(s, Vector3d(1, 2.5, 0), Vector3d(5, 5, 1.2));
  EXPECT_TRUE(sol.feasible);
  EXPECT_GT(sol.evaluations, 0);
  expect_within_limits(sol.primitive, params);
  EXPECT_DOUBLE_EQ(sol.primitive.t0, 10);
  // AND the solution is no worse than the closed-form smallest feasible t_v
  const double t_fb = smallest_feasible_t_v(s.v, s.a, Vector3d(1, 2.5, 0), params.a_max,
                                            params.j_max, params.solver.t_v_min,
                                            params.solver.t_v_max);
  EXPECT_LE(sol.cost, solver.objective(t_fb) + 1e-9);
}

TEST(PlannerPrimitive, Eq20ObjectiveByHand) {
  // GIVEN rest at the origin, v_des = (0,1,0), waypoint (10,0,0) (path line = x axis),
  // eta1 = 10, eta2 = 6, K = 3. J = 2 (0,1,0)/t^2, p_end = J (3t)^3/6 = (0, 9t, 0):
  // d_trj = 9t, objective = 10t + 54t.
  const PlannerParams params = paper_params();
  PrimitiveSolver solver(params);
  PrimitiveStart s;
  const auto sol = solver.solve(s, Vector3d(0, 1, 0), Vector3d(10, 0, 0));
  const double t = sol.primitive.t_v;
  EXPECT_NEAR(sol.d_trj, 9 * t, 1e-9);
  EXPECT_NEAR(sol.cost, 64 * t, 1e-9);
  // The objective increases with t, so t_v is the smallest feasible: max(1/3, sqrt(0.1))
  EXPECT_NEAR(t, 1.0 / 3.0, 2e-3);
}

TEST(PlannerPrimitive, FallbackWhenConstraintsCannotHold) {
  // GIVEN |a_n| > a_max (no t_v satisfies the paper's eq. 20): the closed-form fallback
  PlannerParams params = paper_params();
  PrimitiveSolver solver(params);
  PrimitiveStart s;
  s.a = Vector3d(9, 0, 0);
  const auto sol = solver.solve(s, Vector3d(0, 0, 0), Vector3d(10, 0, 0));
  EXPECT_TRUE(sol.fallback);
  EXPECT_FALSE(sol.feasible);
  EXPECT_EQ(solver.fallbacks(), 1u);
  EXPECT_TRUE(std::isfinite(sol.primitive.t_v));
  EXPECT_GT(sol.primitive.t_v, 0);
  // AND with the settle segment the same start has a feasible primitive: a_{n+1} is
  // -a_max after a jerk phase at j_max ((9 + 6) / 20 = 0.75 s), then hold and settle
  PlannerParams settle;
  settle.j_max = 20;
  PrimitiveSolver two(settle);
  const auto s2 = two.solve(s, Vector3d(0, 0, 0), Vector3d(10, 0, 0));
  EXPECT_FALSE(s2.fallback);
  EXPECT_TRUE(s2.feasible);
  EXPECT_NEAR(s2.primitive.t_v, 0.75, 3e-3);
  EXPECT_NEAR((sample(s2.primitive, s2.primitive.duration()).v).norm(), 0, 1e-9);
}

TEST(PlannerPrimitive, OpposingAccelerationIsReversedQuickly) {
  // GIVEN a vehicle accelerating forward at 2 m/s^2 at 3.11 m/s that must slow and turn
  // to (2.12, 0.9, 0.05) (a crosser appeared): dv = (-0.99, 0.9, 0.05), |dv| = 1.34
  PlannerParams fixed;
  fixed.j_max = 20;
  fixed.solver.settle_segment = false;
  fixed.solver.settle_adaptive = false;  // |a_{n+1}| <= sqrt(2 * 20 * 0.2) = 2.83
  PlannerParams adaptive;  // 2.83 + the opposing part of a_n, 2 * 0.99 / 1.34 = 1.48: 4.31
  adaptive.j_max = 20;
  adaptive.solver.settle_segment = false;
  adaptive.solver.settle_adaptive = true;
  EXPECT_NEAR(adaptive.a_end_bound(Vector3d(-0.99, 0.9, 0.05), Vector3d(2, 0, 0)),
              std::sqrt(8.0) + 2 * 0.99 / std::sqrt(0.99 * 0.99 + 0.81 + 0.0025), 1e-12);
  PrimitiveStart st;
  st.p = Vector3d(1.16, 0, 1.2);
  st.v = Vector3d(3.11, 0, 0);
  st.a = Vector3d(2, 0, 0);
  const Vector3d v_des(2.12, 0.9, 0.05), w_p(20, 0, 1.2);
  PrimitiveSolver slow(fixed), fast(adaptive);
  const auto a = slow.solve(st, v_des, w_p);
  const auto b = fast.solve(st, v_des, w_p);
  // THEN the fixed bound only holds for t_v >= 2.6 s (a_{n+1} = 2 dv / t_v - a_n is at
  // least |a_n| along dv): a jerk under 2 m/s^3 keeps the vehicle accelerating forward
  // for over a second,
  EXPECT_GT(a.primitive.t_v, 2.5);
  EXPECT_GT(a.primitive.jerk.x(), -2.5);
  // while with the opposing part not counted the smallest t_v with
  // |2 dv / t_v - a_n| <= 4.31 is 1.03 s (hand-computed), the forward acceleration is gone
  // in 0.35 s, and the primitive stays within every limit.
  EXPECT_GE(b.primitive.t_v, 1.0);
  EXPECT_LT(b.primitive.t_v, 1.2);
  EXPECT_LT(st.a.x() / -b.primitive.jerk.x(), 0.4);
  expect_within_limits(b.primitive, adaptive);
}

TEST(PlannerPrimitive, SettlePrimitiveByHand) {
  // GIVEN rest, v_des = (1,0,0), t_v = 0.5, j_max 20, a_max 6: r = v_des, |a_e| solves
  // s (0.25 + s / 40) = 1, s = 4 / (0.5 + sqrt(0.25 + 0.4)) = 3.0622 (< a_max: no hold)
  const MotionPrimitive m = settle_primitive(Vector3d::Zero(), Vector3d::Zero(),
                                             Vector3d(1, 0, 0), 0.5, 6.0, 20.0);
  const double s = 4.0 / (0.5 + std::sqrt(0.65));
  EXPECT_NEAR(s, 3.0622, 1e-4);
  EXPECT_NEAR(m.jerk.x(), s / 0.5, 1e-12);
  EXPECT_NEAR(m.t_hold, 0.0, 1e-15);
  EXPECT_NEAR(m.t_settle, s / 20.0, 1e-12);
  EXPECT_NEAR(m.settle_jerk.x(), -20.0, 1e-12);
  // v after the jerk phase s t_v / 2 = 0.7656, after the settle s^2 / 40 more = 1
  EXPECT_NEAR(sample(m, 0.5).v.x(), s * 0.25, 1e-12);
  EXPECT_NEAR(sample(m, m.duration()).v.x(), 1.0, 1e-12);
  // AND with v_des = (3,0,0) the same t_v needs |a_e| = 7.3 > a_max: capped at 6 with a
  // hold of 3 / 6 - 0.25 - 0.15 = 0.1 s
  const MotionPrimitive h = settle_primitive(Vector3d::Zero(), Vector3d::Zero(),
                                             Vector3d(3, 0, 0), 0.5, 6.0, 20.0);
  EXPECT_NEAR((h.a0 + h.jerk * h.t_v).x(), 6.0, 1e-12);
  EXPECT_NEAR(h.t_hold, 0.1, 1e-12);
  EXPECT_NEAR(h.t_settle, 0.3, 1e-12);
  EXPECT_NEAR(sample(h, h.duration()).v.x(), 3.0, 1e-12);
  EXPECT_NEAR(h.jerk.x(), 12.0, 1e-12);
  EXPECT_LE(settle_violation(h, 6.0, 20.0), 0.0);  // at the a_max bound, jerk 12 < 20
  EXPECT_GT(settle_violation(h, 6.0, 10.0), 0.0);  // jerk 12 > 10
}

TEST(PlannerPrimitive, SettleSegmentFromRestIsTheTimeOptimalSCurve) {
  // GIVEN rest, v_des = (3,0,0), waypoint on the x axis (d_trj = 0: the cost is eta1 T)
  // THEN the optimum is the jerk / hold / settle profile. With the default j_max 14:
  // jerk up to a_max in 6 / 14 = 3/7 s (1.5 * 3/7 = 9/7 m/s each ramp), hold
  // (3 - 18/7) / 6 = 1/14 s, settle 3/7 s: T = 13/14 s (the paper's single segment:
  // t_v = 1.0 s, then the end acceleration of 6 m/s^2 is dropped)
  PlannerParams params;
  ASSERT_TRUE(params.solver.settle_segment);
  ASSERT_EQ(params.j_max, 14.0);
  PrimitiveSolver solver(params);
  PrimitiveStart s;
  s.p = Vector3d(0, 0, 1.2);
  const auto sol = solver.solve(s, Vector3d(3, 0, 0), Vector3d(20, 0, 1.2));
  EXPECT_TRUE(sol.feasible);
  EXPECT_NEAR(sol.primitive.t_v, 3.0 / 7, 2e-3);
  EXPECT_NEAR(sol.primitive.t_hold, 1.0 / 14, 3e-3);
  EXPECT_NEAR(sol.primitive.t_settle, 3.0 / 7, 1e-3);
  EXPECT_NEAR(sol.primitive.duration(), 13.0 / 14, 3e-3);
  EXPECT_NEAR(sol.d_trj, 0.0, 1e-9);
  expect_settles_within_limits(sol.primitive, params);
}

TEST(PlannerPrimitive, SettleSegmentReversesAnOpposingFullAcceleration) {
  // GIVEN a vehicle at -1 m/s accelerating at -6 m/s^2 (a_max) along x, v_des = (2,0,0).
  // The paper's single segment has no feasible t_v: a_{n+1} = 2 dv / t_v - a_n =
  // 6 / t_v + 6 > a_max for every t_v (fallback).
  PrimitiveStart st;
  st.v = Vector3d(-1, 0, 0);
  st.a = Vector3d(-6, 0, 0);
  const Vector3d v_des(2, 0, 0), w_p(20, 0, 0);
  PlannerParams single = paper_params();
  PrimitiveSolver one(single);
  EXPECT_TRUE(one.solve(st, v_des, w_p).fallback);
  // THEN with the settle segment and j_max 20: the jerk phase turns -6 into +6 at j_max
  // in 0.6 s, r = 3 + 6 * 0.6 / 2 = 4.8, hold 4.8 / 6 - 0.3 - 0.15 = 0.35 s, settle
  // 0.3 s: T = 1.25 s (for a longer t_v, T = t_v + 0.65 grows)
  PlannerParams params;
  params.j_max = 20;
  PrimitiveSolver two(params);
  const auto sol = two.solve(st, v_des, w_p);
  EXPECT_FALSE(sol.fallback);
  EXPECT_TRUE(sol.feasible);
  EXPECT_NEAR(sol.primitive.t_v, 0.6, 3e-3);
  EXPECT_NEAR(sol.primitive.t_hold, 0.35, 3e-3);
  EXPECT_NEAR(sol.primitive.duration(), 1.25, 3e-3);
  expect_settles_within_limits(sol.primitive, params);
  // AND the closed-form smallest feasible t_v agrees
  EXPECT_NEAR(smallest_settle_t_v(st.v, st.a, v_des, params.a_max, params.j_max,
                                  params.solver.t_v_min, params.solver.t_v_max),
              0.6, 1e-3);
}

TEST(PlannerPrimitive, BoundaryOptimumIsNotAFallback) {
  // GIVEN velocity changes whose cheapest t_v is the smallest feasible one (the bound of
  // |a_{n+1}| or |J| active), which COBYLA approaches from the infeasible side
  PlannerParams params;
  PrimitiveSolver solver(params);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uv(-3, 3), ua(-5, 5);
  int feasible_starts = 0;
  for (int i = 0; i < 300; ++i) {
    PrimitiveStart st;
    st.p = Eigen::Vector3d(0, 0, 1.2);
    st.v = Eigen::Vector3d(uv(rng), uv(rng), 0) * (2.0 / 3.0);  // |v| < 2.9: no speed bound
    st.a = Eigen::Vector3d(ua(rng), ua(rng), 0);
    if (st.a.norm() > 5) st.a *= 5 / st.a.norm();  // within a_max (6)
    Eigen::Vector3d v_des(uv(rng), uv(rng), 0);
    if (v_des.norm() > 3) v_des *= 3 / v_des.norm();  // the planner asks at most v_max
    bool feasible = false;
    smallest_settle_t_v(st.v, st.a, v_des, params.a_max, params.j_max, params.solver.t_v_min,
                        params.solver.t_v_max, &feasible);
    if (!feasible) continue;
    ++feasible_starts;
    const auto sol = solver.solve(st, v_des, Eigen::Vector3d(20, 0, 1.2));
    EXPECT_TRUE(sol.feasible);
  }
  // THEN every solve with a feasible closed-form start ends in NLopt's answer (within
  // xtol of that boundary counts as the boundary), none in the fallback
  EXPECT_GT(feasible_starts, 200);
  EXPECT_EQ(solver.fallbacks(), 0u);
}
