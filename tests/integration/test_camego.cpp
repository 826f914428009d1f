// dynavoid-camera -> dynavoid-egomotion as real processes on domain 44.
//
// GIVEN the vehicle hovering at a known pose (VehicleState at 100 Hz) and a depth
//       camera seeing a flat box face 3 m ahead (RgbdFrame at 30 Hz, with a bad
//       frame now and then), the camera mounted pitched down by --set,
// WHEN  both nodes run,
// THEN  dynavoid/cloud_world arrives at the camera rate, stamped with the frame
//       stamps, carrying the expected camera pose and intrinsics, and every point
//       lies where the box face is in E (within a voxel); the bad frames are
//       counted in dynavoid-camera's diagnostics and nothing crashes.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <cmath>
#include <numbers>
#include <set>
#include <thread>

#include <Eigen/Geometry>

#include "DiagnosticsPubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "PointCloudPubSubTypes.h"
#include "RgbdFramePubSubTypes.h"
#include "VehicleStatePubSubTypes.h"
#include "WorldCloudPubSubTypes.h"
#include "dynavoid/runtime/dds.hpp"
#include "dynavoid/runtime/diagnostics.hpp"
#include "process_util.hpp"

using namespace dynavoid;
using namespace std::chrono_literals;

namespace {

// Each test case runs as its own process (gtest_discover_tests): one lease per
// process gives every case a domain no parallel test or run is using.
const dynavoid::runtime::DomainLease kLease;
const int kDomain = kLease.domain();
constexpr int kW = 424, kH = 240;
constexpr double kHfov = 85.2, kVfov = 58.0;
constexpr double kDepth = 3.0;           // m, the box face
constexpr int kU0 = 172, kU1 = 252;      // box columns [kU0, kU1)
constexpr int kV0 = 80, kV1 = 160;       // box rows [kV0, kV1)
constexpr double kVoxel = 0.1;           // config/camera.yaml voxel_size

const Eigen::Vector3d kBodyPos(2.0, 1.0, 1.5);
constexpr double kBodyYawDeg = 90.0;     // facing +y (ENU)
const Eigen::Vector3d kMountXyz(0.1, 0.0, 0.05);
constexpr double kMountPitchDeg = 10.0;  // camera tilted down

double deg(double d) { return d * std::numbers::pi / 180.0; }

struct Intr {
  double fx, fy, cx, cy;
};
Intr intrinsics() {
  return {(kW / 2.0) / std::tan(deg(kHfov) / 2), (kH / 2.0) / std::tan(deg(kVfov) / 2), kW / 2.0,
          kH / 2.0};
}

// Expected optical -> E, written out here rather than taken from the core.
Eigen::Isometry3d expected_camera_pose() {
  Eigen::Matrix3d flu_from_optical;  // optical x = right = -y, y = down = -z, z = fwd = x
  flu_from_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d body_from_optical = Eigen::Isometry3d::Identity();
  body_from_optical.linear() =
      Eigen::AngleAxisd(deg(kMountPitchDeg), Eigen::Vector3d::UnitY()).toRotationMatrix() *
      flu_from_optical;
  body_from_optical.translation() = kMountXyz;
  Eigen::Isometry3d e_from_body = Eigen::Isometry3d::Identity();
  e_from_body.linear() = Eigen::AngleAxisd(deg(kBodyYawDeg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  e_from_body.translation() = kBodyPos;
  return e_from_body * body_from_optical;
}

void stamp_now(runtime::Clock& clock, msg::Time& t) { runtime::to_msg(clock.now(), t); }

std::int64_t ns_of(const msg::Time& t) { return runtime::from_msg(t).count(); }

msg::RgbdFrame make_frame() {
  const Intr k = intrinsics();
  msg::RgbdFrame f;
  f.header().frame_id("camera");
  f.width(kW);
  f.height(kH);
  f.fx(k.fx);
  f.fy(k.fy);
  f.cx(k.cx);
  f.cy(k.cy);
  f.depth_scale(0.001);
  f.max_range(8.0);
  f.depth_encoding("16UC1");
  f.color_encoding("rgb8");
  f.depth().assign(static_cast<std::size_t>(kW) * kH, 0);
  f.color().assign(static_cast<std::size_t>(kW) * kH * 3, 0);
  for (int v = kV0; v < kV1; ++v)
    for (int u = kU0; u < kU1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * kW + u;
      f.depth()[i] = static_cast<std::uint16_t>(kDepth * 1000);
      f.color()[3 * i] = 200;
      f.color()[3 * i + 1] = 50;
      f.color()[3 * i + 2] = 20;
    }
  return f;
}

msg::VehicleState make_state() {
  msg::VehicleState s;
  s.header().frame_id("E");
  s.position() = {kBodyPos.x(), kBodyPos.y(), kBodyPos.z()};
  s.velocity() = {0, 0, 0};
  s.acceleration() = {0, 0, 0};
  const Eigen::Quaterniond q(Eigen::AngleAxisd(deg(kBodyYawDeg), Eigen::Vector3d::UnitZ()));
  s.orientation() = {q.w(), q.x(), q.y(), q.z()};
  s.angular_velocity() = {0, 0, 0};
  s.armed(true);
  s.offboard(true);
  return s;
}

std::uint64_t counter(const msg::Diagnostics& d, const std::string& name) {
  for (std::size_t i = 0; i < d.counter_names().size(); ++i)
    if (d.counter_names()[i] == name) return d.counter_values()[i];
  return 0;
}

}  // namespace

TEST(IntegrationCamego, BoxLandsInWorldAtCameraRate) {
  const std::string dir = ::testing::TempDir();
  const std::string bin = DYNAVOID_BIN_DIR;
  const std::string cfg = DYNAVOID_SOURCE_CONFIG_DIR;
  const std::vector<std::string> common = {"--domain", std::to_string(kDomain), "--dds-profile",
                                           "loopback"};

  runtime::ParticipantOptions po;
  po.domain = kDomain;
  po.profile = "loopback";
  po.name = "test_camego";
  runtime::Participant part(po);
  runtime::Writer<msg::RgbdFramePubSubType> frames(part, "camera/rgbd", runtime::Qos::kSensor);
  runtime::Writer<msg::VehicleStatePubSubType> states(part, "dynavoid/vehicle_state",
                                                       runtime::Qos::kState);
  runtime::Reader<msg::WorldCloudPubSubType> world(part, "dynavoid/cloud_world", runtime::Qos::kRecord);
  runtime::Reader<msg::PointCloudPubSubType> camera_clouds(part, "dynavoid/cloud_camera",
                                                           runtime::Qos::kRecord);
  runtime::Reader<msg::DiagnosticsPubSubType> diags(part, "dynavoid/diagnostics",
                                                    runtime::Qos::kDiagnostics);

  auto args = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> a = {bin + "/" + name};
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  runtime::Process camera(args("dynavoid-camera", {"--config", cfg + "/camera.yaml"}),
                          dir + "/camego_camera.log");
  runtime::Process ego(args("dynavoid-egomotion",
                            {"--config", cfg + "/egomotion.yaml", "--set", "mount.xyz=[0.1,0,0.05]",
                             "--set", "mount.rpy_deg=[0,10,0]", "--set", "camera.width=424",
                             "--set", "camera.height=240", "--set", "camera.hfov_deg=85.2",
                             "--set", "camera.vfov_deg=58"}),
                       dir + "/camego_egomotion.log");
  ASSERT_TRUE(camera.started());
  ASSERT_TRUE(ego.started());
  auto logs = [&] {
    return "--- camera log:\n" + test::read_file(dir + "/camego_camera.log") +
           "--- egomotion log:\n" + test::read_file(dir + "/camego_egomotion.log");
  };

  runtime::Clock clock;
  // Vehicle states at 100 Hz on their own thread, stamped when sent.
  std::atomic<bool> stop_states{false};
  std::thread state_thread([&] {
    msg::VehicleState s = make_state();
    std::uint32_t seq = 0;
    while (!stop_states.load()) {
      s.header().seq(seq++);
      stamp_now(clock, s.header().stamp());
      states.write(s);
      std::this_thread::sleep_for(10ms);
    }
  });
  struct StopThread {
    std::atomic<bool>& flag;
    std::thread& t;
    ~StopThread() {
      flag = true;
      if (t.joinable()) t.join();
    }
  } stopper{stop_states, state_thread};

  // Wait until both nodes are up and matched.
  const auto t_match = std::chrono::steady_clock::now() + 30s;
  while ((frames.matched() == 0 || world.matched() == 0 || states.matched() == 0) &&
         std::chrono::steady_clock::now() < t_match) {
    ASSERT_TRUE(camera.running()) << logs();
    ASSERT_TRUE(ego.running()) << logs();
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_GT(frames.matched(), 0) << logs();
  ASSERT_GT(world.matched(), 0) << logs();

  const Eigen::Isometry3d T = expected_camera_pose();
  const Eigen::Isometry3d T_inv = T.inverse();
  const Intr k = intrinsics();
  // Box face bounds in the optical frame (pixel centres at integer coordinates).
  const double x_min = (kU0 - k.cx) / k.fx * kDepth, x_max = (kU1 - 1 - k.cx) / k.fx * kDepth;
  const double y_min = (kV0 - k.cy) / k.fy * kDepth, y_max = (kV1 - 1 - k.cy) / k.fy * kDepth;
  const Eigen::Vector3d centre_e = T * Eigen::Vector3d((x_min + x_max) / 2, (y_min + y_max) / 2, kDepth);

  msg::RgbdFrame good = make_frame();
  msg::RgbdFrame bad_intr = make_frame();
  bad_intr.fx(0);
  msg::RgbdFrame bad_enc = make_frame();
  bad_enc.depth_encoding("32FC1");
  msg::RgbdFrame bad_size = make_frame();
  bad_size.depth().resize(100);

  std::set<std::int64_t> sent_stamps;
  std::uint32_t seq = 0;
  int sent_good = 0, sent_bad = 0;
  int received = 0, in_window = 0, sent_in_window = 0;
  int bad_points = 0, checked_points = 0, overlapped = 0, stamp_mismatch = 0;
  int camera_received = 0;
  std::vector<double> camera_ms, ego_ms;
  double worst_pose_err = 0, worst_centroid_err = 0, worst_t_gap = 0;
  bool intrinsics_ok = true;
  std::chrono::steady_clock::time_point first_rx{}, window_end{};
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  auto next_frame = std::chrono::steady_clock::now();
  msg::WorldCloud wc;
  msg::PointCloud pc;

  while (std::chrono::steady_clock::now() < deadline) {
    const auto now = std::chrono::steady_clock::now();
    if (received > 0 && now >= window_end) break;
    if (now >= next_frame) {
      next_frame += std::chrono::microseconds(33333);
      msg::RgbdFrame* f = &good;
      const std::uint32_t n = seq;
      if (n % 10 == 5) f = (n / 10) % 3 == 0 ? &bad_intr : (n / 10) % 3 == 1 ? &bad_enc : &bad_size;
      f->header().seq(seq++);
      stamp_now(clock, f->header().stamp());
      if (f == &good) {
        sent_stamps.insert(ns_of(f->header().stamp()));
        ++sent_good;
        if (received > 0) ++sent_in_window;
      } else {
        ++sent_bad;
      }
      frames.write(*f);
    }
    while (camera_clouds.take(pc)) {
      ++camera_received;
      camera_ms.push_back(pc.compute_ms());
      EXPECT_EQ(pc.header().frame_id(), "camera");
      EXPECT_GT(pc.raw_points(), 0u);
      EXPECT_GT(pc.compute_ms(), 0.0);
      EXPECT_EQ(pc.xyz().size(), 3 * pc.rgb().size());
    }
    while (world.take(wc)) {
      if (received == 0) {
        first_rx = std::chrono::steady_clock::now();
        window_end = first_rx + 4s;
      } else {
        ++in_window;
      }
      ++received;
      if (!sent_stamps.count(ns_of(wc.header().stamp()))) ++stamp_mismatch;
      EXPECT_EQ(wc.header().frame_id(), "E");
      if (wc.frames() == 2) ++overlapped;
      ego_ms.push_back(wc.compute_ms());
      worst_t_gap = std::max(worst_t_gap, std::fabs(wc.t_gap()));
      // Pose: hovering, so compensated pose = the static one.
      const Eigen::Vector3d p(wc.camera_position()[0], wc.camera_position()[1], wc.camera_position()[2]);
      const auto& qa = wc.camera_orientation();
      const Eigen::Quaterniond q(qa[0], qa[1], qa[2], qa[3]);
      const double rot_err = Eigen::AngleAxisd(q.toRotationMatrix().transpose() * T.linear()).angle();
      worst_pose_err = std::max({worst_pose_err, (p - T.translation()).norm(), rot_err});
      if (wc.width() != kW || wc.height() != kH || std::fabs(wc.fx() - k.fx) > 1e-6 ||
          std::fabs(wc.fy() - k.fy) > 1e-6 || std::fabs(wc.cx() - k.cx) > 1e-6)
        intrinsics_ok = false;
      // Points: back into the optical frame with the EXPECTED pose, must be on the box face.
      const std::size_t n = wc.xyz().size() / 3;
      EXPECT_EQ(wc.rgb().size(), n);
      EXPECT_GT(n, 20u);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d pe(wc.xyz()[3 * i], wc.xyz()[3 * i + 1], wc.xyz()[3 * i + 2]);
        sum += pe;
        const Eigen::Vector3d po = T_inv * pe;
        ++checked_points;
        if (std::fabs(po.z() - kDepth) > kVoxel || po.x() < x_min - kVoxel || po.x() > x_max + kVoxel ||
            po.y() < y_min - kVoxel || po.y() > y_max + kVoxel)
          ++bad_points;
      }
      if (n > 0) worst_centroid_err = std::max(worst_centroid_err, (sum / n - centre_e).norm());
    }
    if (!camera.running() || !ego.running()) break;
    std::this_thread::sleep_for(1ms);
  }
  const double window_s = std::chrono::duration<double>(window_end - first_rx).count();
  std::printf("camego: sent %d good + %d bad frames; camera clouds %d; world clouds %d "
              "(%d in %.1f s = %.1f Hz, %d frames sent in it), overlapped %d, stamp mismatches %d\n"
              "camego: points checked %d, off the box %d; worst pose error %.2e; worst centroid "
              "error %.3f m; worst |t_gap| %.1f ms\n",
              sent_good, sent_bad, camera_received, received, in_window, window_s,
              in_window / window_s, sent_in_window, overlapped, stamp_mismatch, checked_points,
              bad_points, worst_pose_err, worst_centroid_err, 1e3 * worst_t_gap);

  std::printf("camego: compute_ms camera p50 %.2f max %.2f, egomotion p50 %.3f max %.3f\n",
              runtime::percentile(camera_ms, 0.5), runtime::percentile(camera_ms, 1.0),
              runtime::percentile(ego_ms, 0.5), runtime::percentile(ego_ms, 1.0));
  ASSERT_TRUE(camera.running()) << logs();
  ASSERT_TRUE(ego.running()) << logs();
  ASSERT_GT(received, 0) << logs();
  EXPECT_GE(in_window, static_cast<int>(0.8 * sent_in_window)) << logs();
  EXPECT_GE(in_window / window_s, 20.0);
  EXPECT_EQ(stamp_mismatch, 0);
  EXPECT_EQ(bad_points, 0);
  EXPECT_LT(worst_pose_err, 1e-4);
  EXPECT_LT(worst_centroid_err, kVoxel);
  EXPECT_LT(worst_t_gap, 0.25);  // states at 100 Hz; a loaded machine may stall the sender
  EXPECT_TRUE(intrinsics_ok);
  EXPECT_GT(overlapped, in_window / 2);

  // Stop the nodes: each publishes its final diagnostics on the way out.
  EXPECT_EQ(camera.stop(), 0) << logs();
  EXPECT_EQ(ego.stop(), 0) << logs();
  msg::Diagnostics d;
  std::uint64_t rejected_intr = 0, rejected_enc = 0, rejected_size = 0, ego_out = 0;
  // Diagnostics come at 1 Hz: wait until the counters have caught up with what we
  // received (or give up after 8 s, and the expectations below fail).
  const auto t_diag = std::chrono::steady_clock::now() + 8s;
  const auto t_min = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < t_diag &&
         (std::chrono::steady_clock::now() < t_min || ego_out < static_cast<std::uint64_t>(received))) {
    while (diags.take(d)) {
      if (d.node() == "dynavoid-camera") {
        rejected_intr = std::max(rejected_intr, counter(d, "rejected_bad_intrinsics"));
        rejected_enc = std::max(rejected_enc, counter(d, "rejected_unknown_encoding"));
        rejected_size = std::max(rejected_size, counter(d, "rejected_depth_size_mismatch"));
      } else if (d.node() == "dynavoid-egomotion") {
        ego_out = std::max(ego_out, counter(d, "clouds_out"));
      }
    }
    std::this_thread::sleep_for(20ms);
  }
  std::printf("camego: camera rejected intrinsics %llu, encoding %llu, size %llu; egomotion out %llu\n",
              (unsigned long long)rejected_intr, (unsigned long long)rejected_enc,
              (unsigned long long)rejected_size, (unsigned long long)ego_out);
  EXPECT_GT(rejected_intr, 0u);
  EXPECT_GT(rejected_enc, 0u);
  EXPECT_GT(rejected_size, 0u);
  EXPECT_GE(ego_out, static_cast<std::uint64_t>(received));
}

// GIVEN dynavoid-sim flying config/scenarios/smoke.yaml (a box 3.5 m ahead, 1.8 m
//       left), its ground truth relayed as dynavoid/vehicle_state by this test (no
//       bridge in the loop),
// WHEN  dynavoid-camera and dynavoid-egomotion run on sim time,
// THEN  dynavoid/cloud_world arrives for (nearly) every camera frame and holds the
//       box's points inside its true box in E.
TEST(IntegrationCamego, SimCameraEgomotionCloudsAtCameraRate) {
  const std::string bin = DYNAVOID_BIN_DIR;
  const std::string cfg = DYNAVOID_SOURCE_CONFIG_DIR;
  if (!std::filesystem::exists(bin + "/dynavoid-sim")) GTEST_SKIP() << "dynavoid-sim not built";
  const std::string dir = ::testing::TempDir();
  const std::vector<std::string> common = {"--domain", std::to_string(kDomain), "--dds-profile",
                                           "loopback"};
  runtime::ParticipantOptions po;
  po.domain = kDomain;
  po.profile = "loopback";
  po.name = "test_camego_sim";
  runtime::Participant part(po);
  runtime::Reader<msg::GroundTruthPubSubType> truth(part, "sim/ground_truth", runtime::Qos::kRecord);
  runtime::Writer<msg::VehicleStatePubSubType> states(part, "dynavoid/vehicle_state",
                                                       runtime::Qos::kState);
  runtime::Reader<msg::WorldCloudPubSubType> world(part, "dynavoid/cloud_world", runtime::Qos::kRecord);
  runtime::Reader<msg::PointCloudPubSubType> camera_clouds(part, "dynavoid/cloud_camera",
                                                           runtime::Qos::kRecord);
  msg::PointCloud pc;
  std::vector<double> camera_ms, ego_ms, camera_points;

  auto args = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> a = {bin + "/" + name};
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  runtime::Process camera(args("dynavoid-camera", {"--config", cfg + "/camera.yaml", "--use-sim-time"}),
                          dir + "/camego_sim_camera.log");
  runtime::Process ego(args("dynavoid-egomotion",
                            {"--config", cfg + "/egomotion.yaml", "--use-sim-time", "--set",
                             "mount.xyz=[0.1,0,0]", "--set", "mount.rpy_deg=[0,0,0]"}),
                       dir + "/camego_sim_egomotion.log");
  runtime::Process simp(args("dynavoid-sim", {"--config", cfg + "/sim.yaml", "--scenario",
                                              cfg + "/scenarios/smoke.yaml"}),
                        dir + "/camego_sim_sim.log");
  ASSERT_TRUE(camera.started() && ego.started() && simp.started());
  auto logs = [&] {
    return "--- sim log:\n" + test::read_file(dir + "/camego_sim_sim.log") + "--- camera log:\n" +
           test::read_file(dir + "/camego_sim_camera.log") + "--- egomotion log:\n" +
           test::read_file(dir + "/camego_sim_egomotion.log");
  };

  msg::GroundTruth gt;
  msg::VehicleState vs;
  msg::WorldCloud wc;
  int frames_in_window = 0, clouds = 0, clouds_in_window = 0, box_points = 0;
  std::array<float, 6> box{};  // aabb of obstacle 0 (the static box), E
  bool have_box = false;
  std::chrono::steady_clock::time_point first{}, end{};
  const auto deadline = std::chrono::steady_clock::now() + 90s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (clouds > 0 && std::chrono::steady_clock::now() >= end) break;
    while (truth.take(gt)) {
      if (clouds > 0) ++frames_in_window;
      if (gt.count() > 0 && gt.aabb_min().size() >= 3) {
        for (int i = 0; i < 3; ++i) {
          box[i] = gt.aabb_min()[i];
          box[3 + i] = gt.aabb_max()[i];
        }
        have_box = true;
      }
      vs.header() = gt.header();
      vs.header().frame_id("E");
      vs.position() = gt.position();
      vs.velocity() = gt.velocity();
      vs.acceleration() = gt.acceleration();
      vs.orientation() = gt.orientation();
      vs.angular_velocity() = {0, 0, 0};
      states.write(vs);
    }
    while (camera_clouds.take(pc)) {
      camera_ms.push_back(pc.compute_ms());
      camera_points.push_back(static_cast<double>(pc.rgb().size()));
    }
    while (world.take(wc)) {
      ego_ms.push_back(wc.compute_ms());
      if (clouds == 0) {
        first = std::chrono::steady_clock::now();
        end = first + 5s;
      } else {
        ++clouds_in_window;
      }
      ++clouds;
      if (have_box) {
        for (std::size_t i = 0; i + 2 < wc.xyz().size(); i += 3) {
          bool inside = true;
          for (int a = 0; a < 3; ++a)
            inside = inside && wc.xyz()[i + a] >= box[a] - 0.15f && wc.xyz()[i + a] <= box[3 + a] + 0.15f;
          if (inside) ++box_points;
        }
      }
    }
    if (!camera.running() || !ego.running() || !simp.running()) break;
    std::this_thread::sleep_for(1ms);
  }
  const double window_s = std::chrono::duration<double>(end - first).count();
  std::printf("camego sim: camera frames %d, world clouds %d in %.1f s (%.1f Hz), box points %d\n",
              frames_in_window, clouds_in_window, window_s, clouds_in_window / window_s, box_points);
  std::printf("camego sim: compute_ms camera p50 %.2f max %.2f (%.0f points p50), egomotion "
              "p50 %.3f max %.3f\n",
              runtime::percentile(camera_ms, 0.5), runtime::percentile(camera_ms, 1.0),
              runtime::percentile(camera_points, 0.5), runtime::percentile(ego_ms, 0.5),
              runtime::percentile(ego_ms, 1.0));
  ASSERT_TRUE(camera.running()) << logs();
  ASSERT_TRUE(ego.running()) << logs();
  ASSERT_TRUE(simp.running()) << logs();
  ASSERT_GT(clouds, 0) << logs();
  EXPECT_GT(frames_in_window, 0) << logs();
  EXPECT_GE(clouds_in_window, static_cast<int>(0.8 * frames_in_window)) << logs();
  EXPECT_GT(box_points, 0);
  EXPECT_EQ(camera.stop(), 0);
  EXPECT_EQ(ego.stop(), 0);
  simp.stop();
}
