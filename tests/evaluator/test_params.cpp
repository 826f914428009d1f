#include <gtest/gtest.h>

#include "dynavoid/evaluator/params.hpp"

using dynavoid::evaluator::EvaluatorParams;
using dynavoid::runtime::ConfigError;
using dynavoid::runtime::ParamReader;

TEST(EvaluatorParams, DefaultsAreValid) {
  const EvaluatorParams p;
  EXPECT_FALSE(p.validate().has_value());
  EXPECT_DOUBLE_EQ(p.match_threshold_m, 0.5);  // DESIGN.md 7
}

TEST(EvaluatorParams, InvalidValuesNameTheKey) {
  auto key_of = [](auto mutate) {
    EvaluatorParams p;
    mutate(p);
    const auto v = p.validate();
    return v ? v->key : std::string("<valid>");
  };
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.match_threshold_m = 0; }), "match_threshold_m");
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.match_threshold_m = std::nan(""); }),
            "match_threshold_m");
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.vehicle_radius_m = -0.1; }), "vehicle_radius_m");
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.gt_history_s = 0; }), "gt_history_s");
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.gt_period_s = -1; }), "gt_period_s");
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.gt_period_s = 3; }), "gt_period_s");
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.collision_merge_s = -1; }), "collision_merge_s");
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.csv_period_s = -1; }), "csv_period_s");
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.max_sample_gap_s = 0; }), "max_sample_gap_s");
  EXPECT_EQ(key_of([](EvaluatorParams& p) { p.trajectory_source = "gps"; }), "trajectory_source");
}

TEST(EvaluatorParams, ReadsEveryKey) {
  // GIVEN a YAML with every key set to a non-default value
  auto r = ParamReader::from_string(
      "match_threshold_m: 0.4\nvehicle_radius_m: 0.3\ngt_history_s: 3\ngt_period_s: 0.1\n"
      "dont_care_hidden_movers: false\ncollision_merge_s: 1\ncsv_period_s: 0.2\n"
      "max_sample_gap_s: 0.25\ntrajectory_source: samples\n",
      "eval.yaml");
  EvaluatorParams p;
  // WHEN read
  read(r, p);
  // THEN every value is taken and no key is left unknown
  EXPECT_NO_THROW(r.finish());
  EXPECT_DOUBLE_EQ(p.match_threshold_m, 0.4);
  EXPECT_DOUBLE_EQ(p.vehicle_radius_m, 0.3);
  EXPECT_DOUBLE_EQ(p.gt_history_s, 3);
  EXPECT_DOUBLE_EQ(p.gt_period_s, 0.1);
  EXPECT_FALSE(p.dont_care_hidden_movers);
  EXPECT_DOUBLE_EQ(p.collision_merge_s, 1);
  EXPECT_DOUBLE_EQ(p.csv_period_s, 0.2);
  EXPECT_DOUBLE_EQ(p.max_sample_gap_s, 0.25);
  EXPECT_EQ(p.trajectory_source, "samples");
  EXPECT_FALSE(p.validate().has_value());
}

TEST(EvaluatorParams, WrongTypeIsAnErrorNamingFileAndKey) {
  auto r = ParamReader::from_string("match_threshold_m: [1, 2]\n", "eval.yaml");
  EvaluatorParams p;
  try {
    read(r, p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("match_threshold_m"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("eval.yaml"), std::string::npos);
  }
}

TEST(EvaluatorParams, UnknownKeyIsAnError) {
  auto r = ParamReader::from_string("match_treshold_m: 0.5\n", "eval.yaml");
  EvaluatorParams p;
  read(r, p);
  try {
    r.finish();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("match_treshold_m"), std::string::npos);
  }
}
