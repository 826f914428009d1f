#include "dynavoid/sim/commander.hpp"

#include <cmath>

namespace dynavoid::sim {

using Ack = px4::VehicleCommandAck;
using Status = px4::VehicleStatus;

Commander::Commander(const Px4Params& params) : p_(params), armed_(params.start_armed) {}

void Commander::prune(std::uint64_t now_us) const {
  const auto window = static_cast<std::uint64_t>(p_.offboard_rate_window_s * 1e6);
  while (!heartbeats_.empty() && heartbeats_.front() + window < now_us) heartbeats_.pop_front();
}

void Commander::on_offboard_control_mode(const px4::OffboardControlMode& m, std::uint64_t now_us) {
  heartbeats_.push_back(now_us);
  prune(now_us);
  last_heartbeat_us_ = now_us;
  last_mode_ = m;
}

bool Commander::offboard_signal_ok(std::uint64_t now_us) const {
  prune(now_us);
  // "Above min rate": more than min_rate * window messages inside the window.
  return static_cast<double>(heartbeats_.size()) > p_.offboard_min_rate_hz * p_.offboard_rate_window_s;
}

void Commander::set_nav_state(std::uint8_t s, std::uint64_t now_us) {
  if (s == nav_state_) return;
  nav_state_ = s;
  nav_state_us_ = now_us;
  ++changes_;
}

std::optional<Ack> Commander::on_vehicle_command(const px4::VehicleCommand& c, std::uint64_t now_us) {
  if (c.target_system != 0 && c.target_system != p_.system_id) return std::nullopt;
  Ack ack;
  ack.timestamp = now_us;
  ack.command = c.command;
  ack.target_system = c.source_system;
  ack.target_component = c.source_component;
  ack.result = Ack::VEHICLE_CMD_RESULT_UNSUPPORTED;
  const auto is = [](float v, int x) { return std::lround(v) == x && std::isfinite(v); };
  if (c.command == px4::VehicleCommand::VEHICLE_CMD_COMPONENT_ARM_DISARM) {
    if (is(c.param1, 1)) {
      if (!armed_) armed_us_ = now_us;
      armed_ = true;
      ack.result = Ack::VEHICLE_CMD_RESULT_ACCEPTED;
    } else if (is(c.param1, 0)) {
      // The sim vehicle is always airborne: PX4 refuses an in-air disarm unless forced.
      if (is(c.param2, 21196)) {
        armed_ = false;
        ack.result = Ack::VEHICLE_CMD_RESULT_ACCEPTED;
      } else {
        ack.result = Ack::VEHICLE_CMD_RESULT_DENIED;
      }
    } else {
      ack.result = Ack::VEHICLE_CMD_RESULT_DENIED;
    }
  } else if (c.command == px4::VehicleCommand::VEHICLE_CMD_DO_SET_MODE) {
    if (!is(c.param1, 1)) {
      ack.result = Ack::VEHICLE_CMD_RESULT_DENIED;  // custom mode flag required
    } else if (is(c.param2, 6)) {
      if (offboard_signal_ok(now_us)) {
        set_nav_state(Status::NAVIGATION_STATE_OFFBOARD, now_us);
        failsafe_ = false;
        ack.result = Ack::VEHICLE_CMD_RESULT_ACCEPTED;
      } else {
        ack.result = Ack::VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED;
      }
    } else if (is(c.param2, 4) && is(c.param3, 3)) {
      set_nav_state(Status::NAVIGATION_STATE_AUTO_LOITER, now_us);
      failsafe_ = false;
      ack.result = Ack::VEHICLE_CMD_RESULT_ACCEPTED;
    } else {
      ack.result = Ack::VEHICLE_CMD_RESULT_UNSUPPORTED;
    }
  }
  return ack;
}

bool Commander::update(std::uint64_t now_us) {
  if (!offboard()) return false;
  const auto loss = static_cast<std::uint64_t>(p_.com_of_loss_t * 1e6);
  if (!last_heartbeat_us_ || now_us > *last_heartbeat_us_ + loss) {
    set_nav_state(Status::NAVIGATION_STATE_AUTO_LOITER, now_us);
    failsafe_ = true;
    return true;
  }
  return false;
}

px4::VehicleStatus Commander::status(std::uint64_t now_us) const {
  Status s;
  s.timestamp = now_us;
  s.arming_state = armed_ ? Status::ARMING_STATE_ARMED : Status::ARMING_STATE_DISARMED;
  s.armed_time = armed_us_;
  s.nav_state = nav_state_;
  s.nav_state_user_intention = nav_state_;
  s.nav_state_timestamp = nav_state_us_;
  s.failsafe = failsafe_;
  s.system_id = static_cast<std::uint8_t>(p_.system_id);
  return s;
}

}  // namespace dynavoid::sim
