// The whole system, as people run it: dynavoid-run flies config/scenarios/smoke.yaml
// through real processes on a private DDS domain (it picks a free one), and the
// report says the mission completed without a collision. Once with the sim's
// oracle perception (sim + planner + bridge), once through all six processes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "process_util.hpp"

using namespace dynavoid::test;
using namespace std::chrono_literals;

namespace {
nlohmann::json fly(const std::string& tag, const std::vector<std::string>& extra) {
  const std::string out = ::testing::TempDir() + "/run-smoke-" + tag;
  std::filesystem::remove_all(out);
  std::vector<std::string> args = {DYNAVOID_BIN_DIR "/dynavoid-run",
                                   DYNAVOID_SOURCE_DIR "/config/scenarios/smoke.yaml", "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  Process run(args, out + ".log");
  EXPECT_TRUE(run.started());
  const int rc = run.wait(240s);
  const std::string log = read_file(out + ".log");
  EXPECT_EQ(rc, 0) << log;
  std::ifstream f(out + "/report.json");
  if (!f) {
    ADD_FAILURE() << "no report.json\n" << log;
    return {};
  }
  std::printf("%s\n", log.substr(log.size() > 600 ? log.size() - 600 : 0).c_str());
  return nlohmann::json::parse(f);
}
}  // namespace

TEST(IntegrationRun, SmokeOracleCompletesWithoutCollision) {
  const auto r = fly("oracle", {"--set", "scenario.perception=oracle"});
  ASSERT_FALSE(r.is_null());
  EXPECT_TRUE(r["completed"].get<bool>());
  EXPECT_EQ(r["collisions"].get<int>(), 0);
  EXPECT_EQ(r["waypoints_reached"].get<int>(), 1);
  EXPECT_GT(r["min_clearance_m"].get<double>(), 0.0);
  EXPECT_TRUE(r["perception"]["mota"].is_null());  // oracle run: no perception figures
  EXPECT_GT(r["v_mean"].get<double>(), 0.3);
  EXPECT_FALSE(r["timing_ms"]["planner_p50"].is_null());
}

TEST(IntegrationRun, SmokePipelineCompletesWithoutCollision) {
  const auto r = fly("pipeline", {});
  ASSERT_FALSE(r.is_null());
  EXPECT_TRUE(r["completed"].get<bool>());
  EXPECT_EQ(r["collisions"].get<int>(), 0);
  EXPECT_EQ(r["waypoints_reached"].get<int>(), 1);
  EXPECT_FALSE(r["timing_ms"]["perception_p50"].is_null());
  EXPECT_FALSE(r["timing_ms"]["camera_p50"].is_null());
  EXPECT_TRUE(r["processes"].contains("dynavoid-perception"));
}
