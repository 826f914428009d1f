// Per-call cost of the bridge core's hot paths: odometry conversion (every odometry
// sample, ~100-250 Hz from PX4) and one state-machine step while tracking (50-100 Hz).
//   build-bridge/bin/bench_bridge --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <algorithm>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "dynavoid/bridge/frames.hpp"
#include "dynavoid/bridge/odometry.hpp"
#include "dynavoid/bridge/offboard.hpp"

using namespace dynavoid;
using namespace dynavoid::bridge;

namespace {
double p99(const std::vector<double>& v) {
  std::vector<double> s(v);
  std::sort(s.begin(), s.end());
  return s[static_cast<std::size_t>(0.99 * static_cast<double>(s.size() - 1))];
}

void BM_OdometryToVehicleState(benchmark::State& st) {
  Px4Odometry o;
  o.timestamp_sample = 1'000'000;
  o.position = {1.0f, 2.0f, -3.0f};
  o.q = {0.9f, 0.1f, 0.2f, 0.3f};
  o.velocity = {1.0f, 0.5f, 0.0f};
  o.angular_velocity = {0.1f, 0.2f, 0.3f};
  Px4LocalAcceleration a;
  a.timestamp_sample = 1'000'000;
  a.a = {0.1f, 0.2f, 0.3f};
  for (auto _ : st) {
    o.timestamp_sample += 4000;
    a.timestamp_sample = o.timestamp_sample;
    OdometryResult r = to_vehicle_state(o, &a, 0.0, 0.1);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_OdometryToVehicleState)->ComputeStatistics("p99", p99);

void BM_OffboardUpdateTracking(benchmark::State& st) {
  BridgeParams p;
  OffboardStateMachine sm(p);
  VehicleState odom;
  Px4Status status;
  status.arming_state = Px4Status::kArmingStateArmed;
  status.nav_state = Px4Status::kNavStateOffboard;
  MotionPrimitive m;
  m.v0 = Eigen::Vector3d(1, 0, 0);
  m.jerk = Eigen::Vector3d(0.1, 0.2, 0);
  m.t_v = 1.0;
  m.yaw = std::nan("");
  TimeS t = 0;
  OffboardInputs in;
  in.odometry = &odom;
  in.status = &status;
  for (int i = 0; i < 200; ++i, t += 0.01) sm.update(t, in);  // reach Active
  in.trajectory = &m;
  for (auto _ : st) {
    t += 0.01;
    odom.stamp = t;
    m.t0 = t;
    const OffboardOutputs& out = sm.update(t, in);
    benchmark::DoNotOptimize(out.setpoint);
  }
  if (sm.state() != OffboardState::kActive) st.SkipWithError("state machine not active");
}
BENCHMARK(BM_OffboardUpdateTracking)->ComputeStatistics("p99", p99);
}  // namespace

BENCHMARK_MAIN();
