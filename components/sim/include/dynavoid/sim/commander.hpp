// A small PX4 commander stand-in: arming, mode switching, the offboard rules and
// the offboard-loss failsafe (DESIGN.md 4). Pure: time comes in as an argument.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "dynavoid/sim/params.hpp"
#include "dynavoid/sim/px4.hpp"

namespace dynavoid::sim {

class Commander {
 public:
  explicit Commander(const Px4Params& params);

  /// An OffboardControlMode heartbeat arrived at now_us (sim time).
  void on_offboard_control_mode(const px4::OffboardControlMode& m, std::uint64_t now_us);
  /// A TrajectorySetpoint arrived (only its arrival time is kept here).
  void on_trajectory_setpoint(std::uint64_t now_us) { last_setpoint_us_ = now_us; }
  /// Handles a VehicleCommand: 400 (param1 1 arm / 0 disarm; in flight disarm
  /// needs param2 = 21196, the force code), 176 (param1 1, param2 6 = offboard;
  /// param2 4 with param3 3 = auto loiter = hold). Offboard is accepted only while
  /// the heartbeat stream is above offboard_min_rate_hz (else TEMPORARILY_REJECTED).
  /// Other commands: UNSUPPORTED. Commands for another target_system (not 0 or
  /// system_id) are ignored: nullopt, as PX4 does not answer them.
  std::optional<px4::VehicleCommandAck> on_vehicle_command(const px4::VehicleCommand& c,
                                                           std::uint64_t now_us);
  /// Failsafe check: in offboard with no heartbeat for com_of_loss_t -> hold
  /// (AUTO_LOITER) with failsafe set. Returns true when the nav state changed.
  bool update(std::uint64_t now_us);

  /// Heartbeat count over the last window is above the minimum rate.
  bool offboard_signal_ok(std::uint64_t now_us) const;

  bool armed() const { return armed_; }
  bool offboard() const { return nav_state_ == px4::VehicleStatus::NAVIGATION_STATE_OFFBOARD; }
  std::uint8_t nav_state() const { return nav_state_; }
  bool failsafe() const { return failsafe_; }
  std::uint64_t nav_state_timestamp() const { return nav_state_us_; }
  std::uint64_t armed_time() const { return armed_us_; }
  /// Increments on every nav state change (the sim re-captures the hold point).
  std::uint32_t nav_state_changes() const { return changes_; }
  const px4::OffboardControlMode& last_control_mode() const { return last_mode_; }
  std::optional<std::uint64_t> last_setpoint_us() const { return last_setpoint_us_; }
  /// Fills the status fields the commander owns.
  px4::VehicleStatus status(std::uint64_t now_us) const;

 private:
  void set_nav_state(std::uint8_t s, std::uint64_t now_us);
  void prune(std::uint64_t now_us) const;

  Px4Params p_;
  bool armed_;
  bool failsafe_ = false;
  std::uint8_t nav_state_ = px4::VehicleStatus::NAVIGATION_STATE_AUTO_LOITER;
  std::uint64_t nav_state_us_ = 0, armed_us_ = 0;
  std::uint32_t changes_ = 0;
  mutable std::deque<std::uint64_t> heartbeats_;  // arrival times within the window
  std::optional<std::uint64_t> last_heartbeat_us_;
  std::optional<std::uint64_t> last_setpoint_us_;
  px4::OffboardControlMode last_mode_;
};

}  // namespace dynavoid::sim
