// CLEAR MOT (Bernardin & Stiefelhagen 2008) for the dynamic-obstacle estimate,
// as DESIGN.md 7 defines it for dynavoid (the paper's Table "Obstacle State
// Estimation Comparison": error_vel, MOTA, MOTP; and f_n, f_p, f_m of its sec. 5).
//
// Per perception output frame, against the ground-truth frame of the same time:
//  - targets     = moving obstacles with in_fov_visible (inside the FOV, not fully occluded);
//  - hypotheses  = reported obstacles with cls == kDynamic (finite position);
//  - a pair may correspond when |true centroid - reported position| <= match_threshold_m;
//  - correspondences of the previous frame are kept while still within the threshold;
//    the remaining targets and hypotheses are assigned optimally (Hungarian algorithm,
//    maximum number of pairs first, then minimum total distance);
//  - mismatch: a matched target whose hypothesis id differs from the id it was last
//    matched to (in any earlier frame);
//  - FN: a target with no hypothesis; FP: a hypothesis with no target. A static
//    obstacle reported as dynamic is therefore an FP (counted also in fp_static).
//    With dont_care_hidden_movers, an unmatched hypothesis within the threshold of a
//    moving obstacle that is not a target (out of FOV, occluded) is neither.
//  MOTA = 1 - (FN + FP + mismatches) / targets;  MOTP = sum(dist) / matches;
//  vel_err = sum(|v_reported - v_true|) / matches (3-D norms).
#pragma once

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "dynavoid/evaluator/hungarian.hpp"
#include "dynavoid/evaluator/params.hpp"
#include "dynavoid/evaluator/records.hpp"

namespace dynavoid::evaluator {

/// One correspondence of a frame (for the perception error time series).
struct MotMatch {
  std::uint32_t target_id = 0;
  std::uint32_t hypothesis_id = 0;
  double distance_m = 0;     ///< |true centroid - reported position|
  double vel_err_mps = 0;    ///< |v_reported - v_true|
  bool mismatch = false;
  Eigen::Vector3d true_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d reported_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d true_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d reported_velocity = Eigen::Vector3d::Zero();
};

/// What one frame contributed.
struct MotFrameResult {
  TimeS stamp = 0;
  int targets = 0, hypotheses = 0, matches = 0;
  int fn = 0, fp = 0, mismatches = 0;
  int fp_static = 0;          ///< FPs lying on a static obstacle (static reported as dynamic)
  int fn_misclassified = 0;   ///< FNs with a non-dynamic report on them (classified static/unknown)
  int dont_care = 0;          ///< hypotheses on hidden movers, not counted
  double distance_sum_m = 0, vel_err_sum_mps = 0;
  std::vector<MotMatch> pairs;
};

/// Sums over all frames, and the figures of report.json ("perception").
struct MotTotals {
  long frames = 0;
  long targets = 0, hypotheses = 0, matches = 0;
  long fn = 0, fp = 0, mismatches = 0, fp_static = 0, fn_misclassified = 0, dont_care = 0;
  double distance_sum_m = 0, vel_err_sum_mps = 0;
  long skipped_obstacles = 0;  ///< ground-truth or reported obstacles with NaN, skipped

  std::optional<double> mota() const;           ///< null when there were no targets
  std::optional<double> motp_m() const;         ///< null when nothing matched
  std::optional<double> vel_err_mps() const;    ///< null when nothing matched
  std::optional<double> fn_rate() const;        ///< FN / targets
  std::optional<double> fp_rate() const;        ///< FP / targets
  std::optional<double> mismatch_rate() const;  ///< mismatches / targets
};

class ClearMot {
 public:
  explicit ClearMot(const EvaluatorParams& params = {}) : params_(params) {}

  /// Scores one perception frame against its ground-truth frame (call in stamp
  /// order) and adds it to the totals. Never throws; NaN obstacles are skipped and
  /// counted. The returned reference is valid until the next call.
  const MotFrameResult& add_frame(const GroundTruthFrame& gt, const PerceptionFrame& perception);

  const MotTotals& totals() const { return totals_; }

 private:
  EvaluatorParams params_;
  MotTotals totals_;
  MotFrameResult frame_;
  HungarianSolver hungarian_;
  // target id -> hypothesis id of its last match (ever), for mismatches.
  std::unordered_map<std::uint32_t, std::uint32_t> last_match_;
  // target id -> hypothesis id, the correspondences of the previous frame (M_{t-1}).
  std::unordered_map<std::uint32_t, std::uint32_t> prev_frame_map_, this_frame_map_;
  // reused per-frame buffers
  std::vector<int> targets_, hyps_, target_hyp_, free_t_, free_h_, assign_;
  std::vector<char> hyp_used_;
  std::vector<double> dist_, cost_;
};

/// Distance from point x to the axis-aligned box [lo, hi] (0 inside).
double distance_to_aabb(const Eigen::Vector3d& x, const Eigen::Vector3d& lo,
                        const Eigen::Vector3d& hi);

}  // namespace dynavoid::evaluator
