// Benchmarks of the evaluator core. Run:
//   build-evaluator/bin/bench_evaluator --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dynavoid/evaluator/clear_mot.hpp"
#include "dynavoid/evaluator/evaluator.hpp"
#include "dynavoid/evaluator/hungarian.hpp"

using namespace dynavoid;
using namespace dynavoid::evaluator;

namespace {

double p99(const std::vector<double>& v) {
  std::vector<double> s(v);
  std::sort(s.begin(), s.end());
  const auto rank = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(s.size())));
  return s[std::max<size_t>(rank, 1) - 1];
}

// A crossing-20 like scene: n_dyn movers crossing the path, n_static boxes; perception
// reports every mover with 0.1 m noise, misses 5 %, and reports 1 static as dynamic.
struct Scene {
  std::vector<GroundTruthFrame> gt;
  std::vector<PerceptionFrame> perc;
};

Scene make_scene(int frames, int n_dyn, int n_static, double rate_hz) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::uniform_real_distribution<double> u(0, 1);
  Scene s;
  s.gt.reserve(frames);
  s.perc.reserve(frames);
  for (int k = 0; k < frames; ++k) {
    const double t = k / rate_hz;
    GroundTruthFrame g;
    g.stamp = t;
    g.p = {2.24 * std::fmod(t, 9.0), 0, 1.2};
    g.v = {2.24, 0, 0};
    PerceptionFrame p;
    p.stamp = t;
    for (int i = 0; i < n_dyn + n_static; ++i) {
      GtObstacle o;
      o.id = static_cast<std::uint32_t>(i);
      o.is_dynamic = i < n_dyn;
      o.in_fov_visible = true;
      const double y = o.is_dynamic ? -6 + std::fmod(1.5 * t + i, 12.0) : 3.0;
      o.centroid = {1.0 + i * 0.8, y, 0.9};
      o.velocity = o.is_dynamic ? Eigen::Vector3d(0, 1.5, 0) : Eigen::Vector3d::Zero();
      o.aabb_min = o.centroid - Eigen::Vector3d(0.25, 0.25, 0.9);
      o.aabb_max = o.centroid + Eigen::Vector3d(0.25, 0.25, 0.9);
      g.obstacles.push_back(o);
      if (o.is_dynamic && u(rng) < 0.05) continue;  // miss
      Obstacle r;
      r.id = 100 + o.id;
      r.cls = (o.is_dynamic || i == n_dyn) ? ObstacleClass::kDynamic : ObstacleClass::kStatic;
      r.position = o.centroid + Eigen::Vector3d(noise(rng), noise(rng), 0);
      r.velocity = o.velocity + Eigen::Vector3d(noise(rng), noise(rng), 0);
      p.obstacles.push_back(r);
    }
    s.gt.push_back(std::move(g));
    s.perc.push_back(std::move(p));
  }
  return s;
}

void BM_ClearMotFrame(benchmark::State& state) {
  const int n_dyn = static_cast<int>(state.range(0));
  const Scene scene = make_scene(300, n_dyn, 10, 30.0);
  ClearMot mot;
  size_t k = 0;
  for (auto _ : state) {
    const auto& r = mot.add_frame(scene.gt[k % scene.gt.size()], scene.perc[k % scene.perc.size()]);
    benchmark::DoNotOptimize(r.matches);
    ++k;
  }
  state.counters["targets"] = n_dyn;
}
BENCHMARK(BM_ClearMotFrame)->Arg(5)->Arg(20)->Arg(50)->ComputeStatistics("p99", p99);

void BM_Hungarian(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> c(static_cast<size_t>(n) * n);
  for (auto& x : c) x = u(rng);
  HungarianSolver h;
  std::vector<int> a;
  for (auto _ : state) benchmark::DoNotOptimize(h.solve(c, n, n, a));
}
BENCHMARK(BM_Hungarian)->Arg(5)->Arg(20)->Arg(50);

// A whole crossing-20 run: 300 s at 30 Hz, ground truth + perception + timings, then finish().
void BM_EvaluatorRun300s(benchmark::State& state) {
  const Scene scene = make_scene(9000, 20, 10, 30.0);
  for (auto _ : state) {
    Evaluator e;
    for (size_t k = 0; k < scene.gt.size(); ++k) {
      e.add_ground_truth(scene.gt[k]);
      e.add_perception(scene.perc[k]);
      e.add_timing_ms("perception", 10.0 + static_cast<double>(k % 17));
      e.add_timing_ms("planner", 1.0 + static_cast<double>(k % 5));
    }
    const Report r = e.finish();
    benchmark::DoNotOptimize(r.perception.matches);
  }
}
BENCHMARK(BM_EvaluatorRun300s)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
