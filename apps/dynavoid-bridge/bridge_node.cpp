#include "bridge_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "MotionPrimitive.h"
#include "MotionPrimitivePubSubTypes.h"
#include "VehicleState.h"
#include "VehicleStatePubSubTypes.h"
#include "dynavoid/bridge/odometry.hpp"
#include "dynavoid/bridge/offboard.hpp"
#include "dynavoid/bridge/px4_time.hpp"
#include "dynavoid/bridge/topics.hpp"
#include "dynavoid/common/convert.hpp"
#include "dynavoid/runtime/node.hpp"
#include "px4/OffboardControlMode.h"
#include "px4/OffboardControlModePubSubTypes.h"
#include "px4/TrajectorySetpoint.h"
#include "px4/TrajectorySetpointPubSubTypes.h"
#include "px4/VehicleCommand.h"
#include "px4/VehicleCommandAck.h"
#include "px4/VehicleCommandAckPubSubTypes.h"
#include "px4/VehicleCommandPubSubTypes.h"
#include "px4/VehicleLocalPosition.h"
#include "px4/VehicleLocalPositionPubSubTypes.h"
#include "px4/VehicleOdometry.h"
#include "px4/VehicleOdometryPubSubTypes.h"
#include "px4/VehicleStatus.h"
#include "px4/VehicleStatusPubSubTypes.h"

namespace dynavoid::bridge_node {

namespace px4 = px4_msgs::msg::dds_;
using bridge::BridgeEventType;
using bridge::OffboardState;
using runtime::Qos;

// --- params -------------------------------------------------------------------

runtime::Validation BridgeNodeParams::validate() const {
  if (auto v = core.validate()) return v;
  if (vehicle_state_topic.empty()) return runtime::Invalid{"vehicle_state_topic", "must not be empty"};
  if (trajectory_topic.empty()) return runtime::Invalid{"trajectory_topic", "must not be empty"};
  if (update_rate_hz != 0)
    return runtime::require_range("update_rate_hz", update_rate_hz,
                                  std::max(core.setpoint_rate_hz, core.offboard_rate_hz), 2000.0);
  return std::nullopt;
}

double BridgeNodeParams::effective_update_rate_hz() const {
  return update_rate_hz > 0 ? update_rate_hz
                            : 2.0 * std::max(core.setpoint_rate_hz, core.offboard_rate_hz);
}

void read(runtime::ParamReader& r, BridgeNodeParams& p) {
  bridge::read(r, p.core);
  r.get("vehicle_state_topic", p.vehicle_state_topic);
  r.get("trajectory_topic", p.trajectory_topic);
  r.get("update_rate_hz", p.update_rate_hz);
}

// --- px4_msgs <-> core mirrors -------------------------------------------------

namespace {

bridge::Px4Odometry from_px4(const px4::VehicleOdometry_& m) {
  bridge::Px4Odometry o;
  o.timestamp = m.timestamp();
  o.timestamp_sample = m.timestamp_sample();
  o.pose_frame = m.pose_frame();
  o.position = m.position();
  o.q = m.q();
  o.velocity_frame = m.velocity_frame();
  o.velocity = m.velocity();
  o.angular_velocity = m.angular_velocity();
  o.reset_counter = m.reset_counter();
  return o;
}

bridge::Px4LocalAcceleration from_px4(const px4::VehicleLocalPosition_& m) {
  bridge::Px4LocalAcceleration a;
  a.timestamp_sample = m.timestamp_sample();
  a.a = {m.ax(), m.ay(), m.az()};
  return a;
}

bridge::Px4Status from_px4(const px4::VehicleStatus_& m) {
  bridge::Px4Status s;
  s.timestamp = m.timestamp();
  s.arming_state = m.arming_state();
  s.nav_state = m.nav_state();
  return s;
}

bridge::Px4CommandAck from_px4(const px4::VehicleCommandAck_& m) {
  bridge::Px4CommandAck a;
  a.timestamp = m.timestamp();
  a.command = m.command();
  a.result = m.result();
  a.result_param1 = m.result_param1();
  a.result_param2 = m.result_param2();
  return a;
}

void to_px4(const bridge::Px4OffboardControlMode& c, px4::OffboardControlMode_& m) {
  m.timestamp(c.timestamp);
  m.position(c.position);
  m.velocity(c.velocity);
  m.acceleration(c.acceleration);
  m.attitude(c.attitude);
  m.body_rate(c.body_rate);
  m.thrust_and_torque(c.thrust_and_torque);
  m.direct_actuator(c.direct_actuator);
}

void to_px4(const bridge::Px4TrajectorySetpoint& s, px4::TrajectorySetpoint_& m) {
  m.timestamp(s.timestamp);
  m.position(s.position);
  m.velocity(s.velocity);
  m.acceleration(s.acceleration);
  m.jerk(s.jerk);
  m.yaw(s.yaw);
  m.yawspeed(s.yawspeed);
}

void to_px4(const bridge::Px4VehicleCommand& c, px4::VehicleCommand_& m) {
  m.timestamp(c.timestamp);
  m.param1(c.param1);
  m.param2(c.param2);
  m.param3(c.param3);
  m.param4(c.param4);
  m.param5(c.param5);
  m.param6(c.param6);
  m.param7(c.param7);
  m.command(c.command);
  m.target_system(c.target_system);
  m.target_component(c.target_component);
  m.source_system(c.source_system);
  m.source_component(c.source_component);
  m.confirmation(c.confirmation);
  m.from_external(c.from_external);
}

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

/// A primitive the setpoint generator can sample: everything finite except yaw (NaN =
/// the bridge chooses), t_v, t_hold, t_settle >= 0.
const char* check_primitive(const MotionPrimitive& m) {
  if (!std::isfinite(m.t0)) return "t0 (header.stamp) not finite";
  if (!finite3(m.p0) || !finite3(m.v0) || !finite3(m.a0)) return "start state not finite";
  if (!finite3(m.jerk)) return "jerk not finite";
  if (!std::isfinite(m.t_v) || m.t_v < 0) return "t_v not finite or negative";
  if (!std::isfinite(m.t_hold) || m.t_hold < 0) return "t_hold not finite or negative";
  if (!finite3(m.settle_jerk)) return "settle_jerk not finite";
  if (!std::isfinite(m.t_settle) || m.t_settle < 0) return "t_settle not finite or negative";
  if (!finite3(m.v_des)) return "v_des not finite";
  if (std::isinf(m.yaw)) return "yaw infinite";
  return nullptr;
}

bool is_warning(BridgeEventType t) {
  switch (t) {
    case BridgeEventType::kCommandRejected:
    case BridgeEventType::kCommandTimeout:
    case BridgeEventType::kCommandRetry:
    case BridgeEventType::kCommandGaveUp:
    case BridgeEventType::kOffboardLeft:
    case BridgeEventType::kTrajectoryStale:
    case BridgeEventType::kOdometryLost:
      return true;
    default:
      return false;
  }
}

std::string event_counter(BridgeEventType t) { return std::string("event_") + bridge::to_string(t); }

// --- the node ------------------------------------------------------------------

class BridgeNode {
 public:
  BridgeNode(runtime::NodeContext& ctx, const BridgeNodeParams& params)
      : ctx_(ctx),
        p_(params),
        topics_(bridge::make_px4_topics(p_.core.ns)),
        sm_(p_.core),
        state_writer_(ctx.participant(), p_.vehicle_state_topic, Qos::kState),
        heartbeat_writer_(ctx.participant(), topics_.offboard_control_mode, Qos::kPx4In),
        setpoint_writer_(ctx.participant(), topics_.trajectory_setpoint, Qos::kPx4In),
        command_writer_(ctx.participant(), topics_.vehicle_command, Qos::kPx4In),
        odom_reader_(ctx.participant(), topics_.vehicle_odometry, Qos::kPx4Out,
                     [this](const px4::VehicleOdometry_& m, const auto&) { on_odometry(m); }),
        local_pos_reader_(ctx.participant(), topics_.vehicle_local_position, Qos::kPx4Out,
                          [this](const px4::VehicleLocalPosition_& m, const auto&) { on_local_position(m); }),
        status_reader_(ctx.participant(), topics_.vehicle_status, Qos::kPx4Out,
                       [this](const px4::VehicleStatus_& m, const auto&) { on_status(m); }),
        ack_reader_(ctx.participant(), topics_.vehicle_command_ack, Qos::kPx4Out,
                    [this](const px4::VehicleCommandAck_& m, const auto&) { on_ack(m); }),
        traj_reader_(ctx.participant(), p_.trajectory_topic, Qos::kCommand,
                     [this](const msg::MotionPrimitive& m, const auto&) { on_trajectory(m); }) {
    acks_.reserve(8);
    auto& d = ctx_.diag();
    for (const char* c : {"odometry_received", "odometry_rejected", "odometry_out_of_order",
                          "odometry_time_reset", "vehicle_state_published", "local_position_received",
                          "status_received", "acks_received", "acks_ignored", "trajectory_received",
                          "trajectory_rejected", "heartbeats_sent", "setpoints_sent", "commands_sent",
                          "write_failed"})
      d.declare(c);
    for (std::size_t i = 0; i < bridge::kBridgeEventTypeCount; ++i)
      d.declare(event_counter(static_cast<BridgeEventType>(i)));

    for (runtime::ReaderBase* r : std::initializer_list<runtime::ReaderBase*>{
             &odom_reader_, &local_pos_reader_, &status_reader_, &ack_reader_, &traj_reader_})
      ctx_.loop().add(*r);
    const double rate = p_.effective_update_rate_hz();
    ctx_.loop().every(std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::duration<double>(1.0 / rate)),
                      [this] { step(); });
    spdlog::info("bridge: {} + {} -> {}; {} -> {} | {} | {} (setpoints {:.0f} Hz, heartbeat {:.0f} Hz, "
                 "update {:.0f} Hz, auto_arm {}, time_sync {})",
                 topics_.vehicle_odometry, topics_.vehicle_local_position, p_.vehicle_state_topic,
                 p_.trajectory_topic, topics_.trajectory_setpoint, topics_.offboard_control_mode,
                 topics_.vehicle_command, p_.core.setpoint_rate_hz, p_.core.offboard_rate_hz, rate,
                 p_.core.auto_arm, bridge::to_string(p_.core.time_sync));
  }

 private:
  double px4_offset() const {
    return p_.core.time_sync == bridge::TimeSync::kEstimate ? clock_offset_.offset() : 0.0;
  }

  void on_odometry(const px4::VehicleOdometry_& m) {
    runtime::ScopedTimer timer(ctx_.diag(), "odometry");
    ctx_.diag().count("odometry_received");
    const bridge::Px4Odometry odom = from_px4(m);
    if (have_odom_stamp_ && odom.timestamp_sample <= last_odom_sample_us_) {
      // A repeat (TRANSIENT_LOCAL history after a reconnect) or an old sample; a jump
      // back of more than a second is a PX4 restart and is taken as a new time base.
      if (last_odom_sample_us_ - odom.timestamp_sample < 1'000'000) {
        ctx_.diag().count("odometry_out_of_order");
        DYNAVOID_WARN_THROTTLED(ctx_.throttle(), "odom_order",
                                "vehicle_odometry timestamp_sample {} us not after the previous {} us: skipped",
                                odom.timestamp_sample, last_odom_sample_us_);
        return;
      }
      ctx_.diag().count("odometry_time_reset");
      spdlog::warn("vehicle_odometry time went back {:.3f} s (PX4 restarted?): new time base",
                   1e-6 * static_cast<double>(last_odom_sample_us_ - odom.timestamp_sample));
      clock_offset_.reset();
    }
    if (p_.core.time_sync == bridge::TimeSync::kEstimate)
      clock_offset_.observe(odom.timestamp, ctx_.clock().now_s());
    const bridge::Px4LocalAcceleration* accel =
        (p_.core.use_local_position_accel && have_accel_) ? &accel_ : nullptr;
    const bridge::OdometryResult r =
        bridge::to_vehicle_state(odom, accel, px4_offset(), p_.core.accel_max_age_s);
    if (!r.ok()) {
      ctx_.diag().count("odometry_rejected");
      DYNAVOID_WARN_THROTTLED(ctx_.throttle(), "odom_reject", "vehicle_odometry rejected: {}",
                              bridge::to_string(r.reject));
      return;
    }
    have_odom_stamp_ = true;
    last_odom_sample_us_ = odom.timestamp_sample;
    odom_state_ = r.state;
    odom_new_ = true;

    convert::to_msg(r.state, state_msg_);
    state_msg_.header().seq(state_seq_++);
    state_msg_.armed(have_status_ && status_.armed());
    state_msg_.offboard(have_status_ && status_.offboard());
    if (state_writer_.write(state_msg_))
      ctx_.diag().count("vehicle_state_published");
    else
      ctx_.diag().count("write_failed");
  }

  void on_local_position(const px4::VehicleLocalPosition_& m) {
    ctx_.diag().count("local_position_received");
    accel_ = from_px4(m);
    have_accel_ = true;
  }

  void on_status(const px4::VehicleStatus_& m) {
    ctx_.diag().count("status_received");
    status_ = from_px4(m);
    have_status_ = true;
    status_new_ = true;
  }

  void on_ack(const px4::VehicleCommandAck_& m) {
    ctx_.diag().count("acks_received");
    if (acks_.size() >= 64) acks_.erase(acks_.begin());  // bounded if the timer stalls
    acks_.push_back(from_px4(m));
  }

  void on_trajectory(const msg::MotionPrimitive& m) {
    runtime::ScopedTimer timer(ctx_.diag(), "trajectory");
    ctx_.diag().count("trajectory_received");
    MotionPrimitive prim = convert::from_msg(m);
    if (const char* why = check_primitive(prim)) {
      ctx_.diag().count("trajectory_rejected");
      DYNAVOID_WARN_THROTTLED(ctx_.throttle(), "traj_reject", "{} rejected: {}", p_.trajectory_topic, why);
      return;
    }
    traj_ = prim;
    traj_new_ = true;
  }

  void step() {
    runtime::ScopedTimer timer(ctx_.diag(), "offboard");
    const double now = ctx_.clock().now_s();
    bridge::OffboardInputs in;
    in.odometry = odom_new_ ? &odom_state_ : nullptr;
    in.trajectory = traj_new_ ? &traj_ : nullptr;
    in.status = status_new_ ? &status_ : nullptr;
    in.acks = acks_;
    in.px4_offset_s = px4_offset();
    const bridge::OffboardOutputs& out = sm_.update(now, in);
    odom_new_ = traj_new_ = status_new_ = false;
    acks_.clear();

    if (out.publish_command) {
      to_px4(out.command, command_msg_);
      count_write(command_writer_.write(command_msg_), "commands_sent");
    }
    if (out.publish_heartbeat) {
      to_px4(out.heartbeat, heartbeat_msg_);
      count_write(heartbeat_writer_.write(heartbeat_msg_), "heartbeats_sent");
    }
    if (out.publish_setpoint) {
      to_px4(out.setpoint, setpoint_msg_);
      count_write(setpoint_writer_.write(setpoint_msg_), "setpoints_sent");
    }
    for (const bridge::BridgeEvent& e : out.events) {
      ctx_.diag().count(event_counter(e.type));
      if (is_warning(e.type))
        spdlog::warn("[{}] {} -> {}: {}", bridge::to_string(e.type), e.time, bridge::to_string(e.state), e.text);
      else
        spdlog::info("[{}] {} -> {}: {}", bridge::to_string(e.type), e.time, bridge::to_string(e.state), e.text);
    }
    if (const std::uint64_t ignored = sm_.ignored_acks(); ignored > ignored_acks_reported_) {
      ctx_.diag().count("acks_ignored", ignored - ignored_acks_reported_);
      ignored_acks_reported_ = ignored;
    }
    update_health();
  }

  void count_write(bool ok, const char* counter) { ctx_.diag().count(ok ? counter : "write_failed"); }

  void update_health() {
    const OffboardState s = sm_.state();
    if (s == last_state_) return;
    last_state_ = s;
    switch (s) {
      case OffboardState::kWaitOdometry:
        ctx_.set_health(runtime::Health::kWarn, "waiting for " + topics_.vehicle_odometry);
        break;
      case OffboardState::kOdometryLost:
        ctx_.set_health(runtime::Health::kError, "odometry lost: streaming stopped");
        break;
      case OffboardState::kGaveUp:
        ctx_.set_health(runtime::Health::kWarn, "commands not accepted: waiting for the operator");
        break;
      default:
        ctx_.set_health(runtime::Health::kOk, bridge::to_string(s));
        break;
    }
  }

  runtime::NodeContext& ctx_;
  const BridgeNodeParams p_;
  const bridge::Px4Topics topics_;
  bridge::OffboardStateMachine sm_;
  bridge::Px4ClockOffset clock_offset_;

  runtime::Writer<msg::VehicleStatePubSubType> state_writer_;
  runtime::Writer<px4::OffboardControlMode_PubSubType> heartbeat_writer_;
  runtime::Writer<px4::TrajectorySetpoint_PubSubType> setpoint_writer_;
  runtime::Writer<px4::VehicleCommand_PubSubType> command_writer_;
  runtime::Reader<px4::VehicleOdometry_PubSubType> odom_reader_;
  runtime::Reader<px4::VehicleLocalPosition_PubSubType> local_pos_reader_;
  runtime::Reader<px4::VehicleStatus_PubSubType> status_reader_;
  runtime::Reader<px4::VehicleCommandAck_PubSubType> ack_reader_;
  runtime::Reader<msg::MotionPrimitivePubSubType> traj_reader_;

  // Inputs gathered between two state-machine steps.
  VehicleState odom_state_;
  bool odom_new_ = false;
  bool have_odom_stamp_ = false;
  std::uint64_t last_odom_sample_us_ = 0;
  bridge::Px4LocalAcceleration accel_;
  bool have_accel_ = false;
  bridge::Px4Status status_;
  bool have_status_ = false;
  bool status_new_ = false;
  std::vector<bridge::Px4CommandAck> acks_;
  MotionPrimitive traj_;
  bool traj_new_ = false;

  // Reused output samples.
  msg::VehicleState state_msg_;
  std::uint32_t state_seq_ = 0;
  px4::OffboardControlMode_ heartbeat_msg_;
  px4::TrajectorySetpoint_ setpoint_msg_;
  px4::VehicleCommand_ command_msg_;

  std::uint64_t ignored_acks_reported_ = 0;
  OffboardState last_state_ = static_cast<OffboardState>(255);
};

}  // namespace

int run_bridge(runtime::NodeContext& ctx, const BridgeNodeParams& params) {
  BridgeNode node(ctx, params);
  return ctx.run();
}

}  // namespace dynavoid::bridge_node
