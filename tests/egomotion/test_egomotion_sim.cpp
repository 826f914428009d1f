// Ego-motion accuracy on the simulator (issue 7): the vehicle flies at 2 m/s
// toward static obstacles, camera frames reach egomotion 30 ms after their
// exposure (so the newest vehicle state is 30 ms newer than the frame), and the
// points of dynavoid/cloud_world are compared with the true surfaces. The whole
// chain is the real cores (sim render with depth noise, camera filter chain,
// egomotion), in sim time, in one process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "sim_chain.hpp"

namespace dynavoid {
namespace {

// Static obstacles ahead of a vehicle that starts at x = -6 facing +x; their faces
// toward the camera are normal to the flight direction, so a position error along
// the flight direction is a distance to the surface.
constexpr const char* kScene = R"(
name: egomotion-accuracy
seed: 3
duration_s: 4.5
perception: pipeline
vehicle: {start: [-6, 0, 1.2], yaw_deg: 0, radius: 0.25}
mission: {waypoints: [], repeat: 1, tolerance: 0.3}
camera: {width: 424, height: 240, fps: 30, hfov_deg: 85.2, vfov_deg: 58, max_range: 8.0,
         depth_noise: 0.001, mount: {xyz: [0.1, 0, 0], rpy_deg: [0, 0, 0]}}
obstacles:
  - {shape: box, size: [0.6, 2.0, 2.0], center: [1.0, -1.2, 1.0], color: [150, 120, 90]}
  - {shape: box, size: [0.6, 1.2, 1.6], center: [0.5, 1.5, 0.8], color: [90, 160, 90]}
  - {shape: cylinder, radius: 0.3, height: 2.0, center: [-0.5, 0.2, 1.0], color: [170, 170, 170]}
)";

struct Figure {
  double median_m = 0;   ///< median distance of static points to the true surfaces
  double p90_m = 0;
  std::size_t points = 0;
  double mean_speed = 0;  ///< vehicle speed over the measured frames, m/s
  double mean_t_gap = 0;  ///< s, cloud stamp - state stamp
};

Figure measure(bool compensation) {
  const sim::Scenario sc = sim::load_scenario_from_string(kScene, "egomotion-accuracy");
  camera::CameraParams cp;  // the defaults are config/camera.yaml's values
  cp.max_distance = sc.camera.max_range;
  egomotion::EgomotionParams ep;
  ep.compensation = compensation;
  ep.overlap = false;  // this frame's points only (each frame's own pose is what is measured)
  testing::SimChainOptions o;
  o.camera_latency_s = 0.030;
  o.velocity_e = Eigen::Vector3d(2.0, 0, 0);
  testing::SimChain chain(sc, sim::SimParams{}, cp, ep, o);
  std::vector<double> d;
  double speed = 0, gap = 0;
  int frames = 0;
  testing::ChainFrame f;
  while (chain.next(f)) {
    if (f.truth.stamp < 3.0) continue;  // accelerate to 2 m/s first
    EXPECT_EQ(f.camera_status, camera::FrameStatus::kOk);
    EXPECT_EQ(f.ego_status, egomotion::EgoStatus::kOk);
    if (f.ego_status != egomotion::EgoStatus::kOk) continue;
    ++frames;
    speed += f.truth.vehicle.v.norm();
    gap += f.world.t_gap;
    const sim::World& w = chain.sim().world();  // static obstacles: any time will do
    for (std::size_t i = 0; i < f.world.current_points; ++i) {
      const auto& q = f.world.cloud.points[i];
      int who = -1;
      const double dist = std::abs(w.clearance(Eigen::Vector3d(q.x, q.y, q.z), 0.0, &who));
      if (who >= 0 && !w.obstacles()[static_cast<std::size_t>(who)].dynamic) d.push_back(dist);
    }
  }
  Figure r;
  EXPECT_GT(frames, 30);
  EXPECT_GT(d.size(), 1000u);
  if (d.empty() || frames == 0) return r;
  std::sort(d.begin(), d.end());
  r.median_m = d[d.size() / 2];
  r.p90_m = d[d.size() * 9 / 10];
  r.points = d.size();
  r.mean_speed = speed / frames;
  r.mean_t_gap = gap / frames;
  return r;
}

TEST(EgomotionSimAccuracy, StaticSurfacesAt2mpsWithCameraFrame30msOld) {
  // GIVEN the vehicle at 2 m/s and camera frames processed 30 ms after exposure
  const Figure on = measure(true);
  const Figure off = measure(false);
  std::printf("[egomotion sim accuracy] %.2f m/s, frame 30 ms older than the newest state\n"
              "  compensation on : median %.4f m, p90 %.4f m (%zu static points, mean t_gap %+.4f s)\n"
              "  compensation off: median %.4f m, p90 %.4f m (%zu static points, mean t_gap %+.4f s)\n",
              on.mean_speed, on.median_m, on.p90_m, on.points, on.mean_t_gap, off.median_m,
              off.p90_m, off.points, off.mean_t_gap);
  RecordProperty("median_compensated_m", std::to_string(on.median_m));
  RecordProperty("median_uncompensated_m", std::to_string(off.median_m));
  // THEN the vehicle really flew at about 2 m/s, the uncompensated run used states
  // about 30 ms newer than the frames, and compensation keeps the median within
  // 0.05 m while the uncompensated error is larger by about 2 m/s * 30 ms
  EXPECT_NEAR(on.mean_speed, 2.0, 0.25);
  EXPECT_NEAR(off.mean_t_gap, -0.030, 0.002);
  EXPECT_LE(on.median_m, 0.05);
  EXPECT_GT(off.median_m, on.median_m + 0.03);
}

}  // namespace
}  // namespace dynavoid
