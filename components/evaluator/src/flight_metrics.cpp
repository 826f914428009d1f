#include "dynavoid/evaluator/flight_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dynavoid::evaluator {

void FlightMetrics::add_sample(const TrajectorySample& s) {
  if (!std::isfinite(s.t) || !finite(s.p) || !finite(s.v) || !finite(s.a) ||
      (!samples_.empty() && !(s.t > samples_.back().t))) {
    ++skipped_;
    return;
  }
  samples_.push_back(s);
}

FlightSummary FlightMetrics::compute(std::optional<TimeS> start, std::optional<TimeS> end,
                                     const std::vector<WaypointEvent>& reached) const {
  FlightSummary out;
  out.skipped_samples = skipped_;
  if (samples_.empty()) return out;
  const TimeS t0 = start.value_or(samples_.front().t);
  const TimeS t1 = end.value_or(samples_.back().t);
  TimeS last_wp = -std::numeric_limits<double>::infinity();
  for (const auto& w : reached) {
    if (w.t < t0 || w.t > t1) continue;
    ++out.legs;
    last_wp = std::max(last_wp, w.t);
  }
  double int_a = 0, int_v = 0, T = 0, L = 0, L_legs = 0;
  for (size_t i = 0; i + 1 < samples_.size(); ++i) {
    const auto& s0 = samples_[i];
    const auto& s1 = samples_[i + 1];
    if (s0.t < t0) continue;
    if (s1.t > t1) break;
    const double dt = s1.t - s0.t;
    const double dl = (s1.p - s0.p).norm();
    L += dl;
    if (s1.t <= last_wp) L_legs += dl;
    if (dt > max_gap_s_) {
      ++out.gaps;
      continue;
    }
    T += dt;
    int_a += 0.5 * (s0.a.norm() + s1.a.norm()) * dt;
    int_v += 0.5 * (s0.v.norm() + s1.v.norm()) * dt;
  }
  out.path_length_m = L;
  out.flight_time_s = T;
  if (T > 0) {
    out.a_mean = int_a / T;
    out.v_mean = int_v / T;
  }
  if (out.legs > 0) out.l_traj_m = L_legs / out.legs;
  return out;
}

}  // namespace dynavoid::evaluator
