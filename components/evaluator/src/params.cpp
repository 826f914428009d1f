#include "dynavoid/evaluator/params.hpp"

namespace dynavoid::evaluator {

runtime::Validation EvaluatorParams::validate() const {
  using namespace runtime;
  Validation src;
  if (trajectory_source != "ground_truth" && trajectory_source != "samples")
    src = Invalid{"trajectory_source",
                  "must be \"ground_truth\" or \"samples\" (got \"" + trajectory_source + "\")"};
  return first_invalid({
      require_positive("match_threshold_m", match_threshold_m),
      require_non_negative("vehicle_radius_m", vehicle_radius_m),
      require_positive("gt_history_s", gt_history_s),
      require_non_negative("gt_period_s", gt_period_s),
      (gt_period_s > gt_history_s)
          ? Validation(Invalid{"gt_period_s", "must not exceed gt_history_s"})
          : std::nullopt,
      require_non_negative("collision_merge_s", collision_merge_s),
      require_non_negative("csv_period_s", csv_period_s),
      require_positive("max_sample_gap_s", max_sample_gap_s),
      src,
  });
}

void read(runtime::ParamReader& r, EvaluatorParams& p) {
  r.get("match_threshold_m", p.match_threshold_m);
  r.get("vehicle_radius_m", p.vehicle_radius_m);
  r.get("gt_history_s", p.gt_history_s);
  r.get("gt_period_s", p.gt_period_s);
  r.get("dont_care_hidden_movers", p.dont_care_hidden_movers);
  r.get("collision_merge_s", p.collision_merge_s);
  r.get("csv_period_s", p.csv_period_s);
  r.get("max_sample_gap_s", p.max_sample_gap_s);
  r.get("trajectory_source", p.trajectory_source);
}

}  // namespace dynavoid::evaluator
