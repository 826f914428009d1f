// Parameters of the evaluator (one struct, defaults in-class, YAML keys = field names).
#pragma once

#include <string>

#include "dynavoid/runtime/config.hpp"

namespace dynavoid::evaluator {

struct EvaluatorParams {
  /// m. CLEAR MOT match threshold: a target and a hypothesis correspond when the
  /// true centroid is within this distance of the reported position (DESIGN.md 7).
  double match_threshold_m = 0.5;
  /// m. r_uav, subtracted from the centre-to-AABB distance for the computed clearance.
  double vehicle_radius_m = 0.25;
  /// s. Ground-truth frames kept for matching late perception frames. A perception
  /// frame whose stamp is older than this behind the newest ground truth is skipped.
  double gt_history_s = 2.0;
  /// s. Nominal ground-truth period; a perception frame matches the nearest ground-truth
  /// frame within half of it. 0 = estimate it (median interval of the buffered frames).
  double gt_period_s = 0.0;
  /// A dynamic hypothesis within match_threshold_m of a moving obstacle that is not a
  /// target (outside the FOV or fully occluded) is "don't care": neither match nor FP.
  bool dont_care_hidden_movers = true;
  /// s. Collision events of the same obstacle closer in time than this are one collision.
  double collision_merge_s = 0.5;
  /// s. Period of the CSV time series (vehicle path, obstacle true paths); 0 = every sample.
  double csv_period_s = 0.05;
  /// s. Trajectory intervals longer than this are not integrated (a gap in the record).
  double max_sample_gap_s = 0.5;
  /// "ground_truth": the flight metrics use the vehicle state of the ground-truth frames;
  /// "samples": they use add_trajectory_sample() only.
  std::string trajectory_source = "ground_truth";

  /// nullopt when valid; else the first failing key and why.
  runtime::Validation validate() const;
};

/// Reads every key of EvaluatorParams from r (absent keys keep their defaults).
/// Call r.finish() afterwards to reject unknown keys.
void read(runtime::ParamReader& r, EvaluatorParams& p);

}  // namespace dynavoid::evaluator
