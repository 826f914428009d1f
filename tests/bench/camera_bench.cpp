// bench_camera: dynavoid's camera chain (deproject -> distance -> voxel -> radius
// outlier) on synthetic 424x240 D435i-like depth frames, and the PCL reference
// (same deprojection, pcl::VoxelGrid + pcl::RadiusOutlierRemoval) on the same frames.
//
//   build-*/bin/bench_camera --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Each benchmark also reports p99_us (99th percentile of the per-frame time within a
// repetition) and the output point count, so both chains can be compared.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dynavoid/camera/filters.hpp"
#include "dynavoid/camera/frame_processor.hpp"
#include "dynavoid/egomotion/egomotion.hpp"

using namespace dynavoid;
using namespace dynavoid::camera;

namespace {

constexpr int kW = 424, kH = 240;
constexpr int kFrames = 8;

// ---------------------------------------------------------- synthetic scene
// Optical frame: x right, y down, z forward; the camera is 1.2 m above the floor.
struct Ray {
  double dx, dy;  // direction (dx, dy, 1): t is the depth z
};
constexpr double kInf = std::numeric_limits<double>::infinity();

double hit_box(const Ray& r, const double lo[3], const double hi[3]) {
  const double d[3] = {r.dx, r.dy, 1.0};
  double t0 = 0, t1 = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(d[i]) < 1e-12) {
      if (0 < lo[i] || 0 > hi[i]) return kInf;
      continue;
    }
    double a = lo[i] / d[i], b = hi[i] / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 && t0 > 0 ? t0 : kInf;
}

// Vertical (axis along y) cylinder at (cx, cz), radius rad, y in [y0, y1].
double hit_cylinder(const Ray& r, double cx, double cz, double rad, double y0, double y1) {
  // (t dx - cx)^2 + (t - cz)^2 = rad^2
  const double a = r.dx * r.dx + 1, b = -2 * (r.dx * cx + cz), c = cx * cx + cz * cz - rad * rad;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return kInf;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  const double y = t * r.dy;
  return t > 0 && y >= y0 && y <= y1 ? t : kInf;
}

double hit_sphere(const Ray& r, double cx, double cy, double cz, double rad) {
  const double a = r.dx * r.dx + r.dy * r.dy + 1;
  const double b = -2 * (r.dx * cx + r.dy * cy + cz);
  const double c = cx * cx + cy * cy + cz * cz - rad * rad;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return kInf;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  return t > 0 ? t : kInf;
}

// Frame k: two boxes, a pillar, a person walking across (torso, head, legs), the
// floor, a back wall at 9.5 m (beyond the 8 m cut), depth noise sigma = 0.001 z^2,
// 3 % dropouts (depth 0), 0.5 % flying pixels at random depths.
DepthFrame make_frame(int k, std::mt19937& rng) {
  DepthFrame f;
  f.stamp = k / 30.0;
  // D435i depth at 424x240: hfov 85.2 deg, vfov 58 deg
  const double fx = kW / (2 * std::tan(85.2 / 2 * M_PI / 180));
  const double fy = kH / (2 * std::tan(58.0 / 2 * M_PI / 180));
  f.intrinsics = Intrinsics{kW, kH, fx, fy, (kW - 1) / 2.0, (kH - 1) / 2.0};
  f.depth.resize(kW * kH);
  f.color_encoding = ColorEncoding::kRgb8;
  f.color.resize(3 * kW * kH);
  std::normal_distribution<double> noise(0, 1);
  std::uniform_real_distribution<double> uni(0, 1);
  const double px = -1.5 + 0.1 * k;  // the person walks to the right
  const double box1_lo[3] = {-1.6, -0.8, 3.0}, box1_hi[3] = {-0.6, 1.2, 4.0};
  const double box2_lo[3] = {2.0, -0.3, 6.5}, box2_hi[3] = {3.5, 1.2, 7.2};
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      const Ray r{(u - f.intrinsics.cx) / fx, (v - f.intrinsics.cy) / fy};
      double t = 9.5;                        // back wall
      if (r.dy > 0) t = std::min(t, 1.2 / r.dy);  // floor
      t = std::min(t, hit_box(r, box1_lo, box1_hi));
      t = std::min(t, hit_box(r, box2_lo, box2_hi));
      t = std::min(t, hit_cylinder(r, 1.2, 5.0, 0.3, -1.3, 1.2));           // pillar
      t = std::min(t, hit_cylinder(r, px, 4.5, 0.2, -0.55, 0.35));          // torso
      t = std::min(t, hit_sphere(r, px, -0.72, 4.5, 0.12));                 // head
      t = std::min(t, hit_cylinder(r, px - 0.1, 4.5, 0.07, 0.35, 1.2));     // legs
      t = std::min(t, hit_cylinder(r, px + 0.1, 4.5 + 0.05 * (k % 3), 0.07, 0.35, 1.2));
      double z = t + 0.001 * t * t * noise(rng);
      const double roll = uni(rng);
      if (roll < 0.03) z = 0;                                   // dropout
      else if (roll < 0.035) z = 0.3 + 7.7 * uni(rng);          // flying pixel
      f.depth[v * kW + u] = static_cast<std::uint16_t>(std::clamp(z * 1000, 0.0, 65535.0));
      std::uint8_t* c = &f.color[3 * (v * kW + u)];
      c[0] = static_cast<std::uint8_t>(40 + 20 * std::fmod(t, 10.0));
      c[1] = static_cast<std::uint8_t>(u % 256);
      c[2] = static_cast<std::uint8_t>(v % 256);
    }
  return f;
}

const std::vector<DepthFrame>& frames() {
  static const std::vector<DepthFrame> fs = [] {
    std::mt19937 rng(42);
    std::vector<DepthFrame> v;
    for (int k = 0; k < kFrames; ++k) v.push_back(make_frame(k, rng));
    return v;
  }();
  return fs;
}

double p99(std::vector<double>& v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(0.99 * (v.size() - 1))];
}

double stat_p99(const std::vector<double>& v) {
  std::vector<double> c = v;
  return p99(c);
}

using Clock = std::chrono::steady_clock;

// --------------------------------------------------------------- benchmarks

// Runs one frame per iteration through fn(frame), collecting per-frame times.
template <class Fn>
void run_frames(benchmark::State& state, Fn&& fn) {
  std::vector<double> us;
  us.reserve(1 << 16);
  std::size_t i = 0, points = 0;
  for (auto _ : state) {
    const DepthFrame& f = frames()[i++ % kFrames];
    const auto t0 = Clock::now();
    points += fn(f);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  state.counters["p99_us"] = p99(us);
  state.counters["points_out"] = static_cast<double>(points) / static_cast<double>(i);
}

void BM_CameraChain(benchmark::State& state) {
  FrameProcessor fp(CameraParams{});
  Cloud out;
  run_frames(state, [&](const DepthFrame& f) {
    fp.process(f.view(), out);
    return out.points.size();
  });
  state.counters["after_voxel"] = static_cast<double>(fp.last_stats().after_voxel);
}
BENCHMARK(BM_CameraChain)->Unit(benchmark::kMicrosecond)->ComputeStatistics("p99", stat_p99);

void BM_CameraDeprojectDistanceOnly(benchmark::State& state) {
  CameraParams p;
  p.enable_voxel_filter = false;
  p.enable_outlier_filter = false;
  FrameProcessor fp(p);
  Cloud out;
  run_frames(state, [&](const DepthFrame& f) {
    fp.process(f.view(), out);
    return out.points.size();
  });
}
BENCHMARK(BM_CameraDeprojectDistanceOnly)->Unit(benchmark::kMicrosecond);

void BM_CameraDeprojectDistanceVoxel(benchmark::State& state) {
  CameraParams p;
  p.enable_outlier_filter = false;
  FrameProcessor fp(p);
  Cloud out;
  run_frames(state, [&](const DepthFrame& f) {
    fp.process(f.view(), out);
    return out.points.size();
  });
}
BENCHMARK(BM_CameraDeprojectDistanceVoxel)->Unit(benchmark::kMicrosecond);

// PCL reference: same deprojection and distance cut (written straight into a
// pcl::PointCloud), then pcl::VoxelGrid (0.1 m, centroid + mean colour) and
// pcl::RadiusOutlierRemoval (0.25 m, >= 14 neighbours) — the paper's chain.
void BM_PclReferenceChain(benchmark::State& state) {
  const CameraParams p;
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr raw(new pcl::PointCloud<pcl::PointXYZRGB>);
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr vox(new pcl::PointCloud<pcl::PointXYZRGB>);
  pcl::PointCloud<pcl::PointXYZRGB> out;
  pcl::VoxelGrid<pcl::PointXYZRGB> vg;
  vg.setLeafSize(static_cast<float>(p.voxel_size), static_cast<float>(p.voxel_size),
                 static_cast<float>(p.voxel_size));
  pcl::RadiusOutlierRemoval<pcl::PointXYZRGB> ror;
  ror.setRadiusSearch(p.outlier_radius);
  ror.setMinNeighborsInRadius(p.outlier_min_neighbours);
  std::vector<PointRGB> pts;
  run_frames(state, [&](const DepthFrame& f) {
    deproject(f.view(), p.min_distance, p.max_distance, pts);
    raw->clear();
    raw->reserve(pts.size());
    for (const PointRGB& q : pts) {
      pcl::PointXYZRGB o;
      o.x = q.x;
      o.y = q.y;
      o.z = q.z;
      o.r = q.r;
      o.g = q.g;
      o.b = q.b;
      raw->push_back(o);
    }
    vg.setInputCloud(raw);
    vg.filter(*vox);
    ror.setInputCloud(vox);
    ror.filter(out);
    return out.size();
  });
}
BENCHMARK(BM_PclReferenceChain)->Unit(benchmark::kMicrosecond)->ComputeStatistics("p99", stat_p99);

// The two filters alone on the same deprojected input, ours vs PCL.
void BM_CameraFiltersOnly(benchmark::State& state) {
  const CameraParams p;
  VoxelFilter vf(p.voxel_size);
  RadiusOutlierFilter rf(p.outlier_radius, p.outlier_min_neighbours);
  std::vector<std::vector<PointRGB>> in(kFrames);
  for (int k = 0; k < kFrames; ++k)
    deproject(frames()[k].view(), p.min_distance, p.max_distance, in[k]);
  std::vector<PointRGB> vox, out;
  std::size_t i = 0;
  for (auto _ : state) {
    vf.apply(in[i++ % kFrames], vox);
    rf.apply(vox, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_CameraFiltersOnly)->Unit(benchmark::kMicrosecond);

void BM_PclFiltersOnly(benchmark::State& state) {
  const CameraParams p;
  std::vector<pcl::PointCloud<pcl::PointXYZRGB>::Ptr> in;
  for (int k = 0; k < kFrames; ++k) {
    std::vector<PointRGB> pts;
    deproject(frames()[k].view(), p.min_distance, p.max_distance, pts);
    pcl::PointCloud<pcl::PointXYZRGB>::Ptr c(new pcl::PointCloud<pcl::PointXYZRGB>);
    for (const PointRGB& q : pts) {
      pcl::PointXYZRGB o;
      o.x = q.x;
      o.y = q.y;
      o.z = q.z;
      c->push_back(o);
    }
    in.push_back(c);
  }
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr vox(new pcl::PointCloud<pcl::PointXYZRGB>);
  pcl::PointCloud<pcl::PointXYZRGB> out;
  pcl::VoxelGrid<pcl::PointXYZRGB> vg;
  vg.setLeafSize(0.1f, 0.1f, 0.1f);
  pcl::RadiusOutlierRemoval<pcl::PointXYZRGB> ror;
  ror.setRadiusSearch(p.outlier_radius);
  ror.setMinNeighborsInRadius(p.outlier_min_neighbours);
  std::size_t i = 0;
  for (auto _ : state) {
    vg.setInputCloud(in[i++ % kFrames]);
    vg.filter(*vox);
    ror.setInputCloud(vox);
    ror.filter(out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_PclFiltersOnly)->Unit(benchmark::kMicrosecond);

// The ego-motion core on the camera chain's output (about 7k points per frame):
// state lookup + eq. 8 + transform into E + overlap with the previous frame.
void BM_EgomotionProcess(benchmark::State& state) {
  FrameProcessor fp(CameraParams{});
  std::vector<Cloud> clouds(kFrames);
  for (int k = 0; k < kFrames; ++k) fp.process(frames()[k].view(), clouds[k]);
  egomotion::Egomotion ego(egomotion::EgomotionParams{});
  egomotion::WorldCloud out;
  std::vector<double> us;
  us.reserve(1 << 16);
  double t = 0;
  std::size_t i = 0, points = 0;
  for (auto _ : state) {
    t += 1.0 / 30;
    VehicleState s;
    s.stamp = t - 0.01;
    s.p = Eigen::Vector3d(2 * t, 0, 1.2);
    s.v = Eigen::Vector3d(2, 0, 0);
    s.omega = Eigen::Vector3d(0, 0, 0.3);
    ego.add_state(s);
    Cloud& c = clouds[i++ % kFrames];
    c.stamp = t;
    const auto t0 = Clock::now();
    ego.process(c, out);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    points += out.cloud.points.size();
  }
  state.counters["p99_us"] = p99(us);
  state.counters["points_out"] = static_cast<double>(points) / static_cast<double>(i);
}
BENCHMARK(BM_EgomotionProcess)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
