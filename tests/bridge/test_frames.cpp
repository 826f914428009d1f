// Frame conversions against hand-computed cases (components/bridge/frames.hpp).
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "dynavoid/bridge/frames.hpp"

using namespace dynavoid::bridge::frames;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {
constexpr double kPi = std::numbers::pi;
void expect_vec_near(const Vector3d& a, const Vector3d& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}
// Same rotation (q and -q are the same rotation).
void expect_same_rotation(const Quaterniond& a, const Quaterniond& b, double tol = 1e-12) {
  EXPECT_NEAR(std::abs(a.dot(b)), 1.0, tol) << a.coeffs().transpose() << " vs " << b.coeffs().transpose();
}
}  // namespace

TEST(BridgeFrames, NedToEnuSwapsXYAndNegatesZ) {
  // GIVEN 1 m north, 2 m east, 3 m down  THEN  ENU is 2 m east, 1 m north, -3 m up
  EXPECT_EQ(ned_to_enu(Vector3d(1, 2, 3)), Vector3d(2, 1, -3));
  EXPECT_EQ(enu_to_ned(Vector3d(2, 1, -3)), Vector3d(1, 2, 3));
}

TEST(BridgeFrames, FrdToFluNegatesYAndZ) {
  EXPECT_EQ(frd_to_flu(Vector3d(1, 2, 3)), Vector3d(1, -2, -3));
  EXPECT_EQ(flu_to_frd(Vector3d(1, -2, -3)), Vector3d(1, 2, 3));
}

TEST(BridgeFrames, VectorRoundTripsAreExact) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d v(u(rng), u(rng), u(rng));
    EXPECT_EQ(enu_to_ned(ned_to_enu(v)), v);
    EXPECT_EQ(ned_to_enu(enu_to_ned(v)), v);
    EXPECT_EQ(flu_to_frd(frd_to_flu(v)), v);
  }
}

TEST(BridgeFrames, LevelFacingNorthIsYawNinetyInEnu) {
  // GIVEN PX4 identity attitude (body FRD aligned with NED: nose north, level)
  const Quaterniond q = q_ned_frd_to_enu_flu(Quaterniond::Identity());
  // THEN dynavoid's quaternion is +90 deg about +z: (cos45, 0, 0, sin45)
  expect_same_rotation(q, Quaterniond(std::sqrt(0.5), 0, 0, std::sqrt(0.5)));
  // AND the nose (FLU x) points north = ENU +y, the left wing (FLU y) points west = ENU -x
  expect_vec_near(q * Vector3d::UnitX(), Vector3d(0, 1, 0));
  expect_vec_near(q * Vector3d::UnitY(), Vector3d(-1, 0, 0));
  EXPECT_NEAR(yaw_of(q), kPi / 2, 1e-12);
}

TEST(BridgeFrames, FacingEastInNedIsIdentityInEnu) {
  // GIVEN PX4 yaw +90 deg (nose east): q = (cos45, 0, 0, sin45)
  const Quaterniond q_ned(std::sqrt(0.5), 0, 0, std::sqrt(0.5));
  // THEN in ENU/FLU this is the identity (nose along +x = east, level)
  expect_same_rotation(q_ned_frd_to_enu_flu(q_ned), Quaterniond::Identity());
  expect_same_rotation(q_enu_flu_to_ned_frd(Quaterniond::Identity()), q_ned);
}

TEST(BridgeFrames, RollRightWingDownKeepsItsSense) {
  // GIVEN nose north and roll +30 deg about FRD x (right wing down)
  const double r = 30.0 * kPi / 180.0;
  const Quaterniond q_ned(std::cos(r / 2), std::sin(r / 2), 0, 0);
  const Quaterniond q = q_ned_frd_to_enu_flu(q_ned);
  // THEN the left wing (FLU +y) points west and up by 30 deg: (-cos30, 0, sin30)
  expect_vec_near(q * Vector3d::UnitY(), Vector3d(-std::cos(r), 0, std::sin(r)));
  // AND the nose still points north
  expect_vec_near(q * Vector3d::UnitX(), Vector3d(0, 1, 0));
}

TEST(BridgeFrames, QuaternionMapsVectorsConsistently) {
  // For any attitude: rotating a body vector then converting == converting then rotating.
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Quaterniond q_ned = Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Vector3d v_frd(n(rng), n(rng), n(rng));
    const Quaterniond q_enu = q_ned_frd_to_enu_flu(q_ned);
    expect_vec_near(q_enu * frd_to_flu(v_frd), ned_to_enu(q_ned * v_frd), 1e-12);
    expect_same_rotation(q_enu_flu_to_ned_frd(q_enu), q_ned, 1e-14);
  }
}

TEST(BridgeFrames, YawConversions) {
  EXPECT_DOUBLE_EQ(yaw_enu_to_ned(0.0), kPi / 2);        // east
  EXPECT_DOUBLE_EQ(yaw_enu_to_ned(kPi / 2), 0.0);        // north
  EXPECT_DOUBLE_EQ(yaw_enu_to_ned(kPi), -kPi / 2);       // west
  EXPECT_DOUBLE_EQ(yaw_enu_to_ned(-kPi / 2), -kPi);      // south (wrapped to [-pi, pi))
  EXPECT_DOUBLE_EQ(yaw_ned_to_enu(0.0), kPi / 2);        // north
  EXPECT_DOUBLE_EQ(yaw_ned_to_enu(kPi / 2), 0.0);        // east
  for (double y = -3.0; y < 3.0; y += 0.25) EXPECT_NEAR(yaw_ned_to_enu(yaw_enu_to_ned(y)), y, 1e-15);
}

TEST(BridgeFrames, WrapPi) {
  EXPECT_DOUBLE_EQ(wrap_pi(0.5), 0.5);
  EXPECT_NEAR(wrap_pi(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_pi(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_pi(kPi), -kPi, 1e-15);
  EXPECT_NEAR(wrap_pi(7 * kPi + 0.1), -kPi + 0.1, 1e-12);
}

TEST(BridgeFrames, NanQuaternionStaysNan) {
  const Quaterniond q(std::nan(""), 0, 0, 0);
  EXPECT_FALSE(q_ned_frd_to_enu_flu(q).coeffs().allFinite());
}
