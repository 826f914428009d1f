// dynavoid-run SCENARIO.yaml [--out DIR] [--set component.key=value ...]
//
// Starts dynavoid-sim and the onboard components as separate processes on a
// private DDS domain (sim time), waits until each is up, publishes the mission on
// dynavoid/goal, records ground truth and the components' outputs while it flies,
// stops every process (SIGTERM, then SIGKILL), and writes DIR/report.json,
// DIR/report.md, CSV series and pictures (DESIGN.md 5-7).
//
// Several hosts: `--dds-profile udp` (or discovery_client) for every process, and
// `--wrap COMPONENT=PREFIX` to start a component under a command that execs it
// elsewhere, e.g. `--wrap planner='ip netns exec hostB'` (tests/integration/netns.sh).
//
// Exit 0: the run reached its end (mission flown, or the scenario's duration
// elapsed: report.json "completed" says which). Exit 1: a process died, the sim
// stalled, or the run could not start. Exit 2: bad usage or a bad scenario.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "Clock.h"
#include "ClockPubSubTypes.h"
#include "Diagnostics.h"
#include "DiagnosticsPubSubTypes.h"
#include "Goal.h"
#include "GoalPubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "MotionPrimitivePubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "PointCloudPubSubTypes.h"
#include "WorldCloudPubSubTypes.h"
#include "dynavoid/common/convert.hpp"
#include "dynavoid/evaluator/evaluator.hpp"
#include "dynavoid/runtime/dds.hpp"
#include "dynavoid/runtime/log.hpp"
#include "dynavoid/runtime/node.hpp"
#include "dynavoid/runtime/options.hpp"
#include "dynavoid/runtime/process.hpp"
#include "dynavoid/sim/scenario.hpp"

namespace fs = std::filesystem;
using namespace dynavoid;
using namespace dynavoid::runtime;
using namespace std::chrono_literals;

namespace {

const std::vector<std::string> kComponents = {"sim", "camera", "egomotion", "perception",
                                               "planner", "bridge"};

std::string find_config_dir(const fs::path& exe_dir) {
  for (const fs::path& c : {exe_dir.parent_path() / "share/dynavoid/config",
                            fs::path("/etc/dynavoid"), fs::path(DYNAVOID_SOURCE_CONFIG_DIR)}) {
    if (fs::exists(c / "planner.yaml")) return c.string();
  }
  return DYNAVOID_SOURCE_CONFIG_DIR;
}

struct Recorder {
  evaluator::Evaluator eval;
  bool pipeline = true;
  double sim_time = 0;
  int waypoints_reached = 0;
  int collisions = 0;
  double min_clearance = std::numeric_limits<double>::infinity();
  std::map<std::string, std::chrono::steady_clock::time_point> seen;  // node -> last diag
  std::uint64_t gt_frames = 0, obstacle_sets = 0, trajectories = 0;
  explicit Recorder(const evaluator::EvaluatorParams& p) : eval(p) {}
};

/// The first executable called name in $PATH ("" when none).
std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/sbin:/usr/bin:/sbin:/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    const fs::path c = fs::path(d.empty() ? "." : d) / name;
    if (access(c.c_str(), X_OK) == 0) return c.string();
  }
  return "";
}

evaluator::GroundTruthFrame to_gt(const msg::GroundTruth& m) {
  evaluator::GroundTruthFrame f;
  f.stamp = convert::from_msg(m.header().stamp());
  f.p = {m.position()[0], m.position()[1], m.position()[2]};
  f.v = {m.velocity()[0], m.velocity()[1], m.velocity()[2]};
  f.a = {m.acceleration()[0], m.acceleration()[1], m.acceleration()[2]};
  f.sim_collisions = static_cast<int>(m.collisions());
  f.sim_min_clearance_m = m.min_clearance();
  f.sim_waypoints_reached = static_cast<int>(m.waypoints_reached());
  const std::size_t n = m.count();
  if (m.id().size() != n || m.centroid().size() != 3 * n || m.velocity_obs().size() != 3 * n ||
      m.aabb_min().size() != 3 * n || m.aabb_max().size() != 3 * n || m.moving().size() != n ||
      m.in_fov().size() != n)
    return f;
  f.obstacles.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& o = f.obstacles[i];
    o.id = m.id()[i];
    o.is_dynamic = m.moving()[i];
    o.in_fov_visible = m.in_fov()[i];
    o.centroid = convert::at3(m.centroid(), i);
    o.velocity = convert::at3(m.velocity_obs(), i);
    o.aabb_min = convert::at3(m.aabb_min(), i);
    o.aabb_max = convert::at3(m.aabb_max(), i);
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, out_dir;
  std::vector<std::string> sets;
  int domain = -1;
  double stall_timeout_s = 20;
  double start_timeout_s = 60;
  std::string log_level = "info";
  std::string dds_profile = "loopback";
  std::vector<std::string> wraps;
  CLI::App app{"dynavoid-run: fly a scenario through dynavoid-sim and every component, "
               "as separate processes, and write a report"};
  app.add_option("scenario", scenario_path, "scenario YAML (config/scenarios/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output folder (default runs/<scenario>-<time>)");
  app.add_option("--set", sets,
                 "override a parameter for this run: COMPONENT.key=value with COMPONENT one of "
                 "sim, camera, egomotion, perception, planner, bridge, scenario (repeatable)");
  app.add_option("--domain", domain, "DDS domain (default: a free one in 100-230)")
      ->check(CLI::Range(0, 232));
  app.add_option("--stall-timeout", stall_timeout_s,
                 "s of wall time without sim progress before the run is abandoned");
  app.add_option("--log-level", log_level, "log level of every process");
  app.add_option("--dds-profile", dds_profile,
                 "DDS participant profile of every process (loopback; udp or discovery_client "
                 "when components run on several hosts)");
  app.add_option("--wrap", wraps,
                 "COMPONENT=PREFIX: start that component as PREFIX BINARY ARGS..., e.g. "
                 "planner='ip netns exec hostB'; PREFIX must exec the binary, not fork it "
                 "(repeatable)");
  if (int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  setup_logging("dynavoid-run", log_level);

  // --- scenario, overrides -----------------------------------------------------
  std::map<std::string, std::vector<std::string>> component_sets;
  std::map<std::string, std::vector<std::string>> component_wraps;  // command prefixes
  YAML::Node scenario_yaml;
  sim::Scenario scenario;
  try {
    scenario_yaml = YAML::LoadFile(scenario_path);
    for (const auto& s : sets) {
      const auto dot = s.find('.');
      const auto eq = s.find('=');
      if (dot == std::string::npos || eq == std::string::npos || dot > eq)
        throw ConfigError("--set", s, "expected COMPONENT.key=value");
      const std::string comp = s.substr(0, dot);
      if (comp == "scenario") {
        apply_override(scenario_yaml, s.substr(dot + 1));
      } else if (std::find(kComponents.begin(), kComponents.end(), comp) != kComponents.end()) {
        component_sets[comp].push_back(s.substr(dot + 1));
      } else {
        throw ConfigError("--set", s, "unknown component '" + comp + "'");
      }
    }
    for (const auto& w : wraps) {
      const auto eq = w.find('=');
      const std::string comp = w.substr(0, eq);
      if (eq == std::string::npos || std::find(kComponents.begin(), kComponents.end(), comp) == kComponents.end())
        throw ConfigError("--wrap", w, "expected COMPONENT=PREFIX with COMPONENT one of sim, camera, "
                                       "egomotion, perception, planner, bridge");
      std::istringstream words(w.substr(eq + 1));
      for (std::string word; words >> word;) component_wraps[comp].push_back(word);
      if (component_wraps[comp].empty()) throw ConfigError("--wrap", w, "empty prefix");
      std::string& exe = component_wraps[comp].front();
      if (exe.find('/') == std::string::npos) {
        exe = find_in_path(exe);
        if (exe.empty()) throw ConfigError("--wrap", w, "'" + component_wraps[comp].front() + "' not in PATH");
      }
    }
    std::stringstream ss;
    ss << scenario_yaml;
    scenario = sim::load_scenario_from_string(ss.str(), scenario_path);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "dynavoid-run: %s\n", e.what());
    return 2;
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "dynavoid-run: %s: %s\n", scenario_path.c_str(), e.what());
    return 2;
  }
  const bool oracle = scenario.perception == "oracle";
  if (out_dir.empty()) {
    char buf[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
    out_dir = "runs/" + scenario.name + "-" + buf;
  }
  fs::create_directories(fs::path(out_dir) / "logs");
  const std::string run_scenario = (fs::path(out_dir) / "scenario.yaml").string();
  {
    std::ofstream f(run_scenario);
    f << scenario_yaml << "\n";
  }

  DomainLease lease;  // parallel runs and tests never share a domain
  if (domain < 0) domain = lease.domain();
  if (domain < 0) {
    spdlog::error("no free DDS domain in 100-230");
    return 1;
  }

  const fs::path exe_dir = fs::read_symlink("/proc/self/exe").parent_path();
  const std::string config_dir = find_config_dir(exe_dir);

  // --- recorder participant ------------------------------------------------------
  Clock clock(true);
  Loop loop(clock);
  std::atomic<bool> interrupted{false};
  // Blocks SIGINT/SIGTERM before any DDS thread exists; the handler thread stops the loop.
  install_signal_handling([&] {
    interrupted = true;
    loop.stop();
  });
  ParticipantOptions po;
  po.domain = domain;
  po.name = "dynavoid-run";
  po.profile = dds_profile;
  std::unique_ptr<Participant> participant;
  try {
    participant = std::make_unique<Participant>(po);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  evaluator::EvaluatorParams ep;
  ep.vehicle_radius_m = scenario.vehicle_radius;
  Recorder rec(ep);
  rec.pipeline = !oracle;

  Reader<msg::ClockPubSubType> clock_reader(
      *participant, "clock", Qos::kClock,
      [&](const msg::Clock& c, const auto&) { clock.set_sim_time(from_msg(c.clock())); });
  Reader<msg::GroundTruthPubSubType> gt_reader(
      *participant, "sim/ground_truth", Qos::kRecord, [&](const msg::GroundTruth& m, const auto&) {
        auto f = to_gt(m);
        rec.sim_time = f.stamp;
        if (f.sim_waypoints_reached > rec.waypoints_reached) {
          for (int i = rec.waypoints_reached; i < f.sim_waypoints_reached; ++i)
            rec.eval.add_waypoint_reached({f.stamp, static_cast<std::uint32_t>(i)});
          rec.waypoints_reached = f.sim_waypoints_reached;
        }
        if (f.sim_collisions > rec.collisions) {
          spdlog::warn("collision at t={:.2f} s (total {})", f.stamp, f.sim_collisions);
          rec.collisions = f.sim_collisions;
        }
        rec.min_clearance = f.sim_min_clearance_m;
        rec.eval.add_ground_truth(f);
        ++rec.gt_frames;
      });
  Reader<msg::ObstacleArrayPubSubType> obstacles_reader(
      *participant, "dynavoid/obstacles", Qos::kRecord,
      [&](const msg::ObstacleArray& m, const auto&) {
        if (oracle) return;
        ObstacleSet s;
        if (!convert::from_msg(m, s)) return;
        rec.eval.add_perception(s);
        rec.eval.add_timing_ms("perception", m.compute_ms());
        ++rec.obstacle_sets;
      });
  double last_e2e_obstacles_stamp = 0;
  Reader<msg::MotionPrimitivePubSubType> traj_reader(
      *participant, "dynavoid/trajectory", Qos::kRecord,
      [&](const msg::MotionPrimitive& m, const auto&) {
        rec.eval.add_timing_ms("planner", 1e3 * m.planner_time());
        rec.eval.add_timing_ms("t_opt", 1e3 * m.solver_time());
        const double obs_stamp = convert::from_msg(m.obstacles_stamp());
        // e2e: trajectory publish time (publish_stamp, the planner's clock when it
        // wrote the sample; header.stamp is the compensated t0) - the stamp of the
        // camera frame it used, for
        // the first trajectory computed from each frame (the planner also re-plans
        // at 50 Hz from state updates with the same obstacles: those measure the
        // frame's age, not the pipeline's latency).
        if (!oracle && obs_stamp > last_e2e_obstacles_stamp) {
          last_e2e_obstacles_stamp = obs_stamp;
          rec.eval.add_e2e_latency_ms(1e3 * (convert::from_msg(m.publish_stamp()) - obs_stamp));
        }
        ++rec.trajectories;
      });
  Reader<msg::PointCloudPubSubType> cloud_reader(
      *participant, "dynavoid/cloud_camera", Qos::kRecord,
      [&](const msg::PointCloud& m, const auto&) { rec.eval.add_timing_ms("camera", m.compute_ms()); });
  Reader<msg::WorldCloudPubSubType> world_reader(
      *participant, "dynavoid/cloud_world", Qos::kRecord,
      [&](const msg::WorldCloud& m, const auto&) {
        rec.eval.add_timing_ms("egomotion", m.compute_ms());
      });
  Reader<msg::DiagnosticsPubSubType> diag_reader(
      *participant, "dynavoid/diagnostics", Qos::kRecord,
      [&](const msg::Diagnostics& m, const auto&) { rec.seen[m.node()] = std::chrono::steady_clock::now(); });
  Writer<msg::GoalPubSubType> goal_writer(*participant, "dynavoid/goal", Qos::kLatched);
  for (ReaderBase* r : std::initializer_list<ReaderBase*>{&clock_reader, &gt_reader, &obstacles_reader,
                                                        &traj_reader, &cloud_reader, &world_reader,
                                                        &diag_reader})
    loop.add(*r);

  // --- processes -------------------------------------------------------------
  std::vector<std::string> names = {"sim", "bridge", "planner"};
  if (!oracle) names = {"sim", "camera", "egomotion", "perception", "planner", "bridge"};
  std::vector<std::unique_ptr<Process>> procs;
  std::vector<std::string> proc_names;
  auto start = [&](const std::string& comp) {
    const std::string bin = (exe_dir / ("dynavoid-" + comp)).string();
    std::vector<std::string> args = component_wraps[comp];
    for (const auto& a : {bin, std::string("--domain"), std::to_string(domain), std::string("--dds-profile"),
                          dds_profile, std::string("--log-level"), log_level})
      args.push_back(a);
    const fs::path cfg = fs::path(config_dir) / (comp + ".yaml");
    if (fs::exists(cfg)) {
      args.push_back("--config");
      args.push_back(cfg.string());
    }
    if (comp == "sim") {
      args.push_back("--scenario");
      args.push_back(run_scenario);
    } else {
      args.push_back("--use-sim-time");
    }
    if (comp == "bridge") {
      // The sim is armed-ready: dynavoid-run plays the operator who arms.
      args.push_back("--set");
      args.push_back("auto_arm=true");
    }
    if (comp == "egomotion" || comp == "camera") {
      // Mount and camera model come from the scenario, as on a real drone's config.
      if (comp == "egomotion") {
        const auto& m = scenario.camera;
        args.push_back("--set");
        args.push_back("mount.xyz=[" + std::to_string(m.mount_xyz[0]) + "," +
                       std::to_string(m.mount_xyz[1]) + "," + std::to_string(m.mount_xyz[2]) + "]");
        args.push_back("--set");
        args.push_back("mount.rpy_deg=[" + std::to_string(m.mount_rpy_deg[0]) + "," +
                       std::to_string(m.mount_rpy_deg[1]) + "," +
                       std::to_string(m.mount_rpy_deg[2]) + "]");
        for (const auto& kv : std::vector<std::pair<std::string, std::string>>{
                 {"camera.width", std::to_string(m.width)},
                 {"camera.height", std::to_string(m.height)},
                 {"camera.hfov_deg", std::to_string(m.hfov_deg)},
                 {"camera.vfov_deg", std::to_string(m.vfov_deg)},
                 {"camera.max_range", std::to_string(m.max_range)}}) {
          args.push_back("--set");
          args.push_back(kv.first + "=" + kv.second);
        }
      } else {
        args.push_back("--set");
        args.push_back("max_distance=" + std::to_string(scenario.camera.max_range));
      }
    }
    if (comp == "planner") {
      args.push_back("--set");
      args.push_back("r_uav=" + std::to_string(scenario.vehicle_radius));
    }
    for (const auto& s : component_sets[comp]) {
      args.push_back("--set");
      args.push_back(s);
    }
    auto p = std::make_unique<Process>(args, (fs::path(out_dir) / "logs" / (comp + ".log")).string());
    if (!p->started()) spdlog::error("cannot start {}", args.front());
    procs.push_back(std::move(p));
    proc_names.push_back("dynavoid-" + comp);  // not Process::name(): a wrapper's
  };
  spdlog::info("scenario {} ({}), domain {}, output {}", scenario.name,
               oracle ? "oracle perception" : "full pipeline", domain, out_dir);
  for (const auto& n : names) start(n);

  // --- fly ---------------------------------------------------------------------
  const int total_waypoints = static_cast<int>(scenario.mission_waypoints.size()) * scenario.mission_repeat;
  const bool tty = isatty(STDOUT_FILENO);
  std::string failure;
  bool goal_sent = false, completed = false, ended = false;
  auto t_start = std::chrono::steady_clock::now();
  auto last_progress = t_start;
  double last_sim_time = -1;
  auto last_sim_advance = t_start;
  double mission_start = 0;
  loop.on_pass([&] {
    const auto now = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < procs.size(); ++i) {
      if (!procs[i]->running()) {
        failure = proc_names[i] + " died (" + procs[i]->describe_exit() + "), see " + out_dir + "/logs/";
        loop.stop();
        return;
      }
    }
    if (clock.valid() && clock.now_s() > last_sim_time) {
      last_sim_time = clock.now_s();
      last_sim_advance = now;
    }
    if (now - last_sim_advance > std::chrono::duration<double>(stall_timeout_s)) {
      failure = "the sim clock stopped advancing";
      loop.stop();
      return;
    }
    if (!goal_sent) {
      bool all = true;
      for (const auto& n : names) all = all && rec.seen.count("dynavoid-" + n);
      if (all) {
        msg::Goal g;
        convert::to_msg(clock.now_s(), g.header().stamp());
        g.header().frame_id("E");
        for (const auto& w : scenario.mission_waypoints)
          for (double c : w) g.waypoints().push_back(c);
        g.repeat(static_cast<std::uint32_t>(scenario.mission_repeat));
        g.tolerance(scenario.mission_tolerance);
        g.mission_id(1);
        goal_writer.write(g);
        goal_sent = true;
        mission_start = clock.now_s();
        rec.eval.set_mission_start(mission_start);
        spdlog::info("all {} processes up; mission sent at t={:.2f} s: {} waypoints", names.size(),
                     mission_start, total_waypoints);
      } else if (now - t_start > std::chrono::duration<double>(start_timeout_s)) {
        std::string missing;
        for (const auto& n : names)
          if (!rec.seen.count("dynavoid-" + n)) missing += " dynavoid-" + n;
        failure = "processes not up after " + std::to_string(int(start_timeout_s)) + " s:" + missing;
        loop.stop();
        return;
      }
    }
    if (goal_sent && total_waypoints > 0 && rec.waypoints_reached >= total_waypoints) {
      completed = ended = true;
      rec.eval.set_mission_end(rec.sim_time);
      loop.stop();
      return;
    }
    if (clock.valid() && clock.now_s() >= scenario.duration_s) {
      ended = true;
      if (total_waypoints == 0) completed = goal_sent;  // hover scenarios: the duration is the mission
      rec.eval.set_mission_end(clock.now_s());
      loop.stop();
      return;
    }
    if (now - last_progress > 1s) {
      last_progress = now;
      for (auto& p : procs) p->sample_peak_rss();
      char line[256];
      std::snprintf(line, sizeof line,
                    "t=%6.1f s  waypoints %d/%d  collisions %d  min clearance %.2f m  wall %.0f s",
                    clock.valid() ? clock.now_s() : 0.0, rec.waypoints_reached, total_waypoints,
                    rec.collisions, std::isfinite(rec.min_clearance) ? rec.min_clearance : 0.0,
                    std::chrono::duration<double>(now - t_start).count());
      if (tty) std::printf("\r%s", line);
      else std::printf("%s\n", line);
      std::fflush(stdout);
    }
  });
  loop.run();
  if (tty) std::printf("\n");
  if (interrupted && failure.empty()) failure = "interrupted";

  // --- stop ------------------------------------------------------------------
  for (auto it = procs.rbegin(); it != procs.rend(); ++it) (*it)->stop(5000ms);
  for (std::size_t i = 0; i < procs.size(); ++i) {
    evaluator::ProcessStats s;
    s.cpu_s = procs[i]->cpu_s();
    s.max_rss_mb = procs[i]->max_rss_mb();
    rec.eval.set_process_stats(proc_names[i], s);
  }
  evaluator::RunInfo info;
  info.scenario = scenario.name;
  info.completed = completed;
  info.sim_time_s = rec.sim_time;
  info.perception_oracle = oracle;
  rec.eval.set_run_info(info);
  const auto report = rec.eval.finish();
  const std::string written = rec.eval.write_outputs(out_dir, report);
  if (!written.empty()) spdlog::warn("report: {}", written);
  // Pictures: best effort (matplotlib from Debian's python3-matplotlib).
  const fs::path plot = fs::path(DYNAVOID_SOURCE_DIR) / "scripts/plot_report.py";
  fs::path plot_script = fs::exists(exe_dir.parent_path() / "share/dynavoid/plot_report.py")
                             ? exe_dir.parent_path() / "share/dynavoid/plot_report.py"
                             : plot;
  if (fs::exists(plot_script)) {
    const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd = py + " '" + plot_script.string() + "' '" + out_dir + "' > '" +
                            out_dir + "/logs/plot.log' 2>&1";
    if (std::system(cmd.c_str()) != 0) spdlog::warn("pictures failed: see {}/logs/plot.log", out_dir);
  }
  std::printf("%s: %s, sim %.1f s, waypoints %d/%d, collisions %d, min clearance %.2f m\n",
              scenario.name.c_str(), completed ? "completed" : (ended ? "not completed" : "aborted"),
              rec.sim_time, rec.waypoints_reached, total_waypoints, rec.collisions,
              std::isfinite(rec.min_clearance) ? rec.min_clearance : -1.0);
  std::printf("report: %s/report.md  %s/report.json\n", out_dir.c_str(), out_dir.c_str());
  std::string pictures;
  for (const auto& e : fs::directory_iterator(out_dir))
    if (e.path().extension() == ".png") pictures += " " + e.path().string();
  if (!pictures.empty()) std::printf("pictures:%s\n", pictures.c_str());
  if (!failure.empty()) {
    std::fprintf(stderr, "dynavoid-run: %s\n", failure.c_str());
    return 1;
  }
  return 0;
}
