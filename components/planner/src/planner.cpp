#include "dynavoid/planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "dynavoid/planner/kinematics.hpp"

namespace dynavoid::planner {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kFree: return "free";
    case PlanStatus::kAvoiding: return "avoiding";
    case PlanStatus::kDroppedObstacles: return "dropped_obstacles";
    case PlanStatus::kEscaping: return "escaping";
    case PlanStatus::kNoSafeVelocity: return "no_safe_velocity";
    case PlanStatus::kStale: return "stale";
    case PlanStatus::kGoalReached: return "goal_reached";
    case PlanStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

Planner::Planner(const PlannerParams& params)
    : params_(params),
      mode_(params.planner_mode()),
      velocity_(params),
      solver_(params),
      frontend_(params) {
  prepared_.reserve(256);
}

PlanResult Planner::step(const VehicleState& state, const ObstacleSet& obstacles,
                         const Eigen::Vector3d& goal, TimeS now) {
  const double t_pl = params_.t_pl_fixed_s >= 0 ? params_.t_pl_fixed_s : last_step_time_s_;
  return step(state, obstacles, goal, now, t_pl);
}

PlanResult Planner::step(const VehicleState& state, const ObstacleSet& obstacles,
                         const Eigen::Vector3d& goal, TimeS now, double t_pl) {
  return step(state, obstacles, goal, now, t_pl, nullptr);
}

PlanResult Planner::step(const VehicleState& state, const ObstacleSet& obstacles,
                         const Eigen::Vector3d& goal, TimeS now, double t_pl,
                         const MotionPrimitive* reference) {
  const auto t_begin = std::chrono::steady_clock::now();
  PlanResult r =
      step_impl(state, obstacles, goal, now, std::isfinite(t_pl) ? t_pl : 0.0, reference);
  r.step_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  last_step_time_s_ = r.step_time_s;
  ++counters_.steps;
  switch (r.status) {
    case PlanStatus::kStale: ++counters_.stale; break;
    case PlanStatus::kNoSafeVelocity: ++counters_.no_safe; break;
    case PlanStatus::kInvalidInput: ++counters_.invalid_state; break;
    case PlanStatus::kDroppedObstacles: ++counters_.dropped_steps; break;
    default: break;
  }
  if (!r.lag_converged) ++counters_.lag_not_converged;
  counters_.invalid_obstacles += static_cast<std::uint64_t>(r.obstacles_invalid);
  counters_.fallbacks = solver_.fallbacks();
  return r;
}

double Planner::yaw_for(const Eigen::Vector3d& v_des, const VehicleState& state) const {
  if (v_des.head<2>().norm() >= params_.yaw_min_speed) return std::atan2(v_des.y(), v_des.x());
  const Eigen::Vector3d fwd = state.q * Eigen::Vector3d::UnitX();
  return std::atan2(fwd.y(), fwd.x());  // hold the current heading
}

double Planner::yaw_scan_offset(TimeS t) const {
  if (params_.yaw_scan_deg <= 0) return 0.0;
  const double phase = t / params_.yaw_scan_period_s - std::floor(t / params_.yaw_scan_period_s);  // 0-1
  // 0 -> +A -> 0 -> -A -> 0 over one period.
  const double tri = phase < 0.25 ? 4 * phase : phase < 0.75 ? 2 - 4 * phase : 4 * phase - 4;
  return tri * params_.yaw_scan_deg * M_PI / 180.0;
}

PlanResult Planner::step_impl(const VehicleState& state, const ObstacleSet& obstacles,
                              const Eigen::Vector3d& goal, TimeS now, double t_pl,
                              const MotionPrimitive* reference) {
  PlanResult r;
  r.t_pl = t_pl;
  r.t_ct = params_.t_ct;
  r.t_pm = now - state.stamp;               // DESIGN 3
  r.t_dp = state.stamp - obstacles.stamp;   // DESIGN 3
  r.waypoint = goal;

  const bool state_ok = state.p.allFinite() && state.v.allFinite() && state.a.allFinite() &&
                        std::isfinite(state.stamp) && goal.allFinite();
  if (!state_ok) {
    r.status = PlanStatus::kInvalidInput;
    r.primitive.t0 = now;
    r.primitive.p0 = last_valid_p_;
    r.primitive.waypoint = last_valid_p_;
    r.primitive.yaw = std::numeric_limits<double>::quiet_NaN();
    r.p_hat = last_valid_p_;
    return r;
  }
  last_valid_p_ = state.p;

  // Eq. 9 (velocity propagated with the same constant-acceleration model).
  const double tau = r.t_pl + r.t_ct + std::max(0.0, r.t_pm);
  PrimitiveStart start;
  start.t0 = state.stamp + tau;
  start.p = compensate_position(state.p, state.v, state.a, tau);
  start.v = state.v + tau * state.a;
  start.a = state.a;
  if (reference) {
    const KinematicState ref = sample(*reference, start.t0);
    if (ref.p.allFinite() && ref.v.allFinite() && ref.a.allFinite()) {
      start.p = ref.p;
      start.v = ref.v;
      start.a = ref.a;
    }
  }
  r.p_hat = start.p;

  auto brake_to = [&](const Eigen::Vector3d& v_target, PlanStatus status) {
    Eigen::Vector3d v = v_target;
    if (v.norm() > params_.v_max) v *= params_.v_max / v.norm();
    // Hover at the goal: end with a settle-able acceleration (a_end_max), so that the
    // vehicle stops where the brake ends; stale / no-safe brakes keep a_max.
    PrimitiveSolution s = solver_.solve_min_time(start, v, status == PlanStatus::kGoalReached);
    r.primitive = s.primitive;
    r.primitive.waypoint = r.waypoint;
    r.primitive.yaw = yaw_for(Eigen::Vector3d::Zero(), state);
    r.solver_time_s = s.t_opt_s;
    r.v_des = v;
    r.status = status;
    last_v_des_ = v;
    last_v_des_t_ = now;
  };

  // Stale inputs: brake to hover.
  const double obs_age = now - obstacles.stamp;
  if (!(r.t_pm <= params_.state_timeout_s) || !(obs_age <= params_.obstacles_timeout_s) ||
      !std::isfinite(obstacles.stamp)) {
    brake_to(Eigen::Vector3d::Zero(), PlanStatus::kStale);
    r.safe = false;
    return r;
  }
  // Goal reached: hover at the goal.
  if ((state.p - goal).norm() <= params_.goal_tolerance) {
    brake_to(Eigen::Vector3d::Zero(), PlanStatus::kGoalReached);
    r.safe = true;
    return r;
  }

  // Obstacles: validity, eq. 10 prediction, range.
  const double tau_obs = tau + r.t_dp;  // t_pl + t_ct + t_pm + t_dp
  prepared_.clear();
  for (const Obstacle& o : obstacles.obstacles) {
    if (!o.aabb_min.allFinite() || !o.aabb_max.allFinite() || !o.velocity.allFinite() ||
        (o.aabb_max - o.aabb_min).minCoeff() < 0) {
      ++r.obstacles_invalid;
      continue;
    }
    PlannerObstacle po;
    po.id = o.id;
    const bool moving_unknown = params_.unknown_with_velocity_dynamic &&
                                o.cls == ObstacleClass::kUnknown && o.velocity.squaredNorm() > 0;
    po.dynamic = mode_ == PlannerMode::kDynamic &&
                 (o.cls == ObstacleClass::kDynamic || moving_unknown) && !o.from_static_map;
    po.velocity = po.dynamic ? o.velocity : Eigen::Vector3d::Zero();
    const Eigen::Vector3d shift = predict_obstacle(Eigen::Vector3d::Zero(), po.velocity, tau_obs);
    po.box_min = o.aabb_min + shift;
    po.box_max = o.aabb_max + shift;
    if (po.dynamic && params_.dynamic_margin_m > 0 && !o.covariance.isZero()) {
      // A perceived mover's position and velocity are estimates (it comes with a
      // covariance; the sim's oracle gives none): a wider box.
      const Eigen::Vector3d m(params_.dynamic_margin_m, params_.dynamic_margin_m, 0);
      po.box_min -= m;
      po.box_max += m;
    }
    // With unknown_velocity_margin, also an unknown obstacle not yet given a velocity.
    const bool unmeasured = params_.unknown_velocity_margin && mode_ == PlannerMode::kDynamic &&
                            o.cls == ObstacleClass::kUnknown && !o.from_static_map && !po.dynamic &&
                            !o.covariance.isZero();
    if ((po.dynamic || unmeasured) && params_.velocity_margin_sigmas > 0 && o.covariance.allFinite()) {
      // The filter's horizontal velocity uncertainty: the largest eigenvalue of [vx vy].
      const double a = o.covariance(3, 3), b = o.covariance(4, 4), c = o.covariance(3, 4);
      const double lambda = 0.5 * (a + b) + std::sqrt(0.25 * (a - b) * (a - b) + c * c);
      if (lambda > 0)
        po.velocity_margin =
            std::min(params_.velocity_margin_max, params_.velocity_margin_sigmas * std::sqrt(lambda));
    }
    const double dist = (start.p.cwiseMax(po.box_min).cwiseMin(po.box_max) - start.p).norm();
    if (dist > params_.obstacle_range_m) {
      ++r.obstacles_out_of_range;
      continue;
    }
    prepared_.push_back(po);
  }

  // Front-end waypoint.
  const WaypointResult wp = frontend_.compute(start.p, goal, prepared_);
  r.waypoint = wp.waypoint;
  r.waypoint_direct = wp.direct;

  // Velocity planning (Algorithm 2).
  VelocityPlanInput vin;
  vin.p_hat = start.p;
  vin.v_n = start.v;
  vin.a_n = start.a;
  vin.waypoint = wp.waypoint;
  vin.obstacles = prepared_;
  const double d_goal = (goal - start.p).norm();
  vin.speed = params_.v_max;
  if (params_.approach_decel > 0)
    vin.speed = std::min(params_.v_max, std::sqrt(2 * params_.approach_decel * d_goal));
  // Blind-motion cap: do not speed toward where the camera has not looked yet.
  bool blind = false;
  if (params_.blind_speed > 0 && params_.view_half_angle_deg > 0) {
    const Eigen::Vector3d fwd = state.q * Eigen::Vector3d::UnitX();
    const Eigen::Vector2d dir = (wp.waypoint - start.p).head<2>();
    if (fwd.head<2>().norm() > 1e-6 && dir.norm() > 1e-6) {
      const double c = fwd.head<2>().normalized().dot(dir.normalized());
      const double ang = std::acos(std::clamp(c, -1.0, 1.0));
      if (ang > params_.view_half_angle_deg * M_PI / 180.0) {
        blind = true;
        vin.speed = std::min(vin.speed, params_.blind_speed);
        if (blind_since_ < 0) {
          // The side the turn is commanded through: where the way lies as it begins
          // (the bridge may go the other way round when the way is nearly behind).
          blind_since_ = now;
          const Eigen::Vector2d f = fwd.head<2>().normalized(), d = dir.normalized();
          turn_sign_ = f.x() * d.y() - f.y() * d.x() >= 0 ? 1.0 : -1.0;
        }
      }
    }
    if (!blind && blind_since_ >= 0) {
      if (params_.look_deg > 0 && now - blind_since_ >= params_.look_min_blind_s) {
        look_start_ = now;
        look_sign_ = turn_sign_;
      }
      blind_since_ = -1;
    }
  }
  const double look_T = params_.look_deg > 0 ? 2 * params_.look_deg * M_PI / 180.0 / params_.look_rate : 0;
  const bool looking = !blind && now - look_start_ < look_T;
  if (looking) vin.speed = std::min(vin.speed, params_.blind_speed);
  vin.has_previous = now - last_v_des_t_ >= 0 && now - last_v_des_t_ <= params_.state_timeout_s;
  vin.v_previous = last_v_des_;
  const VelocityPlanResult vp = velocity_.plan(vin);
  r.v_des_prime = vp.v_des_prime;
  r.obstacles_considered = vp.considered;
  r.obstacles_dropped = vp.dropped;
  r.lag_iterations = vp.lag_iterations;
  r.lag_converged = vp.lag_converged;

  if (vp.status == VelocityStatus::kNoSafeVelocity) {
    // Brake toward zero relative velocity w.r.t. the nearest obstacle.
    // With evasive_when_no_safe, toward the target the evasive check put in its place (a
    // way clear of the boxes, else the least deep), when the brake's own way enters one.
    Eigen::Vector3d v_target = Eigen::Vector3d::Zero();
    if (!prepared_.empty()) v_target = prepared_[velocity_.index_of_rank(0)].velocity;
    if (vp.evaded) v_target = vp.v_des;
    brake_to(v_target, PlanStatus::kNoSafeVelocity);
    r.evaded = vp.evaded;
    r.safe = false;
    r.lag_converged = false;
    return r;
  }

  switch (vp.status) {
    case VelocityStatus::kFree: r.status = PlanStatus::kFree; break;
    case VelocityStatus::kAvoiding: r.status = PlanStatus::kAvoiding; break;
    case VelocityStatus::kDroppedObstacles: r.status = PlanStatus::kDroppedObstacles; break;
    case VelocityStatus::kEscaping: r.status = PlanStatus::kEscaping; break;
    default: break;
  }
  r.safe = vp.safe;
  r.v_des = vp.v_des;
  r.evaded = vp.evaded;
  last_v_des_ = vp.v_des;
  last_v_des_t_ = now;

  // Motion primitive (eq. 20).
  const PrimitiveSolution sol = solver_.solve(start, vp.v_des, wp.waypoint);
  r.primitive = sol.primitive;
  r.primitive.yaw = yaw_for(vp.v_des, state);
  if (vp.v_des.head<2>().norm() >= params_.yaw_min_speed)
    r.primitive.yaw = std::remainder(r.primitive.yaw + yaw_scan_offset(now), 2 * M_PI);
  if (vp.v_des_prime.head<2>().norm() > 1e-6) {
    const double toward = std::atan2(vp.v_des_prime.y(), vp.v_des_prime.x());
    if (blind && vp.v_des.head<2>().norm() < params_.yaw_min_speed)
      r.primitive.yaw = toward;  // keep turning toward the motion
    if (looking) {
      const double u = (now - look_start_) / look_T;  // 0 -> 1 -> 0 of look_deg
      const double amp = (u < 0.5 ? 2 * u : 2 - 2 * u) * params_.look_deg * M_PI / 180.0;
      r.primitive.yaw = std::remainder(toward + look_sign_ * amp, 2 * M_PI);
    }
  }
  if (vp.status == VelocityStatus::kEscaping && params_.escape_hold_yaw && !vp.inside_dynamic)
    r.primitive.yaw = yaw_for(Eigen::Vector3d::Zero(), state);  // face the box it backs off from
  r.solver_time_s = sol.t_opt_s;
  r.fallback_used = sol.fallback;
  r.solver_evaluations = sol.evaluations;
  return r;
}

}  // namespace dynavoid::planner
