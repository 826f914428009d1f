// SimParams (config/sim.yaml): defaults valid, invalid values, wrong types, unknown keys.
#include <string>

#include <gtest/gtest.h>

#include "dynavoid/sim/params.hpp"

using dynavoid::runtime::ConfigError;
using dynavoid::runtime::ParamReader;
using namespace dynavoid::sim;

namespace {
std::string error_key(const std::string& yaml) {
  try {
    ParamReader r = ParamReader::from_string(yaml, "sim.yaml");
    SimParams p;
    read(r, p);
    dynavoid::runtime::throw_if_invalid(p.validate(), "sim.yaml");
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "";
}
}  // namespace

TEST(SimParams, DefaultsAreValidAndArePx4Defaults) {
  const SimParams p;
  EXPECT_FALSE(p.validate().has_value());
  EXPECT_DOUBLE_EQ(p.controller.xy_p, 0.95);
  EXPECT_DOUBLE_EQ(p.controller.z_p, 1.0);
  EXPECT_DOUBLE_EQ(p.controller.xy_vel_p, 1.8);
  EXPECT_DOUBLE_EQ(p.controller.z_vel_p, 4.0);
  EXPECT_DOUBLE_EQ(p.controller.acc_max, 6.0);
  EXPECT_DOUBLE_EQ(p.controller.delay_s, 0.01);
  EXPECT_DOUBLE_EQ(p.px4.com_of_loss_t, 1.0);
  EXPECT_FALSE(p.render.ground);
}

TEST(SimParams, ShippedSimYamlLoads) {
  const SimParams p = load_sim_params(std::string(DYNAVOID_SOURCE_DIR) + "/config/sim.yaml");
  EXPECT_FALSE(p.render.ground);
}

TEST(SimParams, ReadsEveryKey) {
  ParamReader r = ParamReader::from_string(
      "physics_hz: 250\noracle_keep_s: 0.5\noracle_delay_s: 0.2\noracle_velocity_scale: 0.9\n"
      "controller: {xy_p: 1.1, delay_s: 0.02}\n"
      "px4: {com_of_loss_t: 0.5, start_armed: false}\nodometry: {latency_s: 0.01}\n"
      "render: {ground: true, threads: 2}\n",
      "sim.yaml");
  SimParams p;
  read(r, p);
  EXPECT_DOUBLE_EQ(p.physics_hz, 250);
  EXPECT_DOUBLE_EQ(p.oracle_delay_s, 0.2);
  EXPECT_DOUBLE_EQ(p.oracle_velocity_scale, 0.9);
  EXPECT_DOUBLE_EQ(p.controller.xy_p, 1.1);
  EXPECT_DOUBLE_EQ(p.controller.delay_s, 0.02);
  EXPECT_FALSE(p.px4.start_armed);
  EXPECT_DOUBLE_EQ(p.odometry.latency_s, 0.01);
  EXPECT_TRUE(p.render.ground);
  EXPECT_EQ(p.render.threads, 2);
}

TEST(SimParams, InvalidValuesNameTheKey) {
  EXPECT_EQ(error_key("physics_hz: 50\n"), "physics_hz");
  EXPECT_EQ(error_key("controller: {xy_p: 0}\n"), "controller.xy_p");
  EXPECT_EQ(error_key("controller: {tilt_max_deg: 95}\n"), "controller.tilt_max_deg");
  EXPECT_EQ(error_key("px4: {com_of_loss_t: -1}\n"), "px4.com_of_loss_t");
  EXPECT_EQ(error_key("px4: {odometry_hz: 1000}\n"), "px4.odometry_hz");  // above physics_hz
  EXPECT_EQ(error_key("odometry: {position_noise: -0.1}\n"), "odometry.position_noise");
  EXPECT_EQ(error_key("render: {threads: 0}\n"), "render.threads");
}

TEST(SimParams, WrongTypesAndUnknownKeys) {
  EXPECT_EQ(error_key("controller: {xy_p: fast}\n"), "controller.xy_p");
  EXPECT_EQ(error_key("render: {ground: maybe}\n"), "render.ground");
  EXPECT_EQ(error_key("px4: {system_id: 1.5}\n"), "px4.system_id");
  EXPECT_EQ(error_key("controller: {xy_pp: 1}\n"), "controller.xy_pp");
  EXPECT_EQ(error_key("physics: 500\n"), "physics");
  EXPECT_EQ(error_key("render: {ground_color: [1, 2]}\n"), "render.ground_color");
}
