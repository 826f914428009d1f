// dynavoid-perception as a process: world clouds in on dynavoid/cloud_world, tracked
// obstacles out on dynavoid/obstacles stamped with the cloud's stamp, bad clouds
// counted and skipped, the core's counters on dynavoid/diagnostics.
//
// GIVEN dynavoid-perception with the project's config on a private domain,
// WHEN  this test publishes 1.5 s of world clouds (30 Hz) of a 0.5 m face 4 m ahead
//       of a fixed camera moving left at 1 m/s, each with one NaN point, and one
//       cloud whose colours do not match its points,
// THEN  every obstacle set carries the stamp of a cloud sent; the last reports the
//       face as dynamic at its true place and velocity, with point_count > 0;
//       the bad cloud is counted, the process stays up, and its diagnostics count
//       the clouds, NaN points, clusters and created tracks.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <thread>

#include <Eigen/Geometry>

#include "DiagnosticsPubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "WorldCloudPubSubTypes.h"
#include "dynavoid/runtime/dds.hpp"
#include "process_util.hpp"

using namespace dynavoid;
using namespace std::chrono_literals;

namespace {
const runtime::DomainLease kLease;
const int kDomain = kLease.domain();
constexpr double kFrame = 1.0 / 30;
constexpr double kT0 = 100.0;    // s, stamp of the first cloud
constexpr double kSpeed = 1.0;   // m/s, along +y (the face moves left in the image)
constexpr double kDepth = 4.0;   // m, along +x
constexpr int kFrames = 45;
constexpr int kBadFrame = 20;    // this one is sent malformed
constexpr int kW = 424, kH = 240;
const double kFx = (kW / 2.0) / std::tan(85.2 / 2 * M_PI / 180);
const double kFy = (kH / 2.0) / std::tan(58.0 / 2 * M_PI / 180);

std::int64_t stamp_ns(const msg::Time& t) { return std::int64_t{t.sec()} * 1000000000 + t.nanosec(); }
msg::Time to_time(double s) {
  msg::Time t;
  const auto ns = static_cast<std::int64_t>(std::llround(s * 1e9));
  t.sec(static_cast<std::int32_t>(ns / 1000000000));
  t.nanosec(static_cast<std::uint32_t>(ns % 1000000000));
  return t;
}

double face_y(double t) { return -0.5 + kSpeed * (t - kT0); }

msg::WorldCloud cloud_at(int k) {
  const double t = kT0 + k * kFrame;
  msg::WorldCloud m;
  m.header().stamp(to_time(t));
  m.header().frame_id("E");
  m.state_stamp(to_time(t));
  m.t_gap(0.0);
  // Camera at (0, 0, 1) looking along +x: optical z = E x, x = -E y, y = -E z.
  Eigen::Matrix3d r;
  r.col(0) = -Eigen::Vector3d::UnitY();
  r.col(1) = -Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitX();
  const Eigen::Quaterniond q(r);
  m.camera_position({0.0, 0.0, 1.0});
  m.camera_orientation({q.w(), q.x(), q.y(), q.z()});
  m.prev_camera_position({0.0, 0.0, 1.0});
  m.prev_camera_orientation({q.w(), q.x(), q.y(), q.z()});
  m.has_prev(k > 0);
  m.width(kW);
  m.height(kH);
  m.fx(kFx);
  m.fy(kFy);
  m.cx(kW / 2.0);
  m.cy(kH / 2.0);
  m.max_range(8.0);
  m.frames(1);
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      m.xyz().insert(m.xyz().end(), {static_cast<float>(kDepth), static_cast<float>(face_y(t) - 0.25 + 0.05 * i),
                                     static_cast<float>(0.75 + 0.05 * j)});
      m.rgb().push_back(0xc8c828);
    }
  m.xyz().insert(m.xyz().end(), {NAN, 0.0f, 1.0f});  // one bad point per cloud
  m.rgb().push_back(0);
  if (k == kBadFrame) m.rgb().pop_back();  // colours no longer match the points
  return m;
}

std::uint64_t counter(const msg::Diagnostics& d, const std::string& name) {
  for (std::size_t i = 0; i < d.counter_names().size(); ++i)
    if (d.counter_names()[i] == name) return d.counter_values()[i];
  return 0;
}
}  // namespace

TEST(IntegrationPerception, TracksAMovingFaceAndCountsWhatItSkips) {
  const std::string dir = ::testing::TempDir();
  const std::string log = dir + "/perception_node.log";
  runtime::Process node({std::string(DYNAVOID_BIN_DIR) + "/dynavoid-perception", "--domain",
                         std::to_string(kDomain), "--dds-profile", "loopback", "--config",
                         std::string(DYNAVOID_SOURCE_CONFIG_DIR) + "/perception.yaml"},
                        log);
  ASSERT_TRUE(node.started());
  runtime::ParticipantOptions po;
  po.domain = kDomain;
  po.profile = "loopback";
  po.name = "test_perception_node";
  runtime::Participant part(po);
  runtime::Writer<msg::WorldCloudPubSubType> clouds(part, "dynavoid/cloud_world", runtime::Qos::kSensor);
  runtime::Reader<msg::ObstacleArrayPubSubType> obstacles(part, "dynavoid/obstacles", runtime::Qos::kReliable);
  runtime::Reader<msg::DiagnosticsPubSubType> diags(part, "dynavoid/diagnostics", runtime::Qos::kDiagnostics);
  const auto t_match = std::chrono::steady_clock::now() + 30s;
  while ((clouds.matched() == 0 || obstacles.matched() == 0) && std::chrono::steady_clock::now() < t_match) {
    ASSERT_TRUE(node.running()) << test::read_file(log);
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_GT(clouds.matched(), 0) << test::read_file(log);
  ASSERT_GT(obstacles.matched(), 0) << test::read_file(log);

  std::set<std::int64_t> sent;
  msg::ObstacleArray o, last;
  int sets = 0, foreign_stamps = 0;
  const auto drain = [&] {
    while (obstacles.take(o)) {
      ++sets;
      if (!sent.count(stamp_ns(o.header().stamp()))) ++foreign_stamps;
      last = o;
    }
  };
  for (int k = 0; k < kFrames; ++k) {
    msg::WorldCloud c = cloud_at(k);
    sent.insert(stamp_ns(c.header().stamp()));
    clouds.write(c);
    // The camera's rate (the sensor QoS keeps only the last 2); after the bad cloud a
    // longer pause, so that a loaded machine does not drop it before the node reads it.
    std::this_thread::sleep_for(k == kBadFrame ? 200ms : 33ms);
    drain();
  }
  const auto t_last = std::chrono::steady_clock::now() + 3s;
  while (std::chrono::steady_clock::now() < t_last &&
         (last.count() == 0 || stamp_ns(last.header().stamp()) != *sent.rbegin())) {
    std::this_thread::sleep_for(20ms);
    drain();
  }
  ASSERT_TRUE(node.running()) << test::read_file(log);
  EXPECT_GE(sets, kFrames / 2) << test::read_file(log);
  EXPECT_EQ(foreign_stamps, 0);
  ASSERT_EQ(stamp_ns(last.header().stamp()), *sent.rbegin());
  ASSERT_EQ(last.count(), 1u) << test::read_file(log);
  const double t_end = kT0 + (kFrames - 1) * kFrame;
  EXPECT_EQ(last.classification()[0], 2u);  // ObstacleClass DYNAMIC
  EXPECT_NEAR(last.position()[0], kDepth, 0.1);
  EXPECT_NEAR(last.position()[1], face_y(t_end), 0.1);
  EXPECT_NEAR(last.velocity()[1], kSpeed, 0.15);
  EXPECT_NEAR(last.velocity()[0], 0.0, 0.15);
  EXPECT_GT(last.point_count()[0], 0u);

  // Stop it: a node publishes its final diagnostics on the way out.
  EXPECT_EQ(node.stop(), 0) << test::read_file(log);
  msg::Diagnostics d;
  std::uint64_t in = 0, invalid = 0, nan = 0, clusters = 0, created = 0;
  const auto t_diag = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < t_diag && in < static_cast<std::uint64_t>(sets)) {
    while (diags.take(d)) {
      if (d.node() != "dynavoid-perception") continue;
      in = std::max(in, counter(d, "clouds_in"));
      invalid = std::max(invalid, counter(d, "invalid_clouds"));
      nan = std::max(nan, counter(d, "nan_points"));
      clusters = std::max(clusters, counter(d, "clusters"));
      created = std::max(created, counter(d, "tracks_created"));
    }
    std::this_thread::sleep_for(20ms);
  }
  std::printf("perception node: %d sets; last v (%.3f, %.3f), y %.3f (true %.3f); clouds_in %llu, "
              "invalid %llu, nan %llu, clusters %llu, tracks_created %llu\n",
              sets, last.velocity()[0], last.velocity()[1], last.position()[1], face_y(t_end),
              (unsigned long long)in, (unsigned long long)invalid, (unsigned long long)nan,
              (unsigned long long)clusters, (unsigned long long)created);
  EXPECT_GE(in, static_cast<std::uint64_t>(sets));
  EXPECT_EQ(invalid, 1u);
  EXPECT_EQ(nan, in - invalid);  // one per good cloud
  EXPECT_EQ(clusters, in - invalid);
  EXPECT_GE(created, 1u);
  EXPECT_LE(created, 2u);
}
