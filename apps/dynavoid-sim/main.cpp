// dynavoid-sim: the world, an RGB-D camera and a PX4-like vehicle on one sim
// clock, speaking the hardware's own interfaces (camera/rgbd, PX4's rt/fmu/*
// topics) plus what only a simulator knows (sim/ground_truth, clock) and, in
// oracle runs, dynavoid/obstacles from ground truth. The simulation itself is
// components/sim (no DDS); this node paces it against the wall clock at the
// scenario's real_time_factor and adapts its inputs and outputs to topics.
#include <cmath>
#include <deque>
#include <thread>

#include "Clock.h"
#include "ClockPubSubTypes.h"
#include "GroundTruth.h"
#include "GroundTruthPubSubTypes.h"
#include "ObstacleArray.h"
#include "ObstacleArrayPubSubTypes.h"
#include "RgbdFrame.h"
#include "RgbdFramePubSubTypes.h"
#include "px4/OffboardControlMode.h"
#include "px4/OffboardControlModePubSubTypes.h"
#include "px4/TrajectorySetpoint.h"
#include "px4/TrajectorySetpointPubSubTypes.h"
#include "px4/VehicleCommand.h"
#include "px4/VehicleCommandAck.h"
#include "px4/VehicleCommandAckPubSubTypes.h"
#include "px4/VehicleCommandPubSubTypes.h"
#include "px4/VehicleLocalPosition.h"
#include "px4/VehicleLocalPositionPubSubTypes.h"
#include "px4/VehicleOdometry.h"
#include "px4/VehicleOdometryPubSubTypes.h"
#include "px4/VehicleStatus.h"
#include "px4/VehicleStatusPubSubTypes.h"
#include "dynavoid/common/convert.hpp"
#include "dynavoid/runtime/node.hpp"
#include "dynavoid/sim/simulator.hpp"

using namespace dynavoid;
using namespace dynavoid::runtime;
namespace px4m = px4_msgs::msg::dds_;

namespace {

struct SimNodeParams {
  sim::SimParams sim;
  std::string px4_namespace;         ///< "" -> rt/fmu/..., "uav1" -> rt/uav1/fmu/...
  /// s of sim time between clock samples. Nodes advance their clock between samples
  /// (runtime::Clock), so this sets the cost of the topic, not the time resolution.
  double clock_period_s = 0.01;
  bool publish_camera_in_oracle = false;  ///< render camera/rgbd also in oracle runs
  double real_time_factor = 0;       ///< > 0 overrides the scenario's
  /// s of sim time between a frame's exposure (its stamp) and its publication on
  /// camera/rgbd: the camera/driver delay. The ground truth is not delayed.
  double camera_latency_s = 0;
};

void read_node(ParamReader& r, SimNodeParams& p) {
  // Node keys first: sim::read() ends with finish(), which rejects keys not read yet.
  r.get("px4_namespace", p.px4_namespace);
  r.get("clock_period_s", p.clock_period_s);
  r.get("publish_camera_in_oracle", p.publish_camera_in_oracle);
  r.get("real_time_factor", p.real_time_factor);
  r.get("camera_latency_s", p.camera_latency_s);
  sim::read(r, p.sim);
}

Validation validate_node(const SimNodeParams& p) {
  if (auto v = p.sim.validate()) return v;
  return first_invalid({require_positive("clock_period_s", p.clock_period_s),
                        require_non_negative("real_time_factor", p.real_time_factor),
                        require_range("camera_latency_s", p.camera_latency_s, 0.0, 0.5)});
}

std::string fmu(const std::string& ns, const std::string& leaf) {
  return ns.empty() ? "rt/fmu/" + leaf : "rt/" + ns + "/fmu/" + leaf;
}

template <class A, class B>
void copy3(A& dst, const B& src) {
  for (int i = 0; i < 3; ++i) dst[i] = src[i];
}

void to_msg(const sim::px4::VehicleOdometry& o, px4m::VehicleOdometry_& m) {
  m.timestamp(o.timestamp);
  m.timestamp_sample(o.timestamp_sample);
  m.pose_frame(o.pose_frame);
  copy3(m.position(), o.position);
  for (int i = 0; i < 4; ++i) m.q()[i] = o.q[i];
  m.velocity_frame(o.velocity_frame);
  copy3(m.velocity(), o.velocity);
  copy3(m.angular_velocity(), o.angular_velocity);
  copy3(m.position_variance(), o.position_variance);
  copy3(m.orientation_variance(), o.orientation_variance);
  copy3(m.velocity_variance(), o.velocity_variance);
  m.reset_counter(o.reset_counter);
  m.quality(o.quality);
}

void to_msg(const sim::px4::VehicleLocalPosition& l, px4m::VehicleLocalPosition_& m) {
  m.timestamp(l.timestamp);
  m.timestamp_sample(l.timestamp_sample);
  m.xy_valid(l.xy_valid);
  m.z_valid(l.z_valid);
  m.v_xy_valid(l.v_xy_valid);
  m.v_z_valid(l.v_z_valid);
  m.x(l.x);
  m.y(l.y);
  m.z(l.z);
  m.vx(l.vx);
  m.vy(l.vy);
  m.vz(l.vz);
  m.z_deriv(l.z_deriv);
  m.ax(l.ax);
  m.ay(l.ay);
  m.az(l.az);
  m.heading(l.heading);
  m.heading_good_for_control(l.heading_good_for_control);
  m.xy_global(l.xy_global);
  m.z_global(l.z_global);
  m.ref_timestamp(l.ref_timestamp);
  m.ref_lat(l.ref_lat);
  m.ref_lon(l.ref_lon);
  m.ref_alt(l.ref_alt);
  m.dist_bottom(l.dist_bottom);
  m.dist_bottom_valid(l.dist_bottom_valid);
  m.eph(l.eph);
  m.epv(l.epv);
  m.evh(l.evh);
  m.evv(l.evv);
  m.dead_reckoning(l.dead_reckoning);
  m.vxy_max(l.vxy_max);
  m.vz_max(l.vz_max);
  m.hagl_min(l.hagl_min);
  m.hagl_max(l.hagl_max);
}

void to_msg(const sim::px4::VehicleStatus& s, px4m::VehicleStatus_& m) {
  m.timestamp(s.timestamp);
  m.armed_time(s.armed_time);
  m.takeoff_time(s.takeoff_time);
  m.arming_state(s.arming_state);
  m.nav_state_timestamp(s.nav_state_timestamp);
  m.nav_state_user_intention(s.nav_state_user_intention);
  m.nav_state(s.nav_state);
  m.failsafe(s.failsafe);
  m.vehicle_type(s.vehicle_type);
  m.system_id(s.system_id);
  m.component_id(s.component_id);
  m.pre_flight_checks_pass(s.pre_flight_checks_pass);
}

void to_msg(const sim::px4::VehicleCommandAck& a, px4m::VehicleCommandAck_& m) {
  m.timestamp(a.timestamp);
  m.command(a.command);
  m.result(a.result);
  m.result_param1(a.result_param1);
  m.result_param2(a.result_param2);
  m.target_system(a.target_system);
  m.target_component(a.target_component);
  m.from_external(a.from_external);
}

void to_msg(const sim::GroundTruth& g, std::uint32_t waypoints_reached, msg::GroundTruth& m) {
  convert::to_msg(g.stamp, m.header().stamp());
  m.header().frame_id("E");
  copy3(m.position(), g.vehicle.p);
  copy3(m.velocity(), g.vehicle.v);
  copy3(m.acceleration(), g.vehicle.a);
  m.orientation() = {g.vehicle.q.w(), g.vehicle.q.x(), g.vehicle.q.y(), g.vehicle.q.z()};
  m.collisions(g.collisions);
  m.min_clearance(g.min_clearance);
  m.waypoints_reached(waypoints_reached);
  m.count(static_cast<std::uint32_t>(g.obstacles.size()));
  m.id().clear();
  m.shape().clear();
  m.moving().clear();
  m.centroid().clear();
  m.velocity_obs().clear();
  m.aabb_min().clear();
  m.aabb_max().clear();
  m.in_fov().clear();
  m.visible_pixels().clear();
  for (const auto& o : g.obstacles) {
    m.id().push_back(o.id);
    m.shape().push_back(static_cast<std::uint8_t>(o.shape));
    m.moving().push_back(o.dynamic);
    convert::push3(m.centroid(), o.centroid);
    convert::push3(m.velocity_obs(), o.velocity);
    convert::push3(m.aabb_min(), o.aabb_min);
    convert::push3(m.aabb_max(), o.aabb_max);
    m.in_fov().push_back(o.visible);
    m.visible_pixels().push_back(o.visible_pixels);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CommonOptions o;
  std::string scenario_path;
  CLI::App app{"dynavoid-sim: a world, an RGB-D camera and a PX4-like vehicle, with ground truth"};
  add_common_options(app, o);
  app.add_option("--scenario", scenario_path, "scenario YAML (DESIGN.md 6)")->required();
  if (int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  return run_node("dynavoid-sim", o, [&](NodeContext& ctx) -> int {
    const auto params = load_params<SimNodeParams>(o, read_node, validate_node);
    const sim::Scenario scenario = sim::load_scenario(scenario_path);
    sim::Simulator simulator(scenario, params.sim);
    const bool oracle = scenario.perception == "oracle";
    const bool render = !oracle || params.publish_camera_in_oracle;
    simulator.set_render_enabled(render);
    const double rtf = params.real_time_factor > 0 ? params.real_time_factor : scenario.real_time_factor;
    spdlog::info("scenario '{}': {} obstacles, {} s, real-time factor {}, perception {}",
                 scenario.name, simulator.ground_truth().obstacles.size(), scenario.duration_s, rtf,
                 scenario.perception);

    Participant& p = ctx.participant();
    const std::string& ns = params.px4_namespace;
    Writer<msg::ClockPubSubType> clock_w(p, "clock", Qos::kClock);
    Writer<msg::RgbdFramePubSubType> rgbd_w(p, "camera/rgbd", Qos::kSensor);
    Writer<msg::GroundTruthPubSubType> gt_w(p, "sim/ground_truth", Qos::kState);
    std::unique_ptr<Writer<msg::ObstacleArrayPubSubType>> oracle_w;
    if (oracle) oracle_w = std::make_unique<Writer<msg::ObstacleArrayPubSubType>>(p, "dynavoid/obstacles", Qos::kCommand);
    Writer<px4m::VehicleOdometry_PubSubType> odom_w(p, fmu(ns, "out/vehicle_odometry"), Qos::kPx4Out);
    Writer<px4m::VehicleLocalPosition_PubSubType> lpos_w(p, fmu(ns, "out/vehicle_local_position"), Qos::kPx4Out);
    Writer<px4m::VehicleStatus_PubSubType> status_w(p, fmu(ns, "out/vehicle_status"), Qos::kPx4Out);
    Writer<px4m::VehicleCommandAck_PubSubType> ack_w(p, fmu(ns, "out/vehicle_command_ack"), Qos::kPx4Out);

    Reader<px4m::TrajectorySetpoint_PubSubType> sp_r(
        p, fmu(ns, "in/trajectory_setpoint"), Qos::kPx4Out,
        [&](const px4m::TrajectorySetpoint_& m, const auto&) {
          sim::px4::TrajectorySetpoint sp;
          sp.timestamp = m.timestamp();
          copy3(sp.position, m.position());
          copy3(sp.velocity, m.velocity());
          copy3(sp.acceleration, m.acceleration());
          copy3(sp.jerk, m.jerk());
          sp.yaw = m.yaw();
          sp.yawspeed = m.yawspeed();
          simulator.on_trajectory_setpoint(sp);
          ctx.diag().count("setpoints_in");
        });
    Reader<px4m::OffboardControlMode_PubSubType> ocm_r(
        p, fmu(ns, "in/offboard_control_mode"), Qos::kPx4Out,
        [&](const px4m::OffboardControlMode_& m, const auto&) {
          sim::px4::OffboardControlMode c;
          c.timestamp = m.timestamp();
          c.position = m.position();
          c.velocity = m.velocity();
          c.acceleration = m.acceleration();
          c.attitude = m.attitude();
          c.body_rate = m.body_rate();
          c.thrust_and_torque = m.thrust_and_torque();
          c.direct_actuator = m.direct_actuator();
          simulator.on_offboard_control_mode(c);
        });
    px4m::VehicleCommandAck_ ack_msg;
    Reader<px4m::VehicleCommand_PubSubType> cmd_r(
        p, fmu(ns, "in/vehicle_command"), Qos::kPx4Out,
        [&](const px4m::VehicleCommand_& m, const auto&) {
          sim::px4::VehicleCommand c;
          c.timestamp = m.timestamp();
          c.param1 = m.param1();
          c.param2 = m.param2();
          c.param3 = m.param3();
          c.param4 = m.param4();
          c.param5 = m.param5();
          c.param6 = m.param6();
          c.param7 = m.param7();
          c.command = m.command();
          c.target_system = m.target_system();
          c.target_component = m.target_component();
          c.source_system = m.source_system();
          c.source_component = m.source_component();
          c.confirmation = m.confirmation();
          c.from_external = m.from_external();
          ctx.diag().count("commands_in");
          if (auto ack = simulator.on_vehicle_command(c)) {
            to_msg(*ack, ack_msg);
            ack_w.write(ack_msg);
            spdlog::info("vehicle_command {} -> result {}", c.command, static_cast<int>(ack->result));
          }
        });
    ctx.loop().add(sp_r);
    ctx.loop().add(ocm_r);
    ctx.loop().add(cmd_r);

    // Mission progress as ground truth judges it (true position, in order).
    std::vector<Eigen::Vector3d> mission;
    for (int r = 0; r < scenario.mission_repeat; ++r)
      for (const auto& w : scenario.mission_waypoints) mission.emplace_back(w[0], w[1], w[2]);
    std::uint32_t reached = 0;

    msg::Clock clock_msg;
    clock_msg.real_time_factor(rtf);
    msg::RgbdFrame rgbd_msg;
    rgbd_msg.header().frame_id("camera");
    rgbd_msg.depth_encoding("16UC1");
    rgbd_msg.color_encoding("rgb8");
    rgbd_msg.depth_scale(0.001);
    rgbd_msg.max_range(scenario.camera.max_range);
    msg::GroundTruth gt_msg;
    msg::ObstacleArray oracle_msg;
    px4m::VehicleOdometry_ odom_msg;
    px4m::VehicleLocalPosition_ lpos_msg;
    px4m::VehicleStatus_ status_msg;

    // Frames held for camera_latency_s (oldest first; at most kMaxHeld, older ones
    // are dropped and counted, as a driver queue would).
    std::deque<msg::RgbdFrame> held;
    constexpr std::size_t kMaxHeld = 16;
    ctx.diag().declare("frames_dropped_latency");
    auto publish_held = [&] {
      while (!held.empty() &&
             convert::from_msg(held.front().header().stamp()) + params.camera_latency_s <=
                 simulator.now() + 1e-9) {
        rgbd_w.write(held.front());
        held.pop_front();
      }
    };
    const auto wall0 = std::chrono::steady_clock::now();
    const double sim0 = simulator.now();
    double next_clock = 0;
    bool finished_logged = false;
    auto publish_clock = [&] {
      to_msg(std::chrono::microseconds(simulator.now_us()), clock_msg.clock());
      clock_w.write(clock_msg);
    };
    publish_clock();
    ctx.loop().every(std::chrono::milliseconds(2), [&] {
      if (simulator.finished()) {
        if (!finished_logged) {
          spdlog::info("scenario duration reached at t={:.2f} s: holding the clock", simulator.now());
          finished_logged = true;
        }
        return;
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      const double target = sim0 + rtf * wall;
      // Bounded catch-up per tick: a slow machine slows the sim instead of bursting.
      for (int guard = 0; simulator.now() < target && guard < 50 && !simulator.finished(); ++guard) {
        const auto t_step = std::chrono::steady_clock::now();
        const auto out = simulator.step();
        const double step_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_step).count();
        if (out.odometry) {
          to_msg(*out.odometry, odom_msg);
          odom_w.write(odom_msg);
        }
        if (out.local_position) {
          to_msg(*out.local_position, lpos_msg);
          lpos_w.write(lpos_msg);
        }
        if (out.status) {
          to_msg(*out.status, status_msg);
          status_w.write(status_msg);
        }
        if (out.frame) {
          const auto& truth = simulator.ground_truth();
          while (reached < mission.size() &&
                 (truth.vehicle.p - mission[reached]).norm() <= scenario.mission_tolerance) {
            ++reached;
            spdlog::info("waypoint {}/{} reached at t={:.2f} s", reached, mission.size(), truth.stamp);
          }
          to_msg(truth, reached, gt_msg);
          gt_w.write(gt_msg);
          if (render) {
            const auto& f = simulator.frame();
            convert::to_msg(f.stamp, rgbd_msg.header().stamp());
            rgbd_msg.header().seq(f.sequence);
            rgbd_msg.width(static_cast<std::uint32_t>(f.intrinsics.width));
            rgbd_msg.height(static_cast<std::uint32_t>(f.intrinsics.height));
            rgbd_msg.fx(f.intrinsics.fx);
            rgbd_msg.fy(f.intrinsics.fy);
            rgbd_msg.cx(f.intrinsics.cx);
            rgbd_msg.cy(f.intrinsics.cy);
            rgbd_msg.depth() = f.depth_mm;
            rgbd_msg.color() = f.rgb;
            if (params.camera_latency_s > 0) {
              if (held.size() >= kMaxHeld) {
                held.pop_front();
                ctx.diag().count("frames_dropped_latency");
              }
              held.push_back(rgbd_msg);
            } else {
              rgbd_w.write(rgbd_msg);
            }
            ctx.diag().record_ms("step_with_render", step_ms);
          }
          if (oracle_w) {
            convert::to_msg(simulator.oracle(), oracle_msg);
            oracle_msg.compute_ms(0);
            oracle_msg.t_gap(std::nan(""));
            oracle_w->write(oracle_msg);
          }
          ctx.diag().count("frames");
        }
        publish_held();
        if (simulator.now() >= next_clock - 1e-9) {
          publish_clock();
          next_clock = simulator.now() + params.clock_period_s;
        }
      }
    });
    return ctx.run();
  });
}
