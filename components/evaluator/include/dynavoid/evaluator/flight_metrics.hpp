// Flight figures of the paper's Table "Dynamic Planning Comparison":
// a_mean (m/s^2), v_mean (m/s), l_traj (m, per one-way flight).
#pragma once

#include <optional>
#include <vector>

#include "dynavoid/evaluator/records.hpp"

namespace dynavoid::evaluator {

struct FlightSummary {
  /// Time-weighted mean of |a| over the flight window: (1/T) * integral |a| dt,
  /// trapezoidal rule over consecutive samples. null when T == 0.
  std::optional<double> a_mean;
  /// Time-weighted mean of |v| over the flight window, same rule.
  std::optional<double> v_mean;
  /// Path length from the window start to the last waypoint reached, divided by the
  /// number of waypoints reached (= one-way legs flown). null when none was reached.
  std::optional<double> l_traj_m;
  double path_length_m = 0;     ///< sum of |p_{i+1} - p_i| over the whole window
  double flight_time_s = 0;     ///< T: integrated time (gaps excluded)
  int legs = 0;                 ///< one-way legs flown (= waypoints reached)
  long gaps = 0;                ///< intervals longer than max_sample_gap_s, not integrated
  long skipped_samples = 0;     ///< NaN or non-increasing time, never stored
};

/// Collects trajectory samples (in time order) and integrates them over the flight.
class FlightMetrics {
 public:
  explicit FlightMetrics(double max_sample_gap_s = 0.5) : max_gap_s_(max_sample_gap_s) {}

  /// Stores a sample; NaN or a time not after the previous sample's is counted and skipped.
  void add_sample(const TrajectorySample& s);

  /// The figures over [start, end] (defaults: first / last sample). An interval counts
  /// when both its ends lie inside the window. `reached` = waypoint events (any order).
  FlightSummary compute(std::optional<TimeS> start, std::optional<TimeS> end,
                        const std::vector<WaypointEvent>& reached) const;

  const std::vector<TrajectorySample>& samples() const { return samples_; }

 private:
  double max_gap_s_;
  std::vector<TrajectorySample> samples_;
  long skipped_ = 0;
};

}  // namespace dynavoid::evaluator
