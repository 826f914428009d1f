#include "dynavoid/runtime/clock.hpp"

namespace dynavoid::runtime {

Nanos Clock::now() const {
  if (!sim_)
    return std::chrono::duration_cast<Nanos>(
        std::chrono::system_clock::now().time_since_epoch());
  return Nanos(sim_ns_.load());
}

bool Clock::set_sim_time(Nanos t) {
  std::int64_t cur = sim_ns_.load();
  if (sim_valid_.load() && t.count() < cur) return false;
  sim_ns_.store(t.count());
  sim_valid_.store(true);
  return true;
}

}  // namespace dynavoid::runtime
