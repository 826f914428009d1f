#include "dynavoid/runtime/diagnostics.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dynavoid::runtime {

void DiagnosticsCollector::record_ms(const std::string& stage, double ms) {
  stages_[stage].push_back(ms);
}

void DiagnosticsCollector::count(const std::string& name, std::uint64_t n) {
  counters_[name] += n;
}

std::uint64_t DiagnosticsCollector::counter(const std::string& name) const {
  const auto it = counters_.find(name);
  return it == counters_.end() ? 0 : it->second;
}

std::vector<StageSummary> DiagnosticsCollector::take_period() {
  std::vector<StageSummary> out;
  out.reserve(stages_.size());
  for (auto& [name, values] : stages_) {
    StageSummary s;
    s.name = name;
    s.count = static_cast<std::uint32_t>(values.size());
    if (values.empty()) {
      s.p50_ms = s.p99_ms = s.max_ms = std::numeric_limits<double>::quiet_NaN();
    } else {
      s.p50_ms = percentile(values, 0.5);
      s.p99_ms = percentile(values, 0.99);
      s.max_ms = *std::max_element(values.begin(), values.end());
    }
    out.push_back(s);
    values.clear();  // keeps capacity: no allocation in the steady state
  }
  return out;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  // Nearest rank: the smallest value with at least q of the samples at or below it.
  const double rank = std::ceil(q * static_cast<double>(values.size()));
  std::size_t idx = rank < 1 ? 0 : static_cast<std::size_t>(rank) - 1;
  if (idx >= values.size()) idx = values.size() - 1;
  return values[idx];
}

ProcessUsage process_usage() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  ProcessUsage u;
  u.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  u.max_rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is KiB on Linux
  return u;
}

}  // namespace dynavoid::runtime
