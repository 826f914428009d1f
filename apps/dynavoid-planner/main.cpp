// dynavoid-planner: forbidden pyramids, lag compensation and the jerk-limited
// motion primitive (paper section 4), between dynavoid/obstacles +
// dynavoid/vehicle_state + dynavoid/goal and dynavoid/trajectory. The method is
// components/planner (no DDS); this node keeps the mission (waypoints in order,
// repeated) and publishes a primitive at every new obstacle set and at least at
// `rate_hz` from state updates.
#include <cmath>

#include "Goal.h"
#include "GoalPubSubTypes.h"
#include "MotionPrimitive.h"
#include "MotionPrimitivePubSubTypes.h"
#include "ObstacleArray.h"
#include "ObstacleArrayPubSubTypes.h"
#include "VehicleState.h"
#include "VehicleStatePubSubTypes.h"
#include "dynavoid/common/convert.hpp"
#include "dynavoid/planner/session.hpp"
#include "dynavoid/runtime/node.hpp"

using namespace dynavoid;
using namespace dynavoid::runtime;

namespace {

std::uint8_t status_code(planner::PlanStatus s) {
  using S = planner::PlanStatus;
  switch (s) {
    case S::kFree: return 0;
    case S::kAvoiding:
    case S::kEscaping: return 1;
    case S::kDroppedObstacles: return 2;
    case S::kNoSafeVelocity: return 3;
    case S::kStale:
    case S::kInvalidInput: return 4;
    case S::kGoalReached: return 5;
  }
  return 6;
}

}  // namespace

int main(int argc, char** argv) {
  CommonOptions o;
  CLI::App app{"dynavoid-planner: safe desired velocity by forbidden pyramids, then a "
               "jerk-limited motion primitive toward the next waypoint"};
  add_common_options(app, o);
  if (int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  return run_node("dynavoid-planner", o, [&](NodeContext& ctx) -> int {
    const auto params = load_params<planner::SessionParams>(
        o, [](ParamReader& r, planner::SessionParams& p) { planner::read(r, p); },
        [](const planner::SessionParams& p) { return p.validate(); });
    planner::Session session(params);
    spdlog::info("mode {}, v_max {} m/s, a_max {} m/s^2, j_max {} m/s^3", params.core.mode,
                 params.core.v_max, params.core.a_max, params.core.j_max);
    auto log_mission = [&](std::size_t n, int repeat, double tol) {
      spdlog::info("mission: {} waypoints (x{}), tolerance {} m", n, repeat, tol);
    };
    if (!params.mission.empty()) log_mission(params.mission.size(), params.mission_repeat, params.mission_tolerance);

    double obstacles_t_gap = std::nan("");
    double last_status_log = -1e9;
    const double status_log_period = params.status_log_period_s;
    std::uint32_t seq = 0;
    msg::MotionPrimitive out;
    planner::SessionCounters reported;  // counters already passed to diagnostics
    auto report_counters = [&] {
      const auto& c = session.counters();
      auto add = [&](const char* name, std::uint64_t now_v, std::uint64_t& was) {
        if (now_v > was) ctx.diag().count(name, now_v - was);
        was = now_v;
      };
      add("held_obstacles_extrapolated", c.held_obstacles_extrapolated, reported.held_obstacles_extrapolated);
      add("remembered_obstacles", c.remembered_obstacles, reported.remembered_obstacles);
      add("reference_resets", c.reference_resets, reported.reference_resets);
      add("waypoints_reached", c.waypoints_reached, reported.waypoints_reached);
      add("invalid_state", c.invalid_state, reported.invalid_state);
      add("out_of_order_state", c.out_of_order_state, reported.out_of_order_state);
      add("invalid_obstacles", c.invalid_obstacles, reported.invalid_obstacles);
      add("out_of_order_obstacles", c.out_of_order_obstacles, reported.out_of_order_obstacles);
    };

    Writer<msg::MotionPrimitivePubSubType> traj_w(ctx.participant(), "dynavoid/trajectory", Qos::kCommand);

    auto plan = [&] {
      const double now = ctx.clock().now_s();
      const auto step = session.plan(now);
      if (!step) return;
      const planner::PlanResult& res = step->result;
      const auto& state = session.state();
      const auto& obstacles = session.obstacles();
      if (step->waypoints_reached > 0) {
        const auto& w = session.waypoints()[step->current_waypoint];
        spdlog::info("waypoint reached; next {}/{}: ({:.1f}, {:.1f}, {:.1f})", step->current_waypoint + 1,
                     session.waypoints().size(), w.x(), w.y(), w.z());
      }
      report_counters();
      ctx.diag().record_ms("step", 1e3 * res.step_time_s);
      ctx.diag().record_ms("t_opt", 1e3 * res.solver_time_s);
      if (res.fallback_used) ctx.diag().count("solver_fallbacks");
      if (!res.safe) ctx.diag().count("unsafe_steps");
      if (res.evaded) ctx.diag().count("evaded_steps");
      if (res.status == planner::PlanStatus::kStale) {
        ctx.diag().count("stale_inputs");
        DYNAVOID_WARN_THROTTLED(ctx.throttle(), "stale", "inputs stale (t_pm {:.3f} s, t_dp {:.3f} s): braking to hover",
                                res.t_pm, res.t_dp);
      }
      if (res.status == planner::PlanStatus::kNoSafeVelocity) {
        ctx.diag().count("no_safe_velocity");
        DYNAVOID_WARN_THROTTLED(ctx.throttle(), "nosafe", "no safe velocity: braking");
      }
      if (now - last_status_log >= status_log_period) {
        last_status_log = now;
        spdlog::info("t={:.2f} {} p=({:.2f},{:.2f},{:.2f}) v_des=({:.2f},{:.2f},{:.2f}) w_p=({:.2f},{:.2f},{:.2f}) "
                     "obstacles {} (+{} dropped) t_dp {:.3f} s | t0 {:.3f} p0=({:.2f},{:.2f},{:.2f}) v0=({:.2f},{:.2f},{:.2f}) a0=({:.2f},{:.2f},{:.2f}) "
                     "j=({:.1f},{:.1f},{:.1f}) t_v {:.2f}{}",
                     now, planner::to_string(res.status), state->p.x(), state->p.y(), state->p.z(),
                     res.v_des.x(), res.v_des.y(), res.v_des.z(), res.waypoint.x(), res.waypoint.y(),
                     res.waypoint.z(), res.obstacles_considered, res.obstacles_dropped, res.t_dp,
                     res.primitive.t0, res.primitive.p0.x(), res.primitive.p0.y(), res.primitive.p0.z(),
                     res.primitive.v0.x(), res.primitive.v0.y(), res.primitive.v0.z(), res.primitive.a0.x(),
                     res.primitive.a0.y(), res.primitive.a0.z(), res.primitive.jerk.x(),
                     res.primitive.jerk.y(), res.primitive.jerk.z(), res.primitive.t_v,
                     res.fallback_used ? " (fallback)" : "");
      }
      convert::to_msg(res.primitive, out);
      out.header().seq(seq++);
      for (int i = 0; i < 3; ++i) {
        out.v_des()[i] = res.v_des[i];
        out.waypoint()[i] = res.waypoint[i];
      }
      out.t_gap(obstacles_t_gap);
      out.t_pl(res.t_pl);
      out.t_ct(res.t_ct);
      out.t_pm(res.t_pm);
      out.t_dp(res.t_dp);
      out.planner_time(res.step_time_s);
      out.solver_time(res.solver_time_s);
      out.safe(res.safe);
      out.status(status_code(res.status));
      out.obstacles_considered(static_cast<std::uint32_t>(res.obstacles_considered));
      out.obstacles_dropped(static_cast<std::uint32_t>(res.obstacles_dropped));
      out.lag_iterations(static_cast<std::uint32_t>(res.lag_iterations));
      out.solver_fallback(res.fallback_used);
      convert::to_msg(state->stamp, out.state_stamp());
      convert::to_msg(obstacles.stamp, out.obstacles_stamp());
      convert::to_msg(ctx.clock().now_s(), out.publish_stamp());
      traj_w.write(out);
    };

    Reader<msg::VehicleStatePubSubType> state_r(
        ctx.participant(), "dynavoid/vehicle_state", Qos::kState,
        [&](const msg::VehicleState& m, const auto&) {
          if (session.on_state(convert::from_msg(m)) == planner::InputStatus::kInvalid)
            DYNAVOID_WARN_THROTTLED(ctx.throttle(), "badstate", "non-finite vehicle state skipped");
          report_counters();
        });
    Reader<msg::ObstacleArrayPubSubType> obstacles_r(
        ctx.participant(), "dynavoid/obstacles", Qos::kCommand,
        [&](const msg::ObstacleArray& m, const auto&) {
          ObstacleSet s;
          if (!convert::from_msg(m, s)) {
            ctx.diag().count("invalid_obstacles");
            DYNAVOID_WARN_THROTTLED(ctx.throttle(), "badobs", "malformed obstacle array skipped");
            return;
          }
          if (session.on_obstacles(std::move(s)) != planner::InputStatus::kAccepted) {
            report_counters();
            return;
          }
          obstacles_t_gap = m.t_gap();
          plan();  // at every new obstacle set
        });
    Reader<msg::GoalPubSubType> goal_r(
        ctx.participant(), "dynavoid/goal", Qos::kLatched, [&](const msg::Goal& g, const auto&) {
          if (g.waypoints().size() % 3 != 0 || g.waypoints().empty()) {
            ctx.diag().count("invalid_goal");
            spdlog::warn("goal with {} coordinates ignored (need 3 per waypoint)", g.waypoints().size());
            return;
          }
          std::vector<Eigen::Vector3d> w;
          for (std::size_t i = 0; i < g.waypoints().size(); i += 3)
            w.emplace_back(g.waypoints()[i], g.waypoints()[i + 1], g.waypoints()[i + 2]);
          const int repeat = std::max<int>(1, static_cast<int>(g.repeat()));
          const double tol = g.tolerance() > 0 ? g.tolerance() : params.mission_tolerance;
          session.set_mission(w, repeat, tol);
          log_mission(w.size(), repeat, tol);
        });
    ctx.loop().add(state_r);
    ctx.loop().add(obstacles_r);
    ctx.loop().add(goal_r);
    const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(1.0 / params.rate_hz));
    ctx.loop().every(period, [&] {
      if (session.due(ctx.clock().now_s())) plan();
    });
    return ctx.run();
  });
}
