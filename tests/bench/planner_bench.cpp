// Planner micro-benchmarks. Run:
//   build-planner/bin/bench_planner --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "dynavoid/planner/planner.hpp"

using namespace dynavoid;
using namespace dynavoid::planner;
using Eigen::Vector3d;

namespace {
double p99(const std::vector<double>& v) {
  std::vector<double> s(v);
  std::sort(s.begin(), s.end());
  return s[std::min(s.size() - 1, static_cast<std::size_t>(0.99 * s.size()))];
}

// n obstacles in the 8 m in front of the vehicle: half of them crossers, half static.
// perceived: the crossers carry a covariance as perception reports them (velocity s.d.
// 0.1 m/s, every other one 0.37, a young track): the velocity margin applies.
ObstacleSet make_world(int n, unsigned seed, bool perceived = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(1.5, 8.0), uy(-3.0, 3.0), us(-3.0, 3.0);
  ObstacleSet set;
  set.stamp = 10.0;
  for (int i = 0; i < n; ++i) {
    Obstacle o;
    o.id = static_cast<std::uint32_t>(i + 1);
    const bool dyn = i % 2 == 0;
    o.cls = dyn ? ObstacleClass::kDynamic : ObstacleClass::kStatic;
    o.position = Vector3d(ux(rng), uy(rng), 0.9);
    o.velocity = dyn ? Vector3d(0, us(rng), 0) : Vector3d::Zero();
    const Vector3d half(0.25, 0.25, 0.9);
    o.aabb_min = o.position - half;
    o.aabb_max = o.position + half;
    if (perceived && dyn) {
      o.covariance.diagonal() << 0.005, 0.005, 0.005, 0.01, 0.01, 0.01;
      if (i % 4 == 0) o.covariance(3, 3) = o.covariance(4, 4) = 0.14;
    }
    set.obstacles.push_back(o);
  }
  return set;
}

void run_planner_step(benchmark::State& state, bool transition_check, bool perceived = false,
                      bool evasive = false) {
  const int n = static_cast<int>(state.range(0));
  PlannerParams params;
  params.t_pl_fixed_s = 0.0;
  params.transition_check = transition_check;
  params.evasive_check = params.evasive_when_avoiding = evasive;
  Planner planner(params);
  std::vector<ObstacleSet> worlds;
  for (unsigned s = 0; s < 16; ++s) worlds.push_back(make_world(n, s + 1, perceived));
  VehicleState vs;
  vs.stamp = 10.0;
  vs.p = Vector3d(0, 0, 1.2);
  vs.v = Vector3d(2.5, 0.2, 0);
  const Vector3d goal(20, 0, 1.2);
  std::size_t k = 0;
  std::vector<double> t_step, t_opt;
  t_step.reserve(1 << 20);
  t_opt.reserve(1 << 20);
  for (auto _ : state) {
    const PlanResult r = planner.step(vs, worlds[k++ % worlds.size()], goal, 10.0);
    if (t_step.size() < t_step.capacity()) {
      t_step.push_back(r.step_time_s);
      t_opt.push_back(r.solver_time_s);
    }
    benchmark::DoNotOptimize(r.v_des);
  }
  // Per-step percentiles from the planner's own timing (PlanResult::step_time_s, t_opt).
  auto pct = [](std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
  };
  state.counters["step_p50_us"] = 1e6 * pct(t_step, 0.5);
  state.counters["step_p99_us"] = 1e6 * pct(t_step, 0.99);
  state.counters["t_opt_p50_us"] = 1e6 * pct(t_opt, 0.5);
  state.counters["t_opt_p99_us"] = 1e6 * pct(t_opt, 0.99);
}
void BM_PlannerStep(benchmark::State& state) { run_planner_step(state, true); }
BENCHMARK(BM_PlannerStep)
    ->Arg(5)->Arg(20)->Arg(50)->Arg(100)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p99", p99);
// The same worlds as perception reports them: the movers' velocity margin
// (planner.velocity_margin_sigmas) applies; BM_PlannerStep is its baseline.
void BM_PlannerStepPerceived(benchmark::State& state) { run_planner_step(state, true, true); }
BENCHMARK(BM_PlannerStepPerceived)
    ->Arg(5)->Arg(20)->Arg(50)->Arg(100)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p99", p99);
// The way of each avoiding or escaping choice checked against the moving boxes
// (planner.evasive_check, evasive_when_avoiding); BM_PlannerStep is its baseline.
void BM_PlannerStepEvasive(benchmark::State& state) { run_planner_step(state, true, false, true); }
BENCHMARK(BM_PlannerStepEvasive)
    ->Arg(5)->Arg(20)->Arg(50)->Arg(100)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p99", p99);
// Baseline of the same run: without the transition check (planner.transition_check).
void BM_PlannerStepNoTransitionCheck(benchmark::State& state) { run_planner_step(state, false); }
BENCHMARK(BM_PlannerStepNoTransitionCheck)
    ->Arg(5)->Arg(20)->Arg(50)->Arg(100)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p99", p99);

void BM_PrimitiveSolver(benchmark::State& state) {
  PlannerParams params;
  PrimitiveSolver solver(params);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uv(-3, 3), ua(-2, 2);
  std::vector<std::pair<PrimitiveStart, Vector3d>> probs;
  for (int i = 0; i < 64; ++i) {
    PrimitiveStart s;
    s.p = Vector3d(0, 0, 1.2);
    s.v = Vector3d(std::abs(uv(rng)), uv(rng) / 3, 0);
    s.a = Vector3d(ua(rng), ua(rng), 0);
    Vector3d vd(uv(rng), uv(rng), 0);
    if (vd.norm() > 3) vd *= 3 / vd.norm();
    probs.emplace_back(s, vd);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& pr = probs[k++ % probs.size()];
    auto sol = solver.solve(pr.first, pr.second, Vector3d(20, 0, 1.2));
    benchmark::DoNotOptimize(sol.primitive.t_v);
  }
  state.counters["fallbacks"] = static_cast<double>(solver.fallbacks());
}
BENCHMARK(BM_PrimitiveSolver)->Unit(benchmark::kMicrosecond)->ComputeStatistics("p99", p99);
}  // namespace

BENCHMARK_MAIN();
