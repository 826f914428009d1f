// Every binary of DESIGN.md 5 answers --help with exit 0, refuses a config with an
// unknown key with exit 2 naming the key and the file, and refuses bad usage with 2.
#include <gtest/gtest.h>

#include <fstream>

#include "process_util.hpp"

using namespace dynavoid::test;
using namespace std::chrono_literals;

namespace {
const char* kComponents[] = {"dynavoid-camera", "dynavoid-egomotion", "dynavoid-perception",
                             "dynavoid-planner", "dynavoid-bridge", "dynavoid-sim"};

std::string bin(const std::string& name) { return std::string(DYNAVOID_BIN_DIR) + "/" + name; }

int run(std::vector<std::string> args, const std::string& log) {
  Process p(std::move(args), log);
  EXPECT_TRUE(p.started());
  return p.wait(60s);
}
}  // namespace

TEST(IntegrationBinaries, HelpExitsZero) {
  for (const char* b : kComponents) {
    const std::string log = ::testing::TempDir() + "/help-" + b + ".log";
    EXPECT_EQ(run({bin(b), "--help"}, log), 0) << b;
    EXPECT_NE(read_file(log).find("--config"), std::string::npos) << b;
  }
  const std::string log = ::testing::TempDir() + "/help-run.log";
  EXPECT_EQ(run({bin("dynavoid-run"), "--help"}, log), 0);
}

TEST(IntegrationBinaries, UnknownConfigKeyExitsTwoNamingKeyAndFile) {
  const std::string cfg = ::testing::TempDir() + "/bad-config.yaml";
  std::ofstream(cfg) << "no_such_key_anywhere: 1\n";
  const std::string scenario = std::string(DYNAVOID_SOURCE_DIR) + "/config/scenarios/smoke.yaml";
  for (const char* b : kComponents) {
    const std::string log = ::testing::TempDir() + "/badcfg-" + b + ".log";
    std::vector<std::string> args = {bin(b), "--config", cfg, "--domain", "46"};
    if (std::string(b) == "dynavoid-sim") {
      args.push_back("--scenario");
      args.push_back(scenario);
    }
    EXPECT_EQ(run(args, log), 2) << b << ": " << read_file(log);
    const std::string out = read_file(log);
    EXPECT_NE(out.find("bad-config.yaml:no_such_key_anywhere: unknown key"), std::string::npos)
        << b << ": " << out;
  }
}

TEST(IntegrationBinaries, BadUsageExitsTwo) {
  for (const char* b : kComponents) {
    const std::string log = ::testing::TempDir() + "/usage-" + std::string(b) + ".log";
    EXPECT_EQ(run({bin(b), "--no-such-flag"}, log), 2) << b;
  }
}

TEST(IntegrationBinaries, BadScenarioExitsTwoNamingTheKey) {
  const std::string sc = ::testing::TempDir() + "/bad-scenario.yaml";
  std::ofstream(sc) << "name: x\nseed: 1\nduration_s: 5\nvehicle: {start: [0, 0, 1], radius: 0.25, wings: 2}\n";
  const std::string log = ::testing::TempDir() + "/bad-scenario.log";
  EXPECT_EQ(run({bin("dynavoid-run"), sc, "--out", ::testing::TempDir() + "/bad-scenario-out"}, log), 2);
  EXPECT_NE(read_file(log).find("vehicle.wings"), std::string::npos) << read_file(log);
}
