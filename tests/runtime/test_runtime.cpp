// Unit tests of the runtime: parameter loading, overrides, clock, QoS presets,
// diagnostics, throttle.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "dynavoid/runtime/clock.hpp"
#include "dynavoid/runtime/config.hpp"
#include "dynavoid/runtime/dds.hpp"
#include "dynavoid/runtime/diagnostics.hpp"
#include "dynavoid/runtime/log.hpp"
#include "dynavoid/runtime/options.hpp"

using namespace dynavoid::runtime;

namespace {
// A params struct shaped like every component's.
struct DemoParams {
  double d_m = 0.9;
  int n_c = 12;
  bool use_feature_vector = true;
  std::string mode = "dynamic";
  std::array<double, 3> offset{0, 0, 0};
  struct Kf {
    double q = 0.01;
  } kf;
  Validation validate() const {
    return first_invalid({require_positive("d_m", d_m),
                          n_c < 1 ? Validation(Invalid{"n_c", "must be >= 1"}) : std::nullopt,
                          (mode == "dynamic" || mode == "static")
                              ? std::nullopt
                              : Validation(Invalid{"mode", "must be dynamic or static"}),
                          require_positive("kf.q", kf.q)});
  }
};
void read(ParamReader& r, DemoParams& p) {
  r.get("d_m", p.d_m);
  r.get("n_c", p.n_c);
  r.get("use_feature_vector", p.use_feature_vector);
  r.get("mode", p.mode);
  r.get("offset", p.offset);
  auto kf = r.child("kf");
  kf.get("q", p.kf.q);
  kf.finish();
}

DemoParams load(const std::string& yaml, std::vector<std::string> sets = {}) {
  // One file per test: ctest runs each test as its own process, in parallel.
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string dir = ::testing::TempDir() + "/" + info->test_suite_name() + "." + info->name();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/demo.yaml";
  std::ofstream(path) << yaml;
  CommonOptions o;
  o.config = path;
  o.sets = std::move(sets);
  return load_params<DemoParams>(
      o, [](ParamReader& r, DemoParams& p) { read(r, p); },
      [](const DemoParams& p) { return p.validate(); });
}

std::string error_of(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(RuntimeParams, DefaultsAreValid) {
  EXPECT_FALSE(DemoParams{}.validate().has_value());
  CommonOptions o;  // no file: defaults
  const auto p = load_params<DemoParams>(
      o, [](ParamReader& r, DemoParams& p) { read(r, p); },
      [](const DemoParams& p) { return p.validate(); });
  EXPECT_DOUBLE_EQ(p.d_m, 0.9);
}

TEST(RuntimeParams, FileOverridesDefaults) {
  const auto p = load("d_m: 1.5\nn_c: 7\nmode: static\noffset: [1, 2, 3]\nkf: {q: 0.5}\n");
  EXPECT_DOUBLE_EQ(p.d_m, 1.5);
  EXPECT_EQ(p.n_c, 7);
  EXPECT_EQ(p.mode, "static");
  EXPECT_DOUBLE_EQ(p.offset[2], 3.0);
  EXPECT_DOUBLE_EQ(p.kf.q, 0.5);
  EXPECT_TRUE(p.use_feature_vector);  // untouched default
}

TEST(RuntimeParams, UnknownKeyNamesKeyAndFile) {
  const std::string e = error_of("d_m: 1\nd_mm: 2\n");
  EXPECT_NE(e.find("demo.yaml:d_mm: unknown key"), std::string::npos) << e;
}

TEST(RuntimeParams, UnknownNestedKeyHasItsPath) {
  const std::string e = error_of("kf: {q: 1, r: 2}\n");
  EXPECT_NE(e.find(":kf.r: unknown key"), std::string::npos) << e;
}

TEST(RuntimeParams, WrongTypeIsRejected) {
  EXPECT_NE(error_of("d_m: fast\n").find(":d_m: expected a number"), std::string::npos);
  EXPECT_NE(error_of("n_c: 1.5\n").find(":n_c: expected an integer"), std::string::npos);
  EXPECT_NE(error_of("use_feature_vector: 3\n").find(":use_feature_vector: expected a boolean"),
            std::string::npos);
  EXPECT_NE(error_of("offset: [1, 2]\n").find(":offset: expected a list of 3"), std::string::npos);
  EXPECT_NE(error_of("kf: 3\n").find(":kf: expected a mapping"), std::string::npos);
}

TEST(RuntimeParams, OutOfRangeIsRejectedByValidation) {
  EXPECT_NE(error_of("d_m: -1\n").find(":d_m: must be > 0"), std::string::npos);
  EXPECT_NE(error_of("mode: sideways\n").find(":mode: must be dynamic or static"),
            std::string::npos);
  EXPECT_NE(error_of("kf: {q: 0}\n").find(":kf.q: must be > 0"), std::string::npos);
}

TEST(RuntimeParams, MissingFileAndBadYaml) {
  CommonOptions o;
  o.config = "/nonexistent/x.yaml";
  EXPECT_THROW(load_params<DemoParams>(
                   o, [](ParamReader& r, DemoParams& p) { read(r, p); },
                   [](const DemoParams& p) { return p.validate(); }),
               ConfigError);
  EXPECT_NE(error_of("d_m: [1,\n").find("demo.yaml: line"), std::string::npos);
}

TEST(RuntimeParams, SetOverridesApplyOnTopOfFile) {
  const auto p = load("d_m: 1.5\n", {"d_m=2.5", "kf.q=0.25", "use_feature_vector=false"});
  EXPECT_DOUBLE_EQ(p.d_m, 2.5);
  EXPECT_DOUBLE_EQ(p.kf.q, 0.25);
  EXPECT_FALSE(p.use_feature_vector);
}

TEST(RuntimeParams, SetOverrideOfUnknownKeyIsRejected) {
  EXPECT_THROW(load("d_m: 1.5\n", {"nope=1"}), ConfigError);
  EXPECT_THROW(load("d_m: 1.5\n", {"no_equals_sign"}), ConfigError);
}

TEST(RuntimeClock, SystemClockIsNow) {
  Clock c(false);
  const double sys =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(c.now_s(), sys, 1.0);
  EXPECT_TRUE(c.valid());
}

TEST(RuntimeClock, SimClockFollowsSamplesAndNeverGoesBack) {
  Clock c(true);
  EXPECT_FALSE(c.valid());
  EXPECT_EQ(c.now().count(), 0);
  EXPECT_TRUE(c.set_sim_time(std::chrono::milliseconds(1500)));
  EXPECT_TRUE(c.valid());
  EXPECT_DOUBLE_EQ(c.now_s(), 1.5);
  EXPECT_FALSE(c.set_sim_time(std::chrono::milliseconds(1000)));
  EXPECT_DOUBLE_EQ(c.now_s(), 1.5);
}

TEST(RuntimeClock, SimClockAdvancesBetweenSamplesAtTheirRateButNotPastTheNext) {
  using std::chrono::milliseconds;
  Clock c(true);
  const auto a = std::chrono::steady_clock::now();
  // A 10 ms clock topic arriving in real time.
  for (int i = 0; i <= 10; ++i) c.set_sim_time(milliseconds(1000 + 10 * i), a + milliseconds(10 * i));
  const auto last = a + milliseconds(100);
  EXPECT_NEAR(c.rate(), 1.0, 1e-9);
  EXPECT_EQ(c.now_at(last).count(), Nanos(milliseconds(1100)).count());
  EXPECT_EQ(c.now_at(last + milliseconds(4)).count(), Nanos(milliseconds(1104)).count());
  // The next sample is late (a stalled sim): the time holds at its expected value.
  EXPECT_EQ(c.now_at(last + milliseconds(30)).count(), Nanos(milliseconds(1110)).count());
  // ... and does not go back when the late sample brings exactly that time.
  EXPECT_TRUE(c.set_sim_time(milliseconds(1110), last + milliseconds(30)));
  EXPECT_EQ(c.now_at(last + milliseconds(30)).count(), Nanos(milliseconds(1110)).count());
  EXPECT_LT(c.rate(), 1.0);  // 10 ms of sim in 30 ms of steady time pulls the rate down
}

TEST(RuntimeClock, SimClockFollowsASlowSimAndTimesItsDeadlines) {
  using std::chrono::milliseconds;
  Clock c(true);
  const auto a = std::chrono::steady_clock::now();
  // real_time_factor 0.5: 10 ms of sim time every 20 ms.
  for (int i = 0; i <= 40; ++i) c.set_sim_time(milliseconds(10 * i), a + milliseconds(20 * i));
  EXPECT_NEAR(c.rate(), 0.5, 1e-3);
  const auto last = a + milliseconds(800);
  EXPECT_NEAR(static_cast<double>(c.now_at(last + milliseconds(10)).count()), 405e6, 0.1e6);
  // A deadline 4 ms of sim time ahead is 8 ms of steady time away.
  const Nanos now = c.now();  // never behind what now_at gave: 405 ms
  EXPECT_NEAR(static_cast<double>(c.until(now + milliseconds(4)).count()), 8e6, 0.1e6);
  EXPECT_EQ(c.until(now - milliseconds(1)).count(), 0);
  // Past the next sample: that sample, not a timeout, wakes the loop.
  EXPECT_GE(c.until(milliseconds(400 + 11)), std::chrono::minutes(1));
}

TEST(RuntimeClock, SimClockDoesNotRunAheadAfterACatchUpBurst) {
  using std::chrono::milliseconds;
  using std::chrono::microseconds;
  Clock c(true);
  const auto a = std::chrono::steady_clock::now();
  for (int i = 0; i <= 15; ++i) c.set_sim_time(milliseconds(10 * i), a + milliseconds(10 * i));
  // The sim stalls 50 ms, then publishes the five samples it owes within 1 ms.
  auto at = a + milliseconds(200);  // sample 16 was due at 160 ms
  for (int i = 16; i <= 20; ++i, at += microseconds(200)) c.set_sim_time(milliseconds(10 * i), at);
  at -= microseconds(200);  // the last sample's arrival
  // The rate is measured over the last 16 samples: still about 1, so 5 ms after the
  // burst the time is about 5 ms past its last sample, not held at the next one.
  EXPECT_GT(c.rate(), 0.8);
  EXPECT_LT(c.rate(), 1.3);
  const double ahead = std::chrono::duration<double, std::milli>(c.now_at(at + milliseconds(5)) - milliseconds(200)).count();
  EXPECT_NEAR(ahead, 5.0, 1.5);
}

namespace {
struct FakeTime {
  int32_t s = 0;
  uint32_t ns = 0;
  void sec(int32_t v) { s = v; }
  void nanosec(uint32_t v) { ns = v; }
  int32_t sec() const { return s; }
  uint32_t nanosec() const { return ns; }
};
}  // namespace

TEST(RuntimeClock, StampConversionRoundTrips) {
  FakeTime t;
  to_msg(Nanos(3'250'000'001), t);
  EXPECT_EQ(t.s, 3);
  EXPECT_EQ(t.ns, 250'000'001u);
  EXPECT_EQ(from_msg(t).count(), 3'250'000'001);
  to_msg(Nanos(-1), t);  // just before the epoch: sec -1, nanosec 999999999
  EXPECT_EQ(t.s, -1);
  EXPECT_EQ(t.ns, 999'999'999u);
  EXPECT_EQ(from_msg(t).count(), -1);
  EXPECT_NEAR(seconds(t), -1e-9, 1e-12);
  EXPECT_EQ(from_seconds(0.1).count(), 100'000'000);
}

TEST(RuntimeQos, PresetsMatchDesign) {
  namespace dds = eprosima::fastdds::dds;
  // Sensor streams: BEST_EFFORT, KEEP_LAST 1-2 (DESIGN.md 4a).
  EXPECT_EQ(reader_qos(Qos::kSensor).reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(reader_qos(Qos::kSensor).history().kind, dds::KEEP_LAST_HISTORY_QOS);
  EXPECT_LE(reader_qos(Qos::kSensor).history().depth, 2);
  // PX4 fmu/out: our readers BEST_EFFORT; PX4-like writers TRANSIENT_LOCAL.
  EXPECT_EQ(reader_qos(Qos::kPx4Out).reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(writer_qos(Qos::kPx4Out).reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(writer_qos(Qos::kPx4Out).durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  // fmu/in writers: VOLATILE.
  EXPECT_EQ(writer_qos(Qos::kPx4In).durability().kind, dds::VOLATILE_DURABILITY_QOS);
  // Goal: latched for late joiners.
  EXPECT_EQ(writer_qos(Qos::kLatched).durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(reader_qos(Qos::kLatched).reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer_qos(Qos::kReliable).history().kind, dds::KEEP_ALL_HISTORY_QOS);
  // State: a reader never waits on a stale sample to be re-sent.
  EXPECT_EQ(reader_qos(Qos::kState).reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(reader_qos(Qos::kState).history().depth, 1);
}

TEST(RuntimeDiagnostics, PeriodSummaries) {
  DiagnosticsCollector d;
  for (int i = 1; i <= 100; ++i) d.record_ms("step", i);
  d.count("dropped_stale");
  d.count("dropped_stale", 2);
  d.declare("nan_points");
  auto s = d.take_period();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].count, 100u);
  EXPECT_DOUBLE_EQ(s[0].p50_ms, 50);
  EXPECT_DOUBLE_EQ(s[0].p99_ms, 99);
  EXPECT_DOUBLE_EQ(s[0].max_ms, 100);
  EXPECT_EQ(d.counter("dropped_stale"), 3u);
  EXPECT_EQ(d.counters().count("nan_points"), 1u);
  s = d.take_period();  // new period: listed, empty
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].count, 0u);
  EXPECT_TRUE(std::isnan(s[0].p50_ms));
}

TEST(RuntimeDiagnostics, NearestRankPercentile) {
  EXPECT_DOUBLE_EQ(percentile({5, 1, 3}, 0.5), 3);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 0.5), 2);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 0.99), 4);
  EXPECT_DOUBLE_EQ(percentile({7}, 0.0), 7);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

TEST(RuntimeLog, ThrottleLetsOneThroughPerPeriod) {
  Throttle t(std::chrono::hours(1));
  std::uint64_t suppressed = 99;
  EXPECT_TRUE(t.allow("nan", &suppressed));
  EXPECT_EQ(suppressed, 0u);
  EXPECT_FALSE(t.allow("nan"));
  EXPECT_FALSE(t.allow("nan"));
  EXPECT_TRUE(t.allow("stale"));  // independent keys
  Throttle fast(std::chrono::nanoseconds(0));
  EXPECT_TRUE(fast.allow("k"));
  EXPECT_TRUE(fast.allow("k"));
}

TEST(RuntimeLog, UnknownLevelIsRefused) { EXPECT_FALSE(setup_logging("t", "loud")); }
