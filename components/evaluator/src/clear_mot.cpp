#include "dynavoid/evaluator/clear_mot.hpp"

#include <algorithm>
#include <utility>

namespace dynavoid::evaluator {

namespace {
std::optional<double> ratio(double num, long den) {
  if (den <= 0) return std::nullopt;
  return num / static_cast<double>(den);
}
}  // namespace

std::optional<double> MotTotals::mota() const {
  if (targets <= 0) return std::nullopt;
  return 1.0 - static_cast<double>(fn + fp + mismatches) / static_cast<double>(targets);
}
std::optional<double> MotTotals::motp_m() const { return ratio(distance_sum_m, matches); }
std::optional<double> MotTotals::vel_err_mps() const { return ratio(vel_err_sum_mps, matches); }
std::optional<double> MotTotals::fn_rate() const { return ratio(static_cast<double>(fn), targets); }
std::optional<double> MotTotals::fp_rate() const { return ratio(static_cast<double>(fp), targets); }
std::optional<double> MotTotals::mismatch_rate() const {
  return ratio(static_cast<double>(mismatches), targets);
}

double distance_to_aabb(const Eigen::Vector3d& x, const Eigen::Vector3d& lo,
                        const Eigen::Vector3d& hi) {
  const Eigen::Vector3d d = (lo - x).cwiseMax(x - hi).cwiseMax(0.0);
  return d.norm();
}

const MotFrameResult& ClearMot::add_frame(const GroundTruthFrame& gt,
                                          const PerceptionFrame& perception) {
  const double thr = params_.match_threshold_m;
  auto& f = frame_;
  f.pairs.clear();
  f.stamp = perception.stamp;
  f.targets = f.hypotheses = f.matches = f.fn = f.fp = f.mismatches = 0;
  f.fp_static = f.fn_misclassified = f.dont_care = 0;
  f.distance_sum_m = f.vel_err_sum_mps = 0;

  // Targets: moving obstacles inside the FOV and not fully occluded.
  targets_.clear();
  for (int i = 0; i < static_cast<int>(gt.obstacles.size()); ++i) {
    const auto& o = gt.obstacles[i];
    if (!finite(o.centroid) || !finite(o.velocity)) {
      ++totals_.skipped_obstacles;
      continue;
    }
    if (o.is_dynamic && o.in_fov_visible) targets_.push_back(i);
  }
  // Hypotheses: obstacles reported dynamic.
  hyps_.clear();
  for (int j = 0; j < static_cast<int>(perception.obstacles.size()); ++j) {
    const auto& h = perception.obstacles[j];
    if (h.cls != ObstacleClass::kDynamic) continue;
    if (!finite(h.position) || !finite(h.velocity)) {
      ++totals_.skipped_obstacles;
      continue;
    }
    hyps_.push_back(j);
  }
  const int nt = static_cast<int>(targets_.size());
  const int nh = static_cast<int>(hyps_.size());
  f.targets = nt;
  f.hypotheses = nh;

  dist_.resize(static_cast<size_t>(nt) * nh);
  for (int ti = 0; ti < nt; ++ti)
    for (int hj = 0; hj < nh; ++hj)
      dist_[static_cast<size_t>(ti) * nh + hj] =
          (gt.obstacles[targets_[ti]].centroid - perception.obstacles[hyps_[hj]].position).norm();
  auto D = [&](int ti, int hj) { return dist_[static_cast<size_t>(ti) * nh + hj]; };

  target_hyp_.assign(nt, -1);
  hyp_used_.assign(nh, 0);

  // 1. Keep the previous frame's correspondences that are still within the threshold.
  for (int ti = 0; ti < nt; ++ti) {
    const auto it = prev_frame_map_.find(gt.obstacles[targets_[ti]].id);
    if (it == prev_frame_map_.end()) continue;
    int best = -1;
    for (int hj = 0; hj < nh; ++hj) {
      if (hyp_used_[hj] || perception.obstacles[hyps_[hj]].id != it->second) continue;
      if (D(ti, hj) <= thr && (best < 0 || D(ti, hj) < D(ti, best))) best = hj;
    }
    if (best >= 0) {
      target_hyp_[ti] = best;
      hyp_used_[best] = 1;
    }
  }

  // 2. Optimal assignment of the rest (Hungarian; forbidden pairs cost more than any
  //    set of allowed ones, so the number of pairs is maximised first).
  free_t_.clear();
  free_h_.clear();
  for (int ti = 0; ti < nt; ++ti)
    if (target_hyp_[ti] < 0) free_t_.push_back(ti);
  for (int hj = 0; hj < nh; ++hj)
    if (!hyp_used_[hj]) free_h_.push_back(hj);
  const int rt = static_cast<int>(free_t_.size());
  const int rh = static_cast<int>(free_h_.size());
  if (rt > 0 && rh > 0) {
    const double forbidden = 1e3 * thr * (rt + rh + 1);
    cost_.resize(static_cast<size_t>(rt) * rh);
    for (int r = 0; r < rt; ++r)
      for (int c = 0; c < rh; ++c) {
        const double d = D(free_t_[r], free_h_[c]);
        cost_[static_cast<size_t>(r) * rh + c] = d <= thr ? d : forbidden;
      }
    hungarian_.solve(cost_, rt, rh, assign_);
    for (int r = 0; r < rt; ++r) {
      const int c = assign_[r];
      if (c < 0 || D(free_t_[r], free_h_[c]) > thr) continue;
      target_hyp_[free_t_[r]] = free_h_[c];
      hyp_used_[free_h_[c]] = 1;
    }
  }

  // 3. Score.
  this_frame_map_.clear();
  for (int ti = 0; ti < nt; ++ti) {
    const auto& o = gt.obstacles[targets_[ti]];
    const int hj = target_hyp_[ti];
    if (hj < 0) {
      ++f.fn;
      for (const auto& h : perception.obstacles) {
        if (h.cls == ObstacleClass::kDynamic || !finite(h.position)) continue;
        const bool box_ok = finite(h.aabb_min) && finite(h.aabb_max) &&
                            (h.aabb_max.array() >= h.aabb_min.array()).all();
        if ((h.position - o.centroid).norm() <= thr ||
            (box_ok && distance_to_aabb(o.centroid, h.aabb_min, h.aabb_max) == 0.0)) {
          ++f.fn_misclassified;
          break;
        }
      }
      continue;
    }
    const auto& h = perception.obstacles[hyps_[hj]];
    MotMatch m;
    m.target_id = o.id;
    m.hypothesis_id = h.id;
    m.distance_m = D(ti, hj);
    m.vel_err_mps = (h.velocity - o.velocity).norm();
    m.true_position = o.centroid;
    m.reported_position = h.position;
    m.true_velocity = o.velocity;
    m.reported_velocity = h.velocity;
    const auto last = last_match_.find(o.id);
    m.mismatch = last != last_match_.end() && last->second != h.id;
    last_match_[o.id] = h.id;
    this_frame_map_[o.id] = h.id;
    ++f.matches;
    f.mismatches += m.mismatch ? 1 : 0;
    f.distance_sum_m += m.distance_m;
    f.vel_err_sum_mps += m.vel_err_mps;
    f.pairs.push_back(m);
  }
  for (int hj = 0; hj < nh; ++hj) {
    if (hyp_used_[hj]) continue;
    const auto& h = perception.obstacles[hyps_[hj]];
    bool on_hidden_mover = false, on_static = false;
    for (const auto& o : gt.obstacles) {
      if (!finite(o.centroid)) continue;
      if (o.is_dynamic && !o.in_fov_visible && (o.centroid - h.position).norm() <= thr)
        on_hidden_mover = true;
      if (!o.is_dynamic && distance_to_aabb(h.position, o.aabb_min, o.aabb_max) <= thr)
        on_static = true;
    }
    if (params_.dont_care_hidden_movers && on_hidden_mover) {
      ++f.dont_care;
      continue;
    }
    ++f.fp;
    f.fp_static += on_static ? 1 : 0;
  }
  std::swap(prev_frame_map_, this_frame_map_);

  auto& t = totals_;
  ++t.frames;
  t.targets += f.targets;
  t.hypotheses += f.hypotheses;
  t.matches += f.matches;
  t.fn += f.fn;
  t.fp += f.fp;
  t.mismatches += f.mismatches;
  t.fp_static += f.fp_static;
  t.fn_misclassified += f.fn_misclassified;
  t.dont_care += f.dont_care;
  t.distance_sum_m += f.distance_sum_m;
  t.vel_err_sum_mps += f.vel_err_sum_mps;
  return f;
}

}  // namespace dynavoid::evaluator
