#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dynavoid/evaluator/evaluator.hpp"

using namespace dynavoid;
using namespace dynavoid::evaluator;
using nlohmann::json;

namespace {

GroundTruthFrame gt_frame(double t, double walker_y, bool visible = true) {
  GroundTruthFrame g;
  g.stamp = t;
  g.p = {2.0 * t, 0, 1.2};
  g.v = {2, 0, 0};
  g.a = {0, 0, 0};
  GtObstacle w;
  w.id = 3;
  w.is_dynamic = true;
  w.in_fov_visible = visible;
  w.centroid = {10, walker_y, 0.9};
  w.velocity = {0, 1, 0};
  w.aabb_min = w.centroid - Eigen::Vector3d(0.25, 0.25, 0.9);
  w.aabb_max = w.centroid + Eigen::Vector3d(0.25, 0.25, 0.9);
  g.obstacles.push_back(w);
  GtObstacle b;  // a static box 1 m beside the path: clearance 1 - 0.25 = 0.75 m
  b.id = 0;
  b.centroid = {1, 1.5, 1};
  b.aabb_min = {0.5, 1.0, 0};
  b.aabb_max = {1.5, 2.0, 2};
  g.obstacles.push_back(b);
  return g;
}

PerceptionFrame perc(double t, double y) {
  PerceptionFrame f;
  f.stamp = t;
  Obstacle o;
  o.id = 21;
  o.cls = ObstacleClass::kDynamic;
  o.position = {10, y, 0.9};
  o.velocity = {0, 1, 0};
  f.obstacles.push_back(o);
  return f;
}

const char* kTopKeys[] = {"scenario", "completed", "sim_time_s", "collisions", "min_clearance_m",
                          "waypoints_reached", "a_mean", "v_mean", "l_traj_m", "perception",
                          "timing_ms", "processes"};
const char* kPerceptionKeys[] = {"mota", "motp_m", "vel_err_mps", "fn_rate", "fp_rate",
                                 "mismatch_rate"};
const char* kTimingKeys[] = {"camera_p50",  "egomotion_p50", "perception_p50",
                             "perception_p99", "planner_p50", "planner_p99",
                             "t_opt_p50",   "e2e_p50",       "e2e_p99"};

}  // namespace

TEST(EvaluatorReport, PipelineRunHasEveryDesignKeyWithValues) {
  // GIVEN a 1 s run at 10 Hz: the walker is tracked 0.1 m off, one perception frame
  // is 20 ms late in stamp (still within half the 0.1 s period)
  Evaluator e;
  e.set_run_info({"unit", true, 1.0, false});
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k;
    e.add_ground_truth(gt_frame(t, 0.1 * k));
    e.add_perception(perc(k == 5 ? t + 0.02 : t, 0.1 * k + 0.1));
  }
  e.add_waypoint_reached({1.0, 0});
  e.add_collision({0.5, 4});
  e.add_collision({0.6, 4});  // same contact episode (merge 0.5 s)
  for (double ms : {10.0, 20.0, 30.0}) e.add_timing_ms("perception", ms);
  e.add_timing_ms("planner", 2.0);
  e.add_timing_ms("t_opt", 1.5);
  e.add_timing_ms("dbscan", 4.0);
  e.add_e2e_latency_ms(60.0);
  e.add_timing_ms("planner", std::nan(""));  // counted, skipped
  e.set_process_stats("dynavoid-perception", {12.5, 80.0, 0});
  const Report r = e.finish();
  const json j = json::parse(to_json_string(r));

  // THEN every key of DESIGN.md 7 is there
  for (const char* k : kTopKeys) EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : kPerceptionKeys) EXPECT_TRUE(j["perception"].contains(k)) << k;
  for (const char* k : kTimingKeys) EXPECT_TRUE(j["timing_ms"].contains(k)) << k;
  // AND the values are the hand-computed ones
  EXPECT_EQ(j["scenario"], "unit");
  EXPECT_EQ(j["completed"], true);
  EXPECT_EQ(j["collisions"], 1);
  EXPECT_EQ(j["waypoints_reached"], 1);
  EXPECT_NEAR(j["min_clearance_m"].get<double>(), 0.75, 1e-9);
  EXPECT_NEAR(j["v_mean"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["a_mean"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["l_traj_m"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["perception"]["mota"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["perception"]["motp_m"].get<double>(), 0.1, 1e-9);
  // frame 5 is compared with ground truth at 0.5 while the walker really moved on: still 0.1 m
  EXPECT_EQ(j["perception"]["counts"]["targets"], 11);
  EXPECT_NEAR(j["perception"]["vel_err_mps"].get<double>(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["timing_ms"]["perception_p50"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(j["timing_ms"]["perception_p99"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(j["timing_ms"]["planner_p50"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["timing_ms"]["t_opt_p50"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["timing_ms"]["e2e_p99"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(j["timing_ms"]["dbscan_p50"].get<double>(), 4.0);  // added stage
  EXPECT_TRUE(j["timing_ms"]["camera_p50"].is_null());                // no samples
  EXPECT_TRUE(j["timing_ms"]["egomotion_p50"].is_null());
  EXPECT_EQ(j["input_errors"]["timing_samples_skipped"], 1);
  EXPECT_DOUBLE_EQ(j["processes"]["dynavoid-perception"]["cpu_s"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(j["processes"]["dynavoid-perception"]["max_rss_mb"].get<double>(), 80.0);
  EXPECT_EQ(j["processes"]["dynavoid-perception"]["restarts"], 0);
}

TEST(EvaluatorReport, OracleRunHasNullPerceptionFigures) {
  Evaluator e;
  e.set_run_info({"oracle", false, 3.0, true});
  e.add_ground_truth(gt_frame(0.0, 0));
  e.add_perception(perc(0.0, 0));
  const json j = json::parse(to_json_string(e.finish()));
  for (const char* k : kPerceptionKeys) {
    ASSERT_TRUE(j["perception"].contains(k)) << k;
    EXPECT_TRUE(j["perception"][k].is_null()) << k;
  }
  for (const char* k : kTimingKeys) EXPECT_TRUE(j["timing_ms"][k].is_null()) << k;
  EXPECT_TRUE(j["l_traj_m"].is_null());  // no waypoint reached
  EXPECT_EQ(j["completed"], false);
}

TEST(EvaluatorReport, PerceptionFrameWithoutGroundTruthIsCountedNotScored) {
  // GIVEN ground truth at 0, 0.1, 0.2 and perception stamped 0.14 s (0.04 from the nearest
  // frame, within half a period) and 0.5 s (no ground truth within 0.05 s)
  Evaluator e;
  for (int k = 0; k <= 2; ++k) e.add_ground_truth(gt_frame(0.1 * k, 0));
  e.add_perception(perc(0.14, 0.0));
  e.add_perception(perc(0.5, 0.0));
  const Report r = e.finish();
  EXPECT_EQ(r.perception.frames, 1);
  EXPECT_EQ(r.input_errors.at("perception_frames_without_ground_truth"), 1);
}

TEST(EvaluatorReport, SimCountersAreUsedWhenNoEventsAreGiven) {
  // GIVEN the sim's counters only (as in GroundTruth): 2 waypoints, 1 collision, 0.3 m clearance
  Evaluator e;
  for (int k = 0; k <= 4; ++k) {
    auto g = gt_frame(0.5 * k, 0);
    g.sim_waypoints_reached = k >= 2 ? (k >= 4 ? 2 : 1) : 0;
    g.sim_collisions = k >= 3 ? 1 : 0;
    g.sim_min_clearance_m = 0.3;
    e.add_ground_truth(g);
  }
  const Report r = e.finish();
  EXPECT_EQ(r.waypoints_reached, 2);
  EXPECT_EQ(r.collisions, 1);
  EXPECT_NEAR(*r.min_clearance_m, 0.3, 1e-12);
  EXPECT_NEAR(*r.min_clearance_aabb_m, 0.75, 1e-9);
  // legs end at t = 1.0 and t = 2.0; the vehicle moves 2 m/s: 4 m / 2 legs
  EXPECT_NEAR(*r.flight.l_traj_m, 2.0, 1e-9);
}

TEST(EvaluatorReport, MarkdownHasPaperNumbersAndOutputsAreWritten) {
  Evaluator e;
  e.set_run_info({"files", true, 1.0, false});
  for (int k = 0; k <= 3; ++k) {
    e.add_ground_truth(gt_frame(0.1 * k, 0.1 * k));
    e.add_perception(perc(0.1 * k, 0.1 * k));
  }
  const Report r = e.finish();
  const std::string md = to_markdown(r);
  for (const char* s : {"MOTA", "0.843", "0.15", "0.21", "2.96", "2.24", "25.21", "3.15"})
    EXPECT_NE(md.find(s), std::string::npos) << s;

  const auto dir = std::filesystem::temp_directory_path() / "dynavoid_evaluator_test";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(e.write_outputs(dir.string(), r), "");
  auto first_line = [&](const char* name) {
    std::ifstream f(dir / name);
    std::string l;
    std::getline(f, l);
    return l;
  };
  EXPECT_EQ(first_line("vehicle_path.csv"), "t,x,y,z,vx,vy,vz,speed,acc");
  EXPECT_EQ(first_line("obstacles_true.csv"), "t,id,dynamic,in_fov,x,y,z,vx,vy,vz");
  EXPECT_EQ(first_line("perception_error.csv").rfind("t,targets,hypotheses,matches", 0), 0u);
  EXPECT_EQ(first_line("perception_matches.csv").rfind("t,target_id,hypothesis_id", 0), 0u);
  std::ifstream jf(dir / "report.json");
  std::stringstream ss;
  ss << jf.rdbuf();
  EXPECT_EQ(json::parse(ss.str())["scenario"], "files");
  std::ifstream mf(dir / "report.md");
  EXPECT_TRUE(mf.good());
  std::filesystem::remove_all(dir);
}

TEST(EvaluatorReport, CollisionsAreMarkedWhereTheSimCounterRises) {
  // GIVEN the vehicle flying +x at 1.2 m past a walker (id 3) that it touches at t = 0.2,
  // and a fall to the ground at t = 0.3 (the counter rises by 1, then by 1 again)
  Evaluator e;
  e.set_run_info({"marks", true, 1.0, false});
  auto frame = [](double t, int count, Eigen::Vector3d p) {
    GroundTruthFrame g;
    g.stamp = t;
    g.p = p;
    g.sim_collisions = count;
    GtObstacle w;
    w.id = 3;
    w.is_dynamic = true;
    w.centroid = {1.0, 0.4, 0.9};
    w.aabb_min = w.centroid - Eigen::Vector3d(0.25, 0.25, 0.9);
    w.aabb_max = w.centroid + Eigen::Vector3d(0.25, 0.25, 0.9);
    g.obstacles.push_back(w);
    return g;
  };
  e.add_ground_truth(frame(0.0, 0, {0.0, 0, 1.2}));
  e.add_ground_truth(frame(0.1, 0, {0.5, 0, 1.2}));
  e.add_ground_truth(frame(0.2, 1, {1.0, 0, 1.2}));  // 0.15 m from the box: -0.1 clearance
  e.add_ground_truth(frame(0.3, 2, {3.0, 0, 0.2}));  // far from the box, on the ground
  e.add_ground_truth(frame(0.4, 2, {3.0, 0, 0.2}));
  const Report r = e.finish();
  EXPECT_EQ(r.collisions, 2);
  const auto dir = std::filesystem::temp_directory_path() / "dynavoid_evaluator_marks";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(e.write_outputs(dir.string(), r), "");
  std::ifstream f(dir / "collisions.csv");
  std::string header, first, second, none;
  std::getline(f, header);
  std::getline(f, first);
  std::getline(f, second);
  EXPECT_EQ(header, "t,count,x,y,z,nearest_id,clearance_m");
  // THEN one row per count, at the vehicle's position, naming the nearest obstacle
  EXPECT_EQ(first.rfind("0.2,1,1,0,1.2,3,-0.1", 0), 0u) << first;
  EXPECT_EQ(second.rfind("0.3,2,3,0,0.2,0,-0.05", 0), 0u) << second;
  EXPECT_FALSE(std::getline(f, none));
  std::filesystem::remove_all(dir);
}
