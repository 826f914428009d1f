// Primitive sampling against the kinematic formulas (hand-computed), yaw modes, braking.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dynavoid/bridge/setpoint.hpp"

using namespace dynavoid;
using namespace dynavoid::bridge;
using Eigen::Vector3d;

namespace {
constexpr double kPi = std::numbers::pi;
MotionPrimitive test_primitive() {
  MotionPrimitive m;
  m.t0 = 10.0;
  m.p0 = Vector3d(1, 2, 3);
  m.v0 = Vector3d(1, 0, 0);
  m.a0 = Vector3d(0, 0.5, 0);
  m.jerk = Vector3d(0.2, 0, -0.1);
  m.t_v = 2.0;
  m.yaw = std::nan("");
  return m;
}
void expect_arr(const std::array<float, 3>& a, double x, double y, double z, double tol = 2e-6) {
  EXPECT_NEAR(a[0], x, tol);
  EXPECT_NEAR(a[1], y, tol);
  EXPECT_NEAR(a[2], z, tol);
}
bool all_nan(const std::array<float, 3>& a) {
  return std::isnan(a[0]) && std::isnan(a[1]) && std::isnan(a[2]);
}
}  // namespace

TEST(BridgeSetpoint, JerkPhaseSampledAtNowPlusTct) {
  // GIVEN the primitive above and t_ct = 0.01 s
  BridgeParams p;
  p.t_ct = 0.01;
  SetpointGenerator gen(p);
  gen.reset(0.0, 11.0);
  // WHEN tracked at now = 11 s (tau = now + t_ct - t0 = 1.01 s)
  const Px4TrajectorySetpoint& sp = gen.track(test_primitive(), 11.0, 0.0);
  // THEN p = p0 + v0 tau + a0 tau^2/2 + j tau^3/6 etc. (ENU), sent as NED (y, x, -z):
  //   p_E = (2.044343367, 2.255025, 2.9828283167), v_E = (1.10201, 0.505, -0.051005),
  //   a_E = (0.202, 0.5, -0.101), j_E = (0.2, 0, -0.1)
  EXPECT_EQ(sp.timestamp, 11'000'000u);
  expect_arr(sp.position, 2.255025, 2.044343367, -2.9828283167);
  expect_arr(sp.velocity, 0.505, 1.10201, 0.051005);
  expect_arr(sp.acceleration, 0.5, 0.202, 0.101);
  expect_arr(sp.jerk, 0.0, 0.2, 0.1);
}

TEST(BridgeSetpoint, AfterTvConstantVelocityNoAcceleration) {
  BridgeParams p;
  p.t_ct = 0.01;
  SetpointGenerator gen(p);
  gen.reset(0.0, 12.0);
  // WHEN now = 12 s: tau = 2.01 s > t_v = 2 s: state at t_v, then 0.01 s at v(t_v)
  //   p(t_v) = (3.2666667, 3, 2.8666667), v(t_v) = (1.4, 1.0, -0.2)
  const Px4TrajectorySetpoint& sp = gen.track(test_primitive(), 12.0, 0.0);
  expect_arr(sp.position, 3.01, 3.2806667, -2.8646667);
  expect_arr(sp.velocity, 1.0, 1.4, 0.2);
  expect_arr(sp.acceleration, 0, 0, 0);
  expect_arr(sp.jerk, 0, 0, 0);
}

TEST(BridgeSetpoint, HoldAndSettleSegmentsSampled) {
  // GIVEN the planner's settle primitive from rest to 3 m/s along E x: jerk 20 for
  // 0.3 s (a = 6), hold at 6 m/s^2 for 0.2 s, settle at jerk -20 for 0.3 s
  MotionPrimitive m;
  m.t0 = 10.0;
  m.jerk = Vector3d(20, 0, 0);
  m.t_v = 0.3;
  m.t_hold = 0.2;
  m.settle_jerk = Vector3d(-20, 0, 0);
  m.t_settle = 0.3;
  m.v_des = Vector3d(3, 0, 0);
  m.yaw = std::nan("");
  BridgeParams p;
  p.t_ct = 0.01;
  SetpointGenerator gen(p);
  gen.reset(0.0, 10.0);
  // WHEN tracked at now = 10.39 (tau = 0.4 s, 0.1 s into the hold): after the jerk
  //   phase p = 20 0.3^3 / 6 = 0.09, v = 0.9; then p += 0.9 0.1 + 3 0.01 = 0.21, v = 1.5
  const Px4TrajectorySetpoint& a = gen.track(m, 10.39, 0.0);
  expect_arr(a.position, 0, 0.21, 0, 1e-6);
  expect_arr(a.velocity, 0, 1.5, 0, 1e-6);
  expect_arr(a.acceleration, 0, 6, 0, 1e-6);
  expect_arr(a.jerk, 0, 0, 0);
  // AND at tau = 0.65 (0.15 s into the settle): after the hold p = 0.09 + 0.18 + 0.12 =
  //   0.39, v = 2.1; then p += 2.1 0.15 + 3 0.0225 - 20 0.003375 / 6 = 0.37125, v = 2.775
  const Px4TrajectorySetpoint& b = gen.track(m, 10.64, 0.0);
  expect_arr(b.position, 0, 0.76125, 0, 1e-6);
  expect_arr(b.velocity, 0, 2.775, 0, 1e-6);
  expect_arr(b.acceleration, 0, 3, 0, 1e-6);
  expect_arr(b.jerk, 0, -20, 0);
  // AND after the settle (tau = 1.0): v_des, no acceleration; p(0.8) = 0.39 + 0.63 +
  //   0.27 - 0.09 = 1.2, then 0.2 s at 3 m/s
  const Px4TrajectorySetpoint& c = gen.track(m, 10.99, 0.0);
  expect_arr(c.position, 0, 1.8, 0, 1e-6);
  expect_arr(c.velocity, 0, 3, 0, 1e-6);
  expect_arr(c.acceleration, 0, 0, 0);
  expect_arr(c.jerk, 0, 0, 0);
}

TEST(BridgeSetpoint, BeforeT0HoldsTheStartState) {
  BridgeParams p;
  p.t_ct = 0.01;
  SetpointGenerator gen(p);
  gen.reset(0.0, 9.0);
  const Px4TrajectorySetpoint& sp = gen.track(test_primitive(), 9.0, 0.0);
  expect_arr(sp.position, 2, 1, -3);
  expect_arr(sp.velocity, 0, 1, 0);
}

TEST(BridgeSetpoint, TimestampUsesTheClockOffset) {
  BridgeParams p;
  SetpointGenerator gen(p);
  gen.reset(0.0, 100.0);
  EXPECT_EQ(gen.hold(Vector3d::Zero(), 100.5, 100.0).timestamp, 500'000u);
}

TEST(BridgeSetpoint, VelocityModeTurnsTowardMotionAtMaxYawRate) {
  // GIVEN yaw 0 (east), a primitive flying north at 2 m/s, max_yaw_rate 1 rad/s
  BridgeParams p;
  p.yaw_mode = YawMode::kVelocity;
  p.max_yaw_rate = 1.0;
  SetpointGenerator gen(p);
  gen.reset(0.0, 10.0);
  MotionPrimitive m;
  m.t0 = 10.0;
  m.v0 = Vector3d(0, 2, 0);
  m.v_des = m.v0;
  m.yaw = std::nan("");
  // WHEN 0.1 s passes
  const Px4TrajectorySetpoint& sp = gen.track(m, 10.1, 0.0);
  // THEN yaw moved 0.1 rad toward north: ENU 0.1 -> NED pi/2 - 0.1, turning left (NED rate -1)
  EXPECT_NEAR(gen.yaw(), 0.1, 1e-12);
  EXPECT_NEAR(sp.yaw, kPi / 2 - 0.1, 1e-6);
  EXPECT_NEAR(sp.yawspeed, -1.0, 1e-6);
  // AND after 2 s more it faces north (NED yaw 0) and stops turning
  for (int i = 2; i <= 21; ++i) gen.track(m, 10.0 + 0.1 * i, 0.0);
  EXPECT_NEAR(gen.yaw(), kPi / 2, 1e-12);
  EXPECT_NEAR(gen.last().yaw, 0.0, 1e-6);
  EXPECT_NEAR(gen.last().yawspeed, 0.0, 1e-6);
}

TEST(BridgeSetpoint, VelocityModeHoldsYawWhenSlow) {
  BridgeParams p;
  p.yaw_velocity_threshold = 0.5;
  SetpointGenerator gen(p);
  gen.reset(0.3, 0.0);
  MotionPrimitive m;
  m.v0 = Vector3d(0, 0.3, 0);  // slower than the threshold
  m.yaw = std::nan("");
  gen.track(m, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(gen.yaw(), 0.3);
}

TEST(BridgeSetpoint, PrimitiveYawTakesPrecedenceInVelocityMode) {
  BridgeParams p;
  p.max_yaw_rate = 10.0;
  SetpointGenerator gen(p);
  gen.reset(0.0, 0.0);
  MotionPrimitive m;
  m.v0 = Vector3d(0, 2, 0);
  m.yaw = -0.5;
  gen.track(m, 0.1, 0.0);
  EXPECT_NEAR(gen.yaw(), -0.5, 1e-12);
}

TEST(BridgeSetpoint, FixedModeHoldsInitialYawOrTheConfiguredOne) {
  MotionPrimitive m;
  m.v0 = Vector3d(0, 3, 0);
  m.yaw = std::nan("");
  BridgeParams p;
  p.yaw_mode = YawMode::kFixed;
  {
    SetpointGenerator gen(p);  // yaw_fixed NaN: keep the yaw of reset()
    gen.reset(-1.0, 0.0);
    gen.track(m, 0.5, 0.0);
    EXPECT_DOUBLE_EQ(gen.yaw(), -1.0);
  }
  p.yaw_fixed = 1.0;
  p.max_yaw_rate = 0.5;
  SetpointGenerator gen(p);
  gen.reset(0.0, 0.0);
  for (int i = 1; i <= 10; ++i) gen.track(m, 0.1 * i, 0.0);
  EXPECT_NEAR(gen.yaw(), 0.5, 1e-12);  // 1 s at 0.5 rad/s toward 1.0
  for (int i = 11; i <= 30; ++i) gen.track(m, 0.1 * i, 0.0);
  EXPECT_NEAR(gen.yaw(), 1.0, 1e-12);  // reached, no overshoot
}

TEST(BridgeSetpoint, YawTurnsTheShortWayAcrossPi) {
  BridgeParams p;
  p.max_yaw_rate = 1.0;
  p.yaw_mode = YawMode::kFixed;
  p.yaw_fixed = -3.0;
  SetpointGenerator gen(p);
  gen.reset(3.0, 0.0);
  gen.track(MotionPrimitive{}, 0.1, 0.0);
  // from 3.0 to -3.0 the short way is +0.283 rad through pi: one step of +0.1
  EXPECT_NEAR(gen.yaw(), 3.1, 1e-12);
}

TEST(BridgeSetpoint, HoldSetsPositionAndZeroVelocity) {
  BridgeParams p;
  SetpointGenerator gen(p);
  gen.reset(0.0, 0.0);
  const Px4TrajectorySetpoint& sp = gen.hold(Vector3d(1, 2, 3), 0.02, 0.0);
  expect_arr(sp.position, 2, 1, -3, 0);
  expect_arr(sp.velocity, 0, 0, 0, 0);
  EXPECT_TRUE(all_nan(sp.acceleration));
}

TEST(BridgeSetpoint, BrakeRampsVelocityToZeroAtAmax) {
  // GIVEN 3 m/s east and a_max 6 m/s^2: the ramp lasts 0.5 s
  BridgeParams p;
  p.a_max = 6.0;
  SetpointGenerator gen(p);
  gen.reset(0.0, 0.0);
  gen.start_brake(Vector3d(3, 0, 0), 0.0);
  EXPECT_TRUE(gen.braking(0.25));
  // WHEN half-way THEN v = 1.5 m/s east (NED (0, 1.5, 0)), a = -6 m/s^2, position free
  const Px4TrajectorySetpoint& sp = gen.brake(0.25, 0.0);
  expect_arr(sp.velocity, 0, 1.5, 0);
  expect_arr(sp.acceleration, 0, -6, 0);
  EXPECT_TRUE(all_nan(sp.position));
  // AND after 0.5 s velocity is 0 and the ramp is over
  EXPECT_FALSE(gen.braking(0.6));
  expect_arr(gen.brake(0.6, 0.0).velocity, 0, 0, 0, 0);
}
