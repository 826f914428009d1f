// One clock interface for every process (DESIGN.md 2): the system clock on the
// drone, or the simulation time carried by the `clock` topic when use_sim_time is
// on. Stamps are std::chrono::nanoseconds since the clock's epoch; the cores use
// seconds as double (TimeS), converted here.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>

namespace dynavoid::runtime {

using Nanos = std::chrono::nanoseconds;

class Clock {
 public:
  explicit Clock(bool use_sim_time = false) : sim_(use_sim_time) {}

  bool use_sim_time() const { return sim_; }
  /// Current time. With sim time: the latest `clock` sample (0 before the first),
  /// advanced between samples at the rate the samples arrive (sim seconds per
  /// steady second, measured), but never past the next sample's expected time
  /// (latest + the last sample interval). The rate is measured over the last 16
  /// samples (about 0.16 s at 10 ms). So a slow or stalled sim holds the time,
  /// and a 10 ms clock topic still gives stamps and timers sub-millisecond
  /// resolution. Never goes back.
  Nanos now() const;
  double now_s() const { return std::chrono::duration<double>(now()).count(); }
  /// With sim time: true once a clock sample arrived. Always true otherwise.
  bool valid() const { return !sim_ || sim_valid_.load(); }
  /// Feeds a `clock` sample. Time never goes back: an older sample is ignored and
  /// false returned.
  bool set_sim_time(Nanos t);
  /// Same, with the steady-clock time the sample arrived at (tests).
  bool set_sim_time(Nanos t, std::chrono::steady_clock::time_point arrived);
  /// Current time as now() would give it at steady time `at` (tests).
  Nanos now_at(std::chrono::steady_clock::time_point at) const;
  /// Steady-clock duration until node time reaches `t` at the current rate: 0 when
  /// reached; for sim time, an hour when `t` lies past the next sample's expected
  /// time (that sample, not a timeout, should wake the caller).
  Nanos until(Nanos t) const;
  /// Sim seconds per steady second measured from the samples (1 on the system clock).
  double rate() const;

 private:
  bool sim_;
  std::atomic<bool> sim_valid_{false};
  mutable std::mutex m_;
  std::int64_t sim_ns_ = 0;          ///< latest sample
  std::int64_t interval_ns_ = 0;     ///< sim time between the two latest samples
  std::chrono::steady_clock::time_point arrived_{};
  double rate_ = 1.0;                ///< sim ns per steady ns over the kept samples
  /// The latest samples (sim ns, arrival): the rate is measured across all of them,
  /// so a burst of samples after a stall (a sim catching up) moves it little.
  static constexpr int kRateSamples = 16;
  std::int64_t ring_sim_[kRateSamples] = {};
  std::chrono::steady_clock::time_point ring_at_[kRateSamples] = {};
  int ring_n_ = 0, ring_head_ = 0;
  mutable std::int64_t returned_ns_ = 0;  ///< latest value now() gave (monotonic)
};

/// Conversions between durations and the {int32 sec; uint32 nanosec} message stamp.
/// Templated over the generated Time type so this header needs no DDS include.
template <class TimeMsg>
void to_msg(Nanos t, TimeMsg& m) {
  std::int64_t ns = t.count();
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t rem = ns % 1'000'000'000;
  if (rem < 0) {
    rem += 1'000'000'000;
    --sec;
  }
  m.sec(static_cast<std::int32_t>(sec));
  m.nanosec(static_cast<std::uint32_t>(rem));
}
template <class TimeMsg>
Nanos from_msg(const TimeMsg& m) {
  return Nanos(static_cast<std::int64_t>(m.sec()) * 1'000'000'000 +
               static_cast<std::int64_t>(m.nanosec()));
}
template <class TimeMsg>
double seconds(const TimeMsg& m) {
  return static_cast<double>(m.sec()) + 1e-9 * static_cast<double>(m.nanosec());
}
inline Nanos from_seconds(double s) { return Nanos(static_cast<std::int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5))); }
inline double to_seconds(Nanos t) { return std::chrono::duration<double>(t).count(); }

}  // namespace dynavoid::runtime
