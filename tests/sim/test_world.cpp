// World: motion laws, human gait, crossers, determinism, collisions, oracle.
#include <cmath>

#include <gtest/gtest.h>

#include "dynavoid/sim/simulator.hpp"

using namespace dynavoid::sim;
using Eigen::Vector3d;

namespace {
const char* kCrossing = R"(
name: det
seed: 42
duration_s: 30
mission: {waypoints: [[20, 0, 1.2], [0, 0, 1.2]]}
obstacles:
  - {shape: human, height: 1.75, width: 0.5, center: [5, -2, 0.875],
     motion: {type: reciprocate, to: [5, 2, 0.875], speed: 1.2}}
crossers:
  count: 20
  speed: [1, 3]
  shape: {shape: ellipsoid, size: [0.5, 0.5, 1.8]}
  region: {min: [2, -6, 0.9], max: [18, 6, 0.9]}
)";

// Steps until a camera frame at or after t (the oracle is refreshed with frames).
void step_to_frame(Simulator& sim, double t) {
  bool frame = false;
  do frame = sim.step().frame;
  while (sim.now() < t - 1e-9 || !frame);
}
}  // namespace

TEST(SimWorld, MotionLawsByHand) {
  MotionSpec line;
  line.type = MotionKind::kLine;
  line.velocity = {1, 2, 0};
  EXPECT_TRUE(sample_motion(line, {1, 1, 1}, 2.0).p.isApprox(Vector3d(3, 5, 1)));
  // Reciprocate 0 -> 4 m at 2 m/s: period 4 s; at 3 s it is back at 2 m going -x.
  MotionSpec rec;
  rec.type = MotionKind::kReciprocate;
  rec.to = {4, 0, 0};
  rec.speed = 2;
  const MotionSample r = sample_motion(rec, {0, 0, 0}, 3.0);
  EXPECT_TRUE(r.p.isApprox(Vector3d(2, 0, 0)));
  EXPECT_TRUE(r.v.isApprox(Vector3d(-2, 0, 0)));
  rec.phase = 0.25;  // a quarter cycle = 2 m ahead
  EXPECT_TRUE(sample_motion(rec, {0, 0, 0}, 0.0).p.isApprox(Vector3d(2, 0, 0)));
  // Waypoint loop (0,0) -> (2,0) -> (2,2) -> back, 1 m/s: at 3 s at (2, 1) moving +y.
  MotionSpec wp;
  wp.type = MotionKind::kWaypoints;
  wp.points = {{2, 0, 0}, {2, 2, 0}};
  wp.speed = 1;
  const MotionSample w = sample_motion(wp, {0, 0, 0}, 3.0);
  EXPECT_TRUE(w.p.isApprox(Vector3d(2, 1, 0)));
  EXPECT_TRUE(w.v.isApprox(Vector3d(0, 1, 0)));
}

// turn_accel: 0 -> 4 m at 2 m/s with 2 m/s^2 at the ends: 1 s (1 m) to reach speed,
// 1 s of cruise, 1 s (1 m) to stop; leg 3 s, cycle 6 s. Velocity is the derivative of
// position everywhere (central differences), and the speed never jumps by more than
// a dt.
TEST(SimWorld, ReciprocateTurnaroundHasBoundedAcceleration) {
  MotionSpec rec;
  rec.type = MotionKind::kReciprocate;
  rec.to = {4, 0, 0};
  rec.speed = 2;
  rec.turn_accel = 2;
  const auto at = [&](double t) { return sample_motion(rec, {0, 0, 0}, t); };
  EXPECT_TRUE(at(0.0).p.isApprox(Vector3d(0, 0, 0)));
  EXPECT_NEAR(at(0.0).v.norm(), 0.0, 1e-12);
  EXPECT_TRUE(at(0.5).p.isApprox(Vector3d(0.25, 0, 0)));   // 0.5 a t^2
  EXPECT_TRUE(at(0.5).v.isApprox(Vector3d(1, 0, 0)));
  EXPECT_TRUE(at(1.5).p.isApprox(Vector3d(2, 0, 0)));      // cruising
  EXPECT_TRUE(at(1.5).v.isApprox(Vector3d(2, 0, 0)));
  EXPECT_TRUE(at(3.0).p.isApprox(Vector3d(4, 0, 0)));      // at rest at the far end
  EXPECT_NEAR(at(3.0).v.norm(), 0.0, 1e-9);
  EXPECT_TRUE(at(3.5).p.isApprox(Vector3d(3.75, 0, 0)));   // on its way back
  EXPECT_TRUE(at(3.5).v.isApprox(Vector3d(-1, 0, 0)));
  EXPECT_TRUE(at(7.5).p.isApprox(at(1.5).p));              // period 6 s
  EXPECT_NEAR(at(6.0).distance, 8.0, 1e-9);                // one cycle = 2 L of path
  EXPECT_NEAR(at(4.5).distance, 6.0, 1e-9);
  const double h = 1e-5, dt = 0.01;
  for (double t = h; t < 12.0; t += 0.0137) {
    const Vector3d fd = (at(t + h).p - at(t - h).p) / (2 * h);
    EXPECT_LT((fd - at(t).v).norm(), 1e-4) << "t " << t;
    EXPECT_LE((at(t + dt).v - at(t).v).norm(), rec.turn_accel * dt + 1e-9) << "t " << t;
    EXPECT_LE(at(t).v.norm(), rec.speed + 1e-12);
    EXPECT_GE(at(t + dt).distance, at(t).distance);
  }
  // A leg too short to reach speed: 0 -> 0.5 m, peak sqrt(a L) = 1 m/s at 0.5 s.
  rec.to = {0.5, 0, 0};
  EXPECT_TRUE(at(0.5).p.isApprox(Vector3d(0.25, 0, 0)));
  EXPECT_TRUE(at(0.5).v.isApprox(Vector3d(1, 0, 0)));
  EXPECT_TRUE(at(1.0).p.isApprox(Vector3d(0.5, 0, 0)));
  // The phase is a fraction of the (longer) cycle: a quarter = mid-leg.
  rec.to = {4, 0, 0};
  rec.phase = 0.25;
  EXPECT_TRUE(at(0.0).p.isApprox(Vector3d(2, 0, 0)));
  EXPECT_NEAR(at(0.0).distance, 0.0, 1e-12);
  // The key is read for reciprocate only, and validated.
  const char* kBad = R"(
name: ta
obstacles:
  - {shape: sphere, radius: 0.2, center: [5, 0, 1],
     motion: {type: reciprocate, to: [5, 2, 1], speed: 1, turn_accel: -1}}
)";
  try {
    (void)load_scenario_from_string(kBad);
    ADD_FAILURE() << "a negative turn_accel loaded";
  } catch (const dynavoid::runtime::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("turn_accel"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_scenario_from_string(R"(
name: tl
obstacles:
  - {shape: sphere, radius: 0.2, center: [5, 0, 1], motion: {type: line, velocity: [1, 0, 0], turn_accel: 2}}
)"),
               dynavoid::runtime::ConfigError);
}

TEST(SimWorld, HumanFacesItsMotionAndItsSilhouetteDeforms) {
  const Scenario s = load_scenario_from_string(R"(
name: h
obstacles:
  - {shape: human, height: 1.8, width: 0.5, center: [5, 0, 0.9],
     motion: {type: line, velocity: [0, 1.2, 0]}}
  - {shape: human, height: 1.8, width: 0.5, center: [5, 5, 0.9]}
)");
  World w(s);
  // Height spans the feet to the head top.
  EXPECT_NEAR(w.obstacles()[1].aabb_min.z(), 0.0, 1e-9);
  EXPECT_NEAR(w.obstacles()[1].aabb_max.z(), 1.8, 1e-9);
  double min_depth = 1e9, max_depth = 0;
  for (int i = 0; i < 60; ++i) {
    w.update(i * 0.05);
    const ObstacleState& o = w.obstacles()[0];
    EXPECT_NEAR(o.yaw, M_PI / 2, 1e-9);  // walking +y faces +y
    // Extent along the walking direction grows and shrinks with the legs' swing.
    const double depth = o.aabb_max.y() - o.aabb_min.y();
    min_depth = std::min(min_depth, depth);
    max_depth = std::max(max_depth, depth);
  }
  EXPECT_GT(max_depth - min_depth, 0.3);
  EXPECT_EQ(w.obstacles()[0].part_end - w.obstacles()[0].part_begin, 6u);
  // The standing one does not deform.
  w.update(0.5);
  const double a = w.obstacles()[1].aabb_max.x() - w.obstacles()[1].aabb_min.x();
  w.update(1.0);
  EXPECT_NEAR(w.obstacles()[1].aabb_max.x() - w.obstacles()[1].aabb_min.x(), a, 1e-12);
}

TEST(SimWorld, CrossersCrossTheMissionPathInsideTheRegion) {
  const Scenario s = load_scenario_from_string(kCrossing);
  const auto specs = expand_obstacles(s);
  ASSERT_EQ(specs.size(), 21u);
  for (std::size_t i = 1; i < specs.size(); ++i) {
    const ObstacleSpec& c = specs[i];
    EXPECT_EQ(c.shape, ShapeKind::kEllipsoid);
    ASSERT_EQ(c.motion.type, MotionKind::kReciprocate);
    EXPECT_GE(c.motion.speed, 1.0);
    EXPECT_LE(c.motion.speed, 3.0);
    // Each runs across the whole region and turns round at its side edges (|y| = 6),
    // never beside the path; where it crosses y = 0 lies inside the region's x extent.
    for (const auto& p : {c.center, c.motion.to}) EXPECT_NEAR(std::abs(p[1]), 6.0, 1e-9);
    const double f = c.center[1] / (c.center[1] - c.motion.to[1]);
    const double x_cross = c.center[0] + f * (c.motion.to[0] - c.center[0]);
    EXPECT_GE(x_cross, 2 - 1e-9);
    EXPECT_LE(x_cross, 18 + 1e-9);
    // Across the path (the path runs along x): within 25 deg of the y axis, and
    // the two ends lie on opposite sides of y = 0.
    const Vector3d d(c.motion.to[0] - c.center[0], c.motion.to[1] - c.center[1], 0);
    EXPECT_GE(std::abs(d.normalized().y()), std::cos(25.0 * M_PI / 180) - 1e-9);
    EXPECT_LT(c.center[1] * c.motion.to[1], 0);
    ASSERT_TRUE(c.color.has_value());
  }
}

TEST(SimWorld, SameSeedSameRunDifferentSeedDifferentRun) {
  const Scenario s = load_scenario_from_string(kCrossing);
  Scenario s2 = s;
  s2.seed = 43;
  Simulator a(s, SimParams{}), b(s, SimParams{}), c(s2, SimParams{});
  bool differs = false;
  int frames = 0;
  for (int i = 0; i < 1500; ++i) {
    const bool fa = a.step().frame;
    b.step();
    c.step();
    if (!fa) continue;
    ++frames;
    const auto& ga = a.ground_truth().obstacles;
    const auto& gb = b.ground_truth().obstacles;
    ASSERT_EQ(ga.size(), gb.size());
    for (std::size_t k = 0; k < ga.size(); ++k) {
      ASSERT_EQ(ga[k].centroid, gb[k].centroid);
      ASSERT_EQ(ga[k].velocity, gb[k].velocity);
      ASSERT_EQ(ga[k].visible_pixels, gb[k].visible_pixels);
    }
    ASSERT_EQ(a.frame().depth_mm, b.frame().depth_mm);
    for (std::size_t k = 1; k < ga.size(); ++k)
      differs = differs || ga[k].centroid != c.ground_truth().obstacles[k].centroid;
  }
  EXPECT_EQ(frames, 90);  // 3 s at 30 fps
  EXPECT_TRUE(differs);
}

TEST(SimWorld, CollisionIsOneEventPerContactEpisode) {
  // GIVEN a hovering vehicle (r 0.25) at (0,0,1.2) and a 0.3 m ball coming at 1 m/s
  // from x = 3; a static box whose face is 1.5 m away on the side.
  const Scenario s = load_scenario_from_string(R"(
name: col
duration_s: 10
vehicle: {start: [0, 0, 1.2], radius: 0.25}
obstacles:
  - {shape: sphere, radius: 0.3, center: [3, 0, 1.2], motion: {type: line, velocity: [-1, 0, 0]}}
  - {shape: box, size: [1, 1, 1], center: [0, 2, 1.2]}
)");
  Simulator sim(s, SimParams{});
  // THEN before contact the clearance is the box's: 1.5 - 0.25 = 1.25 m
  for (int i = 0; i < 250; ++i) sim.step();  // 0.5 s: ball centre at 2.5 (clearance 1.95)
  EXPECT_NEAR(sim.min_clearance(), 1.25, 1e-6);
  EXPECT_TRUE(sim.collisions().empty());
  // WHEN it runs through (contact from t = 3 - 0.55 = 2.45 s to 3.55 s)
  while (sim.now() < 6.0) sim.step();
  // THEN exactly one event, with the ball's id, at 2.45 s
  ASSERT_EQ(sim.collisions().size(), 1u);
  EXPECT_EQ(sim.collisions()[0].obstacle_id, 1u);
  EXPECT_NEAR(sim.collisions()[0].t, 2.45, 0.003);
  EXPECT_NEAR(sim.collisions()[0].penetration, -0.55, 0.01);  // centres coincide at 3 s
  EXPECT_NEAR(sim.min_clearance(), -0.55, 0.01);
  EXPECT_EQ(sim.ground_truth().collisions, 1u);
}

TEST(SimWorld, OracleSeesTheFovAndKeepsALeaverFor0_7s) {
  const Scenario s = load_scenario_from_string(R"(
name: oracle
perception: oracle
obstacles:
  - {shape: sphere, radius: 0.3, center: [5, 0, 1.2]}
  - {shape: sphere, radius: 0.3, center: [-5, 0, 1.2]}
  - {shape: sphere, radius: 0.3, center: [4, 0, 1.2], motion: {type: line, velocity: [0, 10, 0]}}
  - {shape: box, size: [1, 1, 1], center: [12, 0, 1.2]}
)");
  Simulator sim(s, SimParams{});
  auto run_to = [&](double t) { step_to_frame(sim, t); };
  run_to(0.1);
  const auto& o = sim.oracle().obstacles;
  // In view: the static ball ahead (1) and the mover (3); not the one behind or the
  // box beyond 8 m.
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0].id, 1u);
  EXPECT_EQ(o[0].cls, dynavoid::ObstacleClass::kStatic);
  EXPECT_TRUE(o[0].position.isApprox(Vector3d(5, 0, 1.2)));
  EXPECT_NEAR(o[0].aabb_min.x(), 4.7, 1e-9);
  EXPECT_EQ(o[1].id, 3u);
  EXPECT_EQ(o[1].cls, dynavoid::ObstacleClass::kDynamic);
  EXPECT_TRUE(o[1].velocity.isApprox(Vector3d(0, 10, 0)));
  EXPECT_DOUBLE_EQ(sim.oracle().stamp, sim.ground_truth().stamp);
  // The mover's AABB leaves the frustum at y > 4.3 tan(42.6 deg) + 0.3 = 4.254 m (t = 0.425 s):
  run_to(1.0);  // 0.575 s after: kept with its last state
  ASSERT_EQ(sim.oracle().obstacles.size(), 2u);
  EXPECT_LT(sim.oracle().obstacles[1].position.y(), 4.6);
  EXPECT_FALSE(sim.ground_truth().obstacles[2].in_fov);
  run_to(1.3);  // 0.875 s after: dropped
  ASSERT_EQ(sim.oracle().obstacles.size(), 1u);
  EXPECT_EQ(sim.oracle().obstacles[0].id, 1u);
}

TEST(SimWorld, DegradedOracleReportsAfterItsDelayWithScaledVelocities) {
  // GIVEN an oracle with a 0.3 s delay and half speeds, a static ball in view from
  // the start, and a mover that enters the view from its left border (y from 6 at
  // -2 m/s, 4 m ahead)
  const Scenario s = load_scenario_from_string(R"(
name: oracle
perception: oracle
obstacles:
  - {shape: sphere, radius: 0.3, center: [5, 0, 1.2]}
  - {shape: sphere, radius: 0.3, center: [4, 6, 1.2], motion: {type: line, velocity: [0, -2, 0]}}
)");
  SimParams p;
  p.oracle_delay_s = 0.3;
  p.oracle_velocity_scale = 0.5;
  Simulator sim(s, p);
  auto run_to = [&](double t) { step_to_frame(sim, t); };
  auto has = [&](std::uint32_t id) {
    for (const auto& o : sim.oracle().obstacles)
      if (o.id == id) return true;
    return false;
  };
  run_to(0.25);
  EXPECT_FALSE(has(1));
  run_to(0.34);
  EXPECT_TRUE(has(1));
  // THEN the ball is reported 0.3 s after the first frame, and the mover 0.3 s after
  // the first frame its AABB is in the frustum, with half its velocity.
  double t_in = -1;
  while (sim.now() < 2.0 && t_in < 0) {
    run_to(sim.now() + 0.03);
    if (sim.ground_truth().obstacles[1].in_fov) t_in = sim.now();
  }
  ASSERT_GT(t_in, 0);
  EXPECT_FALSE(has(2));
  run_to(t_in + 0.25);
  EXPECT_FALSE(has(2));
  run_to(t_in + 0.34);
  ASSERT_TRUE(has(2));
  for (const auto& o : sim.oracle().obstacles) {
    if (o.id == 2) {
      EXPECT_TRUE(o.velocity.isApprox(Vector3d(0, -1, 0)));
    }
  }
}

TEST(SimWorld, GroundContactAfterFlightIsACollisionWithIdZero) {
  // GIVEN a vehicle hovering at 1.2 m (radius 0.25) with nothing around
  const Scenario s = load_scenario_from_string(R"(
name: ground
duration_s: 10
vehicle: {start: [0, 0, 1.2], radius: 0.25}
)");
  Simulator sim(s, SimParams{});
  for (int i = 0; i < 500; ++i) sim.step();  // 1 s of hover
  EXPECT_TRUE(sim.collisions().empty());
  // WHEN it is force-disarmed in the air (PX4's 400 with param2 21196) and falls
  px4::VehicleCommand c;
  c.command = px4::VehicleCommand::VEHICLE_CMD_COMPONENT_ARM_DISARM;
  c.param1 = 0;
  c.param2 = 21196;
  c.target_system = 1;
  c.target_component = 1;
  sim.on_vehicle_command(c);
  // (free fall from 1.2 m: the sphere touches the ground sqrt(2 * 0.95 / g) = 0.44 s after
  // the thrust is gone; the thrust cut itself follows the jerk limit (50 m/s^3: 0.2 s to
  // reach -g) and the 0.05 s lag, so the contact comes 0.44-0.65 s after the command)
  while (sim.now() < 4.0) sim.step();
  // THEN one collision with the ground (id 0), and the vehicle lies on it
  ASSERT_EQ(sim.collisions().size(), 1u);
  EXPECT_EQ(sim.collisions()[0].obstacle_id, 0u);
  EXPECT_GE(sim.collisions()[0].t, 1.0 + 0.44);
  EXPECT_LE(sim.collisions()[0].t, 1.0 + 0.65);
  EXPECT_NEAR(sim.collisions()[0].penetration, -0.25, 1e-6);
  EXPECT_LE(sim.min_clearance(), -0.25 + 1e-6);
}
