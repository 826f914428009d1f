// ENU/FLU <-> NED/FRD conversions.
#include <cmath>

#include <gtest/gtest.h>

#include "dynavoid/sim/frames.hpp"

using namespace dynavoid::sim::frames;
using Eigen::Quaterniond;
using Eigen::Vector3d;

TEST(SimFrames, PositionsAndBodyVectors) {
  EXPECT_TRUE(enu_to_ned({1, 2, 3}).isApprox(Vector3d(2, 1, -3)));
  EXPECT_TRUE(ned_to_enu({2, 1, -3}).isApprox(Vector3d(1, 2, 3)));
  EXPECT_TRUE(flu_to_frd({1, 2, 3}).isApprox(Vector3d(1, -2, -3)));
  EXPECT_TRUE(frd_to_flu({1, -2, -3}).isApprox(Vector3d(1, 2, 3)));
}

TEST(SimFrames, YawConventions) {
  EXPECT_NEAR(yaw_enu_to_ned(0.0), M_PI / 2, 1e-12);        // facing east
  EXPECT_NEAR(yaw_enu_to_ned(M_PI / 2), 0.0, 1e-12);        // facing north
  EXPECT_NEAR(std::abs(yaw_enu_to_ned(-M_PI / 2)), M_PI, 1e-12);  // facing south
  EXPECT_NEAR(yaw_ned_to_enu(yaw_enu_to_ned(0.3)), 0.3, 1e-12);
}

TEST(SimFrames, QuaternionsMatchYawAndRotateVectorsConsistently) {
  // GIVEN a level vehicle facing north in ENU (yaw 90 deg)
  const Quaterniond north(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()));
  // THEN in NED/FRD it is the identity attitude
  EXPECT_TRUE(q_enu_flu_to_ned_frd(north).isApprox(Quaterniond::Identity(), 1e-12));
  // AND facing east (ENU identity) is NED yaw +90 deg about down
  const Quaterniond east = q_enu_flu_to_ned_frd(Quaterniond::Identity());
  EXPECT_TRUE(east.isApprox(Quaterniond(std::cos(M_PI / 4), 0, 0, std::sin(M_PI / 4)), 1e-12));
  // AND for an arbitrary attitude, rotating a body vector agrees in both conventions
  const Quaterniond q = Quaterniond(Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()));
  const Vector3d b_flu(0.3, -1.2, 2.0);
  const Vector3d w_enu = q * b_flu;
  const Vector3d w_ned = q_enu_flu_to_ned_frd(q) * flu_to_frd(b_flu);
  EXPECT_TRUE(w_ned.isApprox(enu_to_ned(w_enu), 1e-12));
  EXPECT_TRUE(q_ned_frd_to_enu_flu(q_enu_flu_to_ned_frd(q)).isApprox(q, 1e-12) ||
              q_ned_frd_to_enu_flu(q_enu_flu_to_ned_frd(q)).coeffs().isApprox(-q.coeffs(), 1e-12));
}
