// planner_sim_loop: the planner test of the paper (section 5.2.2) flown in one process,
// faster than real time, with the same cores the DDS processes run: dynavoid_sim_core
// (world, PX4-like vehicle and commander, oracle obstacles limited to the camera FOV),
// dynavoid_bridge_core (odometry -> VehicleState, OffboardStateMachine with auto_arm,
// setpoint sampling at now + t_ct) and planner::Session (the dynavoid-planner node's
// logic). Message passing is immediate; rates are the configured ones (oracle at the
// camera rate, odometry, bridge ticks, planner timer). Obstacles come from the oracle,
// whatever the scenario's `perception` says, or with --pipeline from the camera,
// egomotion and perception cores fed with the rendered frames and the bridge's states
// (no processing latency; the summary then also gives the reported dynamic velocities
// against the truth: mean along-track ratio, error mean and median, the same within
// 4 m of the vehicle, the median ratio of the raw velocity observations, and the
// detection delay: from a mover's AABB entering the frustum, after 0.7 s out of it, to
// the first report within 0.5 m of it that is dynamic or moving, p50 / p90, with the
// count of such entries never reported; seen_delay: the same to the first report of
// any class; along_by_age / near_along_by_age: the along-track ratio of the report
// nearest each mover in view, all / within 4 m of the vehicle, by the time since its
// entry, in bins [0, 0.2, 0.4, 0.6, 1, 2, inf) s, as median/count/share under 0.5;
// box_*: the reported dynamic obstacles' boxes within 4 m of the vehicle against their
// mover's true box, and on stderr a `collision_box` line per collision with the same
// over the second before it). Used to
// sweep parameters in seconds (oracle, 0.5 s a crossing-20 world) or minutes
// (pipeline, 6.5 s); `dynavoid-run` remains the measurement of record.
// t_pl is the measured step time and the solver has a wall-time limit, so runs of one
// seed differ slightly; --set planner.t_pl_fixed_s=0.0001 --set
// planner.solver.max_time_s=10 makes them repeat exactly.
//
//   planner_sim_loop SCENARIO.yaml [--config-dir DIR] [--set C.key=value]... [--trace]
//                    [--pipeline [--truth-velocity | --truth-box | --truth-class | --truth-state |
//                                 --truth-position | --truth-extent | --truth-height | --truth-width |
//                                 --truth-height-unknown | --truth-height-alone | --truth-unknown]
//                     [--truth-union]
//                     [--watch ID@T]] [--log FILE.csv]
//
// C is sim, bridge, planner or scenario (as dynavoid-run --set; with --pipeline also
// camera, egomotion, perception). Prints one summary line (key=value) and, with --trace,
// one line per collision with the planner's view (and perception's, with --pipeline,
// and dropped_1s: the clouds egomotion dropped in the second before, mostly at its
// angular-rate gate), and escape=(window W seen_after S moving_after M): how long after
// the crosser came into view the vehicle could still have got out of its way within the
// planner's limits (escape.hpp; -1: not even then), and, with --pipeline, when
// perception first reported it (any class) and as moving; steps_1s=(...): the planner's
// steps in the second before contact by status, and how many of them the evasive check
// changed (`evaded`); the summary line then ends
// with the collisions split by that check (escape_never_seen, escape_none,
// escape_lost_before_report: not open a frame past the first report, escape_open_at_report;
// a contact with the ground is in none of them).
// --truth-velocity (diagnostic, with --pipeline): each reported obstacle's velocity is
// replaced by the nearest mover's true velocity (within 0.5 m), to tell the share of
// velocity errors in the collisions from that of detection and position.
// --truth-state (diagnostic, with --pipeline): the position, box and class (dynamic) too,
// so that what is left is which movers are reported and when; --truth-box only the
// position and box besides the velocity, --truth-class only the class.
// --truth-height-unknown (diagnostic, with --pipeline): as --truth-velocity, and the
// true bottom and top for the reports of class unknown only (new tracks).
// --truth-unknown (diagnostic, with --pipeline): the true velocity, bottom and top for
// the reports of class unknown only, the others as estimated.
// --truth-height-alone (diagnostic, with --pipeline): only the true bottom and top of
// every reported mover, its velocity as estimated (--truth-height: with the true one).
// --truth-union (diagnostic, with --pipeline, alone or with the above): each reported
// mover's box grown to cover its true box too, the position and velocity as estimated.
// --watch ID@T (diagnostic, with --pipeline): prints, every frame of the 1.5 s before sim
// time T, the true mover ID and perception's reports near it (a collision's `id=` and
// `t=` in --trace).
// Exit 0: the mission completed without collision; 1: otherwise; 2: bad input.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "dynavoid/bridge/odometry.hpp"
#include "dynavoid/bridge/offboard.hpp"
#include "dynavoid/bridge/params.hpp"
#include "dynavoid/evaluator/flight_metrics.hpp"
#include "dynavoid/planner/session.hpp"
#include "dynavoid/runtime/config.hpp"
#include "dynavoid/sim/params.hpp"
#include "dynavoid/sim/scenario.hpp"
#include "dynavoid/sim/simulator.hpp"
#include "dynavoid/sim/world.hpp"
#include "escape.hpp"
#if DYNAVOID_SIM_LOOP_PIPELINE
#include "../egomotion/sim_chain.hpp"
#include "dynavoid/camera/frame_processor.hpp"
#include "dynavoid/camera/params.hpp"
#include "dynavoid/egomotion/egomotion.hpp"
#include "dynavoid/egomotion/params.hpp"
#include "dynavoid/perception/params.hpp"
#include "dynavoid/perception/perception.hpp"
#endif

using namespace dynavoid;

namespace {

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}
double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

// The sim's and the bridge's PX4 mirrors are separate structs with the same fields.
bridge::Px4Odometry to_bridge(const sim::px4::VehicleOdometry& o) {
  bridge::Px4Odometry b;
  b.timestamp = o.timestamp;
  b.timestamp_sample = o.timestamp_sample;
  b.pose_frame = o.pose_frame;
  b.position = o.position;
  b.q = o.q;
  b.velocity_frame = o.velocity_frame;
  b.velocity = o.velocity;
  b.angular_velocity = o.angular_velocity;
  b.reset_counter = o.reset_counter;
  return b;
}
bridge::Px4CommandAck to_bridge(const sim::px4::VehicleCommandAck& a) {
  bridge::Px4CommandAck b;
  b.timestamp = a.timestamp;
  b.command = a.command;
  b.result = a.result;
  b.result_param1 = a.result_param1;
  b.result_param2 = a.result_param2;
  return b;
}
sim::px4::TrajectorySetpoint to_sim(const bridge::Px4TrajectorySetpoint& s) {
  sim::px4::TrajectorySetpoint o;
  o.timestamp = s.timestamp;
  o.position = s.position;
  o.velocity = s.velocity;
  o.acceleration = s.acceleration;
  o.jerk = s.jerk;
  o.yaw = s.yaw;
  o.yawspeed = s.yawspeed;
  return o;
}
sim::px4::OffboardControlMode to_sim(const bridge::Px4OffboardControlMode& m) {
  sim::px4::OffboardControlMode o;
  o.timestamp = m.timestamp;
  o.position = m.position;
  o.velocity = m.velocity;
  o.acceleration = m.acceleration;
  o.attitude = m.attitude;
  o.body_rate = m.body_rate;
  o.thrust_and_torque = m.thrust_and_torque;
  o.direct_actuator = m.direct_actuator;
  return o;
}
sim::px4::VehicleCommand to_sim(const bridge::Px4VehicleCommand& c) {
  sim::px4::VehicleCommand o;
  o.timestamp = c.timestamp;
  o.param1 = c.param1;
  o.param2 = c.param2;
  o.param3 = c.param3;
  o.param4 = c.param4;
  o.param5 = c.param5;
  o.param6 = c.param6;
  o.param7 = c.param7;
  o.command = c.command;
  o.target_system = c.target_system;
  o.target_component = c.target_component;
  o.source_system = c.source_system;
  o.source_component = c.source_component;
  o.confirmation = c.confirmation;
  o.from_external = c.from_external;
  return o;
}

YAML::Node load_yaml(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw runtime::ConfigError(path, "", e.what());
  }
}

struct Options {
  std::string scenario, config_dir = DYNAVOID_CONFIG_DIR;
  std::map<std::string, std::vector<std::string>> sets;  // component -> key=value
  bool trace = false;
  bool pipeline = false;  // camera + egomotion + perception cores instead of the oracle
  // Diagnostic (with --pipeline): each reported mover's velocity replaced by the
  // velocity of the nearest moving truth within 0.5 m, to tell velocity errors from
  // detection and position errors.
  bool truth_velocity = false;
  // Diagnostic (with --pipeline): as --truth-velocity, and the position and box
  // (--truth-box), the class (dynamic; --truth-class) or both (--truth-state): what is
  // left with both is detection (which movers are reported, when).
  bool truth_box = false, truth_class = false;
  // Diagnostic (with --pipeline, as --truth-velocity and): the reported box moved
  // with its position horizontally onto the true centroid, its shape kept
  // (--truth-position); or the true box's horizontal extent about the reported
  // position and its true bottom and top (--truth-extent). The two halves of
  // --truth-box. (Moved in height too it flew 5.96 collisions a world, seeds
  // 2001-2240: as we read it, a box cut by the view's top or bottom went with its cut
  // centre.)
  // --truth-height / --truth-width: only the true bottom and top, or only the true
  // horizontal extent about the reported position, of --truth-extent.
  bool truth_position = false, truth_height = false, truth_width = false;
  // --truth-height-unknown: the true bottom and top for the unknown-class reports only.
  bool truth_height_unknown = false;
  // --truth-unknown: the true velocity, bottom and top for the unknown-class reports only.
  bool truth_unknown_only = false;
  // Diagnostic (with --pipeline, alone or with the above): each reported mover's box
  // grown to cover the nearest mover's true box too (--truth-union), position and
  // velocity as estimated: a bound on what completing the boxes (cut by the view, their
  // back unseen) can give.
  bool truth_union = false;
  // Diagnostic (with --pipeline): every frame of the 1.5 s before watch_t, the true
  // mover watch_id and perception's reports within 1.5 m of it (--watch ID@T).
  int watch_id = -1;
  double watch_t = 0;
  std::string log;  // CSV of every planning step
};

#if DYNAVOID_SIM_LOOP_PIPELINE
// --watch: the true mover `id` (its centre, velocity, whether its box is in the view)
// and the vehicle, then each report within 1.5 m of the mover: track id, class, static
// map flag, horizontal distance, position, velocity, box about the true centre, points
// matched this frame (0: coasting), horizontal velocity s.d., velocity observation.
void watch(double now, int id, const sim::Simulator& simulator, const ObstacleSet& set,
           const perception::Tracker& tracker) {
  for (const auto& g : simulator.ground_truth().obstacles) {
    if (static_cast<int>(g.id) != id) continue;
    const VehicleState& vs = simulator.true_state();
    const Eigen::Vector3d fwd = vs.q * Eigen::Vector3d::UnitX();
    std::printf("watch t=%.3f in_fov=%d true=(%.2f,%.2f,%.2f) v_true=(%.2f,%.2f) vehicle=(%.2f,%.2f,%.2f) "
                "v=(%.2f,%.2f) yaw=%.0f\n",
                now, static_cast<int>(g.in_fov), g.centroid.x(), g.centroid.y(), g.centroid.z(), g.velocity.x(),
                g.velocity.y(), vs.p.x(), vs.p.y(), vs.p.z(), vs.v.x(), vs.v.y(),
                std::atan2(fwd.y(), fwd.x()) * 180.0 / M_PI);
    for (const auto& o : set.obstacles) {
      const double d = (o.position - g.centroid).head<2>().norm();
      if (d > 1.5) continue;
      int obs = -1;
      for (const auto& tr : tracker.tracks())
        if (tr.id == o.id) obs = tr.has_velocity_obs ? 1 : 0;
      const Eigen::Vector3d lo = o.aabb_min - g.centroid, hi = o.aabb_max - g.centroid;
      std::printf("  report id=%u cls=%d map=%d d=%.2f p=(%.2f,%.2f,%.2f) v=(%.2f,%.2f) box=(%.2f,%.2f,%.2f)-"
                  "(%.2f,%.2f,%.2f) points=%u sd_v=%.2f velocity_obs=%d\n",
                  o.id, static_cast<int>(o.cls), static_cast<int>(o.from_static_map), d, o.position.x(),
                  o.position.y(), o.position.z(), o.velocity.x(), o.velocity.y(), lo.x(), lo.y(), lo.z(), hi.x(),
                  hi.y(), hi.z(), o.point_count, std::sqrt(o.covariance(3, 3) + o.covariance(4, 4)), obs);
    }
  }
}
#endif

int usage(const char* why) {
  std::fprintf(stderr, "planner_sim_loop: %s\nusage: planner_sim_loop SCENARIO.yaml [--config-dir DIR] "
                       "[--set C.key=value]... [--trace] [--log FILE.csv]\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config-dir" && i + 1 < argc) {
      opt.config_dir = argv[++i];
    } else if (a == "--set" && i + 1 < argc) {
      const std::string s = argv[++i];
      const auto dot = s.find('.');
      if (dot == std::string::npos || s.find('=') == std::string::npos || s.find('=') < dot)
        return usage(("--set needs C.key=value: " + s).c_str());
      opt.sets[s.substr(0, dot)].push_back(s.substr(dot + 1));
    } else if (a == "--log" && i + 1 < argc) {
      opt.log = argv[++i];
    } else if (a == "--trace") {
      opt.trace = true;
    } else if (a == "--truth-velocity") {
      opt.truth_velocity = true;
    } else if (a == "--truth-state" || a == "--truth-box" || a == "--truth-class") {
      opt.truth_velocity = true;
      opt.truth_box = opt.truth_box || a != "--truth-class";
      opt.truth_class = opt.truth_class || a != "--truth-box";
    } else if (a == "--truth-height-unknown") {
      opt.truth_velocity = true;
      opt.truth_height_unknown = true;
    } else if (a == "--truth-unknown") {
      opt.truth_velocity = opt.truth_height = opt.truth_unknown_only = true;
    } else if (a == "--truth-height-alone") {
      opt.truth_height = true;  // without the true velocity
    } else if (a == "--truth-union") {
      opt.truth_union = true;
    } else if (a == "--truth-position" || a == "--truth-extent" || a == "--truth-height" ||
               a == "--truth-width") {
      opt.truth_velocity = true;
      opt.truth_position = opt.truth_position || a == "--truth-position";
      opt.truth_height = opt.truth_height || a == "--truth-extent" || a == "--truth-height";
      opt.truth_width = opt.truth_width || a == "--truth-extent" || a == "--truth-width";
    } else if (a == "--watch" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%d@%lf", &opt.watch_id, &opt.watch_t) != 2)
        return usage("--watch needs ID@T (a true mover's id, a sim time in s)");
    } else if (a == "--pipeline") {
#if DYNAVOID_SIM_LOOP_PIPELINE
      opt.pipeline = true;
#else
      return usage("--pipeline: built without the camera, egomotion and perception cores");
#endif
    } else if (!a.empty() && a[0] != '-' && opt.scenario.empty()) {
      opt.scenario = a;
    } else {
      return usage(("unexpected argument " + a).c_str());
    }
  }
  if (opt.scenario.empty()) return usage("no scenario");
  for (const auto& [c, v] : opt.sets)
    if (c != "sim" && c != "bridge" && c != "planner" && c != "scenario" &&
        !(opt.pipeline && (c == "camera" || c == "egomotion" || c == "perception")))
      return usage(("--set component must be sim, bridge, planner or scenario (with --pipeline "
                    "also camera, egomotion, perception): " + c).c_str());

  sim::Scenario scenario;
#if DYNAVOID_SIM_LOOP_PIPELINE
  camera::CameraParams cam_params;
  egomotion::EgomotionParams ego_params;
  perception::PerceptionParams perc_params;
#endif
  sim::SimParams sim_params;
  bridge::BridgeParams bridge_params;
  planner::SessionParams planner_params;
  try {
    auto load = [&](const std::string& comp, const std::string& path) {
      YAML::Node n = load_yaml(path);
      for (const auto& s : opt.sets[comp]) runtime::apply_override(n, s);
      return n;
    };
    scenario = sim::load_scenario(opt.scenario, opt.sets["scenario"]);
    {
      const std::string f = opt.config_dir + "/sim.yaml";
      runtime::ParamReader r(load("sim", f), f);
      sim::read(r, sim_params);  // node keys (rates, namespace) are not the core's
      if (auto v = sim_params.validate()) throw runtime::ConfigError(f, v->key, v->reason);
    }
    {
      const std::string f = opt.config_dir + "/bridge.yaml";
      runtime::ParamReader r(load("bridge", f), f);
      bridge::read(r, bridge_params);
      bridge_params.auto_arm = true;
      if (auto v = bridge_params.validate()) throw runtime::ConfigError(f, v->key, v->reason);
    }
    {
      const std::string f = opt.config_dir + "/planner.yaml";
      runtime::ParamReader r(load("planner", f), f);
      planner::read(r, planner_params);
      r.finish();
      planner_params.core.r_uav = scenario.vehicle_radius;
      if (auto v = planner_params.validate()) throw runtime::ConfigError(f, v->key, v->reason);
    }
#if DYNAVOID_SIM_LOOP_PIPELINE
    if (opt.pipeline) {  // the cores' keys, as the nodes read them (bench_perception_scene)
      {
        const std::string f = opt.config_dir + "/camera.yaml";
        runtime::ParamReader r(load("camera", f), f);
        camera::read(r, cam_params);
        cam_params.max_distance = scenario.camera.max_range;  // as dynavoid-run passes it
      }
      {
        const std::string f = opt.config_dir + "/egomotion.yaml";
        runtime::ParamReader r(load("egomotion", f), f);
        egomotion::read(r, ego_params);
        ego_params.mount.xyz = {scenario.camera.mount_xyz[0], scenario.camera.mount_xyz[1],
                                scenario.camera.mount_xyz[2]};
        ego_params.mount.rpy_deg = {scenario.camera.mount_rpy_deg[0], scenario.camera.mount_rpy_deg[1],
                                    scenario.camera.mount_rpy_deg[2]};
      }
      {
        const std::string f = opt.config_dir + "/perception.yaml";
        runtime::ParamReader r(load("perception", f), f);
        perception::read(r, perc_params);
        runtime::throw_if_invalid(perc_params.validate(), f);
      }
    }
#endif
  } catch (const runtime::ConfigError& e) {
    std::fprintf(stderr, "planner_sim_loop: %s\n", e.what());
    return 2;
  }
  sim::Simulator simulator(scenario, sim_params);
  simulator.set_render_enabled(opt.pipeline);
#if DYNAVOID_SIM_LOOP_PIPELINE
  // --pipeline: the frames go through the camera, egomotion and perception cores (no
  // processing latency: the nodes take 2-4 ms end to end, DESIGN 3).
  std::optional<camera::FrameProcessor> cam;
  std::optional<egomotion::Egomotion> ego;
  std::optional<perception::Perception> perc;
  if (opt.pipeline) {
    cam.emplace(cam_params);
    ego.emplace(ego_params);
    perc.emplace(perc_params);
  }
  camera::DepthFrame depth_frame;
  Cloud camera_cloud;
  egomotion::WorldCloud world_cloud;
#endif
  long clouds_used = 0, clouds_dropped = 0;
  std::vector<TimeS> dropped_at;  // sim times of the clouds egomotion dropped (--trace)
  // --pipeline: reported dynamic velocities against the truth (along-track ratios and
  // errors; also within 4 m of the vehicle) and the raw observations' ratios.
  std::vector<double> vel_ratios, vel_errs, near_ratios, near_errs, obs_ratios;
  // --pipeline: the boxes of reported dynamic obstacles within 4 m of the vehicle
  // against their mover's true box: the vehicle's distance to the reported box less
  // that to the true box (positive: reported farther, the unsafe side), the reported
  // position's error along the mover's way (negative: behind it) and along the line of
  // sight (positive: beyond it), the share of the true box's horizontal area the
  // reported box leaves out, the reported horizontal extent over the true one, and the
  // reported top and bottom less the true ones (a top below the truth's: the unsafe side).
  // Per frame and report, with the true box's distance and the vehicle's height over
  // the mover's top (the collisions' lead-up, stderr).
  struct BoxSample {
    TimeS t;
    std::uint32_t id;
    double gap, lead, los, missed, size, top, bottom, dist, z;
  };
  std::vector<BoxSample> box_samples;
  // --pipeline: the same for the reports within 0.5 m of a mover within 4 m of the
  // vehicle that are not dynamic (unknown: a new track; static: a mover classed
  // static), with their class; and per frame and mover within 4 m in view, which class
  // the nearest report within 0.5 m has (none, unknown, static, dynamic).
  struct OtherBox {
    int cls;
    double gap, top, bottom;
  };
  std::vector<OtherBox> other_boxes;
  std::array<long, 4> near_class{};  // none, unknown, static, dynamic
  // --pipeline: detection delay, from a mover's AABB entering the frustum (after 0.7 s
  // out of it) to the first report within 0.5 m of it that is dynamic or moving.
  struct Episode {
    bool open = false, reported = false, seen = false;
    double t_enter = 0, t_last_in = -1e9;
    double t_seen = -1, t_reported = -1;  // sim times of the first report (any class) and the first moving one
  };
  std::vector<double> seen_delays;  // to the first report of any class within 0.5 m
  std::map<std::uint32_t, Episode> episodes;
  std::vector<double> detect_delays;
  long episodes_unreported = 0;
  // --pipeline: the along-track ratio of the report nearest each mover in view (any
  // class; a static or unknown report counts at its own velocity), by the time since
  // the mover's episode began (bins at kAgeEdges, s); then the same for movers within
  // 4 m of the vehicle.
  constexpr double kAgeEdges[] = {0.2, 0.4, 0.6, 1.0, 2.0};
  constexpr std::size_t kAgeBins = std::size(kAgeEdges) + 1;
  std::array<std::vector<double>, 2 * kAgeBins> age_ratios;
  bridge::OffboardStateMachine offboard(bridge_params);
  planner::Session session(planner_params);
  std::vector<Eigen::Vector3d> mission;
  for (const auto& w : scenario.mission_waypoints) mission.emplace_back(w[0], w[1], w[2]);
  session.set_mission(mission, scenario.mission_repeat, scenario.mission_tolerance);

  const double bridge_dt = 0.5 / std::max(bridge_params.setpoint_rate_hz, bridge_params.offboard_rate_hz);
  double next_bridge = 0, next_timer = 0;
  std::optional<sim::px4::VehicleLocalPosition> last_lp;
  std::vector<bridge::Px4CommandAck> acks;
  MotionPrimitive traj;
  bool have_traj = false, new_traj = false;
  std::optional<VehicleState> new_state;
  std::optional<bridge::Px4Status> new_status;
  evaluator::FlightMetrics flight;
  std::vector<evaluator::WaypointEvent> reached;
  std::size_t judged = 0;  // next waypoint index judged on the truth
  const std::size_t n_wp = mission.size() * static_cast<std::size_t>(scenario.mission_repeat);
  std::size_t last_collisions = 0;
  double t_first = -1, max_speed = 0;
  std::uint64_t steps = 0, unsafe = 0, no_safe = 0, fallbacks = 0;
  std::uint64_t escaping = 0, avoiding = 0;  // steps by status (the summary's steps_escaping, steps_avoiding)
  planner::PlanResult last_plan;
  double track_sum = 0, track_v_sum = 0, track_max = 0;
  long track_n = 0;
  long rate_n = 0, rate_over = 0;  // odometry samples in flight / with a body rate > 1.5 rad/s
  std::map<std::uint32_t, std::array<double, 3>> first_sight;  // id -> range, bearing (deg), own speed
  std::map<std::uint32_t, TimeS> known_since;  // id -> start of its continuous presence in the oracle set
  // --trace: the escape check at each collision (escape.hpp). The vehicle's true state at
  // each frame (about 80 bytes a frame), a second world to read the crosser's future
  // from, and the counts of the summary's escape_* keys.
  std::vector<std::pair<TimeS, diag::Kinematics>> kin_history;
  std::optional<sim::World> probe;
  if (opt.trace) probe.emplace(simulator.scenario());
  diag::EscapeLimits escape_limits;
  escape_limits.a_max = planner_params.core.a_max;
  escape_limits.j_max = planner_params.core.j_max;
  escape_limits.v_max = planner_params.core.v_max;
  escape_limits.z_min = planner_params.core.z_min;
  long escape_never_seen = 0, escape_none = 0, escape_lost_before_report = 0, escape_open_at_report = 0;
  // --trace: each step's status and whether the evasive check replaced its choice, for
  // the collision line's `steps_1s` (what the planner did in the second before contact).
  std::vector<std::tuple<TimeS, planner::PlanStatus, bool>> step_history;
  std::FILE* log = opt.log.empty() ? nullptr : std::fopen(opt.log.c_str(), "w");
  if (log)
    std::fprintf(log, "t,x,y,z,vx,vy,vz,status,vdx,vdy,vdz,wpx,wpy,wpz,considered,dropped,t_v,yaw,collisions,"
                      "v0x,v0y,v0z,a0x,a0y,a0z,evaded\n");

  auto plan = [&](TimeS now) {
    if (auto step = session.plan(now)) {
      traj = step->result.primitive;
      have_traj = new_traj = true;
      ++steps;
      unsafe += step->result.safe ? 0 : 1;
      no_safe += step->result.status == planner::PlanStatus::kNoSafeVelocity;
      escaping += step->result.status == planner::PlanStatus::kEscaping;
      avoiding += step->result.status == planner::PlanStatus::kAvoiding ||
                  step->result.status == planner::PlanStatus::kDroppedObstacles;
      fallbacks += step->result.fallback_used;
      last_plan = step->result;
      if (opt.trace) step_history.emplace_back(now, step->result.status, step->result.evaded);
      if (log) {
        const auto& r = step->result;
        const VehicleState tr = simulator.true_state();
        const auto& pr = r.primitive;  // its start: the reference the step planned from
        std::fprintf(log, "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%s,%.3f,%.3f,%.3f,%.2f,%.2f,%.2f,%d,%d,%.3f,%.3f,%zu,"
                     "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d\n", now,
                     tr.p.x(), tr.p.y(), tr.p.z(), tr.v.x(), tr.v.y(), tr.v.z(), planner::to_string(r.status),
                     r.v_des.x(), r.v_des.y(), r.v_des.z(), r.waypoint.x(), r.waypoint.y(), r.waypoint.z(),
                     r.obstacles_considered, r.obstacles_dropped, pr.t_v, pr.yaw, simulator.collisions().size(),
                     pr.v0.x(), pr.v0.y(), pr.v0.z(), pr.a0.x(), pr.a0.y(), pr.a0.z(), r.evaded ? 1 : 0);
      }
    }
  };

  while (!simulator.finished() && judged < n_wp) {
    const sim::StepOutputs out = simulator.step();
    const TimeS now = simulator.now();
    if (out.local_position) last_lp = out.local_position;
    if (out.status) {
      bridge::Px4Status s;
      s.timestamp = out.status->timestamp;
      s.arming_state = out.status->arming_state;
      s.nav_state = out.status->nav_state;
      new_status = s;
    }
    if (out.odometry) {
      // Share of the flight's states egomotion's angular-rate gate (omega_max, Table 2)
      // would reject: any body rate component above 1.5 rad/s drops the cloud.
      if (have_traj) {
        ++rate_n;
        for (float w : out.odometry->angular_velocity)
          if (std::abs(w) > 1.5f) {
            ++rate_over;
            break;
          }
      }
      bridge::Px4LocalAcceleration acc;
      const bridge::Px4LocalAcceleration* accp = nullptr;
      if (last_lp && bridge_params.use_local_position_accel) {
        acc.timestamp_sample = last_lp->timestamp_sample;
        acc.a = {last_lp->ax, last_lp->ay, last_lp->az};
        accp = &acc;
      }
      const auto r = bridge::to_vehicle_state(to_bridge(*out.odometry), accp, 0.0, bridge_params.accel_max_age_s);
      if (r.ok()) {
        new_state = r.state;
        session.on_state(r.state);
#if DYNAVOID_SIM_LOOP_PIPELINE
        if (ego) ego->add_state(r.state);
#endif
      }
    }
    if (out.frame) {
      if (opt.trace) {  // only the collision trace reports how long an obstacle was known
        const VehicleState tv = simulator.true_state();
        kin_history.push_back({now, diag::Kinematics{tv.p, tv.v, tv.a}});
        std::map<std::uint32_t, TimeS> still;
        for (const auto& o : simulator.oracle().obstacles) {
          const auto it = known_since.find(o.id);
          still[o.id] = it == known_since.end() ? now : it->second;
          if (it == known_since.end()) {  // first sight: range, bearing off the heading, own speed
            const VehicleState tv = simulator.true_state();
            const Eigen::Vector3d d = o.position - tv.p;
            const double yaw = simulator.vehicle().yaw;
            const double bearing = std::remainder(std::atan2(d.y(), d.x()) - yaw, 2 * M_PI);
            first_sight[o.id] = {d.head<2>().norm(), bearing * 180 / M_PI, tv.v.norm()};
          }
        }
        known_since.swap(still);
      }
      if (!opt.pipeline) {
        session.on_obstacles(simulator.oracle());
        plan(now);
      }
#if DYNAVOID_SIM_LOOP_PIPELINE
      if (opt.pipeline) {
        const auto& f = simulator.frame();
        testing::to_depth_frame(f, depth_frame);
        if (cam->process(depth_frame.view(), camera_cloud) == camera::FrameStatus::kOk &&
            ego->process(camera_cloud, world_cloud) == egomotion::EgoStatus::kOk) {
          const ObstacleSet& set = perc->process(world_cloud.cloud, world_cloud.camera_pose, f.intrinsics);
          ObstacleSet aided;
          // Velocities against the nearest moving truth within 0.5 m horizontally (at
          // least 0.5 m/s): the along-track ratio v . v_true / |v_true|^2 and the error.
          auto mover_near = [&](const Eigen::Vector3d& p) -> const sim::ObstacleTruth* {
            const sim::ObstacleTruth* best = nullptr;
            double bd = 0.5;
            for (const auto& g : simulator.ground_truth().obstacles) {
              const double d = (g.centroid - p).head<2>().norm();
              if (g.dynamic && d < bd) bd = d, best = &g;
            }
            return best && best->velocity.head<2>().norm() >= 0.5 ? best : nullptr;
          };
          auto along = [](const Eigen::Vector3d& v, const sim::ObstacleTruth& g) {
            const Eigen::Vector2d vt = g.velocity.head<2>();
            return v.head<2>().dot(vt) / vt.squaredNorm();
          };
          const Eigen::Vector3d p = simulator.true_state().p;
          auto box_dist = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
            return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
          };
          for (const auto& o : set.obstacles) {  // the reports near movers, by class
            if (o.cls != ObstacleClass::kDynamic) {
              if (o.from_static_map) continue;
              const sim::ObstacleTruth* g = mover_near(o.position);
              if (!g || (g->centroid - p).head<2>().norm() >= 4.0) continue;
              other_boxes.push_back({o.cls == ObstacleClass::kStatic ? 2 : 1,
                                     box_dist(o.aabb_min, o.aabb_max) - box_dist(g->aabb_min, g->aabb_max),
                                     o.aabb_max.z() - g->aabb_max.z(), o.aabb_min.z() - g->aabb_min.z()});
              continue;
            }
            const sim::ObstacleTruth* g = mover_near(o.position);
            if (!g) continue;
            const double err = (o.velocity - g->velocity).head<2>().norm();
            vel_ratios.push_back(along(o.velocity, *g));
            vel_errs.push_back(err);
            // Near the vehicle (within 4 m), where the planner acts on it.
            if ((g->centroid - p).head<2>().norm() < 4.0) {
              near_ratios.push_back(vel_ratios.back());
              near_errs.push_back(err);
              const double dist = box_dist(g->aabb_min, g->aabb_max);
              const Eigen::Vector2d way = g->velocity.head<2>().normalized();
              const Eigen::Vector2d los = (g->centroid - p).head<2>().normalized();
              const Eigen::Vector2d e = (o.position - g->centroid).head<2>();
              const Eigen::Vector2d ilo = o.aabb_min.head<2>().cwiseMax(g->aabb_min.head<2>());
              const Eigen::Vector2d ihi = o.aabb_max.head<2>().cwiseMin(g->aabb_max.head<2>());
              const Eigen::Vector2d text = (g->aabb_max - g->aabb_min).head<2>();
              const double inter = (ihi - ilo).cwiseMax(0.0).prod();
              box_samples.push_back({now, g->id, box_dist(o.aabb_min, o.aabb_max) - dist, e.dot(way),
                                     e.dot(los), 1.0 - inter / std::max(1e-9, text.prod()),
                                     (o.aabb_max - o.aabb_min).head<2>().norm() / std::max(1e-9, text.norm()),
                                     o.aabb_max.z() - g->aabb_max.z(), o.aabb_min.z() - g->aabb_min.z(), dist,
                                     p.z() - g->aabb_max.z()});
            }
          }
          for (const auto& g : simulator.ground_truth().obstacles) {
            if (!g.dynamic) continue;
            Episode& e = episodes[g.id];
            if (g.in_fov) {
              if (!e.open || now - e.t_last_in > 0.7) {
                if (e.open && !e.reported) ++episodes_unreported;
                e = Episode{true, false, false, now, now};
              }
              e.t_last_in = now;
            }
            if (!e.open || e.reported) continue;
            for (const auto& o : set.obstacles) {
              if ((o.position - g.centroid).head<2>().norm() > 0.5) continue;
              if (!e.seen && !o.from_static_map) {
                e.seen = true;
                e.t_seen = now;
                seen_delays.push_back(now - e.t_enter);
              }
              if (o.cls == ObstacleClass::kDynamic || o.velocity.norm() > 0.3) {
                e.reported = true;
                e.t_reported = now;
                detect_delays.push_back(now - e.t_enter);
                break;
              }
            }
          }
          for (const auto& g : simulator.ground_truth().obstacles) {
            const auto it = episodes.find(g.id);
            if (!g.dynamic || !g.in_fov || it == episodes.end() || !it->second.open) continue;
            if (g.velocity.head<2>().norm() < 0.5) continue;
            const Obstacle* best = nullptr;
            double bd = 0.5;
            for (const auto& o : set.obstacles) {
              const double d = (o.position - g.centroid).head<2>().norm();
              if (!o.from_static_map && d < bd) bd = d, best = &o;
            }
            const bool near_vehicle = (g.centroid - p).head<2>().norm() < 4.0;
            if (near_vehicle)  // the nearest report's class
              ++near_class[!best                                   ? 0
                           : best->cls == ObstacleClass::kDynamic ? 3
                           : best->cls == ObstacleClass::kStatic  ? 2
                                                                  : 1];
            if (!best) continue;
            const double age = now - it->second.t_enter;
            std::size_t b = 0;
            while (b + 1 < kAgeBins && age >= kAgeEdges[b]) ++b;
            const double ratio = along(best->velocity, g);
            age_ratios[b].push_back(ratio);
            if (near_vehicle) age_ratios[kAgeBins + b].push_back(ratio);
          }
          // The raw velocity observations (track-point displacement over d_t).
          for (const auto& tr : perc->tracker().tracks())
            if (tr.has_velocity_obs)
              if (const sim::ObstacleTruth* g = mover_near(tr.position))
                obs_ratios.push_back(along(tr.velocity_obs, *g));
          if (opt.watch_id >= 0 && now > opt.watch_t - 1.5 && now < opt.watch_t + 0.05)
            watch(now, opt.watch_id, simulator, set, perc->tracker());
          if (opt.truth_velocity || opt.truth_union || opt.truth_height) {
            aided = set;
            for (auto& o : aided.obstacles) {
              if (o.from_static_map || (opt.truth_unknown_only && o.cls != ObstacleClass::kUnknown)) continue;
              const sim::ObstacleTruth* best = nullptr;
              double bd = 0.5;
              for (const auto& g : simulator.ground_truth().obstacles) {
                const double d = (g.centroid - o.position).head<2>().norm();
                if (g.dynamic && d < bd) bd = d, best = &g;
              }
              if (!best) continue;
              if (opt.truth_union) {
                o.aabb_min = o.aabb_min.cwiseMin(best->aabb_min);
                o.aabb_max = o.aabb_max.cwiseMax(best->aabb_max);
              }
              if (!opt.truth_velocity && !opt.truth_height) continue;
              if (opt.truth_velocity) o.velocity = best->velocity;
              if (opt.truth_position) {  // horizontally (the height is the box's)
                const Eigen::Vector3d shift(best->centroid.x() - o.position.x(),
                                            best->centroid.y() - o.position.y(), 0.0);
                o.position += shift;
                o.aabb_min += shift;
                o.aabb_max += shift;
              }
              if (opt.truth_width) {  // the true horizontal extent about the reported position
                o.aabb_min.head<2>() = o.position.head<2>() + (best->aabb_min - best->centroid).head<2>();
                o.aabb_max.head<2>() = o.position.head<2>() + (best->aabb_max - best->centroid).head<2>();
              }
              if (opt.truth_height || (opt.truth_height_unknown && o.cls == ObstacleClass::kUnknown)) {
                // the true bottom and top
                o.aabb_min.z() = best->aabb_min.z();
                o.aabb_max.z() = best->aabb_max.z();
              }
              if (opt.truth_box) {
                o.position = best->centroid;
                o.aabb_min = best->aabb_min;
                o.aabb_max = best->aabb_max;
              }
              if (opt.truth_class) o.cls = ObstacleClass::kDynamic;
            }
            session.on_obstacles(aided);
          } else {
            session.on_obstacles(set);
          }
          plan(now);
          ++clouds_used;
        } else {
          ++clouds_dropped;
          dropped_at.push_back(now);
        }
      }
#endif
    }
    if (now >= next_timer) {
      next_timer = now + 1.0 / planner_params.rate_hz;
      if (session.due(now)) plan(now);
    }
    if (now >= next_bridge) {
      next_bridge = now + bridge_dt;
      bridge::OffboardInputs in;
      in.odometry = new_state ? &*new_state : nullptr;
      in.trajectory = new_traj ? &traj : nullptr;
      in.status = new_status ? &*new_status : nullptr;
      in.acks = acks;
      const auto& o = offboard.update(now, in);
      new_state.reset();
      new_status.reset();
      new_traj = false;
      acks.clear();
      if (o.publish_heartbeat) simulator.on_offboard_control_mode(to_sim(o.heartbeat));
      if (o.publish_setpoint) simulator.on_trajectory_setpoint(to_sim(o.setpoint));
      if (o.publish_command)
        if (auto ack = simulator.on_vehicle_command(to_sim(o.command))) acks.push_back(to_bridge(*ack));
    }
    // Judge on the truth, as the sim node does.
    const VehicleState truth = simulator.true_state();
    if (have_traj) {
      if (t_first < 0) t_first = now;
      const KinematicState ref = sample(traj, now);
      const double e = (ref.p - truth.p).norm(), ev = (ref.v - truth.v).norm();
      track_sum += e;
      track_v_sum += ev;
      track_max = std::max(track_max, e);
      ++track_n;
      flight.add_sample({now, truth.p, truth.v, truth.a});
      max_speed = std::max(max_speed, truth.v.norm());
    }
    if (judged < n_wp && (truth.p - mission[judged % mission.size()]).norm() <= scenario.mission_tolerance)
      reached.push_back({now, static_cast<std::uint32_t>(judged++)});
    if (opt.trace && simulator.collisions().size() > last_collisions) {
      const auto& c = simulator.collisions().back();
      const auto& P = session.planner().prepared_obstacles();
      Eigen::Vector3d rel = Eigen::Vector3d::Constant(NAN), vo = rel;
      Eigen::Vector3d t_lo = Eigen::Vector3d::Zero(), t_hi = t_lo;
      for (const auto& o : simulator.ground_truth().obstacles)
        if (o.id == c.obstacle_id) {
          rel = o.centroid - truth.p;
          vo = o.velocity;
          t_lo = o.aabb_min - o.centroid;
          t_hi = o.aabb_max - o.centroid;
        }
      const auto ks = known_since.find(c.obstacle_id);
      const double known_for = ks == known_since.end() ? -1.0 : now - ks->second;
      // The crosser's path ends, for telling turnarounds beside the path from crossings.
      const auto specs = sim::expand_obstacles(scenario);
      Eigen::Vector2d A = Eigen::Vector2d::Constant(NAN), B = A;
      if (c.obstacle_id >= 1 && c.obstacle_id <= specs.size()) {
        const auto& sp = specs[c.obstacle_id - 1];
        A = {sp.center[0], sp.center[1]};
        B = {sp.motion.to[0], sp.motion.to[1]};
      }
      std::printf("collision ends=(%.2f,%.2f)-(%.2f,%.2f) ", A.x(), A.y(), B.x(), B.y());
      if (opt.pipeline) {  // clouds egomotion dropped (angular-rate gate, stale state) in the last second
        const auto n = std::count_if(dropped_at.begin(), dropped_at.end(), [&](TimeS t) { return t > now - 1.0; });
        std::printf("dropped_1s=%ld ", static_cast<long>(n));
      }
#if DYNAVOID_SIM_LOOP_PIPELINE
      if (perc) {  // what perception last reported nearest the crosser
        const Eigen::Vector3d c_true = truth.p + rel;
        const Obstacle* near = nullptr;
        double dn = 1e9;
        for (const auto& o : perc->obstacles().obstacles) {
          const double d = (o.position - c_true).head<2>().norm();
          if (d < dn) dn = d, near = &o;
        }
        if (near) {
          std::printf("reported=(d %.2f cls %d map %d v %.2f,%.2f) ", dn, static_cast<int>(near->cls),
                      near->from_static_map ? 1 : 0, near->velocity.x(), near->velocity.y());
          // Its box about the true centroid, beside the true box.
          const Eigen::Vector3d lo = near->aabb_min - c_true, hi = near->aabb_max - c_true;
          std::printf("box=(%.2f,%.2f,%.2f)-(%.2f,%.2f,%.2f) true_box=(%.2f,%.2f,%.2f)-(%.2f,%.2f,%.2f) ",
                      lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z(), t_lo.x(), t_lo.y(), t_lo.z(),
                      t_hi.x(), t_hi.y(), t_hi.z());
        }
        else
          std::printf("reported=none ");
      }
#endif
      {  // what the planner's last step used nearest the crosser (its memory included)
        const Eigen::Vector3d c_true = truth.p + rel;
        const planner::PlannerObstacle* near = nullptr;
        double dn = 1e9;
        for (const auto& po : P) {
          const double d = (0.5 * (po.box_min + po.box_max) - c_true).head<2>().norm();
          if (d < dn) dn = d, near = &po;
        }
        if (near)
          std::printf("planned=(d %.2f dyn %d v %.2f,%.2f) ", dn, near->dynamic ? 1 : 0,
                      near->velocity.x(), near->velocity.y());
        else
          std::printf("planned=none ");
      }
      if (ks != known_since.end() && first_sight.count(c.obstacle_id)) {
        const auto& f = first_sight[c.obstacle_id];
        std::printf("first_sight=(range %.2f bearing %.0f speed %.2f) ", f[0], f[1], f[2]);
      }
      // Could the vehicle still have got out of the way (escape.hpp)? From its true state
      // at each frame since the crosser came into the view (this continuous presence in
      // the oracle set), the crosser's true future to 1 s past the contact: `window` is
      // how long after that sight an escape still existed (-1: none even then). With
      // --pipeline, `seen_after` / `moving_after`: when perception first reported it
      // (any class) / as moving, after the same sight (-1: not in this presence).
      if (c.obstacle_id != 0) {
        if (ks == known_since.end()) {
          ++escape_never_seen;
          std::printf("escape=(never_seen) ");
        } else {
          const TimeS t_sight = ks->second;
          const diag::ObstaclePath path = diag::sample_obstacle_path(*probe, c.obstacle_id, t_sight, c.t + 1.0);
          double window = -1;
          for (const auto& [t, k] : kin_history) {
            if (t < t_sight - 1e-9) continue;
            if (t > c.t || !diag::escape_exists(k, t, path, simulator.scenario().vehicle_radius, escape_limits))
              break;
            window = t - t_sight;
          }
          // An escape counts as open at the report when it still existed a frame after it
          // (the planner's step and the setpoint's way to the controller take about that).
          const double frame_dt = 1.0 / simulator.scenario().camera.fps;
          double t_info = t_sight;  // when the planner first had it: the oracle at sight
          double seen_after = -1, moving_after = -1;
          if (opt.pipeline) {
            t_info = -1;
            const auto e = episodes.find(c.obstacle_id);
            if (e != episodes.end() && e->second.t_seen >= t_sight - 1e-9) {
              seen_after = e->second.t_seen - t_sight;
              t_info = e->second.t_seen;
            }
            if (e != episodes.end() && e->second.t_reported >= t_sight - 1e-9)
              moving_after = e->second.t_reported - t_sight;
          }
          if (window < 0)
            ++escape_none;
          else if (t_info < 0 || t_info - t_sight + frame_dt > window + 1e-9)
            ++escape_lost_before_report;
          else
            ++escape_open_at_report;
          std::printf("escape=(window %.2f seen_after %.2f moving_after %.2f) ", window, seen_after, moving_after);
        }
      }
      if (opt.trace) {  // the steps of the second before contact, by status
        int by[8] = {0}, evaded = 0;
        for (auto it = step_history.rbegin(); it != step_history.rend() && std::get<0>(*it) > c.t - 1.0; ++it) {
          if (std::get<0>(*it) > c.t) continue;
          ++by[static_cast<int>(std::get<1>(*it)) & 7];
          evaded += std::get<2>(*it) ? 1 : 0;
        }
        using PS = planner::PlanStatus;
        std::printf("steps_1s=(free %d avoiding %d dropped %d escaping %d no_safe %d evaded %d) ",
                    by[static_cast<int>(PS::kFree)], by[static_cast<int>(PS::kAvoiding)],
                    by[static_cast<int>(PS::kDroppedObstacles)], by[static_cast<int>(PS::kEscaping)],
                    by[static_cast<int>(PS::kNoSafeVelocity)], evaded);
      }
      std::printf("t=%.2f id=%u known_for=%.2f rel=(%.2f,%.2f,%.2f) v_obs=(%.2f,%.2f) yaw=%.0f "
                  "p=(%.2f,%.2f,%.2f) v=(%.2f,%.2f,%.2f) status=%s v_des=(%.2f,%.2f,%.2f) "
                  "considered=%d dropped=%d prepared=%zu\n", c.t, c.obstacle_id, known_for, rel.x(),
                  rel.y(), rel.z(), vo.x(), vo.y(), simulator.vehicle().yaw * 180 / M_PI,
                  truth.p.x(), truth.p.y(), truth.p.z(), truth.v.x(), truth.v.y(),
                  truth.v.z(), planner::to_string(last_plan.status), last_plan.v_des.x(), last_plan.v_des.y(),
                  last_plan.v_des.z(), last_plan.obstacles_considered, last_plan.obstacles_dropped, P.size());
    }
    last_collisions = simulator.collisions().size();
  }
  if (log) std::fclose(log);
  const auto fs = flight.compute(t_first, reached.empty() ? std::nullopt : std::optional<TimeS>(reached.back().t), reached);
  const bool completed = judged >= n_wp;
  auto by_age = [&](std::size_t first) {  // median/count/share under 0.5 per age bin
    std::string r;
    for (std::size_t b = first; b < first + kAgeBins; ++b) {
      const auto& v = age_ratios[b];
      const auto slow = std::count_if(v.begin(), v.end(), [](double x) { return x < 0.5; });
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%.3f/%zu/%.2f", b == first ? "" : ",", median(v), v.size(),
                    static_cast<double>(slow) / std::max<std::size_t>(1, v.size()));
      r += buf;
    }
    return r;
  };
  std::printf("scenario=%s completed=%d sim_time=%.1f collisions=%zu min_clearance=%.3f waypoints=%zu/%zu "
              "a_mean=%.3f v_mean=%.3f l_traj=%.2f max_speed=%.2f steps=%llu unsafe=%llu no_safe=%llu "
              "fallbacks=%llu track_err_mean=%.3f track_err_max=%.3f track_verr_mean=%.3f rate_gated=%.3f "
              "pipeline=%d clouds_used=%ld clouds_dropped=%ld vel_along_ratio=%.3f vel_err=%.3f vel_err_p50=%.3f near_along_ratio=%.3f near_along_ratio_p50=%.3f near_vel_err_p50=%.3f obs_along_ratio_p50=%.3f "
              "detect_delay_p50=%.3f detect_delay_p90=%.3f detected=%zu undetected=%ld "
              "along_by_age=%s near_along_by_age=%s seen_delay_p50=%.3f seen_delay_p90=%.3f "
              "steps_escaping=%llu steps_avoiding=%llu",
              scenario.name.c_str(), completed ? 1 : 0, simulator.now(), simulator.collisions().size(),
              simulator.min_clearance(), judged, n_wp, fs.a_mean.value_or(NAN), fs.v_mean.value_or(NAN),
              fs.l_traj_m.value_or(NAN), max_speed, static_cast<unsigned long long>(steps),
              static_cast<unsigned long long>(unsafe), static_cast<unsigned long long>(no_safe),
              static_cast<unsigned long long>(fallbacks), track_sum / std::max(1L, track_n), track_max,
              track_v_sum / std::max(1L, track_n), static_cast<double>(rate_over) / std::max(1L, rate_n),
              opt.pipeline ? 1 : 0, clouds_used, clouds_dropped, mean(vel_ratios), mean(vel_errs),
              median(vel_errs), mean(near_ratios), median(near_ratios), median(near_errs),
              median(obs_ratios), median(detect_delays), quantile(detect_delays, 0.9), detect_delays.size(),
              episodes_unreported, by_age(0).c_str(), by_age(kAgeBins).c_str(),
              median(seen_delays), quantile(seen_delays, 0.9), static_cast<unsigned long long>(escaping),
              static_cast<unsigned long long>(avoiding));
  // --pipeline: each collision with a mover, its reported boxes over the second before
  // (stderr; n=0: none reported dynamic within 0.5 m while within 4 m of the vehicle).
  for (const auto& c : simulator.collisions()) {
    if (!opt.pipeline || c.obstacle_id == 0) continue;
    std::vector<double> gap, lead, los, missed, top, z;
    double last_t = -1, last_dist = -1;
    for (const auto& b : box_samples)
      if (b.id == c.obstacle_id && b.t <= c.t && b.t > c.t - 1.0) {
        gap.push_back(b.gap), lead.push_back(b.lead), los.push_back(b.los), missed.push_back(b.missed);
        top.push_back(b.top), z.push_back(b.z);
        last_t = b.t, last_dist = b.dist;
      }
    std::fprintf(stderr,
                 "collision_box t=%.2f id=%u n=%zu gap_mean=%.3f gap_max=%.3f lead_mean=%.3f los_mean=%.3f "
                 "missed_mean=%.3f top_mean=%.3f z_over_top_last=%.2f last_before=%.2f last_dist=%.2f\n",
                 c.t, c.obstacle_id, gap.size(), mean(gap),
                 gap.empty() ? NAN : *std::max_element(gap.begin(), gap.end()), mean(lead), mean(los),
                 mean(missed), mean(top), z.empty() ? NAN : z.back(), last_t < 0 ? NAN : c.t - last_t,
                 last_dist);
  }
  if (opt.pipeline) {
    auto field = [&](double BoxSample::*m) {
      std::vector<double> v;
      v.reserve(box_samples.size());
      for (const auto& b : box_samples) v.push_back(b.*m);
      return v;
    };
    const auto box_gap = field(&BoxSample::gap), box_top = field(&BoxSample::top);
    const auto box_bottom = field(&BoxSample::bottom);
    std::printf(" box_n=%zu box_gap_p10=%.3f box_gap_p50=%.3f box_gap_p90=%.3f box_lead_p50=%.3f box_los_p50=%.3f "
                "box_missed_mean=%.3f box_size_p50=%.3f box_top_p10=%.3f box_top_p50=%.3f box_top_p90=%.3f "
                "box_bottom_p10=%.3f box_bottom_p50=%.3f box_bottom_p90=%.3f",
                box_gap.size(), quantile(box_gap, 0.1), median(box_gap), quantile(box_gap, 0.9),
                median(field(&BoxSample::lead)),
                median(field(&BoxSample::los)), mean(field(&BoxSample::missed)), median(field(&BoxSample::size)),
                quantile(box_top, 0.1), median(box_top), quantile(box_top, 0.9),
                quantile(box_bottom, 0.1), median(box_bottom), quantile(box_bottom, 0.9));
    // The non-dynamic reports near movers, by class (1 unknown, 2 static).
    for (int cls : {1, 2}) {
      std::vector<double> gap, top, bottom;
      for (const auto& b : other_boxes)
        if (b.cls == cls) gap.push_back(b.gap), top.push_back(b.top), bottom.push_back(b.bottom);
      const char* k = cls == 1 ? "ubox" : "sbox";
      std::printf(" %s_n=%zu %s_gap_p10=%.3f %s_gap_p50=%.3f %s_top_p10=%.3f %s_top_p50=%.3f %s_top_p90=%.3f "
                  "%s_bottom_p10=%.3f %s_bottom_p50=%.3f %s_bottom_p90=%.3f",
                  k, gap.size(), k, quantile(gap, 0.1), k, median(gap), k, quantile(top, 0.1), k, median(top), k,
                  quantile(top, 0.9), k, quantile(bottom, 0.1), k, median(bottom), k, quantile(bottom, 0.9));
    }
    std::printf(" near_none=%ld near_unknown=%ld near_static=%ld near_dynamic=%ld", near_class[0], near_class[1],
                near_class[2], near_class[3]);
    const auto& tc = perc->tracker().counters();
    std::printf(" tracks_created=%llu tracks_reidentified=%llu", static_cast<unsigned long long>(tc.created),
                static_cast<unsigned long long>(tc.reidentified));
  }
  // --trace: the collisions by the escape check: the crosser never in the view; in it,
  // but no escape even from the state at first sight; an escape until some time after
  // the sight but not by the planner's first report of it (the oracle's is at sight);
  // an escape still open at that report.
  if (opt.trace)
    std::printf(" escape_never_seen=%ld escape_none=%ld escape_lost_before_report=%ld escape_open_at_report=%ld",
                escape_never_seen, escape_none, escape_lost_before_report, escape_open_at_report);
  std::printf("\n");
  return completed && simulator.collisions().empty() ? 0 : 1;
}
