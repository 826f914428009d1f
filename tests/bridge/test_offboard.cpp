// The offboard state machine, driven with a simulated 100 Hz loop (GIVEN/WHEN/THEN).
#include <algorithm>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "dynavoid/bridge/offboard.hpp"

using namespace dynavoid;
using namespace dynavoid::bridge;
using Eigen::Vector3d;

namespace {

constexpr double kDt = 0.01;

/// Runs the state machine like the node does: one update per 10 ms tick.
struct Harness {
  explicit Harness(BridgeParams params) : p(std::move(params)), sm(p) {
    odom.p = Vector3d(1, 2, 3);
    odom.q = Eigen::Quaterniond::Identity();
  }

  BridgeParams p;
  OffboardStateMachine sm;
  TimeS t = 0;
  int step_index = 0;
  VehicleState odom;
  Px4Status status;
  bool status_known = false;
  std::vector<Px4CommandAck> acks;  // delivered on the next step

  int heartbeats = 0, setpoints = 0;
  TimeS first_heartbeat = -1;
  std::vector<std::pair<TimeS, Px4VehicleCommand>> commands;
  std::vector<BridgeEvent> events;
  Px4TrajectorySetpoint last_sp;
  SetpointSource last_source = SetpointSource::kNone;
  bool published_anything = false;  // in the last step

  void step(bool with_odom = true, const MotionPrimitive* traj = nullptr) {
    t = step_index++ * kDt;
    OffboardInputs in;
    in.odometry = with_odom ? &odom : nullptr;
    in.trajectory = traj;
    in.status = status_known ? &status : nullptr;
    in.acks = acks;
    const OffboardOutputs& out = sm.update(t, in);
    acks.clear();
    published_anything = out.publish_heartbeat || out.publish_setpoint || out.publish_command;
    if (out.publish_heartbeat) {
      ++heartbeats;
      if (first_heartbeat < 0) first_heartbeat = t;
    }
    if (out.publish_setpoint) {
      ++setpoints;
      last_sp = out.setpoint;
      last_source = out.source;
    }
    if (out.publish_command) commands.emplace_back(t, out.command);
    events.insert(events.end(), out.events.begin(), out.events.end());
  }
  void run(double seconds, bool with_odom = true, const MotionPrimitive* traj = nullptr) {
    const int n = static_cast<int>(seconds / kDt + 0.5);
    for (int i = 0; i < n; ++i) step(with_odom, traj);
  }
  void set_status(bool armed, bool offboard) {
    status_known = true;
    status.arming_state = armed ? Px4Status::kArmingStateArmed : 1;
    status.nav_state = offboard ? Px4Status::kNavStateOffboard : 4;
  }
  void ack(std::uint32_t command, std::uint8_t result) {
    Px4CommandAck a;
    a.command = command;
    a.result = result;
    acks.push_back(a);
  }
  bool has_event(BridgeEventType type) const {
    return std::any_of(events.begin(), events.end(), [&](const BridgeEvent& e) { return e.type == type; });
  }
  /// Runs until a command is published (at most `max_s`).
  bool run_until_command(double max_s) {
    const std::size_t n0 = commands.size();
    for (int i = 0; i < static_cast<int>(max_s / kDt); ++i) {
      step();
      if (commands.size() > n0) return true;
    }
    return false;
  }
};

BridgeParams auto_params() {
  BridgeParams p;
  p.auto_arm = true;
  p.command_retries = 2;
  p.ack_timeout_s = 0.5;
  return p;
}

MotionPrimitive hover_primitive(TimeS t0, const Vector3d& p0) {
  MotionPrimitive m;
  m.t0 = t0;
  m.p0 = p0;
  m.v0 = Vector3d(1, 0, 0);
  m.v_des = m.v0;
  m.yaw = std::nan("");
  return m;
}

/// Brings a harness (auto_arm off) to Active.
void bring_to_active(Harness& h) {
  h.run(1.2);
  h.set_status(true, true);
  h.step();
  ASSERT_EQ(h.sm.state(), OffboardState::kActive);
}

}  // namespace

TEST(BridgeOffboard, NothingIsPublishedBeforeOdometry) {
  Harness h(auto_params());
  h.run(2.0, /*with_odom=*/false);
  EXPECT_EQ(h.heartbeats + h.setpoints, 0);
  EXPECT_TRUE(h.commands.empty());
  EXPECT_EQ(h.sm.state(), OffboardState::kWaitOdometry);
}

TEST(BridgeOffboard, StreamsHeartbeatAndHoldAtConfiguredRates) {
  // GIVEN offboard_rate 20 Hz, setpoint_rate 50 Hz
  BridgeParams p;
  p.offboard_rate_hz = 20;
  p.setpoint_rate_hz = 50;
  Harness h(p);
  // WHEN 1 s of odometry
  h.run(1.0);
  // THEN 20 heartbeats and 50 setpoints, holding the first odometry position (NED)
  EXPECT_EQ(h.heartbeats, 20);
  EXPECT_EQ(h.setpoints, 50);
  EXPECT_EQ(h.last_source, SetpointSource::kHold);
  EXPECT_FLOAT_EQ(h.last_sp.position[0], 2.0f);
  EXPECT_FLOAT_EQ(h.last_sp.position[1], 1.0f);
  EXPECT_FLOAT_EQ(h.last_sp.position[2], -3.0f);
  EXPECT_TRUE(h.has_event(BridgeEventType::kOdometryReceived));
  EXPECT_TRUE(h.sm.event_counts()[static_cast<std::size_t>(BridgeEventType::kOdometryReceived)] == 1);
}

TEST(BridgeOffboard, NoModeOrArmRequestBeforeOneSecondOfHeartbeat) {
  // GIVEN auto_arm
  Harness h(auto_params());
  // WHEN streaming starts
  ASSERT_TRUE(h.run_until_command(3.0));
  // THEN the first command (176, offboard) comes >= 1 s after the first heartbeat
  const auto& [t_cmd, cmd] = h.commands.front();
  EXPECT_GE(t_cmd - h.first_heartbeat, 1.0 - 1e-9);
  EXPECT_GE(h.heartbeats, 20);
  EXPECT_EQ(cmd.command, 176u);
  EXPECT_FLOAT_EQ(cmd.param1, 1.0f);
  EXPECT_FLOAT_EQ(cmd.param2, 6.0f);
  EXPECT_TRUE(cmd.from_external);
  EXPECT_EQ(cmd.target_system, 1);
  EXPECT_EQ(h.sm.state(), OffboardState::kRequestOffboard);
}

TEST(BridgeOffboard, WithoutAutoArmNoCommandIsEverSent) {
  Harness h(BridgeParams{});
  h.run(5.0);
  EXPECT_TRUE(h.commands.empty());
  EXPECT_EQ(h.sm.state(), OffboardState::kWaitArmedOffboard);
  // WHEN the operator arms and switches to offboard THEN active
  h.set_status(true, true);
  h.step();
  EXPECT_EQ(h.sm.state(), OffboardState::kActive);
  EXPECT_TRUE(h.has_event(BridgeEventType::kOffboardActive));
}

TEST(BridgeOffboard, AutoArmFullSequence) {
  Harness h(auto_params());
  ASSERT_TRUE(h.run_until_command(3.0));
  // WHEN PX4 accepts offboard THEN arm (400, param1 1) is sent
  h.ack(176, Px4CommandAck::kAccepted);
  h.step();
  ASSERT_EQ(h.commands.size(), 2u);
  EXPECT_EQ(h.commands[1].second.command, 400u);
  EXPECT_FLOAT_EQ(h.commands[1].second.param1, 1.0f);
  EXPECT_EQ(h.sm.state(), OffboardState::kRequestArm);
  // WHEN PX4 accepts arming THEN wait for the status, then active
  h.ack(400, Px4CommandAck::kAccepted);
  h.step();
  EXPECT_EQ(h.sm.state(), OffboardState::kWaitArmedOffboard);
  h.set_status(true, true);
  h.step();
  EXPECT_EQ(h.sm.state(), OffboardState::kActive);
  EXPECT_EQ(h.commands.size(), 2u);
}

TEST(BridgeOffboard, RetriesOnRejectedAckThenGivesUp) {
  // GIVEN command_retries 2, ack_timeout 0.5 s
  Harness h(auto_params());
  ASSERT_TRUE(h.run_until_command(3.0));
  // WHEN PX4 denies the mode switch every time
  for (int attempt = 0; attempt < 3; ++attempt) {
    h.ack(176, Px4CommandAck::kDenied);
    h.step();
    if (attempt < 2) {
      // THEN it is re-sent after ack_timeout_s, with confirmation = retry index
      ASSERT_TRUE(h.run_until_command(1.0)) << attempt;
      EXPECT_EQ(h.commands.back().second.command, 176u);
      EXPECT_EQ(h.commands.back().second.confirmation, attempt + 1);
      const TimeS gap = h.commands.back().first - h.commands[h.commands.size() - 2].first;
      EXPECT_GE(gap, 0.5 - 1e-9);
    }
  }
  // AND after 1 + 2 attempts it gives up, still streaming
  EXPECT_EQ(h.commands.size(), 3u);
  EXPECT_EQ(h.sm.state(), OffboardState::kGaveUp);
  EXPECT_EQ(h.sm.count(BridgeEventType::kCommandRejected), 3u);
  EXPECT_EQ(h.sm.count(BridgeEventType::kCommandRetry), 2u);
  EXPECT_EQ(h.sm.count(BridgeEventType::kCommandGaveUp), 1u);
  h.run(2.0);
  EXPECT_EQ(h.commands.size(), 3u);
  EXPECT_TRUE(h.published_anything);
}

TEST(BridgeOffboard, RetriesWhenNoAckArrives) {
  Harness h(auto_params());
  ASSERT_TRUE(h.run_until_command(3.0));
  const TimeS t_first = h.commands.back().first;
  ASSERT_TRUE(h.run_until_command(1.0));
  EXPECT_NEAR(h.commands.back().first - t_first, 0.51, 0.011);  // first tick after 0.5 s
  EXPECT_EQ(h.sm.count(BridgeEventType::kCommandTimeout), 1u);
}

TEST(BridgeOffboard, IgnoresAcksOfOtherCommands) {
  Harness h(auto_params());
  ASSERT_TRUE(h.run_until_command(3.0));
  h.ack(400, Px4CommandAck::kAccepted);  // not the pending 176
  h.step();
  EXPECT_EQ(h.sm.state(), OffboardState::kRequestOffboard);
  EXPECT_EQ(h.sm.ignored_acks(), 1u);
}

TEST(BridgeOffboard, TracksTrajectoryThenBrakesToHoverWhenStaleThenResumes) {
  BridgeParams p;
  p.a_max = 5.0;
  Harness h(p);
  bring_to_active(h);
  // WHEN a trajectory arrives
  MotionPrimitive m = hover_primitive(h.t, h.odom.p);
  h.step(true, &m);
  h.run(0.1);
  EXPECT_EQ(h.last_source, SetpointSource::kTrajectory);
  EXPECT_TRUE(h.has_event(BridgeEventType::kTrajectoryTracking));
  // WHEN no new trajectory for > 0.3 s while flying 1 m/s east
  h.odom.v = Vector3d(1, 0, 0);
  h.run(0.15);  // 0.26 s since it arrived
  EXPECT_EQ(h.last_source, SetpointSource::kTrajectory);
  h.run(0.1);
  // THEN it brakes: velocity setpoint below 1 m/s, position not controlled
  EXPECT_EQ(h.last_source, SetpointSource::kBraking);
  EXPECT_TRUE(h.has_event(BridgeEventType::kTrajectoryStale));
  EXPECT_LT(h.last_sp.velocity[1], 1.0f);
  EXPECT_TRUE(std::isnan(h.last_sp.position[0]));
  // AND after |v|/a_max = 0.2 s it holds position where the vehicle is
  h.odom.p = Vector3d(5, 2, 3);
  h.odom.v.setZero();
  h.run(0.25);
  EXPECT_EQ(h.last_source, SetpointSource::kHold);
  EXPECT_TRUE(h.has_event(BridgeEventType::kHoverReached));
  EXPECT_FLOAT_EQ(h.last_sp.position[0], 2.0f);  // NED north = ENU y
  EXPECT_FLOAT_EQ(h.last_sp.position[1], 5.0f);
  // WHEN a new trajectory arrives THEN tracking resumes
  m = hover_primitive(h.t, h.odom.p);
  h.step(true, &m);
  h.step();
  EXPECT_EQ(h.last_source, SetpointSource::kTrajectory);
  EXPECT_EQ(h.sm.count(BridgeEventType::kTrajectoryTracking), 2u);
}

TEST(BridgeOffboard, TrajectoryIsNotTrackedBeforeActive) {
  Harness h(BridgeParams{});
  h.run(0.5);
  MotionPrimitive m = hover_primitive(h.t, Vector3d(9, 9, 9));
  h.step(true, &m);
  h.step();
  EXPECT_EQ(h.last_source, SetpointSource::kHold);
}

TEST(BridgeOffboard, StopsStreamingWhenOdometryIsLostAndResumes) {
  Harness h(BridgeParams{});
  bring_to_active(h);
  // WHEN odometry stops for 0.5 s
  h.run(0.49, /*with_odom=*/false);
  EXPECT_TRUE(h.published_anything || h.sm.state() == OffboardState::kActive);
  h.run(0.05, false);
  // THEN neither heartbeat nor setpoints are published any more
  EXPECT_EQ(h.sm.state(), OffboardState::kOdometryLost);
  EXPECT_TRUE(h.has_event(BridgeEventType::kOdometryLost));
  const int hb = h.heartbeats, sp = h.setpoints;
  h.run(2.0, false);
  EXPECT_EQ(h.heartbeats, hb);
  EXPECT_EQ(h.setpoints, sp);
  // WHEN odometry comes back THEN warm-up again, holding where the vehicle is now
  h.odom.p = Vector3d(-1, -2, 1);
  h.step();
  EXPECT_EQ(h.sm.state(), OffboardState::kWarmup);
  EXPECT_TRUE(h.has_event(BridgeEventType::kOdometryRestored));
  EXPECT_GT(h.heartbeats, hb);
  EXPECT_FLOAT_EQ(h.last_sp.position[0], -2.0f);
  EXPECT_EQ(h.sm.count(BridgeEventType::kOdometryLost), 1u);
}

TEST(BridgeOffboard, LeavingOffboardHoldsAndWaits) {
  Harness h(BridgeParams{});
  bring_to_active(h);
  h.odom.p = Vector3d(3, 3, 3);
  h.set_status(true, false);  // operator switched to another mode
  h.step();
  EXPECT_EQ(h.sm.state(), OffboardState::kWaitArmedOffboard);
  EXPECT_TRUE(h.has_event(BridgeEventType::kOffboardLeft));
  EXPECT_EQ(h.sm.hold_position(), Vector3d(3, 3, 3));
}

TEST(BridgeOffboard, EveryTransitionEmitsOneEvent) {
  Harness h(auto_params());
  ASSERT_TRUE(h.run_until_command(3.0));
  // wait_odometry -> warmup -> (warmup_done) -> request_offboard
  EXPECT_EQ(h.sm.count(BridgeEventType::kOdometryReceived), 1u);
  EXPECT_EQ(h.sm.count(BridgeEventType::kWarmupDone), 1u);
  EXPECT_EQ(h.sm.count(BridgeEventType::kOffboardRequested), 1u);
  for (const BridgeEvent& e : h.events) EXPECT_FALSE(e.text.empty());
}
