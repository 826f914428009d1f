// One clock interface for every process (DESIGN.md 2): the system clock on the
// drone, or the simulation time carried by the `clock` topic when use_sim_time is
// on. Stamps are std::chrono::nanoseconds since the clock's epoch; the cores use
// seconds as double (TimeS), converted here.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

namespace dynavoid::runtime {

using Nanos = std::chrono::nanoseconds;

class Clock {
 public:
  explicit Clock(bool use_sim_time = false) : sim_(use_sim_time) {}

  bool use_sim_time() const { return sim_; }
  /// Current time. With sim time: the latest `clock` sample (0 before the first).
  Nanos now() const;
  double now_s() const { return std::chrono::duration<double>(now()).count(); }
  /// With sim time: true once a clock sample arrived. Always true otherwise.
  bool valid() const { return !sim_ || sim_valid_.load(); }
  /// Feeds a `clock` sample. Time never goes back: an older sample is ignored and
  /// false returned.
  bool set_sim_time(Nanos t);

 private:
  bool sim_;
  std::atomic<std::int64_t> sim_ns_{0};
  std::atomic<bool> sim_valid_{false};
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
