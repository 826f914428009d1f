#include "dynavoid/planner/params.hpp"

#include <cmath>

namespace dynavoid::planner {

using runtime::first_invalid;
using runtime::Invalid;
using runtime::require_non_negative;
using runtime::require_positive;
using runtime::require_range;
using runtime::Validation;

Validation PlannerParams::validate() const {
  if (mode != "dynamic" && mode != "static")
    return Invalid{"mode", "must be \"dynamic\" or \"static\" (got \"" + mode + "\")"};
  if (auto v = first_invalid({
          require_positive("v_max", v_max),
          require_positive("a_max", a_max),
          require_positive("j_max", j_max),
          require_non_negative("eta1", eta1),
          require_non_negative("eta2", eta2),
          require_range("K", K, 1.0, 20.0),
          require_positive("epsilon", epsilon),
          require_non_negative("r_uav", r_uav),
          require_range("t_ct", t_ct, 0.0, 1.0),
          require_range("t_pl_fixed_s", t_pl_fixed_s, -1.0, 1.0),
          require_range("max_lag_iterations", max_lag_iterations, 0, 100),
          require_positive("collision_horizon_s", collision_horizon_s),
          require_positive("obstacle_range_m", obstacle_range_m),
          require_positive("obstacles_timeout_s", obstacles_timeout_s),
          require_positive("state_timeout_s", state_timeout_s),
          require_positive("goal_tolerance", goal_tolerance),
          require_non_negative("approach_decel", approach_decel),
          require_positive("escape_speed", escape_speed),
          require_range("transition_check_dt", transition_check_dt, 1e-3, 1.0),
          require_range("transition_check_max", transition_check_max, 1, 100000),
          require_range("evasive_horizon_s", evasive_horizon_s, 0.05, 10.0),
          require_range("evasive_clearance_m", evasive_clearance_m, 0.0, 5.0),
          require_range("evasive_dt", evasive_dt, 1e-3, 1.0),
          require_positive("yaw_min_speed", yaw_min_speed),
          require_non_negative("view_half_angle_deg", view_half_angle_deg),
          require_non_negative("blind_speed", blind_speed),
          require_range("look_deg", look_deg, 0.0, 180.0),
          require_positive("look_rate", look_rate),
          require_non_negative("look_min_blind_s", look_min_blind_s),
          require_range("previous_choice_weight", previous_choice_weight, 0.0, 10.0),
          require_range("vertical_cost_weight", vertical_cost_weight, 0.1, 10.0),
          require_non_negative("dynamic_margin_m", dynamic_margin_m),
          require_range("velocity_margin_sigmas", velocity_margin_sigmas, 0.0, 10.0),
          require_range("velocity_margin_max", velocity_margin_max, 0.0, 10.0),
          require_non_negative("yaw_scan_deg", yaw_scan_deg),
          require_positive("yaw_scan_period_s", yaw_scan_period_s),
      }))
    return v;
  if (eta1 == 0 && eta2 == 0) return Invalid{"eta1", "eta1 and eta2 cannot both be 0"};
  if (escape_speed > v_max) return Invalid{"escape_speed", "must be <= v_max"};
  if (escape_faces < 1 || escape_faces > 4) return Invalid{"escape_faces", "must be 1-4"};
  if (!std::isfinite(z_min)) return Invalid{"z_min", "must be finite"};
  if (!(z_max > z_min)) return Invalid{"z_max", "must be > z_min"};
  if (!(current_velocity_weight >= 0 && current_velocity_weight <= 1))
    return Invalid{"current_velocity_weight", "must be in [0, 1]"};
  if (auto v = first_invalid({
          require_range("solver.max_evaluations", solver.max_evaluations, 1, 100000),
          require_positive("solver.max_time_s", solver.max_time_s),
          require_range("solver.xtol_rel", solver.xtol_rel, 1e-12, 0.5),
          require_positive("solver.t_v_min", solver.t_v_min),
          require_positive("solver.t_v_max", solver.t_v_max),
          require_range("solver.speed_margin", solver.speed_margin, 0.0, 1.0),
          require_non_negative("solver.settle_dv", solver.settle_dv),
      }))
    return v;
  if (solver.t_v_max <= solver.t_v_min)
    return Invalid{"solver.t_v_max", "must be > solver.t_v_min"};
  if (auto v = first_invalid({
          require_positive("frontend.lookahead_m", frontend.lookahead_m),
          require_range("frontend.yaw_step_deg", frontend.yaw_step_deg, 1.0, 90.0),
          require_range("frontend.max_yaw_deg", frontend.max_yaw_deg, 0.0, 180.0),
          require_range("frontend.pitch_step_deg", frontend.pitch_step_deg, 1.0, 90.0),
          require_range("frontend.max_pitch_deg", frontend.max_pitch_deg, 0.0, 80.0),
          require_non_negative("frontend.margin_m", frontend.margin_m),
          require_non_negative("frontend.w_goal", frontend.w_goal),
          require_non_negative("frontend.w_prev", frontend.w_prev),
      }))
    return v;
  return std::nullopt;
}

void read(runtime::ParamReader& r, PlannerParams& p) {
  r.get("mode", p.mode);
  r.get("v_max", p.v_max);
  r.get("a_max", p.a_max);
  r.get("j_max", p.j_max);
  r.get("eta1", p.eta1);
  r.get("eta2", p.eta2);
  r.get("K", p.K);
  r.get("epsilon", p.epsilon);
  r.get("r_uav", p.r_uav);
  r.get("t_ct", p.t_ct);
  r.get("t_pl_fixed_s", p.t_pl_fixed_s);
  r.get("max_lag_iterations", p.max_lag_iterations);
  r.get("collision_horizon_s", p.collision_horizon_s);
  r.get("obstacle_range_m", p.obstacle_range_m);
  r.get("obstacles_timeout_s", p.obstacles_timeout_s);
  r.get("state_timeout_s", p.state_timeout_s);
  r.get("goal_tolerance", p.goal_tolerance);
  r.get("approach_decel", p.approach_decel);
  r.get("escape_speed", p.escape_speed);
  r.get("escape_faces", p.escape_faces);
  r.get("band_desired_velocity", p.band_desired_velocity);
  r.get("z_min", p.z_min);
  r.get("second_level_proposals", p.second_level_proposals);
  r.get("transition_check", p.transition_check);
  r.get("transition_check_dt", p.transition_check_dt);
  r.get("transition_check_max", p.transition_check_max);
  r.get("evasive_check", p.evasive_check);
  r.get("evasive_when_avoiding", p.evasive_when_avoiding);
  r.get("evasive_when_no_safe", p.evasive_when_no_safe);
  r.get("evasive_horizon_s", p.evasive_horizon_s);
  r.get("evasive_clearance_m", p.evasive_clearance_m);
  r.get("evasive_dt", p.evasive_dt);
  r.get("z_max", p.z_max);
  r.get("proposals_from_current", p.proposals_from_current);
  r.get("current_velocity_weight", p.current_velocity_weight);
  r.get("previous_choice_weight", p.previous_choice_weight);
  r.get("vertical_cost_weight", p.vertical_cost_weight);
  r.get("escape_hold_yaw", p.escape_hold_yaw);
  r.get("yaw_min_speed", p.yaw_min_speed);
  r.get("view_half_angle_deg", p.view_half_angle_deg);
  r.get("blind_speed", p.blind_speed);
  r.get("look_deg", p.look_deg);
  r.get("look_rate", p.look_rate);
  r.get("look_min_blind_s", p.look_min_blind_s);
  r.get("dynamic_margin_m", p.dynamic_margin_m);
  r.get("velocity_margin_sigmas", p.velocity_margin_sigmas);
  r.get("velocity_margin_max", p.velocity_margin_max);
  r.get("unknown_velocity_margin", p.unknown_velocity_margin);
  r.get("yaw_scan_deg", p.yaw_scan_deg);
  r.get("yaw_scan_period_s", p.yaw_scan_period_s);
  r.get("unknown_with_velocity_dynamic", p.unknown_with_velocity_dynamic);

  runtime::ParamReader s = r.child("solver");
  s.get("max_evaluations", p.solver.max_evaluations);
  s.get("max_time_s", p.solver.max_time_s);
  s.get("xtol_rel", p.solver.xtol_rel);
  s.get("t_v_min", p.solver.t_v_min);
  s.get("t_v_max", p.solver.t_v_max);
  s.get("speed_margin", p.solver.speed_margin);
  s.get("settle_dv", p.solver.settle_dv);
  s.get("settle_adaptive", p.solver.settle_adaptive);
  s.get("settle_segment", p.solver.settle_segment);
  s.finish();

  runtime::ParamReader f = r.child("frontend");
  f.get("enabled", p.frontend.enabled);
  f.get("lookahead_m", p.frontend.lookahead_m);
  f.get("yaw_step_deg", p.frontend.yaw_step_deg);
  f.get("max_yaw_deg", p.frontend.max_yaw_deg);
  f.get("pitch_step_deg", p.frontend.pitch_step_deg);
  f.get("max_pitch_deg", p.frontend.max_pitch_deg);
  f.get("margin_m", p.frontend.margin_m);
  f.get("w_goal", p.frontend.w_goal);
  f.get("w_prev", p.frontend.w_prev);
  f.finish();
}

}  // namespace dynavoid::planner
