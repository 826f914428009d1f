#include <gtest/gtest.h>

#include "dynavoid/evaluator/flight_metrics.hpp"

using namespace dynavoid::evaluator;

namespace {
// Hand-made mission along +x, sampled every 10 ms:
//  hover    t in [-1, 0): at rest at x = 0, with a bogus |a| = 5 (must not count);
//  leg 1    t in [0, 2]:  a = +2, v = 2t, x = t^2             -> waypoint at x = 4, t = 2
//  leg 2    t in (2, 4]:  a = -2, v = 4 - 2(t-2), x = 4 + 4(t-2) - (t-2)^2 -> x = 8, v = 0
// Hand values over [0, 4]: |a| = 2 throughout -> a_mean = 2; integral of v = 8 -> v_mean = 2;
// path 8 m over 2 legs -> l_traj = 4 m.
FlightMetrics two_legs() {
  FlightMetrics f(0.5);
  for (int k = -100; k <= 400; ++k) {
    const double t = k * 0.01;
    TrajectorySample s;
    s.t = t;
    if (t < 0) {
      s.a = {5, 0, 0};
    } else if (t <= 2) {
      s.p = {t * t, 0, 1.2};
      s.v = {2 * t, 0, 0};
      s.a = {2, 0, 0};
    } else {
      const double u = t - 2;
      s.p = {4 + 4 * u - u * u, 0, 1.2};
      s.v = {4 - 2 * u, 0, 0};
      s.a = {-2, 0, 0};
    }
    f.add_sample(s);
  }
  return f;
}
}  // namespace

TEST(EvaluatorFlight, ConstantAccelerationLegsGiveHandComputedFigures) {
  // GIVEN the two-leg mission, flight window from mission start (t = 0)
  const FlightMetrics f = two_legs();
  // WHEN computed with both waypoints reached
  const auto s = f.compute(0.0, std::nullopt, {{2.0, 0}, {4.0, 1}});
  // THEN
  ASSERT_TRUE(s.a_mean && s.v_mean && s.l_traj_m);
  EXPECT_NEAR(*s.a_mean, 2.0, 1e-9);
  EXPECT_NEAR(*s.v_mean, 2.0, 1e-9);  // trapezoid is exact for piecewise-linear v
  EXPECT_NEAR(*s.l_traj_m, 4.0, 1e-9);
  EXPECT_NEAR(s.path_length_m, 8.0, 1e-9);
  EXPECT_NEAR(s.flight_time_s, 4.0, 1e-9);
  EXPECT_EQ(s.legs, 2);
}

TEST(EvaluatorFlight, WithoutMissionStartTheHoverCounts) {
  // |a| = 5 for 1 s then 2 for 4 s; the interval [-0.01, 0] averages 3.5:
  // integral = 0.99 * 5 + 0.01 * 3.5 + 4 * 2 = 12.985 over 5 s
  const auto s = two_legs().compute(std::nullopt, std::nullopt, {{2.0, 0}, {4.0, 1}});
  EXPECT_NEAR(*s.a_mean, 12.985 / 5.0, 1e-9);
}

TEST(EvaluatorFlight, PartialLastLegIsNotALeg) {
  // GIVEN the mission continues back towards x = 6 (2 m) without reaching the next waypoint
  FlightMetrics f = two_legs();
  for (int k = 1; k <= 100; ++k) {
    const double t = 4 + k * 0.01;
    f.add_sample({t, {8 - 2 * (t - 4), 0, 1.2}, {-2, 0, 0}, {0, 0, 0}});
  }
  const auto s = f.compute(0.0, std::nullopt, {{2.0, 0}, {4.0, 1}});
  // THEN l_traj still counts the two legs flown, the total path includes the partial one
  EXPECT_NEAR(*s.l_traj_m, 4.0, 1e-9);
  EXPECT_NEAR(s.path_length_m, 10.0, 1e-9);
}

TEST(EvaluatorFlight, NoWaypointMeansNullLtraj) {
  const auto s = two_legs().compute(0.0, std::nullopt, {});
  EXPECT_FALSE(s.l_traj_m.has_value());
  EXPECT_TRUE(s.v_mean.has_value());
}

TEST(EvaluatorFlight, BadSamplesAndGapsAreSkipped) {
  FlightMetrics f(0.5);
  f.add_sample({0.0, {0, 0, 0}, {1, 0, 0}, {0, 0, 0}});
  f.add_sample({0.0, {0, 0, 0}, {1, 0, 0}, {0, 0, 0}});            // same time
  f.add_sample({0.1, {std::nan(""), 0, 0}, {1, 0, 0}, {0, 0, 0}}); // NaN
  f.add_sample({1.0, {1, 0, 0}, {1, 0, 0}, {0, 0, 0}});            // 1 s gap
  f.add_sample({1.1, {1.1, 0, 0}, {3, 0, 0}, {0, 0, 0}});
  const auto s = f.compute(std::nullopt, std::nullopt, {});
  EXPECT_EQ(s.skipped_samples, 2);
  EXPECT_EQ(s.gaps, 1);
  EXPECT_NEAR(s.flight_time_s, 0.1, 1e-12);
  EXPECT_NEAR(*s.v_mean, 2.0, 1e-9);          // only [1.0, 1.1]: (1 + 3) / 2
  EXPECT_NEAR(s.path_length_m, 1.1, 1e-12);   // the path still counts across the gap
  EXPECT_TRUE(FlightMetrics().compute(std::nullopt, std::nullopt, {}).a_mean == std::nullopt);
}
