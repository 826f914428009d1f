#include <gtest/gtest.h>

#include "dynavoid/planner/params.hpp"
#include "dynavoid/planner/session.hpp"

using namespace dynavoid;
using namespace dynavoid::planner;

TEST(PlannerParams, DefaultsAreValidAndMatchTable2) {
  // GIVEN the defaults
  const PlannerParams p;
  // THEN they validate and carry the paper's Table 2 values
  EXPECT_FALSE(p.validate().has_value());
  EXPECT_DOUBLE_EQ(p.a_max, 6.0);
  EXPECT_DOUBLE_EQ(p.eta1, 10.0);
  EXPECT_DOUBLE_EQ(p.eta2, 6.0);
  EXPECT_DOUBLE_EQ(p.K, 3.0);
  EXPECT_DOUBLE_EQ(p.epsilon, 0.05);
  EXPECT_DOUBLE_EQ(p.t_ct, 0.01);
  EXPECT_DOUBLE_EQ(p.r_safe(), 0.30);
}

TEST(PlannerParams, InvalidValuesNameTheKey) {
  struct Case {
    void (*mutate)(PlannerParams&);
    const char* key;
  };
  const Case cases[] = {
      {[](PlannerParams& p) { p.v_max = 0; }, "v_max"},
      {[](PlannerParams& p) { p.a_max = -1; }, "a_max"},
      {[](PlannerParams& p) { p.j_max = 0; }, "j_max"},
      {[](PlannerParams& p) { p.mode = "fast"; }, "mode"},
      {[](PlannerParams& p) { p.epsilon = 0; }, "epsilon"},
      {[](PlannerParams& p) { p.K = 0.5; }, "K"},
      {[](PlannerParams& p) { p.max_lag_iterations = -1; }, "max_lag_iterations"},
      {[](PlannerParams& p) { p.eta1 = 0, p.eta2 = 0; }, "eta1"},
      {[](PlannerParams& p) { p.escape_speed = 5; }, "escape_speed"},
      {[](PlannerParams& p) { p.state_timeout_s = 0; }, "state_timeout_s"},
      {[](PlannerParams& p) { p.solver.max_evaluations = 0; }, "solver.max_evaluations"},
      {[](PlannerParams& p) { p.solver.t_v_max = 0.01; }, "solver.t_v_max"},
      {[](PlannerParams& p) { p.frontend.yaw_step_deg = 0; }, "frontend.yaw_step_deg"},
      {[](PlannerParams& p) { p.obstacle_range_m = std::nan(""); }, "obstacle_range_m"},
      {[](PlannerParams& p) { p.velocity_margin_sigmas = -1; }, "velocity_margin_sigmas"},
      {[](PlannerParams& p) { p.velocity_margin_max = std::nan(""); }, "velocity_margin_max"},
      {[](PlannerParams& p) { p.look_deg = -5; }, "look_deg"},
      {[](PlannerParams& p) { p.look_rate = 0; }, "look_rate"},
      {[](PlannerParams& p) { p.look_min_blind_s = std::nan(""); }, "look_min_blind_s"},
      {[](PlannerParams& p) { p.previous_choice_weight = -0.5; }, "previous_choice_weight"},
      {[](PlannerParams& p) { p.vertical_cost_weight = 0.0; }, "vertical_cost_weight"},
  };
  for (const Case& c : cases) {
    PlannerParams p;
    c.mutate(p);
    const auto v = p.validate();
    ASSERT_TRUE(v.has_value()) << c.key;
    EXPECT_EQ(v->key, c.key);
  }
}

TEST(PlannerParams, ReadsEveryKeyFromYaml) {
  auto r = runtime::ParamReader::from_string(
      "mode: static\nv_max: 2.5\nj_max: 30\nsolver: {max_evaluations: 10}\n"
      "frontend: {enabled: false, lookahead_m: 4}\nvelocity_margin_sigmas: 1.5\nvelocity_margin_max: 0.6\n"
      "look_deg: 45\nlook_rate: 0.8\nlook_min_blind_s: 1.5\nprevious_choice_weight: 3\n"
      "escape_hold_yaw: false\n",
      "test.yaml");
  PlannerParams p;
  read(r, p);
  r.finish();
  EXPECT_EQ(p.planner_mode(), PlannerMode::kStatic);
  EXPECT_DOUBLE_EQ(p.v_max, 2.5);
  EXPECT_DOUBLE_EQ(p.j_max, 30);
  EXPECT_EQ(p.solver.max_evaluations, 10);
  EXPECT_FALSE(p.frontend.enabled);
  EXPECT_DOUBLE_EQ(p.frontend.lookahead_m, 4);
  EXPECT_DOUBLE_EQ(p.velocity_margin_sigmas, 1.5);
  EXPECT_DOUBLE_EQ(p.velocity_margin_max, 0.6);
  EXPECT_DOUBLE_EQ(p.look_deg, 45);
  EXPECT_DOUBLE_EQ(p.look_rate, 0.8);
  EXPECT_DOUBLE_EQ(p.look_min_blind_s, 1.5);
  EXPECT_DOUBLE_EQ(p.previous_choice_weight, 3);
  EXPECT_FALSE(p.escape_hold_yaw);
  EXPECT_DOUBLE_EQ(p.a_max, 6.0);  // untouched default
}

TEST(PlannerParams, WrongTypeIsAConfigErrorNamingTheKey) {
  auto r = runtime::ParamReader::from_string("v_max: fast\n", "test.yaml");
  PlannerParams p;
  try {
    read(r, p);
    FAIL() << "expected ConfigError";
  } catch (const runtime::ConfigError& e) {
    EXPECT_EQ(e.key(), "v_max");
    EXPECT_EQ(e.file(), "test.yaml");
  }
}

TEST(PlannerParams, UnknownKeysAreRejected) {
  {
    auto r = runtime::ParamReader::from_string("v_maxx: 3\n", "test.yaml");
    PlannerParams p;
    read(r, p);
    EXPECT_THROW(r.finish(), runtime::ConfigError);
  }
  {
    auto r = runtime::ParamReader::from_string("solver: {max_evals: 3}\n", "test.yaml");
    PlannerParams p;
    try {
      read(r, p);
      FAIL() << "expected ConfigError";
    } catch (const runtime::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("solver.max_evals"), std::string::npos) << e.what();
    }
  }
}

TEST(PlannerParams, ShippedConfigFileLoadsAndValidates) {
  // The shipped file holds the session's keys too (planner::read(SessionParams)).
  auto r = runtime::ParamReader::from_file(DYNAVOID_PLANNER_YAML);
  SessionParams sp;
  read(r, sp);
  r.finish();
  EXPECT_FALSE(sp.validate().has_value());
  const PlannerParams& p = sp.core;
  const PlannerParams d;
  const SessionParams ds;
  // The file and the in-class defaults agree (one source of truth for the docs).
  EXPECT_DOUBLE_EQ(p.z_min, d.z_min);
  EXPECT_EQ(p.escape_faces, d.escape_faces);
  EXPECT_DOUBLE_EQ(p.current_velocity_weight, d.current_velocity_weight);
  EXPECT_DOUBLE_EQ(p.previous_choice_weight, d.previous_choice_weight);
  EXPECT_EQ(p.escape_hold_yaw, d.escape_hold_yaw);
  EXPECT_EQ(p.proposals_from_current, d.proposals_from_current);
  EXPECT_EQ(p.solver.settle_adaptive, d.solver.settle_adaptive);
  EXPECT_EQ(p.solver.settle_segment, d.solver.settle_segment);
  EXPECT_DOUBLE_EQ(sp.obstacle_memory_s, ds.obstacle_memory_s);
  EXPECT_DOUBLE_EQ(p.v_max, d.v_max);
  EXPECT_DOUBLE_EQ(p.blind_speed, d.blind_speed);
  EXPECT_DOUBLE_EQ(p.dynamic_margin_m, d.dynamic_margin_m);
  EXPECT_DOUBLE_EQ(p.velocity_margin_sigmas, d.velocity_margin_sigmas);
  EXPECT_DOUBLE_EQ(p.velocity_margin_max, d.velocity_margin_max);
  EXPECT_EQ(p.unknown_velocity_margin, d.unknown_velocity_margin);
  EXPECT_EQ(p.evasive_check, d.evasive_check);
  EXPECT_EQ(p.evasive_when_avoiding, d.evasive_when_avoiding);
  EXPECT_EQ(p.evasive_when_no_safe, d.evasive_when_no_safe);
  EXPECT_DOUBLE_EQ(p.evasive_horizon_s, d.evasive_horizon_s);
  EXPECT_DOUBLE_EQ(p.look_deg, d.look_deg);
  EXPECT_DOUBLE_EQ(p.look_rate, d.look_rate);
  EXPECT_DOUBLE_EQ(p.look_min_blind_s, d.look_min_blind_s);
  EXPECT_EQ(p.transition_check, d.transition_check);
  EXPECT_DOUBLE_EQ(p.j_max, d.j_max);
  EXPECT_DOUBLE_EQ(p.collision_horizon_s, d.collision_horizon_s);
  EXPECT_EQ(p.mode, d.mode);
}
