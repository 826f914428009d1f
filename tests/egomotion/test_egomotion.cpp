// Unit tests of dynavoid_egomotion_core. GIVEN / WHEN / THEN; expected values are
// computed by hand from the paper's eq. 8 and the mount convention.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "dynavoid/egomotion/egomotion.hpp"
#include "dynavoid/egomotion/params.hpp"

using namespace dynavoid;
using namespace dynavoid::egomotion;
using Eigen::Vector3d;

namespace {

constexpr double kDeg = M_PI / 180.0;
const Vector3d Z = Vector3d::Zero();  // (Eigen's {} would be uninitialised)

VehicleState state(double t, Vector3d p = Vector3d::Zero(), Vector3d v = Vector3d::Zero(),
                   Vector3d a = Vector3d::Zero(), double yaw = 0,
                   Vector3d omega = Vector3d::Zero()) {
  VehicleState s;
  s.stamp = t;
  s.p = p;
  s.v = v;
  s.a = a;
  s.q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()));
  s.omega = omega;
  return s;
}

Cloud cloud_at(double t, std::vector<Vector3d> pts) {
  Cloud c;
  c.stamp = t;
  for (const auto& p : pts)
    c.points.push_back(PointRGB{static_cast<float>(p.x()), static_cast<float>(p.y()),
                                static_cast<float>(p.z()), 1, 2, 3});
  return c;
}

Vector3d xyz(const PointRGB& p) { return Vector3d(p.x, p.y, p.z); }

EgomotionParams no_overlap() {
  EgomotionParams p;
  p.overlap = false;
  return p;
}

#define EXPECT_VEC_NEAR(a, b, tol)                                      \
  do {                                                                  \
    const Vector3d a_ = (a), b_ = (b);                                  \
    EXPECT_LT((a_ - b_).norm(), tol) << "got " << a_.transpose()        \
                                     << "\nexpected " << b_.transpose(); \
  } while (0)

}  // namespace

// ------------------------------------------------------------------ params

TEST(EgomotionParams, DefaultsAreValid) {
  const EgomotionParams p;
  EXPECT_FALSE(p.validate().has_value());
  EXPECT_DOUBLE_EQ(p.omega_max, 1.5);  // Table 2
  EXPECT_TRUE(p.overlap);
  EXPECT_TRUE(p.compensation);
}

TEST(EgomotionParams, InvalidValuesNameTheKey) {
  auto key_of = [](const EgomotionParams& p) {
    return p.validate() ? p.validate()->key : std::string();
  };
  EgomotionParams p;
  p.omega_max = 0;
  EXPECT_EQ(key_of(p), "omega_max");
  p = {};
  p.state_max_age = -0.1;
  EXPECT_EQ(key_of(p), "state_max_age");
  p = {};
  p.history_length = 1;
  EXPECT_EQ(key_of(p), "history_length");
  p = {};
  p.overlap_max_gap = 0;
  EXPECT_EQ(key_of(p), "overlap_max_gap");
  p = {};
  p.mount.rpy_deg[1] = 400;
  EXPECT_EQ(key_of(p), "mount.rpy_deg");
  p = {};
  p.mount.xyz[2] = NAN;
  EXPECT_EQ(key_of(p), "mount.xyz");
  EXPECT_THROW(Egomotion{p}, std::invalid_argument);
}

TEST(EgomotionParams, ReadsYamlRejectsWrongTypesAndUnknownKeys) {
  auto r = runtime::ParamReader::from_string(
      "omega_max: 1.2\noverlap: false\nmount: {xyz: [0.2, 0, 0.05], rpy_deg: [0, 30, 0]}\n", "t");
  EgomotionParams p;
  read(r, p);
  r.finish();
  EXPECT_DOUBLE_EQ(p.omega_max, 1.2);
  EXPECT_FALSE(p.overlap);
  EXPECT_DOUBLE_EQ(p.mount.xyz[0], 0.2);
  EXPECT_DOUBLE_EQ(p.mount.rpy_deg[1], 30);
  EXPECT_DOUBLE_EQ(p.state_max_age, 0.1);  // default kept

  auto key_error = [](const std::string& yaml) {
    auto rr = runtime::ParamReader::from_string(yaml, "e.yaml");
    EgomotionParams q;
    try {
      read(rr, q);
      rr.finish();
    } catch (const runtime::ConfigError& e) {
      return e.key();
    }
    return std::string("no error");
  };
  EXPECT_EQ(key_error("mount: {xyz: [0.1, 0], rpy_deg: [0, 0, 0]}\n"), "mount.xyz");
  EXPECT_EQ(key_error("mount: {xyz: [0.1, 0, 0], rpy: [0, 0, 0]}\n"), "mount.rpy");
  EXPECT_EQ(key_error("overlap: 3\n"), "overlap");
  EXPECT_EQ(key_error("history_length: 1.5\n"), "history_length");
  EXPECT_EQ(key_error("omega_max_deg: 90\n"), "omega_max_deg");
}

TEST(EgomotionParams, ShippedConfigFileIsCompleteAndValid) {
  // The file also holds the node's own keys (topics, camera); they are the node's
  // to check. Every other key must be one of ours.
  YAML::Node root = YAML::LoadFile(DYNAVOID_SOURCE_DIR "/config/egomotion.yaml");
  for (const char* node_key : {"topics", "camera"}) root.remove(node_key);
  runtime::ParamReader r(root, "egomotion.yaml");
  EgomotionParams p;
  p.omega_max = 99;
  read(r, p);
  r.finish();
  EXPECT_FALSE(p.validate().has_value());
  EXPECT_DOUBLE_EQ(p.omega_max, 1.5);
  EXPECT_DOUBLE_EQ(p.mount.xyz[0], 0.1);
}

// ----------------------------------------------------------------- eq. 8

TEST(EgomotionPropagate, ConstantAccelerationEq8) {
  // GIVEN p = (1,2,3), v = (2,0,-1), a = (0.5,1,0) WHEN propagated by t_gap = 0.2
  const VehicleState s = state(1.0, {1, 2, 3}, {2, 0, -1}, {0.5, 1, 0});
  const VehicleState o = propagate(s, 0.2);
  // THEN p + v t + a t^2 / 2 = (1 + 0.4 + 0.01, 2 + 0.02, 3 - 0.2)
  EXPECT_VEC_NEAR(o.p, Vector3d(1.41, 2.02, 2.8), 1e-12);
  EXPECT_VEC_NEAR(o.v, Vector3d(2.1, 0.2, -1), 1e-12);
  EXPECT_DOUBLE_EQ(o.stamp, 1.2);
}

TEST(EgomotionPropagate, ConstantBodyRate) {
  // GIVEN yaw 0.3 rad and a body yaw rate 1 rad/s WHEN propagated 0.5 s THEN yaw 0.8
  const VehicleState s = state(0, Z, Z, Z, 0.3, {0, 0, 1});
  const VehicleState o = propagate(s, 0.5);
  const Vector3d fwd = o.q * Vector3d::UnitX();
  EXPECT_VEC_NEAR(fwd, Vector3d(std::cos(0.8), std::sin(0.8), 0), 1e-12);
  // and a body roll rate on a yawed vehicle rolls about the body x axis (right-multiplied)
  const VehicleState r = propagate(state(0, Z, Z, Z, M_PI / 2, {1, 0, 0}), M_PI / 2);
  EXPECT_VEC_NEAR(r.q * Vector3d::UnitX(), Vector3d(0, 1, 0), 1e-12);  // still facing +y
  EXPECT_VEC_NEAR(r.q * Vector3d::UnitZ(), Vector3d(1, 0, 0), 1e-12);  // up tilted to +x
}

TEST(EgomotionCompensation, CloudNewerThanStateUsesEq8) {
  // GIVEN one state at t = 1.0 (identity attitude, mount (0.1, 0, 0)) and a cloud at 1.05
  Egomotion ego(no_overlap());
  ASSERT_TRUE(ego.add_state(state(1.0, {1, 2, 3}, {2, 0, -1}, {0.5, 1, 0})));
  WorldCloud out;
  // WHEN a point 1 m straight ahead of the camera is placed
  ASSERT_EQ(ego.process(cloud_at(1.05, {{0, 0, 1}}), out), EgoStatus::kOk);
  // THEN t_gap = 0.05 and body p = (1 + 0.1 + 0.000625, 2 + 0.00125, 3 - 0.05)
  EXPECT_NEAR(out.t_gap, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(out.state_stamp, 1.0);
  EXPECT_DOUBLE_EQ(out.cloud_stamp, 1.05);
  EXPECT_DOUBLE_EQ(out.cloud.stamp, 1.05);
  EXPECT_FALSE(out.interpolated);
  EXPECT_VEC_NEAR(out.camera_pose.translation(), Vector3d(1.200625, 2.00125, 2.95), 1e-9);
  ASSERT_EQ(out.cloud.points.size(), 1u);
  EXPECT_VEC_NEAR(xyz(out.cloud.points[0]), Vector3d(2.200625, 2.00125, 2.95), 1e-5);
  EXPECT_EQ(out.cloud.points[0].g, 2);  // colour carried
}

TEST(EgomotionCompensation, BracketingStatesOfConstantAccelerationAreExact) {
  // GIVEN two states of the same constant-acceleration motion, at 1.0 and 1.1
  const VehicleState s0 = state(1.0, {0, 0, 1}, {2, 1, 0}, {1, 0, -2});
  Egomotion ego(no_overlap());
  ASSERT_TRUE(ego.add_state(s0));
  ASSERT_TRUE(ego.add_state(propagate(s0, 0.1)));
  CameraPoseEstimate est;
  // WHEN the pose at 1.04 is asked
  ASSERT_EQ(ego.camera_pose_at(1.04, est), EgoStatus::kOk);
  // THEN p = p0 + v 0.04 + a 0.0008 = (0.0808, 0.04, 0.9984), + mount x 0.1
  EXPECT_TRUE(est.interpolated);
  EXPECT_NEAR(est.t_gap, 0.04, 1e-12);
  EXPECT_VEC_NEAR(est.camera_pose.translation(), Vector3d(0.1808, 0.04, 0.9984), 1e-12);
}

TEST(EgomotionCompensation, InterpolatesBetweenTwoStates) {
  // GIVEN states at 0 (origin, yaw 0) and 0.1 (x = 1, yaw 90 deg), not moving
  EgomotionParams p = no_overlap();
  p.mount = CameraMount{{0, 0, 0}, {0, 0, 0}};
  Egomotion ego(p);
  ASSERT_TRUE(ego.add_state(state(0.0)));
  ASSERT_TRUE(ego.add_state(state(0.1, {1, 0, 0}, Z, Z, M_PI / 2)));
  CameraPoseEstimate est;
  // WHEN the pose at 0.025 is asked THEN weight 0.25: x = 0.25, yaw 22.5 deg
  ASSERT_EQ(ego.camera_pose_at(0.025, est), EgoStatus::kOk);
  EXPECT_TRUE(est.interpolated);
  EXPECT_DOUBLE_EQ(est.state_stamp, 0.0);
  EXPECT_VEC_NEAR(est.camera_pose.translation(), Vector3d(0.25, 0, 0), 1e-12);
  const Vector3d optical_z = est.camera_pose.rotation() * Vector3d::UnitZ();
  EXPECT_VEC_NEAR(optical_z, Vector3d(std::cos(22.5 * kDeg), std::sin(22.5 * kDeg), 0), 1e-12);
  // and newer than the newest: extrapolated from the newest (not moving: its pose)
  ASSERT_EQ(ego.camera_pose_at(0.15, est), EgoStatus::kOk);
  EXPECT_FALSE(est.interpolated);
  EXPECT_NEAR(est.t_gap, 0.05, 1e-12);
  EXPECT_VEC_NEAR(est.camera_pose.translation(), Vector3d(1, 0, 0), 1e-12);
}

// ---------------------------------------------------------------- mount

TEST(EgomotionMount, OpticalAxesOnALevelBody) {
  // GIVEN the identity mount: optical z = forward, x = right, y = down
  const Pose t = body_from_optical(CameraMount{{0, 0, 0}, {0, 0, 0}});
  EXPECT_VEC_NEAR(t.rotation() * Vector3d::UnitZ(), Vector3d(1, 0, 0), 1e-12);
  EXPECT_VEC_NEAR(t.rotation() * Vector3d::UnitX(), Vector3d(0, -1, 0), 1e-12);
  EXPECT_VEC_NEAR(t.rotation() * Vector3d::UnitY(), Vector3d(0, 0, -1), 1e-12);
}

TEST(EgomotionMount, PitchedDownCameraOnAYawedVehicle) {
  // GIVEN a camera 0.1 m ahead of the centre, pitched down 30 deg (rpy [0, 30, 0])
  EgomotionParams p = no_overlap();
  p.mount = CameraMount{{0.1, 0, 0}, {0, 30, 0}};
  Egomotion ego(p);
  // and a level vehicle at the origin
  ASSERT_TRUE(ego.add_state(state(1.0)));
  WorldCloud out;
  // WHEN a point 2 m straight ahead of the camera is seen
  ASSERT_EQ(ego.process(cloud_at(1.0, {{0, 0, 2}}), out), EgoStatus::kOk);
  // THEN it is 2 m along (cos 30, 0, -sin 30) from the camera: (0.1 + 1.732, 0, -1)
  EXPECT_VEC_NEAR(xyz(out.cloud.points[0]), Vector3d(0.1 + 2 * std::cos(30 * kDeg), 0, -1), 1e-5);

  // GIVEN the same camera on a vehicle at (1, 2, 3) yawed +90 deg (facing +y, ENU)
  Egomotion ego2(p);
  ASSERT_TRUE(ego2.add_state(state(1.0, {1, 2, 3}, Z, Z, M_PI / 2)));
  ASSERT_EQ(ego2.process(cloud_at(1.0, {{0, 0, 2}, {1, 0, 0}}), out), EgoStatus::kOk);
  // THEN the point ahead lands 1.832 m north and 1 m below; a point 1 m to the
  // camera's right (optical +x) lands 1 m east (the vehicle's right is -y_body = +x_E)
  EXPECT_VEC_NEAR(xyz(out.cloud.points[0]), Vector3d(1, 2 + 0.1 + 2 * std::cos(30 * kDeg), 2),
                  1e-5);
  EXPECT_VEC_NEAR(xyz(out.cloud.points[1]), Vector3d(2, 2.1, 3), 1e-5);
}

// --------------------------------------------------------------- overlap

TEST(EgomotionOverlap, UnionOfNeighbourFramesAndMeanPose) {
  // GIVEN a vehicle at 3 m/s along x with a yaw rate 1 rad/s, mount (0.1, 0, 0)
  Egomotion ego(EgomotionParams{});
  ASSERT_TRUE(ego.add_state(state(1.0, {0, 0, 0}, {3, 0, 0}, Z, 0, {0, 0, 1})));
  WorldCloud out;
  // WHEN frame 1 (3 points, t = 1.0) then frame 2 (2 points, t = 1.06) arrive
  ASSERT_EQ(ego.process(cloud_at(1.0, {{0, 0, 1}, {0, 0, 2}, {0, 0, 3}}), out), EgoStatus::kOk);
  EXPECT_FALSE(out.overlapped);
  EXPECT_FALSE(out.has_previous);
  EXPECT_EQ(out.cloud.points.size(), 3u);
  const Pose pose1 = out.camera_pose;
  EXPECT_VEC_NEAR(pose1.translation(), Vector3d(0.1, 0, 0), 1e-12);
  ASSERT_EQ(ego.process(cloud_at(1.06, {{0, 0, 1}, {0, 0, 4}}), out), EgoStatus::kOk);
  // THEN the output is Pcl_2 U Pcl_1: 2 + 3 points, this frame's first
  EXPECT_TRUE(out.overlapped);
  EXPECT_EQ(out.cloud.points.size(), 5u);
  EXPECT_EQ(out.current_points, 2u);
  EXPECT_EQ(out.previous_points, 3u);
  EXPECT_VEC_NEAR(xyz(out.cloud.points[4]), Vector3d(3.1, 0, 0), 1e-5);  // frame 1's 3 m point
  // frame 2's own pose: body at x = 0.18, yaw 0.06; camera 0.1 ahead along the yaw
  const Vector3d t2(0.18 + 0.1 * std::cos(0.06), 0.1 * std::sin(0.06), 0);
  EXPECT_VEC_NEAR(out.frame_pose.translation(), t2, 1e-12);
  // and the reported pose is the mean: translation average, yaw 0.03
  EXPECT_VEC_NEAR(out.camera_pose.translation(), 0.5 * (t2 + Vector3d(0.1, 0, 0)), 1e-12);
  EXPECT_VEC_NEAR(out.camera_pose.rotation() * Vector3d::UnitZ(),
                  Vector3d(std::cos(0.03), std::sin(0.03), 0), 1e-12);
  EXPECT_TRUE(out.has_previous);
  EXPECT_DOUBLE_EQ(out.previous_stamp, 1.0);
  EXPECT_VEC_NEAR(out.previous_pose.translation(), pose1.translation(), 1e-12);

  // WHEN frame 3 comes 0.15 s after frame 2 (beyond overlap_max_gap 0.1)
  ASSERT_TRUE(ego.add_state(state(1.2, {0.6, 0, 0}, {3, 0, 0}, Z, 0.2, {0, 0, 1})));
  ASSERT_EQ(ego.process(cloud_at(1.21, {{0, 0, 1}}), out), EgoStatus::kOk);
  // THEN it is not overlapped: previous frame is no neighbour
  EXPECT_FALSE(out.overlapped);
  EXPECT_EQ(out.cloud.points.size(), 1u);
  EXPECT_TRUE(out.camera_pose.isApprox(out.frame_pose));
}

TEST(EgomotionOverlap, OffGivesOnlyTheCurrentFrame) {
  Egomotion ego(no_overlap());
  ASSERT_TRUE(ego.add_state(state(1.0)));
  WorldCloud out;
  ASSERT_EQ(ego.process(cloud_at(1.0, {{0, 0, 1}}), out), EgoStatus::kOk);
  ASSERT_EQ(ego.process(cloud_at(1.03, {{0, 0, 1}, {0, 0, 2}}), out), EgoStatus::kOk);
  EXPECT_FALSE(out.overlapped);
  EXPECT_EQ(out.cloud.points.size(), 2u);
}

// ------------------------------------------------------------- rejections

TEST(EgomotionReject, AngularRateGate) {
  Egomotion ego(no_overlap());
  WorldCloud out;
  // GIVEN a roll rate of -1.6 rad/s (above omega_max 1.5) THEN the cloud is dropped
  ASSERT_TRUE(ego.add_state(state(1.0, Z, Z, Z, 0, {-1.6, 0, 0})));
  out.cloud.points.resize(7);
  EXPECT_EQ(ego.process(cloud_at(1.01, {{0, 0, 1}}), out), EgoStatus::kAngularRateGate);
  EXPECT_TRUE(out.cloud.points.empty());
  // WHEN the next state's rate is 1.4 (and the cloud is closer to it) THEN...
  ASSERT_TRUE(ego.add_state(state(1.02, Z, Z, Z, 0, {0, 0, 1.4})));
  // ...a cloud bracketed by the gated state and the good one is still dropped
  EXPECT_EQ(ego.process(cloud_at(1.015, {{0, 0, 1}}), out), EgoStatus::kAngularRateGate);
  // ...and one after the good state is accepted
  EXPECT_EQ(ego.process(cloud_at(1.03, {{0, 0, 1}}), out), EgoStatus::kOk);
  EXPECT_EQ(ego.counters().count(EgoStatus::kAngularRateGate), 2u);
  EXPECT_EQ(ego.counters().count(EgoStatus::kOk), 1u);
}

TEST(EgomotionReject, NoStateStaleAndOutOfOrder) {
  Egomotion ego(no_overlap());
  WorldCloud out;
  EXPECT_EQ(ego.process(cloud_at(0.5, {{0, 0, 1}}), out), EgoStatus::kNoState);
  ASSERT_TRUE(ego.add_state(state(1.0)));
  EXPECT_EQ(ego.process(cloud_at(0.85, {{0, 0, 1}}), out), EgoStatus::kStaleState);  // 0.15 before
  EXPECT_EQ(ego.process(cloud_at(1.15, {{0, 0, 1}}), out), EgoStatus::kStaleState);  // 0.15 after
  EXPECT_EQ(ego.process(cloud_at(1.15, {{0, 0, 1}}), out), EgoStatus::kOutOfOrder);  // equal
  EXPECT_EQ(ego.process(cloud_at(1.10, {{0, 0, 1}}), out), EgoStatus::kOutOfOrder);  // older
  EXPECT_EQ(ego.process(cloud_at(NAN, {{0, 0, 1}}), out), EgoStatus::kOutOfOrder);
  ASSERT_TRUE(ego.add_state(state(1.2)));
  EXPECT_EQ(ego.process(cloud_at(1.25, {{0, 0, 1}}), out), EgoStatus::kOk);
  const EgoCounters& c = ego.counters();
  EXPECT_EQ(c.clouds, 7u);
  EXPECT_EQ(c.count(EgoStatus::kNoState), 1u);
  EXPECT_EQ(c.count(EgoStatus::kStaleState), 2u);
  EXPECT_EQ(c.count(EgoStatus::kOutOfOrder), 3u);
  EXPECT_EQ(c.count(EgoStatus::kOk), 1u);
}

TEST(EgomotionReject, BadStatesAndHistoryWrap) {
  EgomotionParams p = no_overlap();
  p.history_length = 4;
  Egomotion ego(p);
  VehicleState bad = state(0.0);
  bad.v.x() = NAN;
  EXPECT_FALSE(ego.add_state(bad));
  bad = state(0.0);
  bad.q.coeffs().setZero();
  EXPECT_FALSE(ego.add_state(bad));
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(ego.add_state(state(0.1 * i, {double(i), 0, 0})));
  EXPECT_FALSE(ego.add_state(state(0.9)));  // not newer
  EXPECT_EQ(ego.history_size(), 4u);        // keeps 0.6 .. 0.9
  EXPECT_EQ(ego.counters().states_rejected, 3u);
  CameraPoseEstimate est;
  // before the oldest kept state but within state_max_age of it: propagated back from it
  ASSERT_EQ(ego.camera_pose_at(0.55, est), EgoStatus::kOk);
  EXPECT_DOUBLE_EQ(est.state_stamp, 0.6);
  EXPECT_NEAR(est.t_gap, -0.05, 1e-12);
  EXPECT_EQ(ego.camera_pose_at(0.45, est), EgoStatus::kStaleState);
}

TEST(EgomotionReject, NonFinitePointsSkippedAndCounted) {
  Egomotion ego(no_overlap());
  ASSERT_TRUE(ego.add_state(state(1.0)));
  WorldCloud out;
  Cloud c = cloud_at(1.0, {{0, 0, 1}, {0, 0, 2}});
  c.points[0].y = NAN;
  ASSERT_EQ(ego.process(c, out), EgoStatus::kOk);
  EXPECT_EQ(out.cloud.points.size(), 1u);
  EXPECT_EQ(ego.counters().nan_points, 1u);
}

// ------------------------------------------------------- accuracy figure

namespace {
// A vehicle flying at 2 m/s along x (optionally yawing), a camera frame exposed
// 30 ms before the only state; points on a static wall x = 6 m. Returns the max
// world-position error of the wall points.
double wall_error(bool compensation, double yaw_rate) {
  const double t_state = 2.0, t_cloud = 1.97;
  const VehicleState s = state(t_state, {1.0, 0.2, 1.2}, {2, 0, 0}, Z, 0.1, {0, 0, yaw_rate});
  EgomotionParams p = no_overlap();
  p.compensation = compensation;
  Egomotion ego(p);
  EXPECT_TRUE(ego.add_state(s));
  // truth: constant velocity and yaw rate, 30 ms earlier
  VehicleState truth = s;
  truth.p = s.p - 0.03 * s.v;
  truth.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 - yaw_rate * 0.03, Vector3d::UnitZ()));
  const Pose cam_true = body_pose(truth) * body_from_optical(p.mount);
  std::vector<Vector3d> wall_e, wall_cam;
  for (double y = -1.0; y <= 1.0; y += 0.1)
    for (double z = 0.5; z <= 2.0; z += 0.1) {
      wall_e.emplace_back(6.0, y, z);
      wall_cam.push_back(cam_true.inverse() * wall_e.back());
    }
  WorldCloud out;
  EXPECT_EQ(ego.process(cloud_at(t_cloud, wall_cam), out), EgoStatus::kOk);
  EXPECT_NEAR(out.t_gap, -0.03, 1e-12);
  double worst = 0;
  for (std::size_t i = 0; i < wall_e.size(); ++i)
    worst = std::max(worst, (xyz(out.cloud.points[i]) - wall_e[i]).norm());
  return worst;
}
}  // namespace

TEST(EgomotionAccuracy, StaticWallAt2mpsWith30msGap) {
  // GIVEN straight flight at 2 m/s, the frame 30 ms older than the state
  const double with = wall_error(true, 0.0);
  const double without = wall_error(false, 0.0);
  std::printf("[egomotion accuracy] 2 m/s, t_gap = -30 ms: max wall-point error %.4f m "
              "compensated, %.4f m uncompensated\n",
              with, without);
  RecordProperty("error_compensated_m", std::to_string(with));
  RecordProperty("error_uncompensated_m", std::to_string(without));
  // THEN compensation removes the error; without it, 2 m/s * 30 ms = 0.06 m
  EXPECT_LT(with, 0.05);
  EXPECT_NEAR(without, 0.06, 0.002);

  // GIVEN also a yaw rate of 0.5 rad/s: the 15 mrad attitude error adds ~6 m * 0.015
  const double with_yaw = wall_error(true, 0.5);
  const double without_yaw = wall_error(false, 0.5);
  std::printf("[egomotion accuracy] + 0.5 rad/s yaw: %.4f m compensated, %.4f m uncompensated\n",
              with_yaw, without_yaw);
  EXPECT_LT(with_yaw, 0.05);
  EXPECT_GT(without_yaw, 0.1);
}
