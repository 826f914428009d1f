#include "dynavoid/bridge/px4_time.hpp"

#include <cmath>

namespace dynavoid::bridge {

std::uint64_t time_to_px4_us(TimeS t, double offset_s) {
  const double us = (t - offset_s) * 1e6;
  if (!(us > 0)) return 0;  // also catches NaN
  if (us >= 1.8e19) return UINT64_MAX;
  return static_cast<std::uint64_t>(std::llround(us));
}

double Px4ClockOffset::observe(std::uint64_t px4_us, TimeS arrival) {
  const double bound = arrival - px4_us_to_time(px4_us);
  if (!std::isfinite(bound)) return offset_;
  if (!valid_) {
    offset_ = bound;
    valid_ = true;
  } else {
    const double dt = arrival > last_arrival_ ? arrival - last_arrival_ : 0.0;
    offset_ += rise_rate_ * dt;  // forget slowly
    if (bound < offset_) offset_ = bound;
  }
  last_arrival_ = arrival;
  return offset_;
}

}  // namespace dynavoid::bridge
