// bench_sim: one 424x240 RGB-D frame with 30 obstacles in view (10 walking humans,
// 10 ellipsoids, 5 boxes, 3 cylinders, 2 spheres, 2-7.5 m ahead), single-threaded
// and with 2 threads; one physics step (vehicle + 30 obstacles + collision check).
//
//   build-sim/bin/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <algorithm>
#include <vector>

#include <benchmark/benchmark.h>

#include "dynavoid/sim/simulator.hpp"

using namespace dynavoid::sim;
using dynavoid::Pose;

namespace {

Scenario thirty_in_view() {
  Scenario s;
  s.name = "bench";
  s.seed = 5;
  s.vehicle_start = {0, 0, 1.2};
  SplitMix64 rng(99);
  auto place = [&](ObstacleSpec o, double z) {
    const double x = rng.uniform(2.0, 7.5);
    const double y = rng.uniform(-0.7, 0.7) * x * 0.9;  // inside the 85.2 deg FOV
    o.center = {x, y, z};
    // Movers reciprocate over 1 m across the view, so all stay in the FOV.
    o.motion.to = {x, y + (y > 0 ? -1.0 : 1.0), z};
    s.obstacles.push_back(o);
  };
  for (int i = 0; i < 10; ++i) {
    ObstacleSpec h;
    h.shape = ShapeKind::kHuman;
    h.motion.type = MotionKind::kReciprocate;
    h.motion.speed = rng.uniform(1, 3);
    place(h, 0.875);
  }
  for (int i = 0; i < 10; ++i) {
    ObstacleSpec e;
    e.shape = ShapeKind::kEllipsoid;
    e.size = {0.5, 0.5, 1.8};
    e.motion.type = MotionKind::kReciprocate;
    e.motion.speed = rng.uniform(1, 3);
    place(e, 0.9);
  }
  for (int i = 0; i < 5; ++i) {
    ObstacleSpec b;
    b.shape = ShapeKind::kBox;
    b.size = {0.8, 0.8, 1.6};
    b.yaw_deg = rng.uniform(0, 90);
    place(b, 0.8);
  }
  for (int i = 0; i < 3; ++i) {
    ObstacleSpec c;
    c.shape = ShapeKind::kCylinder;
    c.radius = 0.25;
    c.height = 2.0;
    place(c, 1.0);
  }
  for (int i = 0; i < 2; ++i) {
    ObstacleSpec b;
    b.shape = ShapeKind::kSphere;
    b.radius = 0.3;
    place(b, 1.2);
  }
  return s;
}

double p99(const std::vector<double>& v) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return s[std::min(s.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(s.size())))];
}

void BM_Render(benchmark::State& state) {
  const Scenario s = thirty_in_view();
  RenderParams rp;
  rp.threads = static_cast<int>(state.range(0));
  World world(s);
  RayCastCamera cam(s.camera, rp, s.seed);
  Pose T_wb = Pose::Identity();
  T_wb.translation() = Eigen::Vector3d(0, 0, 1.2);
  const Pose T_wc = T_wb * camera_mount(s.camera);
  RgbdFrame frame;
  std::vector<std::uint32_t> visible;
  double t = 0;
  RenderStats st;
  for (auto _ : state) {
    t += 1.0 / 30;
    world.update(t);
    st = cam.render(world, T_wc, t, frame, visible);
    benchmark::DoNotOptimize(frame.depth_mm.data());
  }
  int in_view = 0, in_fov = 0;
  for (auto v : visible) in_view += v > 0;
  for (const auto& o : world.obstacles()) in_fov += cam.in_frustum(T_wc, o.aabb_min, o.aabb_max);
  state.counters["obstacles_in_fov"] = in_fov;
  state.counters["obstacles_visible"] = in_view;
  state.counters["parts_drawn"] = st.parts_drawn;
  state.counters["rays_tested"] = static_cast<double>(st.rays_tested);
  state.counters["valid_pixels"] = st.valid_pixels;
}
BENCHMARK(BM_Render)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->ComputeStatistics("p99", p99);

void BM_PhysicsStep(benchmark::State& state) {
  Simulator sim(thirty_in_view(), SimParams{});
  sim.set_render_enabled(false);
  for (auto _ : state) {
    auto out = sim.step();
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond)->ComputeStatistics("p99", p99);

void BM_SimulateOneSecond(benchmark::State& state) {
  // 500 physics steps + 30 rendered frames + all PX4 outputs: the cost of 1 s of sim time.
  Simulator sim(thirty_in_view(), SimParams{});
  for (auto _ : state) {
    for (int i = 0; i < 500; ++i) benchmark::DoNotOptimize(sim.step());
  }
}
BENCHMARK(BM_SimulateOneSecond)->Unit(benchmark::kMillisecond)->ComputeStatistics("p99", p99);

}  // namespace

BENCHMARK_MAIN();
