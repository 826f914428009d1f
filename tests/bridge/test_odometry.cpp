// VehicleOdometry (+ VehicleLocalPosition acceleration) -> VehicleState.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dynavoid/bridge/frames.hpp"
#include "dynavoid/bridge/odometry.hpp"

using namespace dynavoid::bridge;
using Eigen::Vector3d;

namespace {
Px4Odometry level_north_odometry() {
  Px4Odometry o;
  o.timestamp = 2'600'000;
  o.timestamp_sample = 2'500'000;
  o.position = {1.0f, 2.0f, 3.0f};   // 1 m north, 2 m east, 3 m down
  o.q = {1.0f, 0.0f, 0.0f, 0.0f};    // nose north, level
  o.velocity = {4.0f, 5.0f, 6.0f};   // NED
  o.angular_velocity = {0.5f, 0.25f, 0.125f};  // FRD
  return o;
}
}  // namespace

TEST(BridgeOdometry, ConvertsEveryFieldToEnuFlu) {
  // GIVEN an odometry sample in NED/FRD and an acceleration sample 20 ms later
  const Px4Odometry o = level_north_odometry();
  Px4LocalAcceleration acc;
  acc.timestamp_sample = 2'520'000;
  acc.a = {0.5f, -1.0f, 2.0f};
  // WHEN converted with a clock offset of 10 s
  const OdometryResult r = to_vehicle_state(o, &acc, 10.0, 0.1);
  // THEN everything lands in E (ENU) and body FLU
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.state.stamp, 12.5);  // timestamp_sample, not timestamp
  EXPECT_EQ(r.state.p, Vector3d(2, 1, -3));
  EXPECT_EQ(r.state.v, Vector3d(5, 4, -6));
  EXPECT_EQ(r.state.a, Vector3d(-1, 0.5, -2));
  EXPECT_EQ(r.state.omega, Vector3d(0.5, -0.25, -0.125));
  EXPECT_NEAR(frames::yaw_of(r.state.q), std::numbers::pi / 2, 1e-7);  // facing north
}

TEST(BridgeOdometry, StaleOrMissingAccelerationIsZero) {
  const Px4Odometry o = level_north_odometry();
  Px4LocalAcceleration acc;
  acc.timestamp_sample = 2'700'000;  // 200 ms away
  acc.a = {1.0f, 1.0f, 1.0f};
  EXPECT_EQ(to_vehicle_state(o, &acc, 0, 0.1).state.a, Vector3d::Zero());
  EXPECT_EQ(to_vehicle_state(o, nullptr, 0, 0.1).state.a, Vector3d::Zero());
  acc.timestamp_sample = 2'500'000;
  acc.a = {kNaNf, 0.0f, 0.0f};
  EXPECT_EQ(to_vehicle_state(o, &acc, 0, 0.1).state.a, Vector3d::Zero());
}

TEST(BridgeOdometry, BodyFrameVelocityIsRotatedToEarth) {
  // GIVEN the vehicle faces east (NED yaw +90 deg) and moves 1 m/s forward in body FRD
  Px4Odometry o = level_north_odometry();
  const float h = static_cast<float>(std::sqrt(0.5));
  o.q = {h, 0.0f, 0.0f, h};
  o.velocity_frame = Px4Odometry::kVelocityFrameBodyFrd;
  o.velocity = {1.0f, 0.0f, 0.0f};
  const OdometryResult r = to_vehicle_state(o, nullptr, 0, 0.1);
  ASSERT_TRUE(r.ok());
  // THEN it moves east: ENU (1, 0, 0)
  EXPECT_NEAR(r.state.v.x(), 1.0, 1e-6);
  EXPECT_NEAR(r.state.v.y(), 0.0, 1e-6);
  EXPECT_NEAR(r.state.v.z(), 0.0, 1e-6);
}

TEST(BridgeOdometry, BadSamplesAreRejectedWithAReason) {
  Px4Odometry o = level_north_odometry();
  o.position[1] = kNaNf;
  EXPECT_EQ(to_vehicle_state(o, nullptr, 0, 0.1).reject, OdometryReject::kBadPosition);
  o = level_north_odometry();
  o.q = {kNaNf, 0, 0, 0};
  EXPECT_EQ(to_vehicle_state(o, nullptr, 0, 0.1).reject, OdometryReject::kBadAttitude);
  o.q = {0, 0, 0, 0};
  EXPECT_EQ(to_vehicle_state(o, nullptr, 0, 0.1).reject, OdometryReject::kBadAttitude);
  o = level_north_odometry();
  o.velocity[2] = INFINITY;
  EXPECT_EQ(to_vehicle_state(o, nullptr, 0, 0.1).reject, OdometryReject::kBadVelocity);
  o = level_north_odometry();
  o.pose_frame = 0;  // unknown
  EXPECT_EQ(to_vehicle_state(o, nullptr, 0, 0.1).reject, OdometryReject::kUnsupportedFrame);
  o = level_north_odometry();
  o.velocity_frame = 7;
  EXPECT_EQ(to_vehicle_state(o, nullptr, 0, 0.1).reject, OdometryReject::kUnsupportedFrame);
}

TEST(BridgeOdometry, NanBodyRatesBecomeZero) {
  Px4Odometry o = level_north_odometry();
  o.angular_velocity = {kNaNf, kNaNf, kNaNf};
  const OdometryResult r = to_vehicle_state(o, nullptr, 0, 0.1);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.state.omega, Vector3d::Zero());
}

TEST(BridgeOdometry, UnnormalisedQuaternionIsNormalised) {
  Px4Odometry o = level_north_odometry();
  o.q = {2.0f, 0.0f, 0.0f, 0.0f};
  const OdometryResult r = to_vehicle_state(o, nullptr, 0, 0.1);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.state.q.norm(), 1.0, 1e-12);
}
