// The figures of a run (DESIGN.md 7) and their writers: report.json, report.md.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "dynavoid/evaluator/clear_mot.hpp"
#include "dynavoid/evaluator/flight_metrics.hpp"
#include "dynavoid/evaluator/records.hpp"

namespace dynavoid::evaluator {

/// Every figure of report.json. std::nullopt is written as null: a figure the run
/// cannot have (perception in an oracle run, a percentile with no samples, MOTA
/// without targets...).
struct Report {
  std::string scenario;
  bool completed = false;
  double sim_time_s = 0;
  int collisions = 0;
  std::optional<double> min_clearance_m;
  int waypoints_reached = 0;
  FlightSummary flight;                   ///< a_mean, v_mean, l_traj_m and details
  bool perception_available = false;      ///< false in an oracle run: perception = nulls
  MotTotals perception;                   ///< CLEAR MOT sums (figures via its methods)
  /// Timing percentiles, key "<stage>_p50" / "<stage>_p99" (ms). Always holds the
  /// keys of DESIGN.md 7 (null without samples) plus both for every stage seen.
  std::map<std::string, std::optional<double>> timing_ms;
  std::map<std::string, long> timing_counts;  ///< samples per stage
  std::map<std::string, ProcessStats> processes;
  // Added keys (DESIGN.md 7 allows additions):
  std::optional<double> min_clearance_aabb_m;  ///< computed: centre to obstacle AABB - r_uav
  std::map<std::string, long> input_errors;    ///< bad or unusable records, by kind
};

/// report.json text: exactly the keys of DESIGN.md 7 in that order, plus the added
/// ones ("flight", "perception.counts", "timing_counts", "min_clearance_aabb_m",
/// "input_errors").
std::string to_json_string(const Report& r, int indent = 2);

/// report.md: one markdown table per group, the paper's number beside each figure
/// it reports (Tables "Obstacle State Estimation Comparison", "Dynamic Planning
/// Comparison", and f_n/f_p/f_m of its section 5).
std::string to_markdown(const Report& r);

/// The paper's numbers used in report.md.
struct PaperFigures {
  static constexpr double mota = 0.843, motp_m = 0.15, vel_err_mps = 0.21;
  static constexpr double fn_rate = 0.067, fp_rate = 0.069, mismatch_rate = 0.021;
  static constexpr double a_mean = 2.96, v_mean = 2.24, l_traj_m = 25.21, t_opt_ms = 3.15;
};

}  // namespace dynavoid::evaluator
