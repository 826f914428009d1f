// dynavoid-bridge as a real process against a fake PX4 played by the test: the test
// publishes VehicleOdometry / VehicleStatus / VehicleCommandAck on rt/fmu/out/*,
// answers VehicleCommand 176 / 400 like PX4's commander, and checks what the bridge
// writes on rt/fmu/in/* and dynavoid/vehicle_state:
//   - one vehicle_state per odometry sample, in ENU, stamped with timestamp_sample;
//   - the OffboardControlMode heartbeat at >= 10 Hz before any command;
//   - offboard (176: 1, 6) requested only after >= 1 s of heartbeat, then arm (400: 1);
//   - NED setpoints that follow a published primitive, sampled at now + t_ct;
//   - a stale primitive -> braking -> position hold; no odometry -> streaming stops;
//   - bad odometry / primitives are skipped, the process survives;
//   - the namespace option moves every topic to rt/<ns>/fmu/...
// Domain 43, loopback profile. The clock is the system clock (PX4 stamps in system
// microseconds, time_sync none), so timing checks have generous margins.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "MotionPrimitive.h"
#include "MotionPrimitivePubSubTypes.h"
#include "VehicleState.h"
#include "VehicleStatePubSubTypes.h"
#include "dynavoid/runtime/dds.hpp"
#include "dynavoid/runtime/log.hpp"
#include "process_util.hpp"
#include "px4/OffboardControlMode.h"
#include "px4/OffboardControlModePubSubTypes.h"
#include "px4/TrajectorySetpoint.h"
#include "px4/TrajectorySetpointPubSubTypes.h"
#include "px4/VehicleCommand.h"
#include "px4/VehicleCommandAck.h"
#include "px4/VehicleCommandAckPubSubTypes.h"
#include "px4/VehicleCommandPubSubTypes.h"
#include "px4/VehicleOdometry.h"
#include "px4/VehicleOdometryPubSubTypes.h"
#include "px4/VehicleStatus.h"
#include "px4/VehicleStatusPubSubTypes.h"

using namespace dynavoid;
using namespace dynavoid::runtime;
using dynavoid::test::Process;
using dynavoid::test::read_file;
using namespace std::chrono_literals;
namespace px4 = px4_msgs::msg::dds_;

namespace {

// Each test case runs as its own process (gtest_discover_tests): one lease per
// process gives every case a domain no parallel test or run is using.
const dynavoid::runtime::DomainLease kLease;
const int kDomain = kLease.domain();
const std::string kBin = DYNAVOID_BIN_DIR "/dynavoid-bridge";
const std::string kConfig = DYNAVOID_SOURCE_DIR "/config/bridge.yaml";

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
std::uint64_t to_us(double t) { return static_cast<std::uint64_t>(std::llround(t * 1e6)); }

struct Stamped {
  double rx = 0;  // receive time, s (system clock)
};
struct Heartbeat : Stamped {
  px4::OffboardControlMode_ m;
};
struct Setpoint : Stamped {
  px4::TrajectorySetpoint_ m;
};
struct Command : Stamped {
  px4::VehicleCommand_ m;
};
struct State : Stamped {
  msg::VehicleState m;
};

/// The PX4 side: odometry at 100 Hz at a fixed NED pose, status at 10 Hz, a
/// commander that accepts 176 (offboard) and 400 (arm), and recorders of everything
/// the bridge writes.
class FakePx4 {
 public:
  explicit FakePx4(const std::string& ns = "")
      : part_(ParticipantOptions{kDomain, "fake_px4", "", "loopback"}),
        prefix_(ns.empty() ? "rt/fmu/" : "rt/" + ns + "/fmu/"),
        odom_w_(part_, prefix_ + "out/vehicle_odometry", Qos::kPx4Out),
        status_w_(part_, prefix_ + "out/vehicle_status", Qos::kPx4Out),
        ack_w_(part_, prefix_ + "out/vehicle_command_ack", Qos::kPx4Out),
        traj_w_(part_, "dynavoid/trajectory", Qos::kCommand),
        hb_r_(part_, prefix_ + "in/offboard_control_mode", Qos::kPx4Out),
        sp_r_(part_, prefix_ + "in/trajectory_setpoint", Qos::kPx4Out),
        cmd_r_(part_, prefix_ + "in/vehicle_command", Qos::kPx4Out),
        state_r_(part_, "dynavoid/vehicle_state", Qos::kRecord) {}
  ~FakePx4() { stop(); }

  void start() {
    running_ = true;
    thread_ = std::thread([this] { run(); });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

  std::atomic<bool> publish_odometry{true};
  std::atomic<bool> bad_odometry{false};  // NaN position instead of the real sample
  std::atomic<int> odometry_sent{0};
  std::atomic<bool> armed{false}, offboard{false};
  // NED pose of the vehicle: north 1, east 2, down -1.5; facing north.
  const float pn = 1.0f, pe = 2.0f, pd = -1.5f;

  template <class T>
  std::vector<T> copy(const std::vector<T>& v) {
    std::lock_guard<std::mutex> l(mu_);
    return v;
  }
  std::vector<Heartbeat> heartbeats() { return copy(heartbeats_); }
  std::vector<Setpoint> setpoints() { return copy(setpoints_); }
  std::vector<Command> commands() { return copy(commands_); }
  std::vector<State> states() { return copy(states_); }
  std::vector<std::uint64_t> odom_samples() { return copy(odom_samples_); }

  Writer<msg::MotionPrimitivePubSubType>& trajectory_writer() { return traj_w_; }

 private:
  void run() {
    int tick = 0;
    while (running_) {
      const double t = now_s();
      if (publish_odometry) {
        px4::VehicleOdometry_ o;
        o.timestamp(to_us(t));
        o.timestamp_sample(to_us(t) - 2000);  // estimate 2 ms old
        o.pose_frame(1);
        o.velocity_frame(1);
        o.position({bad_odometry ? NAN : pn, pe, pd});
        o.q({1.0f, 0.0f, 0.0f, 0.0f});
        o.velocity({0.0f, 0.0f, 0.0f});
        o.angular_velocity({0.0f, 0.0f, 0.0f});
        odom_w_.write(o);
        if (!bad_odometry) {
          std::lock_guard<std::mutex> l(mu_);
          odom_samples_.push_back(o.timestamp_sample());
        }
        ++odometry_sent;
      }
      if (tick % 10 == 0) publish_status(t);
      drain(t);
      ++tick;
      std::this_thread::sleep_until(std::chrono::system_clock::time_point(
          std::chrono::duration_cast<std::chrono::system_clock::duration>(
              std::chrono::duration<double>(t + 0.01))));
    }
  }

  void publish_status(double t) {
    px4::VehicleStatus_ s;
    s.timestamp(to_us(t));
    s.arming_state(armed ? 2 : 1);
    s.nav_state(offboard ? 14 : 4);
    status_w_.write(s);
  }

  void drain(double t) {
    Heartbeat hb;
    while (hb_r_.take(hb.m)) {
      hb.rx = now_s();
      std::lock_guard<std::mutex> l(mu_);
      heartbeats_.push_back(hb);
    }
    Setpoint sp;
    while (sp_r_.take(sp.m)) {
      sp.rx = now_s();
      std::lock_guard<std::mutex> l(mu_);
      setpoints_.push_back(sp);
    }
    State st;
    while (state_r_.take(st.m)) {
      st.rx = now_s();
      std::lock_guard<std::mutex> l(mu_);
      states_.push_back(st);
    }
    Command c;
    while (cmd_r_.take(c.m)) {
      c.rx = now_s();
      {
        std::lock_guard<std::mutex> l(mu_);
        commands_.push_back(c);
      }
      px4::VehicleCommandAck_ a;
      a.timestamp(to_us(t));
      a.command(c.m.command());
      a.result(0);
      if (c.m.command() == 176 && c.m.param1() == 1.0f && c.m.param2() == 6.0f)
        offboard = true;
      else if (c.m.command() == 400 && c.m.param1() == 1.0f)
        armed = true;
      else
        a.result(3);  // UNSUPPORTED
      ack_w_.write(a);
      publish_status(t);
    }
  }

  Participant part_;
  std::string prefix_;
  Writer<px4::VehicleOdometry_PubSubType> odom_w_;
  Writer<px4::VehicleStatus_PubSubType> status_w_;
  Writer<px4::VehicleCommandAck_PubSubType> ack_w_;
  Writer<msg::MotionPrimitivePubSubType> traj_w_;
  Reader<px4::OffboardControlMode_PubSubType> hb_r_;
  Reader<px4::TrajectorySetpoint_PubSubType> sp_r_;
  Reader<px4::VehicleCommand_PubSubType> cmd_r_;
  Reader<msg::VehicleStatePubSubType> state_r_;
  std::mutex mu_;
  std::vector<Heartbeat> heartbeats_;
  std::vector<Setpoint> setpoints_;
  std::vector<Command> commands_;
  std::vector<State> states_;
  std::vector<std::uint64_t> odom_samples_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

/// Constant-velocity primitive along +x (ENU) from p0 at t0: p(t) = p0 + v (t - t0).
msg::MotionPrimitive primitive(double t0, const std::array<double, 3>& p0, double v) {
  msg::MotionPrimitive m;
  const double sec = std::floor(t0);
  m.header().stamp().sec(static_cast<std::int32_t>(sec));
  m.header().stamp().nanosec(static_cast<std::uint32_t>(std::llround((t0 - sec) * 1e9)) % 1000000000u);
  m.header().frame_id("E");
  m.p0(p0);
  m.v0({v, 0, 0});
  m.a0({0, 0, 0});
  m.jerk({0, 0, 0});
  m.t_v(0.0);
  m.v_des({v, 0, 0});
  m.waypoint({p0[0] + 10, p0[1], p0[2]});
  m.yaw(0.0);  // face +x (east)
  return m;
}

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

template <class T>
double rate_hz(const std::vector<T>& v, double t_from, double t_to) {
  int n = 0;
  for (const auto& s : v)
    if (s.rx >= t_from && s.rx < t_to) ++n;
  return n / (t_to - t_from);
}

class BridgeVsFakePx4 : public ::testing::Test {
 protected:
  std::unique_ptr<Process> start_bridge(const std::string& log, std::vector<std::string> sets) {
    std::vector<std::string> args = {kBin, "--domain", std::to_string(kDomain), "--dds-profile",
                                     "loopback", "--config", kConfig};
    for (auto& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    log_ = ::testing::TempDir() + "/" + log;
    return std::make_unique<Process>(args, log_);
  }
  std::string log() const { return read_file(log_); }
  std::string log_;
};

}  // namespace

TEST_F(BridgeVsFakePx4, ArmsEntersOffboardTracksPrimitiveBrakesAndStopsWithoutOdometry) {
  FakePx4 px4;
  auto bridge = start_bridge("bridge_px4.log", {"auto_arm=true"});
  ASSERT_TRUE(bridge->started());
  px4.start();

  // GIVEN odometry at 100 Hz: the bridge streams a heartbeat, then asks for offboard, then arm.
  ASSERT_TRUE(wait_for([&] { return px4.armed && px4.offboard; }, 15s)) << log();
  const auto hb = px4.heartbeats();
  const auto cmds = px4.commands();
  ASSERT_FALSE(hb.empty());
  ASSERT_GE(cmds.size(), 2u);
  EXPECT_EQ(cmds[0].m.command(), 176u);
  EXPECT_EQ(cmds[0].m.param1(), 1.0f);
  EXPECT_EQ(cmds[0].m.param2(), 6.0f);
  EXPECT_EQ(cmds[1].m.command(), 400u);
  EXPECT_EQ(cmds[1].m.param1(), 1.0f);
  EXPECT_TRUE(cmds[0].m.from_external());
  const double warmup = cmds[0].rx - hb.front().rx;
  EXPECT_GE(warmup, 0.95) << "offboard requested after only " << warmup << " s of heartbeat";
  EXPECT_LT(warmup, 2.0);
  const double hb_rate = rate_hz(hb, hb.front().rx + 0.1, cmds[0].rx);
  std::printf("heartbeat before offboard: %.1f Hz over %.2f s\n", hb_rate, warmup);
  EXPECT_GE(hb_rate, 10.0);
  // Heartbeat content: position + velocity + acceleration control, microsecond stamps.
  EXPECT_TRUE(hb.back().m.position());
  EXPECT_TRUE(hb.back().m.velocity());
  EXPECT_FALSE(hb.back().m.attitude());
  EXPECT_NEAR(hb.back().m.timestamp() * 1e-6, hb.back().rx, 0.5);

  // Hold setpoints before any trajectory: the first odometry's position, NED.
  {
    const auto sp = px4.setpoints();
    ASSERT_FALSE(sp.empty());
    EXPECT_NEAR(sp.back().m.position()[0], px4.pn, 1e-4);
    EXPECT_NEAR(sp.back().m.position()[1], px4.pe, 1e-4);
    EXPECT_NEAR(sp.back().m.position()[2], px4.pd, 1e-4);
  }

  // vehicle_state: one per odometry sample, ENU, stamp = timestamp_sample, flags follow status.
  ASSERT_TRUE(wait_for([&] {
    const auto st = px4.states();
    return !st.empty() && st.back().m.armed() && st.back().m.offboard();
  }, 3s));
  {
    const auto st = px4.states();
    const auto samples = px4.odom_samples();
    const auto& s = st.back().m;
    EXPECT_NEAR(s.position()[0], px4.pe, 1e-5);  // x east
    EXPECT_NEAR(s.position()[1], px4.pn, 1e-5);  // y north
    EXPECT_NEAR(s.position()[2], -px4.pd, 1e-5); // z up
    // Facing north = yaw +90 deg in ENU: q = (cos 45, 0, 0, sin 45).
    EXPECT_NEAR(std::abs(s.orientation()[0]), std::sqrt(0.5), 1e-5);
    EXPECT_NEAR(std::abs(s.orientation()[3]), std::sqrt(0.5), 1e-5);
    EXPECT_EQ(s.header().frame_id(), "E");
    const std::uint64_t stamp_us = to_us(s.header().stamp().sec() + 1e-9 * s.header().stamp().nanosec());
    EXPECT_NE(std::find_if(samples.begin(), samples.end(),
                           [&](std::uint64_t u) { return u + 1 >= stamp_us && u <= stamp_us + 1; }),
              samples.end())
        << "vehicle_state stamp is not a timestamp_sample";
    // The first samples precede discovery: count odometry samples over the span of the
    // received states; every one of them must have been forwarded (best effort on
    // loopback: allow a few losses).
    auto us = [](const msg::VehicleState& v) {
      return to_us(v.header().stamp().sec() + 1e-9 * v.header().stamp().nanosec());
    };
    const std::uint64_t a = us(st.front().m), b = us(st.back().m);
    const auto in_span = std::count_if(samples.begin(), samples.end(),
                                       [&](std::uint64_t u) { return u + 1 >= a && u <= b + 1; });
    std::printf("vehicle_state: %zu for %ld odometry samples in the same span\n", st.size(),
                static_cast<long>(in_span));
    EXPECT_GE(static_cast<double>(st.size()), 0.95 * static_cast<double>(in_span));
    EXPECT_LE(static_cast<long>(st.size()), static_cast<long>(in_span));
  }

  // WHEN a primitive (1 m/s along +x from the hover point) is published at 20 Hz,
  // THEN setpoints follow it in NED, sampled at now + t_ct (0.01 s), at ~50 Hz.
  const std::array<double, 3> p0 = {px4.pe, px4.pn, -px4.pd};
  const double t0 = now_s();
  const auto traj_msg = primitive(t0, p0, 1.0);
  auto& tw = px4.trajectory_writer();
  ASSERT_TRUE(wait_for([&] { return tw.matched() > 0; }, 5s));
  const double track_from = now_s();
  while (now_s() < track_from + 2.0) {
    auto m = traj_msg;
    tw.write(m);
    std::this_thread::sleep_for(50ms);
  }
  const double track_to = now_s();
  {
    const auto sp = px4.setpoints();
    int checked = 0;
    double max_err = 0;
    for (const auto& s : sp) {
      if (s.rx < track_from + 0.3 || s.rx > track_to) continue;
      const double t = s.m.timestamp() * 1e-6 + 0.01;  // sampled at stamp + t_ct
      const double east = p0[0] + (t - t0);
      max_err = std::max({max_err, std::abs(double(s.m.position()[1]) - east),
                          double(std::abs(s.m.position()[0] - px4.pn)),
                          double(std::abs(s.m.position()[2] - px4.pd))});
      EXPECT_NEAR(s.m.velocity()[0], 0.0, 1e-5);
      EXPECT_NEAR(s.m.velocity()[1], 1.0, 1e-5);
      EXPECT_NEAR(s.m.velocity()[2], 0.0, 1e-5);
      ++checked;
    }
    std::printf("tracking: %d setpoints checked, max position error %.2e m\n", checked, max_err);
    EXPECT_GT(checked, 50);
    EXPECT_LT(max_err, 1e-3);  // float positions of ~3 m
    const double sp_rate = rate_hz(sp, track_from + 0.3, track_to);
    std::printf("setpoint rate while tracking: %.1f Hz\n", sp_rate);
    EXPECT_GT(sp_rate, 45.0);
    EXPECT_LT(sp_rate, 55.0);
    // Yaw: primitive yaw 0 (east) = NED pi/2, reached from north (pi/2 NED... i.e. already there).
    EXPECT_NEAR(sp.back().m.yaw(), M_PI / 2, 1e-3);
    // Heartbeat kept streaming during offboard.
    EXPECT_GE(rate_hz(px4.heartbeats(), track_from, track_to), 10.0);
  }

  // WHEN the primitive stops, THEN after trajectory_timeout_s (0.3 s) the bridge brakes
  // and holds a position with zero velocity.
  const double stop_at = now_s();
  std::this_thread::sleep_for(1500ms);
  {
    const auto sp = px4.setpoints();
    ASSERT_FALSE(sp.empty());
    const auto& last = sp.back().m;
    EXPECT_TRUE(std::isfinite(last.position()[0]));
    EXPECT_NEAR(last.position()[0], px4.pn, 1e-4);  // hold at the (fake, fixed) odometry
    EXPECT_NEAR(last.position()[1], px4.pe, 1e-4);
    EXPECT_NEAR(last.velocity()[0], 0.0, 1e-6);
    EXPECT_NEAR(last.velocity()[1], 0.0, 1e-6);
    EXPECT_NEAR(last.velocity()[2], 0.0, 1e-6);
    // Still tracking until the timeout.
    bool tracked_after_stop = false;
    for (const auto& s : sp)
      if (s.rx > stop_at + 0.05 && s.rx < stop_at + 0.2 && std::abs(s.m.velocity()[1] - 1.0) < 1e-5)
        tracked_after_stop = true;
    EXPECT_TRUE(tracked_after_stop);
  }

  // Bad input is skipped: NaN odometry for 0.3 s gives no vehicle_state, the bridge lives.
  const std::size_t states_before = px4.states().size();
  px4.bad_odometry = true;
  std::this_thread::sleep_for(300ms);
  px4.bad_odometry = false;
  {
    auto bad = primitive(now_s(), {NAN, 0, 0}, 1.0);
    tw.write(bad);
  }
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(bridge->running()) << log();
  EXPECT_LT(px4.states().size() - states_before, 45u);  // ~30 good samples in the last 0.3 s

  // WHEN odometry stops, THEN heartbeat and setpoints stop (PX4's failsafe takes over).
  px4.publish_odometry = false;
  const double lost_at = now_s();
  std::this_thread::sleep_for(1500ms);
  {
    const auto hb2 = px4.heartbeats();
    const auto sp2 = px4.setpoints();
    EXPECT_LT(hb2.back().rx, lost_at + 0.5 + 0.3) << "heartbeat went on without odometry";
    EXPECT_LT(sp2.back().rx, lost_at + 0.5 + 0.3);
  }
  px4.stop();
  EXPECT_EQ(bridge->stop(), 0) << log();
  const std::string l = log();
  for (const char* ev : {"[odometry_received]", "[warmup_done]", "[offboard_requested]", "[arm_requested]",
                         "[offboard_active]", "[trajectory_tracking]", "[trajectory_stale]",
                         "[hover_reached]", "[odometry_lost]"})
    EXPECT_NE(l.find(ev), std::string::npos) << "event " << ev << " not logged:\n" << l;
  EXPECT_NE(l.find("vehicle_odometry rejected"), std::string::npos) << l;
  EXPECT_NE(l.find("rejected: start state not finite"), std::string::npos) << l;
}

TEST_F(BridgeVsFakePx4, WithoutAutoArmOnlyStreamsAndWaitsForTheOperator) {
  FakePx4 px4;
  auto bridge = start_bridge("bridge_px4_noarm.log", {});
  ASSERT_TRUE(bridge->started());
  px4.start();
  ASSERT_TRUE(wait_for([&] { return px4.heartbeats().size() > 40; }, 10s)) << log();
  std::this_thread::sleep_for(1000ms);
  EXPECT_TRUE(px4.commands().empty()) << "auto_arm is off by default: no commands";
  // The operator arms and switches: the bridge becomes active.
  px4.armed = true;
  px4.offboard = true;
  EXPECT_TRUE(wait_for([&] { return log().find("[offboard_active]") != std::string::npos; }, 3s)) << log();
  px4.stop();
  EXPECT_EQ(bridge->stop(), 0);
}

TEST_F(BridgeVsFakePx4, NamespaceMovesEveryPx4Topic) {
  FakePx4 px4("uav1");
  FakePx4 other;  // on rt/fmu/...: must see nothing from the bridge
  other.publish_odometry = false;
  auto bridge = start_bridge("bridge_px4_ns.log", {"namespace=uav1", "auto_arm=true"});
  ASSERT_TRUE(bridge->started());
  px4.start();
  other.start();
  EXPECT_TRUE(wait_for([&] { return px4.armed && px4.offboard; }, 15s)) << log();
  EXPECT_FALSE(px4.heartbeats().empty());
  EXPECT_TRUE(other.heartbeats().empty());
  EXPECT_TRUE(other.commands().empty());
  px4.stop();
  other.stop();
  EXPECT_EQ(bridge->stop(), 0);
}

TEST_F(BridgeVsFakePx4, BadConfigExitsTwoNamingTheKey) {
  auto bridge = start_bridge("bridge_badcfg.log", {"setpoint_rate_hz=5"});
  ASSERT_TRUE(bridge->started());
  EXPECT_EQ(bridge->wait(10s), 2);
  EXPECT_NE(log().find("setpoint_rate_hz"), std::string::npos) << log();
  auto unknown = start_bridge("bridge_badkey.log", {"no_such_key=1"});
  EXPECT_EQ(unknown->wait(10s), 2);
  EXPECT_NE(log().find("no_such_key"), std::string::npos) << log();
}
