#include "dynavoid/planner/session.hpp"

#include <algorithm>
#include <utility>

namespace dynavoid::planner {

runtime::Validation SessionParams::validate() const {
  using namespace runtime;
  if (auto v = core.validate()) return v;
  return first_invalid({require_positive("rate_hz", rate_hz),
                        require_positive("reference_max_position_error", reference_max_position_error),
                        require_positive("reference_max_velocity_error", reference_max_velocity_error),
                        require_positive("mission.tolerance", mission_tolerance),
                        require_non_negative("status_log_period_s", status_log_period_s),
                        require_non_negative("obstacle_memory_s", obstacle_memory_s),
                        require_non_negative("waypoint_margin_m", waypoint_margin_m),
                        mission_repeat < 1 ? Validation(Invalid{"mission.repeat", "must be >= 1"})
                                           : std::nullopt});
}

void read(runtime::ParamReader& r, SessionParams& p) {
  read(r, p.core);
  r.get("rate_hz", p.rate_hz);
  r.get("status_log_period_s", p.status_log_period_s);
  r.get("replan_from_reference", p.replan_from_reference);
  r.get("reference_max_position_error", p.reference_max_position_error);
  r.get("reference_max_velocity_error", p.reference_max_velocity_error);
  r.get("extrapolate_held_obstacles", p.extrapolate_held_obstacles);
  r.get("obstacle_memory_s", p.obstacle_memory_s);
  r.get("waypoint_margin_m", p.waypoint_margin_m);
  auto m = r.child("mission");
  m.get("waypoints", p.mission);
  m.get("repeat", p.mission_repeat);
  m.get("tolerance", p.mission_tolerance);
  m.finish();
}

Session::Session(const SessionParams& params)
    : params_(params), planner_(params_.core) {
  use_tolerance(params_.mission_tolerance);
  if (params_.core.t_pl_fixed_s >= 0) t_pl_ = params_.core.t_pl_fixed_s;
  std::vector<Eigen::Vector3d> w;
  for (const auto& a : params_.mission) w.emplace_back(a[0], a[1], a[2]);
  if (!w.empty()) set_mission(w, params_.mission_repeat, params_.mission_tolerance);
}

void Session::set_mission(const std::vector<Eigen::Vector3d>& w, int repeat, double tol) {
  waypoints_.clear();
  for (int r = 0; r < std::max(1, repeat); ++r) waypoints_.insert(waypoints_.end(), w.begin(), w.end());
  use_tolerance(tol > 0 ? tol : params_.mission_tolerance);
  current_ = 0;
  planner_.reset();
}

// The estimate must come waypoint_margin_m (at most half the tolerance) closer than the
// mission tolerance, which is judged on the true position; the hover at the last
// waypoint too.
void Session::use_tolerance(double tol) {
  tolerance_ = tol - std::min(params_.waypoint_margin_m, 0.5 * tol);
  planner_.set_goal_tolerance(std::min(params_.core.goal_tolerance, tolerance_));
}

InputStatus Session::on_state(const VehicleState& s) {
  if (!s.p.allFinite() || !s.v.allFinite() || !std::isfinite(s.stamp)) {
    ++counters_.invalid_state;
    return InputStatus::kInvalid;
  }
  if (state_ && s.stamp < state_->stamp) {
    ++counters_.out_of_order_state;
    return InputStatus::kOutOfOrder;
  }
  state_ = s;
  return InputStatus::kAccepted;
}

InputStatus Session::on_obstacles(ObstacleSet s) {
  if (!std::isfinite(s.stamp)) {
    ++counters_.invalid_obstacles;
    return InputStatus::kInvalid;
  }
  if (have_obstacles_ && s.stamp < obstacles_.stamp) {
    ++counters_.out_of_order_obstacles;
    return InputStatus::kOutOfOrder;
  }
  if (params_.extrapolate_held_obstacles) extrapolate_held(s);
  if (params_.obstacle_memory_s > 0) add_remembered(s);
  obstacles_ = std::move(s);
  have_obstacles_ = true;
  return InputStatus::kAccepted;
}

// Held (repeated) states are moved on at their velocity from their first stamp.
void Session::extrapolate_held(ObstacleSet& s) {
  held_next_.clear();
  for (Obstacle& o : s.obstacles) {
    if (o.id == 0 || o.cls != ObstacleClass::kDynamic || o.velocity.squaredNorm() == 0) continue;
    HeldTrack t{o.position, o.velocity, o.aabb_min, s.stamp};
    const auto it = held_.find(o.id);
    if (it != held_.end() && it->second.position == o.position && it->second.velocity == o.velocity &&
        it->second.aabb_min == o.aabb_min) {
      t.since = it->second.since;
      const Eigen::Vector3d d = o.velocity * std::max(0.0, s.stamp - t.since);
      o.position += d;
      o.aabb_min += d;
      o.aabb_max += d;
      o.track_point += d;
      ++counters_.held_obstacles_extrapolated;
    }
    held_next_.emplace(o.id, t);
  }
  held_.swap(held_next_);
}

// Dynamic obstacles missing from s but seen within obstacle_memory_s are appended,
// moved on at their last velocity; the ones present refresh the memory.
void Session::add_remembered(ObstacleSet& s) {
  const std::size_t n_in = s.obstacles.size();
  for (std::size_t i = 0; i < n_in; ++i) {
    const Obstacle& o = s.obstacles[i];
    if (o.id != 0 && o.cls == ObstacleClass::kDynamic) memory_[o.id] = {o, s.stamp};
  }
  for (auto it = memory_.begin(); it != memory_.end();) {
    const double age = s.stamp - it->second.stamp;
    if (age > params_.obstacle_memory_s) {
      it = memory_.erase(it);
      continue;
    }
    if (age > 0) {
      Obstacle o = it->second.last;
      const Eigen::Vector3d d = o.velocity * age;
      o.position += d;
      o.aabb_min += d;
      o.aabb_max += d;
      o.track_point += d;
      s.obstacles.push_back(o);
      ++counters_.remembered_obstacles;
    }
    ++it;
  }
}

std::optional<SessionStep> Session::plan(TimeS now) {
  if (!ready()) return std::nullopt;
  SessionStep out;
  // Advance the mission on the estimated position (the sim judges it on the truth).
  while (current_ + 1 < waypoints_.size() && (state_->p - waypoints_[current_]).norm() <= tolerance_) {
    ++current_;
    ++out.waypoints_reached;
    ++counters_.waypoints_reached;
  }
  // Re-plan from the reference when it agrees with the measured state: the core
  // samples it at the new primitive's t0 (jerk included); the measured state is
  // used for the checks (goal, staleness) and the heading.
  bool use_reference = false;
  if (params_.replan_from_reference && have_reference_) {
    const KinematicState ref = sample(reference_, state_->stamp);
    if ((ref.p - state_->p).norm() <= params_.reference_max_position_error &&
        (ref.v - state_->v).norm() <= params_.reference_max_velocity_error) {
      use_reference = true;
    } else {
      out.reference_reset = true;
      ++counters_.reference_resets;
    }
  }
  out.result = planner_.step(*state_, obstacles_, waypoints_[current_], now, t_pl_,
                             use_reference ? &reference_ : nullptr);
  reference_ = out.result.primitive;
  have_reference_ = true;
  // t_pl of the next step (eq. 9): this step's time, or the configured constant.
  t_pl_ = params_.core.t_pl_fixed_s >= 0 ? params_.core.t_pl_fixed_s : out.result.step_time_s;
  last_step_ = now;
  out.current_waypoint = current_;
  return out;
}

}  // namespace dynavoid::planner
