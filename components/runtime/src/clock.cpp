#include "dynavoid/runtime/clock.hpp"

#include <algorithm>

namespace dynavoid::runtime {

namespace {
using Steady = std::chrono::steady_clock;
constexpr double kRateMin = 0.02;
constexpr double kRateMax = 50.0;
}  // namespace

Nanos Clock::now() const { return now_at(Steady::now()); }

Nanos Clock::now_at(Steady::time_point at) const {
  if (!sim_)
    return std::chrono::duration_cast<Nanos>(
        std::chrono::system_clock::now().time_since_epoch());
  std::lock_guard<std::mutex> lock(m_);
  std::int64_t t = sim_ns_;
  if (interval_ns_ > 0 && at > arrived_) {
    const double ahead = rate_ * static_cast<double>(Nanos(at - arrived_).count());
    t += std::min<std::int64_t>(interval_ns_, static_cast<std::int64_t>(ahead));
  }
  t = std::max(t, returned_ns_);
  returned_ns_ = t;
  return Nanos(t);
}

Nanos Clock::until(Nanos target) const {
  if (!sim_) return std::max(Nanos(0), target - now());
  const Nanos n = now();
  if (n >= target) return Nanos(0);
  double rate;
  std::int64_t due;
  {
    std::lock_guard<std::mutex> lock(m_);
    rate = rate_;
    due = sim_ns_ + interval_ns_;
  }
  // Beyond the next sample's expected time the time holds until that sample comes,
  // and the sample itself wakes the loop: no deadline to wait for.
  if (target.count() > due) return std::chrono::hours(1);
  return Nanos(static_cast<std::int64_t>(static_cast<double>((target - n).count()) / rate));
}

double Clock::rate() const {
  if (!sim_) return 1.0;
  std::lock_guard<std::mutex> lock(m_);
  return rate_;
}

bool Clock::set_sim_time(Nanos t) { return set_sim_time(t, Steady::now()); }

bool Clock::set_sim_time(Nanos t, Steady::time_point arrived) {
  std::lock_guard<std::mutex> lock(m_);
  if (sim_valid_.load() && t.count() < sim_ns_) return false;
  if (sim_valid_.load() && t.count() > sim_ns_) interval_ns_ = t.count() - sim_ns_;
  if (!sim_valid_.load() || t.count() > sim_ns_) {
    ring_sim_[ring_head_] = t.count();
    ring_at_[ring_head_] = arrived;
    ring_head_ = (ring_head_ + 1) % kRateSamples;
    ring_n_ = std::min(ring_n_ + 1, kRateSamples);
    if (ring_n_ >= 2) {
      const int oldest = (ring_head_ - ring_n_ + kRateSamples) % kRateSamples;
      const double dwall = static_cast<double>(Nanos(arrived - ring_at_[oldest]).count());
      const double dsim = static_cast<double>(t.count() - ring_sim_[oldest]);
      if (dwall > 0) rate_ = std::clamp(dsim / dwall, kRateMin, kRateMax);
    }
  }
  sim_ns_ = t.count();
  arrived_ = arrived;
  sim_valid_.store(true);
  return true;
}

}  // namespace dynavoid::runtime
