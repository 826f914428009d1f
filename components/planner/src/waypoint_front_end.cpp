#include "dynavoid/planner/waypoint_front_end.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dynavoid::planner {

namespace {
double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}
}  // namespace

bool WaypointFrontEnd::segment_hits_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d d = b - a;
  double t0 = 0, t1 = 1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    double ta = (lo[i] - a[i]) / d[i], tb = (hi[i] - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

bool WaypointFrontEnd::segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    std::span<const PlannerObstacle> obstacles,
                                    double inflate) const {
  const Eigen::Vector3d e = Eigen::Vector3d::Constant(inflate);
  for (const PlannerObstacle& o : obstacles) {
    if (o.dynamic) continue;
    const Eigen::Vector3d lo = o.box_min - e, hi = o.box_max + e;
    if ((a.array() > lo.array()).all() && (a.array() < hi.array()).all()) continue;
    if (segment_hits_box(a, b, lo, hi)) return false;
  }
  return true;
}

WaypointResult WaypointFrontEnd::compute(const Eigen::Vector3d& p_hat, const Eigen::Vector3d& goal,
                                         std::span<const PlannerObstacle> obstacles) {
  WaypointResult res;
  res.waypoint = goal;
  const Eigen::Vector3d to_goal = goal - p_hat;
  const double d_goal = to_goal.norm();
  if (!params_.frontend.enabled || d_goal < 1e-6) return res;
  const Eigen::Vector3d g = to_goal / d_goal;
  const double L = std::min(params_.frontend.lookahead_m, d_goal);
  const double inflate = params_.r_safe() + params_.frontend.margin_m;

  ++res.directions_tested;
  if (segment_free(p_hat, p_hat + L * g, obstacles, inflate)) {
    prev_dir_ = g;
    has_prev_ = true;
    return res;
  }
  res.direct = false;

  const double deg = M_PI / 180.0;
  const double yaw_g = std::atan2(g.y(), g.x());
  const double pitch_g = std::asin(std::clamp(g.z(), -1.0, 1.0));
  const int ny = static_cast<int>(params_.frontend.max_yaw_deg / params_.frontend.yaw_step_deg);
  const int np = static_cast<int>(params_.frontend.max_pitch_deg / params_.frontend.pitch_step_deg);
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_dir = g;
  bool found = false;
  for (int ip = -np; ip <= np; ++ip) {
    const double pitch = pitch_g + ip * params_.frontend.pitch_step_deg * deg;
    if (std::abs(pitch) > 85 * deg) continue;
    for (int iy = -ny; iy <= ny; ++iy) {
      if (ip == 0 && iy == 0) continue;
      const double yaw = yaw_g + iy * params_.frontend.yaw_step_deg * deg;
      const Eigen::Vector3d d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                              std::sin(pitch));
      double cost = params_.frontend.w_goal * angle_between(d, g);
      if (has_prev_) cost += params_.frontend.w_prev * angle_between(d, prev_dir_);
      if (cost >= best_cost) continue;
      const Eigen::Vector3d end = p_hat + L * d;
      if (end.z() < params_.z_min) continue;
      ++res.directions_tested;
      if (!segment_free(p_hat, end, obstacles, inflate)) continue;
      best_cost = cost;
      best_dir = d;
      found = true;
    }
  }
  res.found = found;
  if (found) {
    res.waypoint = p_hat + L * best_dir;
    prev_dir_ = best_dir;
    has_prev_ = true;
  }
  return res;
}

}  // namespace dynavoid::planner
