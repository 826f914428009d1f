// Benchmarks of the perception core (components/perception).
//   BM_Dbscan5k: DBSCAN (eps 0.3, min_pts 18) on a 5,000-point world cloud.
//   BM_PerceptionFrame/<map>: one Perception::process() call on a hover scene with
//     3 moving and 4 static obstacles (~3,800 points), frames at 30 Hz; counters
//     give the per-frame p50/p99 inside the run and the mean of every stage.
//   BM_PerceptionFrameShape/<max_points>: the same with shape.velocity on (off by
//     default), to be read against BM_PerceptionFrame/map:1 of the same run.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "dynavoid/perception/dbscan.hpp"
#include "dynavoid/perception/perception.hpp"

using namespace dynavoid;
using namespace dynavoid::perception;

namespace {
constexpr double kFrame = 1.0 / 30.0;
constexpr int kFrames = 60;  // the movers' period: 2 s

Intrinsics d435() {
  Intrinsics k;
  k.width = 424;
  k.height = 240;
  k.fx = k.fy = 230;
  k.cx = 212;
  k.cy = 120;
  return k;
}

Pose camera(double yaw) {
  Pose T = Pose::Identity();
  T.linear().col(0) = Eigen::Vector3d(std::sin(yaw), -std::cos(yaw), 0);
  T.linear().col(1) = Eigen::Vector3d(0, 0, -1);
  T.linear().col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
  T.translation() = Eigen::Vector3d(0, 0, 1.2);
  return T;
}

// A camera-facing surface x = x0 + bulge*r^2, sampled every `step` with depth noise.
void face(std::vector<PointRGB>& out, std::mt19937& rng, double x0, double yc, double zc,
          double hy, double hz, double step, double bulge, std::uint8_t r, std::uint8_t g,
          std::uint8_t b) {
  std::normal_distribution<double> noise(0.0, 0.001 * x0 * x0);
  for (double y = yc - hy; y <= yc + hy + 1e-9; y += step)
    for (double z = zc - hz; z <= zc + hz + 1e-9; z += step) {
      const double x = x0 + bulge * ((y - yc) * (y - yc) + (z - zc) * (z - zc)) + noise(rng);
      out.push_back({float(x), float(y), float(z), r, g, b});
    }
}

std::vector<PointRGB> hover_scene(int k, std::mt19937& rng, int extra_static = 0) {
  std::vector<PointRGB> pts;
  const double phase = 2 * M_PI * k / kFrames;
  // static: a wall patch, two boxes, a pillar (+ optional extra boxes)
  face(pts, rng, 7.0, -1.5, 1.2, 0.8, 0.8, 0.05, 0.0, 150, 150, 150);
  face(pts, rng, 5.0, 2.5, 0.5, 0.5, 0.5, 0.05, 0.0, 180, 60, 60);
  face(pts, rng, 6.0, -3.5, 0.5, 0.4, 0.5, 0.05, 0.0, 60, 180, 60);
  face(pts, rng, 4.0, 3.0, 1.2, 0.15, 1.2, 0.05, 2.0, 90, 90, 200);
  for (int i = 0; i < extra_static; ++i)
    face(pts, rng, 3.0 + 0.8 * i, -2.0 + 1.1 * i, 1.0, 0.45, 0.45, 0.05, 0.0, 100, 100, 100);
  // moving: three human-sized ellipsoid fronts (0.5 x 1.8 m) crossing at 1-1.5 m/s
  face(pts, rng, 3.0, 1.5 * std::sin(phase), 0.9, 0.25, 0.9, 0.05, 0.3, 200, 150, 40);
  face(pts, rng, 5.0 + 0.5 * std::sin(phase), -0.5, 0.9, 0.25, 0.9, 0.05, 0.3, 40, 150, 200);
  face(pts, rng, 6.3, 0.8 + 1.2 * std::cos(phase), 0.9, 0.25, 0.9, 0.05, 0.3, 150, 40, 200);
  return pts;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

double p99_of(const std::vector<double>& v) { return percentile(v, 0.99); }

void BM_Dbscan5k(benchmark::State& state) {
  std::mt19937 rng(3);
  std::vector<PointRGB> pts = hover_scene(0, rng, 2);
  pts.resize(std::min<std::size_t>(pts.size(), 5000));
  while (pts.size() < 5000) {  // top up with uniform clutter
    std::uniform_real_distribution<float> u(0.f, 8.f);
    pts.push_back({u(rng), u(rng) - 4.f, u(rng) / 4.f});
  }
  Dbscan db;
  int clusters = 0;
  for (auto _ : state) {
    clusters = db.run(pts, 0.3f, 18);
    benchmark::DoNotOptimize(db.labels().data());
  }
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["clusters"] = clusters;
}
BENCHMARK(BM_Dbscan5k)->Unit(benchmark::kMicrosecond)->ComputeStatistics("p99", p99_of);

void run_frames(benchmark::State& state, const PerceptionParams& p) {
  std::mt19937 rng(7);
  std::vector<Cloud> frames(kFrames);
  std::size_t total_points = 0;
  for (int k = 0; k < kFrames; ++k) {
    frames[k].points = hover_scene(k, rng);
    total_points += frames[k].points.size();
  }
  Perception per(p);
  const Intrinsics intr = d435();
  long k = 0;
  std::vector<double> per_frame;
  PerceptionTimings sum;
  auto step = [&]() {
    Cloud& c = frames[k % kFrames];
    c.stamp = k * kFrame;
    const double yaw = 0.05 * std::sin(2 * M_PI * k * kFrame / 3.0);  // hover sway
    const auto& out = per.process(c, camera(yaw), intr);
    ++k;
    return out.obstacles.size();
  };
  for (int i = 0; i < kFrames; ++i) step();  // warm up: tracks, map, buffers
  std::size_t obstacles = 0;
  for (auto _ : state) {
    obstacles = step();
    const auto& t = per.timings();
    per_frame.push_back(t.total_ms);
    sum.fov_ms += t.fov_ms;
    sum.dbscan_ms += t.dbscan_ms;
    sum.features_ms += t.features_ms;
    sum.matching_ms += t.matching_ms;
    sum.kf_ms += t.kf_ms;
    sum.map_ms += t.map_ms;
  }
  const double n = static_cast<double>(per_frame.size());
  state.counters["points"] = static_cast<double>(total_points) / kFrames;
  state.counters["obstacles"] = static_cast<double>(obstacles);
  state.counters["frame_p50_ms"] = percentile(per_frame, 0.5);
  state.counters["frame_p99_ms"] = percentile(per_frame, 0.99);
  state.counters["fov_ms"] = sum.fov_ms / n;
  state.counters["dbscan_ms"] = sum.dbscan_ms / n;
  state.counters["features_ms"] = sum.features_ms / n;
  state.counters["matching_ms"] = sum.matching_ms / n;
  state.counters["kf_ms"] = sum.kf_ms / n;
  state.counters["map_ms"] = sum.map_ms / n;
  state.counters["shape_obs"] = static_cast<double>(per.tracker().counters().shape_observations);
}

void BM_PerceptionFrame(benchmark::State& state) {
  PerceptionParams p;
  p.static_map.enabled = state.range(0) != 0;
  run_frames(state, p);
}

// The same frames with shape.velocity (and its view correction) on, at
// shape.max_points points a cluster: its cost against BM_PerceptionFrame/map:1.
void BM_PerceptionFrameShape(benchmark::State& state) {
  PerceptionParams p;
  p.shape.velocity = true;
  p.shape.view_correction = true;
  p.shape.max_points = static_cast<int>(state.range(0));
  run_frames(state, p);
}
BENCHMARK(BM_PerceptionFrameShape)
    ->ArgName("max_points")
    ->Arg(256)
    ->Arg(64)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p99", p99_of);

BENCHMARK(BM_PerceptionFrame)
    ->ArgName("map")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p99", p99_of);
}  // namespace

BENCHMARK_MAIN();
