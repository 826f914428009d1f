// dynavoid-planner: forbidden pyramids, lag compensation and the jerk-limited
// motion primitive (paper section 4), between dynavoid/obstacles +
// dynavoid/vehicle_state + dynavoid/goal and dynavoid/trajectory. The method is
// components/planner (no DDS); this node keeps the mission (waypoints in order,
// repeated) and publishes a primitive at every new obstacle set and at least at
// `rate_hz` from state updates.
#include <cmath>
#include <unordered_map>

#include "Goal.h"
#include "GoalPubSubTypes.h"
#include "MotionPrimitive.h"
#include "MotionPrimitivePubSubTypes.h"
#include "ObstacleArray.h"
#include "ObstacleArrayPubSubTypes.h"
#include "VehicleState.h"
#include "VehicleStatePubSubTypes.h"
#include "dynavoid/common/convert.hpp"
#include "dynavoid/planner/planner.hpp"
#include "dynavoid/runtime/node.hpp"

using namespace dynavoid;
using namespace dynavoid::runtime;

namespace {

struct PlannerNodeParams {
  planner::PlannerParams core;
  double rate_hz = 50;                          ///< minimum publish rate from state updates
  std::vector<std::array<double, 3>> mission;   ///< used until a dynavoid/goal arrives
  int mission_repeat = 1;
  double mission_tolerance = 0.3;               ///< m
  double status_log_period_s = 1.0;             ///< s between status lines in the log; 0 = every step
  /// Re-plan from the previous primitive's state at the state stamp (the reference
  /// the flight controller is tracking) instead of the measured state, while the
  /// two agree within the limits below. Re-planning from the measured state every
  /// 20-30 ms makes each new primitive start where the vehicle already is, so the
  /// controller's feedback terms vanish and only the acceleration feed-forward
  /// moves it: decelerations then lag by seconds.
  bool replan_from_reference = true;
  double reference_max_position_error = 0.5;    ///< m, beyond: restart from the measured state
  double reference_max_velocity_error = 1.0;    ///< m/s, beyond: restart from the measured state
  /// A tracked dynamic obstacle republished with exactly the same state in a newer set
  /// is a held memory (e.g. out of the FOV), not a new measurement: move it on at its
  /// velocity from the stamp of the set that first carried that state (eq. 10
  /// prediction from the measurement time instead of the set time).
  bool extrapolate_held_obstacles = true;
};

void read_node(ParamReader& r, PlannerNodeParams& p) {
  planner::read(r, p.core);
  r.get("rate_hz", p.rate_hz);
  r.get("status_log_period_s", p.status_log_period_s);
  r.get("replan_from_reference", p.replan_from_reference);
  r.get("reference_max_position_error", p.reference_max_position_error);
  r.get("reference_max_velocity_error", p.reference_max_velocity_error);
  r.get("extrapolate_held_obstacles", p.extrapolate_held_obstacles);
  auto m = r.child("mission");
  m.get("waypoints", p.mission);
  m.get("repeat", p.mission_repeat);
  m.get("tolerance", p.mission_tolerance);
  m.finish();
}

Validation validate_node(const PlannerNodeParams& p) {
  if (auto v = p.core.validate()) return v;
  return first_invalid({require_positive("rate_hz", p.rate_hz),
                        require_positive("reference_max_position_error", p.reference_max_position_error),
                        require_positive("reference_max_velocity_error", p.reference_max_velocity_error),
                        require_positive("mission.tolerance", p.mission_tolerance),
                        p.mission_repeat < 1 ? Validation(Invalid{"mission.repeat", "must be >= 1"})
                                             : std::nullopt});
}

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
    const auto params = load_params<PlannerNodeParams>(o, read_node, validate_node);
    planner::Planner planner(params.core);
    spdlog::info("mode {}, v_max {} m/s, a_max {} m/s^2, j_max {} m/s^3", params.core.mode,
                 params.core.v_max, params.core.a_max, params.core.j_max);

    // Mission state.
    std::vector<Eigen::Vector3d> waypoints;
    double tolerance = params.mission_tolerance;
    std::size_t current = 0;
    auto set_mission = [&](const std::vector<Eigen::Vector3d>& w, int repeat, double tol) {
      waypoints.clear();
      for (int r = 0; r < repeat; ++r) waypoints.insert(waypoints.end(), w.begin(), w.end());
      tolerance = tol;
      current = 0;
      planner.reset();
      spdlog::info("mission: {} waypoints (x{}), tolerance {} m", w.size(), repeat, tol);
    };
    {
      std::vector<Eigen::Vector3d> w;
      for (const auto& a : params.mission) w.emplace_back(a[0], a[1], a[2]);
      if (!w.empty()) set_mission(w, params.mission_repeat, params.mission_tolerance);
    }

    std::optional<VehicleState> state;
    ObstacleSet obstacles;
    bool have_obstacles = false;
    double obstacles_t_gap = std::nan("");
    double last_publish = -1;
    double t_pl = 0;
    double last_status_log = -1e9;
    MotionPrimitive reference;
    bool have_reference = false;
    const double status_log_period = params.status_log_period_s;
    std::uint32_t seq = 0;
    msg::MotionPrimitive out;
    struct HeldTrack {
      Eigen::Vector3d position, velocity, aabb_min;
      double since = 0;  ///< stamp of the first set that carried this state
    };
    std::unordered_map<std::uint32_t, HeldTrack> held;
    // Held (repeated) states are moved on at their velocity from their first stamp.
    auto extrapolate_held = [&](ObstacleSet& s) {
      std::unordered_map<std::uint32_t, HeldTrack> next;
      for (Obstacle& o : s.obstacles) {
        if (o.id == 0 || o.cls != ObstacleClass::kDynamic || o.velocity.squaredNorm() == 0) continue;
        auto it = held.find(o.id);
        HeldTrack t{o.position, o.velocity, o.aabb_min, s.stamp};
        if (it != held.end() && it->second.position == o.position &&
            it->second.velocity == o.velocity && it->second.aabb_min == o.aabb_min) {
          t.since = it->second.since;
          const Eigen::Vector3d d = o.velocity * std::max(0.0, s.stamp - t.since);
          o.position += d;
          o.aabb_min += d;
          o.aabb_max += d;
          o.track_point += d;
          ctx.diag().count("held_obstacles_extrapolated");
        }
        next.emplace(o.id, t);
      }
      held.swap(next);
    };

    Writer<msg::MotionPrimitivePubSubType> traj_w(ctx.participant(), "dynavoid/trajectory", Qos::kCommand);

    auto plan = [&] {
      if (!state || waypoints.empty() || !have_obstacles) return;
      const double now = ctx.clock().now_s();
      // Advance the mission on the estimated position (the sim judges it on the truth).
      while (current + 1 < waypoints.size() && (state->p - waypoints[current]).norm() <= tolerance) {
        ++current;
        ctx.diag().count("waypoints_reached");
        spdlog::info("waypoint reached; next {}/{}: ({:.1f}, {:.1f}, {:.1f})", current + 1,
                     waypoints.size(), waypoints[current].x(), waypoints[current].y(),
                     waypoints[current].z());
      }
      // Re-plan from the reference when it agrees with the measured state: the core
      // samples it at the new primitive's t0 (jerk included); the measured state is
      // used for the checks (goal, staleness) and the heading.
      bool use_reference = false;
      if (params.replan_from_reference && have_reference) {
        const KinematicState ref = sample(reference, state->stamp);
        if ((ref.p - state->p).norm() <= params.reference_max_position_error &&
            (ref.v - state->v).norm() <= params.reference_max_velocity_error) {
          use_reference = true;
        } else {
          ctx.diag().count("reference_resets");
        }
      }
      const auto res = planner.step(*state, obstacles, waypoints[current], now, t_pl,
                                    use_reference ? &reference : nullptr);
      reference = res.primitive;
      have_reference = true;
      t_pl = res.step_time_s;
      ctx.diag().record_ms("step", 1e3 * res.step_time_s);
      ctx.diag().record_ms("t_opt", 1e3 * res.solver_time_s);
      if (res.fallback_used) ctx.diag().count("solver_fallbacks");
      if (!res.safe) ctx.diag().count("unsafe_steps");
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
      traj_w.write(out);
      last_publish = now;
    };

    Reader<msg::VehicleStatePubSubType> state_r(
        ctx.participant(), "dynavoid/vehicle_state", Qos::kState,
        [&](const msg::VehicleState& m, const auto&) {
          VehicleState s = convert::from_msg(m);
          if (!s.p.allFinite() || !s.v.allFinite()) {
            ctx.diag().count("invalid_state");
            DYNAVOID_WARN_THROTTLED(ctx.throttle(), "badstate", "non-finite vehicle state skipped");
            return;
          }
          if (state && s.stamp < state->stamp) {
            ctx.diag().count("out_of_order_state");
            return;
          }
          state = s;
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
          if (have_obstacles && s.stamp < obstacles.stamp) {
            ctx.diag().count("out_of_order_obstacles");
            return;
          }
          if (params.extrapolate_held_obstacles) extrapolate_held(s);
          obstacles = std::move(s);
          obstacles_t_gap = m.t_gap();
          have_obstacles = true;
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
          set_mission(w, std::max<int>(1, static_cast<int>(g.repeat())),
                      g.tolerance() > 0 ? g.tolerance() : params.mission_tolerance);
        });
    ctx.loop().add(state_r);
    ctx.loop().add(obstacles_r);
    ctx.loop().add(goal_r);
    const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(1.0 / params.rate_hz));
    ctx.loop().every(period, [&] {
      if (ctx.clock().now_s() - last_publish >= 0.9 / params.rate_hz) plan();
    });
    return ctx.run();
  });
}
