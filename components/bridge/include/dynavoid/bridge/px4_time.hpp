// PX4 time <-> dynavoid time.
//
// PX4 stamps are microseconds (uint64) on PX4's clock; the field that says when an
// estimate was valid is `timestamp_sample`. dynavoid time is seconds (double) on the
// clock every dynavoid process shares (DESIGN.md 2):
//   - with the simulator (use_sim_time): the sim publishes PX4 stamps as microseconds of
//     sim time, and the `clock` topic carries the same sim time, so offset = 0;
//   - on real hardware: PX4's uXRCE-DDS client synchronises its clock with the agent
//     (UXRCE_DDS_SYNCT, on by default), so the stamps PX4 sends are already in the
//     companion's system-clock base: offset = 0 as well.
// When neither holds (time sync disabled, a bench setup), Px4ClockOffset estimates the
// offset from the arrival times of samples (minimum-delay filter).
//
//   t_dynavoid [s] = t_px4 [us] * 1e-6 + offset [s]
#pragma once

#include <cstdint>

#include "dynavoid/common/types.hpp"

namespace dynavoid::bridge {

/// PX4 microseconds -> dynavoid seconds.
inline TimeS px4_us_to_time(std::uint64_t us, double offset_s = 0.0) {
  return static_cast<double>(us) * 1e-6 + offset_s;
}

/// dynavoid seconds -> PX4 microseconds (rounded to nearest; 0 for times before PX4's
/// epoch or NaN).
std::uint64_t time_to_px4_us(TimeS t, double offset_s = 0.0);

/// Estimates offset = t_dynavoid - t_px4 from (PX4 stamp, local arrival time) pairs.
/// Each pair gives an upper bound (arrival = stamp + offset + transport delay, delay >= 0),
/// so the estimate follows the smallest bound at once and drifts up slowly
/// (by `rise_rate` s per s of arrival time) so that a clock step back is forgotten.
class Px4ClockOffset {
 public:
  explicit Px4ClockOffset(double rise_rate = 1e-3) : rise_rate_(rise_rate) {}

  /// Feeds one sample. Returns the current offset estimate in seconds.
  double observe(std::uint64_t px4_us, TimeS arrival);
  /// Current estimate (0 before the first sample).
  double offset() const { return offset_; }
  bool valid() const { return valid_; }
  void reset() { valid_ = false; offset_ = 0; }

 private:
  double rise_rate_;
  double offset_ = 0;
  TimeS last_arrival_ = 0;
  bool valid_ = false;
};

}  // namespace dynavoid::bridge
