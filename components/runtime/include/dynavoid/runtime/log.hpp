// Logging, set up once per process: spdlog with the level from --log-level, a plain
// format without colour when stdout is not a terminal (journald adds its own stamps),
// and a throttle for per-frame problems.
#pragma once

#include <chrono>
#include <map>
#include <string>

#include <spdlog/spdlog.h>

namespace dynavoid::runtime {

/// Configures the default logger. level: trace|debug|info|warn|error|critical|off.
/// Returns false (and leaves the default) when level is not one of them.
bool setup_logging(const std::string& process_name, const std::string& level);

/// Rate limiter for repeated warnings: allow(key) is true at most once per period
/// per key, and reports how many were suppressed since the last allowed one.
class Throttle {
 public:
  explicit Throttle(std::chrono::steady_clock::duration period = std::chrono::seconds(2))
      : period_(period) {}
  /// True when a message for key may be logged now; suppressed is set to the number
  /// of calls swallowed since the previous true.
  bool allow(const std::string& key, std::uint64_t* suppressed = nullptr);

 private:
  struct Entry {
    std::chrono::steady_clock::time_point last{};
    std::uint64_t suppressed = 0;
    bool seen = false;
  };
  std::chrono::steady_clock::duration period_;
  std::map<std::string, Entry> entries_;
};

}  // namespace dynavoid::runtime

/// Logs a warning at most once per throttle period for this key.
#define DYNAVOID_WARN_THROTTLED(throttle, key, ...)                                  \
  do {                                                                              \
    std::uint64_t dynavoid_suppressed_ = 0;                                         \
    if ((throttle).allow((key), &dynavoid_suppressed_)) {                           \
      if (dynavoid_suppressed_ > 0)                                                 \
        spdlog::warn("{} (and {} more since the last report)", fmt::format(__VA_ARGS__), \
                     dynavoid_suppressed_);                                         \
      else                                                                          \
        spdlog::warn(__VA_ARGS__);                                                  \
    }                                                                               \
  } while (0)
