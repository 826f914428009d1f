// Latency compensation (eq. 9, 10) and lag estimate (eq. 16-18), hand-computed.
#include <gtest/gtest.h>

#include <cmath>

#include "dynavoid/planner/kinematics.hpp"

using namespace dynavoid::planner;
using Eigen::Vector3d;

TEST(PlannerKinematics, PositionCompensationEq9) {
  // p + tau v + tau^2/2 a with tau = 0.1: (1,2,3) + 0.1 (2,0,0) + 0.005 (0,4,0)
  const Vector3d p = compensate_position(Vector3d(1, 2, 3), Vector3d(2, 0, 0), Vector3d(0, 4, 0), 0.1);
  EXPECT_NEAR(p.x(), 1.2, 1e-12);
  EXPECT_NEAR(p.y(), 2.02, 1e-12);
  EXPECT_NEAR(p.z(), 3.0, 1e-12);
}

TEST(PlannerKinematics, ObstaclePredictionEq10) {
  const Vector3d p = predict_obstacle(Vector3d(5, 0, 1), Vector3d(0, -2, 0), 0.25);
  EXPECT_NEAR(p.y(), -0.5, 1e-12);
  EXPECT_NEAR(p.x(), 5.0, 1e-12);
}

TEST(PlannerKinematics, LagTimeEq16FromRest) {
  // GIVEN rest, v_des = (2,0,0), J_max = 20: 20 t^2 = 2*2 -> t = sqrt(0.2)
  const double t = lag_time_eq16(Vector3d::Zero(), Vector3d::Zero(), Vector3d(2, 0, 0), 20);
  EXPECT_NEAR(t, std::sqrt(0.2), 1e-12);
  // AND eq. 17: J = 20, d_uav = J t^3 / 6
  const Vector3d J = jerk_for(Vector3d::Zero(), Vector3d::Zero(), Vector3d(2, 0, 0), t);
  EXPECT_NEAR(J.x(), 20.0, 1e-9);
  const Vector3d d = displacement_eq17(Vector3d::Zero(), Vector3d::Zero(), J, t);
  EXPECT_NEAR(d.x(), 20.0 * std::pow(0.2, 1.5) / 6.0, 1e-12);  // 0.298142
  EXPECT_NEAR(d.x(), 0.298142, 1e-6);
}

TEST(PlannerKinematics, LagTimeEq16WithAcceleration) {
  // GIVEN v_n = (1,0,0), a_n = (2,0,0), v_des = (3,1,0), J_max = 10.
  // Axis x: |2 (2 - 2t)| = 10 t^2 -> 10 t^2 + 4 t - 4 = 0 -> t = (-4 + sqrt(176)) / 20.
  // Axis y there: 2 * 1 / t^2 = 9.317 <= 10, so this is where ||.||_inf first hits J_max
  // (the y root sqrt(0.2) = 0.447 has x at 11.06 > 10).
  const Vector3d v(1, 0, 0), a(2, 0, 0), vd(3, 1, 0);
  const double t_hand = (-4 + std::sqrt(176.0)) / 20.0;  // 0.463325
  const double t = lag_time_eq16(v, a, vd, 10);
  EXPECT_NEAR(t, t_hand, 1e-12);
  // Eq. 17 by hand: J = 2 ((2,1,0) - (2,0,0) t) / t^2
  const Vector3d J_hand(2 * (2 - 2 * t_hand) / (t_hand * t_hand), 2 / (t_hand * t_hand), 0);
  const Vector3d J = jerk_for(v, a, vd, t);
  EXPECT_NEAR(J.x(), 10.0, 1e-9);
  EXPECT_NEAR((J - J_hand).norm(), 0, 1e-9);
  const double t3 = t_hand * t_hand * t_hand;
  const Vector3d d = displacement_eq17(v, a, J, t);
  EXPECT_NEAR(d.x(), t_hand + t_hand * t_hand + 10.0 * t3 / 6.0, 1e-9);  // 0.843765
  EXPECT_NEAR(d.x(), 0.843765, 1e-5);
  EXPECT_NEAR(d.y(), J_hand.y() * t3 / 6.0, 1e-9);                     // 0.154443
  // Eq. 18
  EXPECT_NEAR(displacement_eq18(Vector3d(0, 2, 0), t).y(), 2 * t_hand, 1e-12);
}

TEST(PlannerKinematics, AccelBoundClosedForm) {
  // From rest to (3,0,0): |2*3/t| <= 6 -> t >= 1
  EXPECT_NEAR(min_t_for_accel(Vector3d::Zero(), Vector3d::Zero(), Vector3d(3, 0, 0), 6), 1.0, 1e-12);
  // Smallest feasible t with j_max = 20: max(1, sqrt(6/20)) = 1
  bool ok = false;
  const double t = smallest_feasible_t_v(Vector3d::Zero(), Vector3d::Zero(), Vector3d(3, 0, 0),
                                         6, 20, 0.02, 5, &ok);
  EXPECT_TRUE(ok);
  EXPECT_NEAR(t, 1.0, 1e-6);
  // Jerk-limited: (0.3,0,0) with a_max 6, j_max 1 -> 2*0.3/t^2 <= 1 -> t >= sqrt(0.6)
  const double tj = smallest_feasible_t_v(Vector3d::Zero(), Vector3d::Zero(), Vector3d(0.3, 0, 0),
                                          6, 1, 0.02, 5, &ok);
  EXPECT_TRUE(ok);
  EXPECT_NEAR(tj, std::sqrt(0.6), 1e-6);
}
