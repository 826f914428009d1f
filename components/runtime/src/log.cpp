#include "dynavoid/runtime/log.hpp"

#include <unistd.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>

namespace dynavoid::runtime {

bool setup_logging(const std::string& process_name, const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") return false;
  const bool tty = isatty(STDOUT_FILENO) != 0;
  std::shared_ptr<spdlog::logger> logger;
  if (tty) {
    logger = spdlog::stdout_color_mt(process_name);
    logger->set_pattern("%H:%M:%S.%e %^%-5l%$ [%n] %v");
  } else {
    // journald / log files: no colour; journald stamps lines itself but log files
    // written by dynavoid-run need a time, so keep a short one.
    logger = spdlog::stdout_logger_mt(process_name);
    logger->set_pattern("%H:%M:%S.%e %l [%n] %v");
  }
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
  return true;
}

bool Throttle::allow(const std::string& key, std::uint64_t* suppressed) {
  const auto now = std::chrono::steady_clock::now();
  Entry& e = entries_[key];
  if (e.seen && now - e.last < period_) {
    ++e.suppressed;
    return false;
  }
  if (suppressed) *suppressed = e.suppressed;
  e.seen = true;
  e.last = now;
  e.suppressed = 0;
  return true;
}

}  // namespace dynavoid::runtime
