// BridgeParams: defaults, validation, YAML reading (wrong types, unknown keys).
#include <cmath>

#include <gtest/gtest.h>

#include "dynavoid/bridge/params.hpp"
#include "dynavoid/bridge/topics.hpp"

using namespace dynavoid::bridge;
using dynavoid::runtime::ConfigError;
using dynavoid::runtime::ParamReader;

namespace {
std::string invalid_key(const BridgeParams& p) {
  const auto v = p.validate();
  return v ? v->key : std::string();
}
BridgeParams read_yaml(const std::string& text) {
  auto r = ParamReader::from_string(text, "test.yaml");
  BridgeParams p;
  read(r, p);
  r.finish();
  return p;
}
std::string config_error_key(const std::string& text) {
  try {
    read_yaml(text);
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "<no error>";
}
}  // namespace

TEST(BridgeParams, DefaultsAreValid) {
  const BridgeParams p;
  EXPECT_FALSE(p.validate().has_value());
  EXPECT_DOUBLE_EQ(p.t_ct, 0.01);   // paper Table 2
  EXPECT_DOUBLE_EQ(p.a_max, 6.0);   // paper Table 2
  EXPECT_DOUBLE_EQ(p.trajectory_timeout_s, 0.3);
  EXPECT_FALSE(p.auto_arm);
  EXPECT_GE(p.offboard_rate_hz, 10.0);
}

TEST(BridgeParams, InvalidValuesNameTheirKey) {
  BridgeParams p;
  p.offboard_rate_hz = 5;
  EXPECT_EQ(invalid_key(p), "offboard_rate_hz");
  p = {};
  p.setpoint_rate_hz = 0;
  EXPECT_EQ(invalid_key(p), "setpoint_rate_hz");
  p = {};
  p.warmup_s = 0.5;
  EXPECT_EQ(invalid_key(p), "warmup_s");
  p = {};
  p.command_retries = -1;
  EXPECT_EQ(invalid_key(p), "command_retries");
  p = {};
  p.ack_timeout_s = 0;
  EXPECT_EQ(invalid_key(p), "ack_timeout_s");
  p = {};
  p.t_ct = -0.01;
  EXPECT_EQ(invalid_key(p), "t_ct");
  p = {};
  p.trajectory_timeout_s = std::nan("");
  EXPECT_EQ(invalid_key(p), "trajectory_timeout_s");
  p = {};
  p.odometry_timeout_s = 0;
  EXPECT_EQ(invalid_key(p), "odometry_timeout_s");
  p = {};
  p.a_max = 0;
  EXPECT_EQ(invalid_key(p), "a_max");
  p = {};
  p.yaw_fixed = 4.0;
  EXPECT_EQ(invalid_key(p), "yaw_fixed");
  p = {};
  p.max_yaw_rate = 0;
  EXPECT_EQ(invalid_key(p), "max_yaw_rate");
  p = {};
  p.yaw_velocity_threshold = -1;
  EXPECT_EQ(invalid_key(p), "yaw_velocity_threshold");
  p = {};
  p.accel_max_age_s = 0;
  EXPECT_EQ(invalid_key(p), "accel_max_age_s");
  p = {};
  p.ns = "uav 1";
  EXPECT_EQ(invalid_key(p), "namespace");
  p = {};
  p.ns = "a//b";
  EXPECT_EQ(invalid_key(p), "namespace");
  p = {};
  p.target_system = 256;
  EXPECT_EQ(invalid_key(p), "target_system");
  p = {};
  p.source_component = 1000;
  EXPECT_EQ(invalid_key(p), "source_component");
}

TEST(BridgeParams, ReadsEveryKey) {
  const BridgeParams p = read_yaml(
      "namespace: uav1\nsetpoint_rate_hz: 100\noffboard_rate_hz: 12\nwarmup_s: 2\nauto_arm: true\n"
      "command_retries: 5\nack_timeout_s: 0.2\nt_ct: 0.02\ntrajectory_timeout_s: 0.4\n"
      "odometry_timeout_s: 0.6\na_max: 3\nyaw_mode: fixed\nyaw_fixed: 0.5\n"
      "yaw_velocity_threshold: 0.2\nmax_yaw_rate: 0.8\nuse_local_position_accel: false\n"
      "accel_max_age_s: 0.05\ntime_sync: estimate\ntarget_system: 2\ntarget_component: 3\n"
      "source_system: 4\nsource_component: 5\n");
  EXPECT_EQ(p.ns, "uav1");
  EXPECT_DOUBLE_EQ(p.setpoint_rate_hz, 100);
  EXPECT_DOUBLE_EQ(p.offboard_rate_hz, 12);
  EXPECT_DOUBLE_EQ(p.warmup_s, 2);
  EXPECT_TRUE(p.auto_arm);
  EXPECT_EQ(p.command_retries, 5);
  EXPECT_DOUBLE_EQ(p.ack_timeout_s, 0.2);
  EXPECT_DOUBLE_EQ(p.t_ct, 0.02);
  EXPECT_DOUBLE_EQ(p.trajectory_timeout_s, 0.4);
  EXPECT_DOUBLE_EQ(p.odometry_timeout_s, 0.6);
  EXPECT_DOUBLE_EQ(p.a_max, 3);
  EXPECT_EQ(p.yaw_mode, YawMode::kFixed);
  EXPECT_DOUBLE_EQ(p.yaw_fixed, 0.5);
  EXPECT_DOUBLE_EQ(p.yaw_velocity_threshold, 0.2);
  EXPECT_DOUBLE_EQ(p.max_yaw_rate, 0.8);
  EXPECT_FALSE(p.use_local_position_accel);
  EXPECT_DOUBLE_EQ(p.accel_max_age_s, 0.05);
  EXPECT_EQ(p.time_sync, TimeSync::kEstimate);
  EXPECT_EQ(p.target_system, 2u);
  EXPECT_EQ(p.target_component, 3u);
  EXPECT_EQ(p.source_system, 4u);
  EXPECT_EQ(p.source_component, 5u);
  EXPECT_FALSE(p.validate().has_value());
}

TEST(BridgeParams, WrongTypesAndUnknownKeysAreErrors) {
  EXPECT_EQ(config_error_key("setpoint_rate_hz: fast\n"), "setpoint_rate_hz");
  EXPECT_EQ(config_error_key("auto_arm: 3.5\n"), "auto_arm");
  EXPECT_EQ(config_error_key("command_retries: [1, 2]\n"), "command_retries");
  EXPECT_EQ(config_error_key("yaw_mode: spin\n"), "yaw_mode");
  EXPECT_EQ(config_error_key("time_sync: ntp\n"), "time_sync");
  EXPECT_EQ(config_error_key("odometry_timout_s: 0.5\n"), "odometry_timout_s");  // typo
  EXPECT_EQ(config_error_key("yaw_fixed: north\n"), "yaw_fixed");
  EXPECT_EQ(config_error_key("yaw_fixed: 1.0x\n"), "yaw_fixed");
}

TEST(BridgeParams, ShippedConfigFileIsValidAndMatchesDefaults) {
  auto r = ParamReader::from_file(DYNAVOID_SOURCE_DIR "/config/bridge.yaml");
  BridgeParams p;
  read(r, p);
  // Keys the node (apps/dynavoid-bridge) reads on top of BridgeParams.
  std::string topic;
  double rate = 0;
  r.get("vehicle_state_topic", topic);
  r.get("trajectory_topic", topic);
  r.get("update_rate_hz", rate);
  r.finish();
  EXPECT_FALSE(p.validate().has_value());
  const BridgeParams d;
  EXPECT_EQ(p.ns, d.ns);
  EXPECT_DOUBLE_EQ(p.setpoint_rate_hz, d.setpoint_rate_hz);
  EXPECT_DOUBLE_EQ(p.offboard_rate_hz, d.offboard_rate_hz);
  EXPECT_DOUBLE_EQ(p.t_ct, d.t_ct);
  EXPECT_DOUBLE_EQ(p.a_max, d.a_max);
  EXPECT_TRUE(std::isnan(p.yaw_fixed));
  EXPECT_EQ(p.auto_arm, d.auto_arm);
  EXPECT_TRUE(std::isnan(read_yaml("yaw_fixed: start\n").yaw_fixed));
  EXPECT_DOUBLE_EQ(read_yaml("yaw_fixed: -1.5\n").yaw_fixed, -1.5);
}

TEST(BridgeTopics, DefaultNamespace) {
  const Px4Topics t = make_px4_topics("");
  EXPECT_EQ(t.trajectory_setpoint, "rt/fmu/in/trajectory_setpoint");
  EXPECT_EQ(t.offboard_control_mode, "rt/fmu/in/offboard_control_mode");
  EXPECT_EQ(t.vehicle_command, "rt/fmu/in/vehicle_command");
  EXPECT_EQ(t.vehicle_odometry, "rt/fmu/out/vehicle_odometry");
  EXPECT_EQ(t.vehicle_local_position, "rt/fmu/out/vehicle_local_position");
  EXPECT_EQ(t.vehicle_status, "rt/fmu/out/vehicle_status");
  EXPECT_EQ(t.vehicle_command_ack, "rt/fmu/out/vehicle_command_ack");
}

TEST(BridgeTopics, Namespaced) {
  EXPECT_EQ(make_px4_topics("uav1").trajectory_setpoint, "rt/uav1/fmu/in/trajectory_setpoint");
  EXPECT_EQ(make_px4_topics("/uav1/").vehicle_odometry, "rt/uav1/fmu/out/vehicle_odometry");
  EXPECT_EQ(make_px4_topics("/").vehicle_status, "rt/fmu/out/vehicle_status");
}
