// PX4 microseconds <-> dynavoid seconds, and the clock-offset estimator.
#include <cmath>

#include <gtest/gtest.h>

#include "dynavoid/bridge/px4_time.hpp"

using namespace dynavoid::bridge;

TEST(BridgeTime, MicrosecondsToSeconds) {
  EXPECT_DOUBLE_EQ(px4_us_to_time(1'500'000), 1.5);
  EXPECT_DOUBLE_EQ(px4_us_to_time(1'500'000, 100.0), 101.5);
  EXPECT_DOUBLE_EQ(px4_us_to_time(0), 0.0);
}

TEST(BridgeTime, SecondsToMicroseconds) {
  EXPECT_EQ(time_to_px4_us(1.5), 1'500'000u);
  EXPECT_EQ(time_to_px4_us(10.0, 2.0), 8'000'000u);
  EXPECT_EQ(time_to_px4_us(0.0000014), 1u);  // rounds to nearest
  EXPECT_EQ(time_to_px4_us(-1.0), 0u);       // before PX4's epoch
  EXPECT_EQ(time_to_px4_us(std::nan("")), 0u);
}

TEST(BridgeTime, MicrosecondRoundTripIsExact) {
  for (std::uint64_t us : {0ull, 1ull, 999'999ull, 123'456'789ull, 86'400'000'000ull, 3'000'000'000'123ull})
    EXPECT_EQ(time_to_px4_us(px4_us_to_time(us, 1.7e9), 1.7e9), us) << us;
}

TEST(BridgeTime, OffsetEstimatorFollowsTheSmallestDelay) {
  // GIVEN PX4 clock = dynavoid clock - 100 s and transport delays 5, 1, 3 ms
  Px4ClockOffset est(0.0);
  EXPECT_FALSE(est.valid());
  est.observe(1'000'000, 100.0 + 1.0 + 0.005);
  est.observe(1'100'000, 100.0 + 1.1 + 0.001);
  est.observe(1'200'000, 100.0 + 1.2 + 0.003);
  // THEN the offset is the one of the fastest sample: 100.001 s
  EXPECT_TRUE(est.valid());
  EXPECT_NEAR(est.offset(), 100.001, 1e-9);
}

TEST(BridgeTime, OffsetEstimatorForgetsSlowly) {
  // GIVEN an early sample with a (wrong) small offset, then samples 1 ms higher
  Px4ClockOffset est(1e-3);  // rises by 1 ms per second
  est.observe(0, 10.000);
  for (int i = 1; i <= 3; ++i) est.observe(static_cast<std::uint64_t>(i) * 1'000'000, 10.001 + i);
  // THEN after 3 s it rose by 1 ms (clamped by the bound 10.001) and not more
  EXPECT_NEAR(est.offset(), 10.001, 1e-9);
}
