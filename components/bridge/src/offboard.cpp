#include "dynavoid/bridge/offboard.hpp"

#include <cmath>
#include <cstdio>

#include "dynavoid/bridge/frames.hpp"
#include "dynavoid/bridge/px4_time.hpp"

namespace dynavoid::bridge {

const char* to_string(OffboardState s) {
  switch (s) {
    case OffboardState::kWaitOdometry: return "wait_odometry";
    case OffboardState::kWarmup: return "warmup";
    case OffboardState::kRequestOffboard: return "request_offboard";
    case OffboardState::kRequestArm: return "request_arm";
    case OffboardState::kWaitArmedOffboard: return "wait_armed_offboard";
    case OffboardState::kActive: return "active";
    case OffboardState::kOdometryLost: return "odometry_lost";
    case OffboardState::kGaveUp: return "gave_up";
  }
  return "?";
}

const char* to_string(SetpointSource s) {
  switch (s) {
    case SetpointSource::kNone: return "none";
    case SetpointSource::kHold: return "hold";
    case SetpointSource::kTrajectory: return "trajectory";
    case SetpointSource::kBraking: return "braking";
  }
  return "?";
}

const char* to_string(BridgeEventType t) {
  switch (t) {
    case BridgeEventType::kOdometryReceived: return "odometry_received";
    case BridgeEventType::kWarmupDone: return "warmup_done";
    case BridgeEventType::kOffboardRequested: return "offboard_requested";
    case BridgeEventType::kArmRequested: return "arm_requested";
    case BridgeEventType::kCommandAccepted: return "command_accepted";
    case BridgeEventType::kCommandRejected: return "command_rejected";
    case BridgeEventType::kCommandTimeout: return "command_timeout";
    case BridgeEventType::kCommandRetry: return "command_retry";
    case BridgeEventType::kCommandGaveUp: return "command_gave_up";
    case BridgeEventType::kWaitingForOperator: return "waiting_for_operator";
    case BridgeEventType::kOffboardActive: return "offboard_active";
    case BridgeEventType::kOffboardLeft: return "offboard_left";
    case BridgeEventType::kTrajectoryTracking: return "trajectory_tracking";
    case BridgeEventType::kTrajectoryStale: return "trajectory_stale";
    case BridgeEventType::kHoverReached: return "hover_reached";
    case BridgeEventType::kOdometryLost: return "odometry_lost";
    case BridgeEventType::kOdometryRestored: return "odometry_restored";
    case BridgeEventType::kCount: break;
  }
  return "?";
}

namespace {
std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}
const char* command_name(std::uint32_t c) {
  if (c == Px4VehicleCommand::kDoSetMode) return "DO_SET_MODE(176) offboard";
  if (c == Px4VehicleCommand::kComponentArmDisarm) return "ARM_DISARM(400) arm";
  return "command";
}
const char* result_name(std::uint8_t r) {
  switch (r) {
    case Px4CommandAck::kAccepted: return "ACCEPTED";
    case Px4CommandAck::kTemporarilyRejected: return "TEMPORARILY_REJECTED";
    case Px4CommandAck::kDenied: return "DENIED";
    case Px4CommandAck::kUnsupported: return "UNSUPPORTED";
    case Px4CommandAck::kFailed: return "FAILED";
    case Px4CommandAck::kInProgress: return "IN_PROGRESS";
    case Px4CommandAck::kCancelled: return "CANCELLED";
  }
  return "UNKNOWN";
}
}  // namespace

OffboardStateMachine::OffboardStateMachine(const BridgeParams& params)
    : params_(params), generator_(params_) {
  out_.events.reserve(8);
}

bool OffboardStateMachine::streaming() const {
  return state_ != OffboardState::kWaitOdometry && state_ != OffboardState::kOdometryLost;
}

void OffboardStateMachine::emit(BridgeEventType t, TimeS now, std::string text) {
  ++counts_[static_cast<std::size_t>(t)];
  out_.events.push_back(BridgeEvent{t, now, state_, std::move(text)});
}

void OffboardStateMachine::transition(OffboardState s, BridgeEventType t, TimeS now,
                                      std::string text) {
  state_ = s;
  emit(t, now, std::move(text));
}

void OffboardStateMachine::enter_streaming(TimeS now, BridgeEventType t, std::string text) {
  hold_p_ = odom_.p;
  generator_.reset(frames::yaw_of(odom_.q), now);
  stream_start_ = now;
  next_heartbeat_ = now;
  next_setpoint_ = now;
  source_ = SetpointSource::kHold;
  pending_ = retry_scheduled_ = false;
  transition(OffboardState::kWarmup, t, now, std::move(text));
}

void OffboardStateMachine::send_command(std::uint32_t command, float p1, float p2, TimeS now,
                                        double offset_s) {
  Px4VehicleCommand& c = out_.command;
  c = Px4VehicleCommand{};
  c.timestamp = time_to_px4_us(now, offset_s);
  c.command = command;
  c.param1 = p1;
  c.param2 = p2;
  c.target_system = static_cast<std::uint8_t>(params_.target_system);
  c.target_component = static_cast<std::uint8_t>(params_.target_component);
  c.source_system = static_cast<std::uint8_t>(params_.source_system);
  c.source_component = static_cast<std::uint16_t>(params_.source_component);
  c.confirmation = static_cast<std::uint8_t>(retries_used_ > 255 ? 255 : retries_used_);
  c.from_external = true;
  out_.publish_command = true;
  pending_ = true;
  retry_scheduled_ = false;
  pending_cmd_ = command;
  pending_p1_ = p1;
  pending_p2_ = p2;
  pending_since_ = now;
}

void OffboardStateMachine::command_succeeded(TimeS now, double offset_s) {
  pending_ = retry_scheduled_ = false;
  retries_used_ = 0;
  if (state_ == OffboardState::kRequestOffboard) {
    if (have_status_ && status_.armed()) {
      transition(OffboardState::kWaitArmedOffboard, BridgeEventType::kWaitingForOperator, now,
                 "offboard accepted, already armed: waiting for status armed + offboard");
    } else {
      send_command(Px4VehicleCommand::kComponentArmDisarm, 1.0f, 0.0f, now, offset_s);
      transition(OffboardState::kRequestArm, BridgeEventType::kArmRequested, now,
                 "VehicleCommand 400 (arm) sent");
    }
  } else if (state_ == OffboardState::kRequestArm) {
    transition(OffboardState::kWaitArmedOffboard, BridgeEventType::kWaitingForOperator, now,
               "arm accepted: waiting for status armed + offboard");
  }
}

void OffboardStateMachine::command_failed(TimeS now, double offset_s, bool timeout,
                                          std::string why) {
  pending_ = false;
  emit(timeout ? BridgeEventType::kCommandTimeout : BridgeEventType::kCommandRejected, now,
       std::string(command_name(pending_cmd_)) + ": " + why);
  if (retries_used_ >= params_.command_retries) {
    retry_scheduled_ = false;
    transition(OffboardState::kGaveUp, BridgeEventType::kCommandGaveUp, now,
               std::string(command_name(pending_cmd_)) + ": gave up after " +
                   std::to_string(retries_used_) + " retries; streaming hold, operator may switch to offboard");
    retries_used_ = 0;
    return;
  }
  if (timeout) {
    ++retries_used_;
    send_command(pending_cmd_, pending_p1_, pending_p2_, now, offset_s);
    emit(BridgeEventType::kCommandRetry, now,
         std::string(command_name(pending_cmd_)) + ": retry " + std::to_string(retries_used_) +
             "/" + std::to_string(params_.command_retries));
  } else {
    retry_scheduled_ = true;  // resend after ack_timeout_s, not in a burst
    retry_at_ = now + params_.ack_timeout_s;
  }
}

void OffboardStateMachine::handle_ack(const Px4CommandAck& ack, TimeS now, double offset_s) {
  if (!pending_ || ack.command != pending_cmd_) {
    ++ignored_acks_;
    return;
  }
  if (ack.result == Px4CommandAck::kAccepted) {
    emit(BridgeEventType::kCommandAccepted, now, std::string(command_name(ack.command)) + ": ACCEPTED");
    command_succeeded(now, offset_s);
  } else if (ack.result == Px4CommandAck::kInProgress) {
    pending_since_ = now;  // keep waiting
  } else {
    command_failed(now, offset_s, false,
                   std::string("rejected with ") + result_name(ack.result) + " (param1 " +
                       std::to_string(ack.result_param1) + ")");
  }
}

bool OffboardStateMachine::trajectory_fresh(TimeS now) const {
  return have_traj_ && now - traj_rx_ <= params_.trajectory_timeout_s;
}

void OffboardStateMachine::update_setpoint(TimeS now, double offset_s) {
  if (state_ == OffboardState::kActive) {
    const bool fresh = trajectory_fresh(now);
    if (fresh && source_ != SetpointSource::kTrajectory) {
      source_ = SetpointSource::kTrajectory;
      emit(BridgeEventType::kTrajectoryTracking, now, "tracking dynavoid/trajectory");
    } else if (!fresh && source_ == SetpointSource::kTrajectory) {
      source_ = SetpointSource::kBraking;
      generator_.start_brake(odom_.v, now);
      emit(BridgeEventType::kTrajectoryStale, now,
           fmt("trajectory %.3f s old (> %.3f s): braking to hover from %.2f m/s",
               now - traj_rx_, params_.trajectory_timeout_s, odom_.v.norm()));
    }
    if (source_ == SetpointSource::kBraking && !generator_.braking(now)) {
      source_ = SetpointSource::kHold;
      hold_p_ = odom_.p;
      emit(BridgeEventType::kHoverReached, now,
           fmt("braked: holding at (%.2f, %.2f, %.2f) E", hold_p_.x(), hold_p_.y(), hold_p_.z()));
    }
  } else {
    source_ = SetpointSource::kHold;
  }
  if (now < next_setpoint_) return;
  const double period = 1.0 / params_.setpoint_rate_hz;
  next_setpoint_ += period;
  if (next_setpoint_ <= now) next_setpoint_ = now + period;
  switch (source_) {
    case SetpointSource::kTrajectory: out_.setpoint = generator_.track(traj_, now, offset_s); break;
    case SetpointSource::kBraking: out_.setpoint = generator_.brake(now, offset_s); break;
    default: out_.setpoint = generator_.hold(hold_p_, now, offset_s); break;
  }
  out_.publish_setpoint = true;
  out_.source = source_;
}

const OffboardOutputs& OffboardStateMachine::update(TimeS now, const OffboardInputs& in) {
  out_.publish_heartbeat = out_.publish_setpoint = out_.publish_command = false;
  out_.source = SetpointSource::kNone;
  out_.events.clear();
  const double off = in.px4_offset_s;

  const bool odom_new = in.odometry != nullptr;
  if (odom_new) {
    odom_ = *in.odometry;
    odom_rx_ = now;
    have_odom_ = true;
  }
  if (in.trajectory) {
    traj_ = *in.trajectory;
    traj_rx_ = now;
    have_traj_ = true;
  }
  if (in.status) {
    status_ = *in.status;
    have_status_ = true;
  }

  // Odometry watchdog and (re)start.
  if (state_ == OffboardState::kWaitOdometry) {
    if (!odom_new) return out_;
    enter_streaming(now, BridgeEventType::kOdometryReceived,
                    fmt("first odometry at (%.2f, %.2f, %.2f) E: streaming heartbeat + hold",
                        odom_.p.x(), odom_.p.y(), odom_.p.z()));
  } else if (state_ == OffboardState::kOdometryLost) {
    if (!odom_new) return out_;
    enter_streaming(now, BridgeEventType::kOdometryRestored,
                    fmt("odometry back at (%.2f, %.2f, %.2f) E: warm-up again", odom_.p.x(),
                        odom_.p.y(), odom_.p.z()));
  } else if (now - odom_rx_ > params_.odometry_timeout_s) {
    pending_ = retry_scheduled_ = false;
    retries_used_ = 0;
    source_ = SetpointSource::kNone;
    transition(OffboardState::kOdometryLost, BridgeEventType::kOdometryLost, now,
               fmt("no odometry for %.3f s (> %.3f s): stopped heartbeat and setpoints",
                   now - odom_rx_, params_.odometry_timeout_s));
    return out_;
  }

  for (const Px4CommandAck& ack : in.acks) handle_ack(ack, now, off);
  if (pending_ && now - pending_since_ > params_.ack_timeout_s)
    command_failed(now, off, true, fmt("no ack within %.3f s", params_.ack_timeout_s));
  if (retry_scheduled_ && now >= retry_at_) {
    ++retries_used_;
    send_command(pending_cmd_, pending_p1_, pending_p2_, now, off);
    emit(BridgeEventType::kCommandRetry, now,
         std::string(command_name(pending_cmd_)) + ": retry " + std::to_string(retries_used_) +
             "/" + std::to_string(params_.command_retries));
  }

  const bool armed_offboard = have_status_ && status_.armed() && status_.offboard();
  switch (state_) {
    case OffboardState::kWarmup:
      if (now - stream_start_ >= params_.warmup_s) {
        if (params_.auto_arm) {
          emit(BridgeEventType::kWarmupDone, now,
               fmt("heartbeat streamed %.2f s: requesting offboard", now - stream_start_));
          send_command(Px4VehicleCommand::kDoSetMode, 1.0f, 6.0f, now, off);
          transition(OffboardState::kRequestOffboard, BridgeEventType::kOffboardRequested, now,
                     "VehicleCommand 176 (param1 1, param2 6: offboard) sent");
        } else {
          transition(OffboardState::kWaitArmedOffboard, BridgeEventType::kWarmupDone, now,
                     fmt("heartbeat streamed %.2f s: offboard-ready, waiting for the operator to "
                         "arm and switch to offboard (auto_arm off)", now - stream_start_));
        }
      }
      break;
    case OffboardState::kRequestOffboard:
    case OffboardState::kRequestArm:
    case OffboardState::kWaitArmedOffboard:
    case OffboardState::kGaveUp:
      if (armed_offboard) {
        pending_ = retry_scheduled_ = false;
        retries_used_ = 0;
        transition(OffboardState::kActive, BridgeEventType::kOffboardActive, now,
                   "vehicle armed and in offboard: active");
      }
      break;
    case OffboardState::kActive:
      if (!armed_offboard) {
        hold_p_ = odom_.p;
        transition(OffboardState::kWaitArmedOffboard, BridgeEventType::kOffboardLeft, now,
                   std::string("vehicle left offboard (") + (status_.armed() ? "armed" : "disarmed") +
                       ", nav_state " + std::to_string(status_.nav_state) +
                       "): holding, waiting for operator");
      }
      break;
    default:
      break;
  }

  // Streaming: heartbeat and setpoint, each at its own rate.
  if (now >= next_heartbeat_) {
    const double period = 1.0 / params_.offboard_rate_hz;
    next_heartbeat_ += period;
    if (next_heartbeat_ <= now) next_heartbeat_ = now + period;
    out_.heartbeat = Px4OffboardControlMode{};
    out_.heartbeat.timestamp = time_to_px4_us(now, off);
    out_.publish_heartbeat = true;
  }
  update_setpoint(now, off);
  return out_;
}

}  // namespace dynavoid::bridge
