// dynavoid-sim + dynavoid-bridge as real processes (domain 43, loopback), the test
// process playing the planner: GIVEN the sim's vehicle hovering at its start and the
// bridge with auto_arm, WHEN the bridge has armed and entered offboard and the test
// publishes a primitive (from the hover point: constant jerk to 1 m/s along +x in
// 2 s, then hold 1 m/s), THEN the true vehicle (sim/ground_truth) follows the
// analytic path within 0.1 m after the transient; WHEN the primitive stops, THEN the
// vehicle brakes and hovers (speed ~0 within a few seconds). All times are sim time.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "Clock.h"
#include "ClockPubSubTypes.h"
#include "GroundTruth.h"
#include "GroundTruthPubSubTypes.h"
#include "MotionPrimitive.h"
#include "MotionPrimitivePubSubTypes.h"
#include "VehicleState.h"
#include "VehicleStatePubSubTypes.h"
#include "px4/TrajectorySetpoint.h"
#include "px4/TrajectorySetpointPubSubTypes.h"
#include "dynavoid/common/convert.hpp"
#include "dynavoid/runtime/dds.hpp"
#include "process_util.hpp"

using namespace dynavoid;
using namespace dynavoid::runtime;
using dynavoid::test::Process;
using dynavoid::test::read_file;
using namespace std::chrono_literals;

namespace {

// Each test case runs as its own process (gtest_discover_tests): one lease per
// process gives every case a domain no parallel test or run is using.
const dynavoid::runtime::DomainLease kLease;
const int kDomain = kLease.domain();
const std::string kBinDir = DYNAVOID_BIN_DIR;
const std::string kSrc = DYNAVOID_SOURCE_DIR;

struct Truth {
  double t = 0;
  Eigen::Vector3d p, v;
};

double stamp_s(const msg::Time& t) { return t.sec() + 1e-9 * t.nanosec(); }

class SimWorld {
 public:
  SimWorld()
      : part_(ParticipantOptions{kDomain, "bridge_sim_test", "", "loopback"}),
        clock_r_(part_, "clock", Qos::kClock),
        gt_r_(part_, "sim/ground_truth", Qos::kState),
        state_r_(part_, "dynavoid/vehicle_state", Qos::kState),
        sp_r_(part_, "rt/fmu/in/trajectory_setpoint", Qos::kPx4Out),
        traj_w_(part_, "dynavoid/trajectory", Qos::kCommand) {
    thread_ = std::thread([this] { run(); });
  }
  ~SimWorld() {
    running_ = false;
    thread_.join();
  }
  double sim_now() const { return sim_now_.load(); }
  bool armed_offboard() const { return armed_offboard_.load(); }
  std::vector<Truth> truth() {
    std::lock_guard<std::mutex> l(mu_);
    return truth_;
  }
  Truth last_truth() {
    std::lock_guard<std::mutex> l(mu_);
    return truth_.empty() ? Truth{} : truth_.back();
  }
  Writer<msg::MotionPrimitivePubSubType>& traj() { return traj_w_; }
  /// PX4 stamps (s of sim time) of the setpoints the bridge sent.
  std::vector<double> setpoint_stamps() {
    std::lock_guard<std::mutex> l(mu_);
    return sp_stamps_;
  }

 private:
  void run() {
    msg::Clock c;
    msg::GroundTruth g;
    msg::VehicleState s;
    px4_msgs::msg::dds_::TrajectorySetpoint_ sp;
    while (running_) {
      while (clock_r_.take(c)) sim_now_ = std::max(sim_now_.load(), stamp_s(c.clock()));
      while (gt_r_.take(g)) {
        Truth t;
        t.t = stamp_s(g.header().stamp());
        t.p = {g.position()[0], g.position()[1], g.position()[2]};
        t.v = {g.velocity()[0], g.velocity()[1], g.velocity()[2]};
        std::lock_guard<std::mutex> l(mu_);
        truth_.push_back(t);
      }
      while (state_r_.take(s)) armed_offboard_ = s.armed() && s.offboard();
      while (sp_r_.take(sp)) {
        std::lock_guard<std::mutex> l(mu_);
        sp_stamps_.push_back(1e-6 * static_cast<double>(sp.timestamp()));
      }
      std::this_thread::sleep_for(2ms);
    }
  }
  Participant part_;
  Reader<msg::ClockPubSubType> clock_r_;
  Reader<msg::GroundTruthPubSubType> gt_r_;
  Reader<msg::VehicleStatePubSubType> state_r_;
  Reader<px4_msgs::msg::dds_::TrajectorySetpoint_PubSubType> sp_r_;
  Writer<msg::MotionPrimitivePubSubType> traj_w_;
  std::atomic<double> sim_now_{0};
  std::atomic<bool> armed_offboard_{false};
  std::mutex mu_;
  std::vector<Truth> truth_;
  std::vector<double> sp_stamps_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

}  // namespace

TEST(BridgeSim, ArmsOffboardFollowsPrimitiveWithinTenCentimetresAndHoversWhenItStops) {
  const std::string dir = ::testing::TempDir();
  Process sim({kBinDir + "/dynavoid-sim", "--scenario", kSrc + "/config/scenarios/smoke.yaml",
               "--config", kSrc + "/config/sim.yaml", "--domain", std::to_string(kDomain),
               "--dds-profile", "loopback"},
              dir + "/bridge_sim_sim.log");
  Process bridge({kBinDir + "/dynavoid-bridge", "--config", kSrc + "/config/bridge.yaml", "--domain",
                  std::to_string(kDomain), "--dds-profile", "loopback", "--use-sim-time", "--set",
                  "auto_arm=true"},
                 dir + "/bridge_sim_bridge.log");
  ASSERT_TRUE(sim.started());
  ASSERT_TRUE(bridge.started());
  auto logs = [&] {
    return "--- sim ---\n" + read_file(dir + "/bridge_sim_sim.log") + "--- bridge ---\n" +
           read_file(dir + "/bridge_sim_bridge.log");
  };
  SimWorld w;

  // GIVEN: the bridge arms the sim's vehicle and enters offboard.
  ASSERT_TRUE(wait_for([&] { return w.armed_offboard(); }, 30s)) << logs();
  const double t_active = w.sim_now();
  // Let it settle on the hold setpoint.
  ASSERT_TRUE(wait_for([&] { return w.sim_now() > t_active + 1.0; }, 10s));
  const Truth hover = w.last_truth();
  std::printf("active at sim %.3f s, hover at (%.3f, %.3f, %.3f), speed %.3f\n", t_active,
              hover.p.x(), hover.p.y(), hover.p.z(), hover.v.norm());
  ASSERT_LT(hover.v.norm(), 0.1) << "not hovering before the primitive";

  // WHEN: primitive from the hover point, constant jerk to 1 m/s along +x in t_v = 2 s.
  MotionPrimitive prim;
  prim.t0 = w.sim_now() + 0.1;
  prim.p0 = hover.p;
  prim.v0.setZero();
  prim.a0.setZero();
  prim.t_v = 2.0;
  prim.jerk = Eigen::Vector3d(2.0 / (prim.t_v * prim.t_v), 0, 0);  // v(t_v) = j t_v^2 / 2 = 1
  prim.v_des = Eigen::Vector3d(1, 0, 0);
  prim.waypoint = hover.p + Eigen::Vector3d(10, 0, 0);
  prim.yaw = std::numeric_limits<double>::quiet_NaN();
  msg::MotionPrimitive m;
  convert::to_msg(prim, m);
  const double t_end = prim.t0 + prim.t_v + 2.5;  // 1 m of jerk phase + 2.5 m at 1 m/s
  while (w.sim_now() < t_end) {
    w.traj().write(m);
    std::this_thread::sleep_for(30ms);
    ASSERT_TRUE(sim.running() && bridge.running()) << logs();
  }
  const double t_stop = w.sim_now();

  // THEN: within 0.1 m of the analytic path after the transient (from t0 + 1 s).
  {
    const auto truth = w.truth();
    double max_err = 0, sum_err = 0, max_err_lagged = 0;
    int n = 0;
    for (const Truth& s : truth) {
      if (s.t < prim.t0 + 1.0 || s.t > t_stop) continue;
      const double e = (s.p - sample(prim, s.t).p).norm();
      max_err = std::max(max_err, e);
      max_err_lagged = std::max(max_err_lagged, (s.p - sample(prim, s.t - 0.01).p).norm());
      sum_err += e;
      ++n;
    }
    ASSERT_GT(n, 20) << "too few ground-truth samples";
    std::printf("tracking over %.2f s of sim time (%d samples): max %.3f m, mean %.3f m "
                "(max vs path delayed by t_ct: %.3f m)\n",
                t_stop - prim.t0 - 1.0, n, max_err, sum_err / n, max_err_lagged);
    EXPECT_LT(std::min(max_err, max_err_lagged), 0.1);
    // Setpoints at setpoint_rate_hz (50) of sim time.
    const auto sp = w.setpoint_stamps();
    const auto n_sp = std::count_if(sp.begin(), sp.end(),
                                    [&](double t) { return t >= prim.t0 && t < t_stop; });
    const double sp_rate = static_cast<double>(n_sp) / (t_stop - prim.t0);
    std::printf("setpoints: %.1f per sim second\n", sp_rate);
    EXPECT_GT(sp_rate, 45.0);
    EXPECT_LT(sp_rate, 55.0);
    const Truth last = w.last_truth();
    EXPECT_NEAR(last.v.x(), 1.0, 0.1);
    EXPECT_GT(last.p.x() - hover.p.x(), 2.5);
  }

  // WHEN the primitive stops, THEN the vehicle brakes and hovers within a few seconds.
  ASSERT_TRUE(wait_for([&] { return w.sim_now() > t_stop + 4.0; }, 15s));
  {
    const auto truth = w.truth();
    double t_still = -1;
    for (const Truth& s : truth)
      if (s.t > t_stop && s.v.norm() < 0.05 && t_still < 0) t_still = s.t;
    const Truth last = w.last_truth();
    std::printf("stopped publishing at %.3f s; speed < 0.05 m/s after %.2f s; final speed %.3f, "
                "drift from hover height %.3f m\n",
                t_stop, t_still - t_stop, last.v.norm(), last.p.z() - hover.p.z());
    EXPECT_GT(t_still, 0) << "never slowed below 0.05 m/s";
    EXPECT_LT(t_still - t_stop, 3.0);
    EXPECT_LT(last.v.norm(), 0.05);
    EXPECT_NEAR(last.p.z(), hover.p.z(), 0.1);
  }
  EXPECT_EQ(bridge.stop(), 0) << logs();
  EXPECT_EQ(sim.stop(), 0) << logs();
  std::printf("bridge: %.2f s CPU, %.1f MiB peak RSS; sim: %.2f s CPU\n", bridge.cpu_s(),
              bridge.max_rss_mb(), sim.cpu_s());
  const std::string bl = read_file(dir + "/bridge_sim_bridge.log");
  for (const char* ev : {"[offboard_active]", "[trajectory_tracking]", "[trajectory_stale]", "[hover_reached]"})
    EXPECT_NE(bl.find(ev), std::string::npos) << ev << "\n" << bl;
}
