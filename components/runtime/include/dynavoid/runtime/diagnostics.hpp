// Per-stage timers (PX4-style scoped timers) and counters of dropped, late and
// invalid inputs. Plain C++; the node publishes a snapshot on dynavoid/diagnostics
// at 1 Hz.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace dynavoid::runtime {

struct StageSummary {
  std::string name;
  std::uint32_t count = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;  // NaN when count == 0
};

/// Collects stage durations over one reporting period and monotonic counters.
/// Not thread-safe: one node loop owns it.
class DiagnosticsCollector {
 public:
  /// Records one duration of `stage`, in milliseconds.
  void record_ms(const std::string& stage, double ms);
  /// Adds n to counter `name` (created at 0 on first use).
  void count(const std::string& name, std::uint64_t n = 1);
  /// Declares a counter so it is reported as 0 before its first event.
  void declare(const std::string& name) { counters_.try_emplace(name, 0); }
  std::uint64_t counter(const std::string& name) const;
  const std::map<std::string, std::uint64_t>& counters() const { return counters_; }

  /// Summaries of every stage seen so far over the current period, then starts a
  /// new period (stages stay listed with count 0).
  std::vector<StageSummary> take_period();

 private:
  std::map<std::string, std::vector<double>> stages_;
  std::map<std::string, std::uint64_t> counters_;
};

/// Measures the lifetime of a scope and records it into a collector.
class ScopedTimer {
 public:
  ScopedTimer(DiagnosticsCollector& c, std::string stage)
      : c_(c), stage_(std::move(stage)), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { c_.record_ms(stage_, elapsed_ms()); }
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_)
        .count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  DiagnosticsCollector& c_;
  std::string stage_;
  std::chrono::steady_clock::time_point t0_;
};

/// Nearest-rank percentile (q in [0, 1]) of values; NaN when empty. Sorts a copy.
double percentile(std::vector<double> values, double q);

/// CPU seconds (user + system) and peak RSS (MiB) of this process.
struct ProcessUsage {
  double cpu_s = 0;
  double max_rss_mb = 0;
};
ProcessUsage process_usage();

}  // namespace dynavoid::runtime
