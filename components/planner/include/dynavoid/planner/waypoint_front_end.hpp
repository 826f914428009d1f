// Waypoint front-end for static clutter: a small heuristic angular search (in the
// spirit of the paper's HAS, ref. [chen2020computationally]) over the static
// obstacles' AABBs, so that the velocity planner does not dead-end behind a wall.
//
// If the segment p̂_n -> goal (clipped to lookahead_m) is free of every static box
// inflated by r_safe + margin_m, w_p = goal. Otherwise directions around the goal
// direction (yaw offsets in steps of yaw_step_deg up to max_yaw_deg, pitch offsets
// likewise) are scored by cost = w_goal * angle(d, goal dir) + w_prev * angle(d,
// previous chosen dir); the cheapest direction whose segment of length
// min(lookahead_m, |goal - p̂_n|) is free gives w_p = p̂_n + L d. Boxes that already
// contain p̂_n are ignored (the velocity planner's escape handles them). With no
// static obstacles w_p is the goal. No free direction: w_p = goal, found = false.
// Cost: O(directions x static obstacles) slab tests, no allocation.
#pragma once

#include <span>

#include <Eigen/Core>

#include "dynavoid/planner/params.hpp"
#include "dynavoid/planner/velocity_planner.hpp"

namespace dynavoid::planner {

struct WaypointResult {
  Eigen::Vector3d waypoint = Eigen::Vector3d::Zero();  ///< w_p, E, m
  bool direct = true;        ///< the straight segment to the goal is free
  bool found = true;         ///< a free direction was found (direct or searched)
  int directions_tested = 0; ///< segment tests performed
};

class WaypointFrontEnd {
 public:
  explicit WaypointFrontEnd(const PlannerParams& params) : params_(params) {}

  /// Uses only the obstacles with dynamic == false.
  WaypointResult compute(const Eigen::Vector3d& p_hat, const Eigen::Vector3d& goal,
                         std::span<const PlannerObstacle> obstacles);

  /// Forgets the previous direction (new mission leg).
  void reset() { has_prev_ = false; }

  /// True when segment a->b intersects the box [lo, hi] (slab method).
  static bool segment_hits_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

 private:
  bool segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    std::span<const PlannerObstacle> obstacles, double inflate) const;

  PlannerParams params_;
  Eigen::Vector3d prev_dir_ = Eigen::Vector3d::UnitX();
  bool has_prev_ = false;
};

}  // namespace dynavoid::planner
