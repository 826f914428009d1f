// Scenario loader: every key, unknown keys with their path, validation key names,
// and every shipped scenario file.
#include <string>

#include <gtest/gtest.h>

#include "dynavoid/sim/scenario.hpp"

using dynavoid::runtime::ConfigError;
using namespace dynavoid::sim;

namespace {
// Returns the key of the ConfigError the text raises ("" when it loads).
std::string error_key(const std::string& yaml) {
  try {
    load_scenario_from_string(yaml, "t.yaml");
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "";
}
}  // namespace

TEST(SimScenario, DesignExampleLoadsWithEveryKey) {
  const Scenario s = load_scenario_from_string(R"(
name: crossing-20
seed: 7
duration_s: 300
real_time_factor: 0.5
perception: oracle
vehicle: {start: [0, 0, 1.2], yaw_deg: 10, radius: 0.3}
mission: {waypoints: [[20, 0, 1.2], [0, 0, 1.2]], repeat: 10, tolerance: 0.4}
camera:
  width: 320
  height: 200
  fps: 15
  hfov_deg: 80
  vfov_deg: 50
  max_range: 7.0
  depth_noise: 0.002
  mount: {xyz: [0.2, 0, 0.05], rpy_deg: [0, 10, 0]}
obstacles:
  - {shape: box, size: [1, 1, 2], center: [6, 2, 1], color: [180, 60, 60]}
  - {shape: cylinder, radius: 0.3, height: 2.5, center: [9, -1, 1.25]}
  - {shape: sphere, radius: 0.3, center: [4, 0, 1.2], color: [40, 40, 220],
     motion: {type: reciprocate, to: [4, 3, 1.2], speed: 1.5}}
  - {shape: human, height: 1.75, width: 0.5, center: [8, -3, 0.875],
     motion: {type: reciprocate, to: [8, 3, 0.875], speed: 1.2}}
  - {shape: ellipsoid, size: [0.5, 0.5, 1.8], center: [10, -4, 0.9],
     motion: {type: line, velocity: [0, 2, 0]}}
  - {shape: sphere, radius: 0.2, center: [1, 1, 1],
     motion: {type: waypoints, points: [[2, 1, 1], [2, 2, 1]], speed: 1}}
crossers:
  count: 20
  speed: [1, 3]
  shape: {shape: ellipsoid, size: [0.5, 0.5, 1.8]}
  region: {min: [2, -6, 0.9], max: [18, 6, 0.9]}
)");
  EXPECT_EQ(s.name, "crossing-20");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_DOUBLE_EQ(s.real_time_factor, 0.5);
  EXPECT_EQ(s.perception, "oracle");
  EXPECT_DOUBLE_EQ(s.vehicle_radius, 0.3);
  EXPECT_DOUBLE_EQ(s.vehicle_yaw_deg, 10);
  ASSERT_EQ(s.mission_waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(s.mission_waypoints[0][0], 20);
  EXPECT_EQ(s.mission_repeat, 10);
  EXPECT_EQ(s.camera.width, 320);
  EXPECT_DOUBLE_EQ(s.camera.mount_rpy_deg[1], 10);
  ASSERT_EQ(s.obstacles.size(), 6u);
  EXPECT_EQ(s.obstacles[0].shape, ShapeKind::kBox);
  EXPECT_EQ((*s.obstacles[0].color)[0], 180);
  EXPECT_FALSE(s.obstacles[1].color.has_value());
  EXPECT_EQ(s.obstacles[3].shape, ShapeKind::kHuman);
  EXPECT_EQ(s.obstacles[3].motion.type, MotionKind::kReciprocate);
  EXPECT_EQ(s.obstacles[4].motion.type, MotionKind::kLine);
  EXPECT_DOUBLE_EQ(s.obstacles[4].motion.velocity[1], 2);
  EXPECT_EQ(s.obstacles[5].motion.points.size(), 2u);
  ASSERT_TRUE(s.crossers.has_value());
  EXPECT_EQ(s.crossers->count, 20);
  EXPECT_DOUBLE_EQ(s.crossers->speed[1], 3);
  EXPECT_DOUBLE_EQ(s.crossers->region_max[0], 18);
}

TEST(SimScenario, DefaultsAreTheD435iAndValid) {
  const Scenario s = load_scenario_from_string("name: x\n");
  EXPECT_EQ(s.camera.width, 424);
  EXPECT_EQ(s.camera.height, 240);
  EXPECT_DOUBLE_EQ(s.camera.hfov_deg, 85.2);
  EXPECT_DOUBLE_EQ(s.camera.max_range, 8.0);
  EXPECT_FALSE(s.validate().has_value());
}

TEST(SimScenario, UnknownKeysAreRejectedWithTheirPath) {
  EXPECT_EQ(error_key("nam: x\n"), "nam");
  EXPECT_EQ(error_key("vehicle: {strat: [0, 0, 1]}\n"), "vehicle.strat");
  EXPECT_EQ(error_key("camera: {mount: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}\n"), "camera.mount.rpy");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: sphere, radius: 1, center: [1, 1, 1], colour: [1, 2, 3]}\n"),
            "obstacles[0].colour");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: sphere, radius: 1, center: [1, 1, 1],\n"
                      "     motion: {type: line, velocity: [1, 0, 0], sped: 2}}\n"),
            "obstacles[0].motion.sped");
  EXPECT_EQ(error_key("crossers: {count: 1, shape: {shape: sphere, radius: 1}, "
                      "region: {min: [0, 0, 0], max: [1, 1, 1], mid: 0}}\n"),
            "crossers.region.mid");
}

TEST(SimScenario, KeysOfAnotherShapeOrMotionAreErrors) {
  EXPECT_EQ(error_key("obstacles:\n  - {shape: box, size: [1, 1, 1], radius: 2, center: [0, 0, 0]}\n"),
            "obstacles[0].radius");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: sphere, radius: 1, center: [0, 0, 0],\n"
                      "     motion: {type: line, velocity: [1, 0, 0], to: [1, 1, 1]}}\n"),
            "obstacles[0].motion.to");
}

TEST(SimScenario, WrongTypesAndMissingKeysNameTheKey) {
  EXPECT_EQ(error_key("seed: seven\n"), "seed");
  EXPECT_EQ(error_key("camera: {width: 42.5}\n"), "camera.width");
  EXPECT_EQ(error_key("vehicle: {start: [0, 0]}\n"), "vehicle.start");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: sphere, center: [0, 0, 0]}\n"), "obstacles[0].radius");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: cube, size: [1, 1, 1], center: [0, 0, 0]}\n"),
            "obstacles[0].shape");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: box, size: [1, 1, 1]}\n"), "obstacles[0].center");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: box, size: [1, 1, 1], center: [0, 0, 0], color: [300, 0, 0]}\n"),
            "obstacles[0].color");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: box, size: [1, 1, 1], center: [0, 0, 0],\n"
                      "     motion: {type: teleport}}\n"),
            "obstacles[0].motion.type");
  EXPECT_EQ(error_key("crossers: {count: 1, speed: [1, 2, 3], shape: {shape: sphere, radius: 1}, "
                      "region: {min: [0, 0, 0], max: [1, 1, 1]}}\n"),
            "crossers.speed");
}

TEST(SimScenario, InvalidValuesNameTheKey) {
  EXPECT_EQ(error_key("duration_s: 0\n"), "duration_s");
  EXPECT_EQ(error_key("perception: magic\n"), "perception");
  EXPECT_EQ(error_key("camera: {fps: -1}\n"), "camera.fps");
  EXPECT_EQ(error_key("camera: {hfov_deg: 180}\n"), "camera.hfov_deg");
  EXPECT_EQ(error_key("mission: {repeat: 0}\n"), "mission.repeat");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: box, size: [1, -1, 1], center: [0, 0, 0]}\n"),
            "obstacles[0].size[1]");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: sphere, radius: 1, center: [0, 0, 0],\n"
                      "     motion: {type: reciprocate, to: [0, 0, 0], speed: 1}}\n"),
            "obstacles[0].motion.to");
  EXPECT_EQ(error_key("obstacles:\n  - {shape: sphere, radius: 1, center: [0, 0, 0],\n"
                      "     motion: {type: reciprocate, to: [1, 0, 0], speed: 0}}\n"),
            "obstacles[0].motion.speed");
  EXPECT_EQ(error_key("crossers: {count: 2, speed: [3, 1], shape: {shape: sphere, radius: 1}, "
                      "region: {min: [0, 0, 0], max: [1, 1, 1]}}\n"),
            "crossers.speed");
}

class SimScenarioFiles : public ::testing::TestWithParam<const char*> {};

TEST_P(SimScenarioFiles, ShippedScenarioLoads) {
  const std::string path = std::string(DYNAVOID_SOURCE_DIR) + "/config/scenarios/" + GetParam();
  Scenario s;
  ASSERT_NO_THROW(s = load_scenario(path)) << path;
  EXPECT_FALSE(s.validate().has_value());
}

INSTANTIATE_TEST_SUITE_P(SimScenario, SimScenarioFiles,
                         ::testing::Values("perception-hover.yaml", "perception-hover-b.yaml",
                                           "perception-hover-c.yaml", "crossing-20.yaml",
                                           "system-demo.yaml", "smoke.yaml"));

TEST(SimScenario, MissingFileIsAConfigError) {
  EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), ConfigError);
}

TEST(SimScenario, OverridesApplyBeforeTheFileIsRead) {
  // GIVEN the shipped crossing-20 (seed 7, 400 s, oracle perception)
  const std::string path = std::string(DYNAVOID_SOURCE_DIR) + "/config/scenarios/crossing-20.yaml";
  // WHEN it is loaded with --set style overrides, a nested one among them
  const Scenario s = load_scenario(path, {"seed=12", "duration_s=8", "camera.fps=15"});
  // THEN they replace the file's values and the rest is the file's
  const Scenario f = load_scenario(path);
  EXPECT_EQ(f.seed, 7u);
  EXPECT_EQ(s.seed, 12u);
  EXPECT_DOUBLE_EQ(s.duration_s, 8.0);
  EXPECT_DOUBLE_EQ(s.camera.fps, 15.0);
  ASSERT_TRUE(s.crossers && f.crossers);
  EXPECT_EQ(s.crossers->count, f.crossers->count);
  // AND an unknown or invalid key is a ConfigError naming the file and the key
  try {
    (void)load_scenario(path, {"sed=12"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("crossing-20.yaml:sed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_scenario(path, {"duration_s=-1"}), ConfigError);
}
