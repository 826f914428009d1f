// Could the vehicle still have got out of the way? A diagnostic of planner_sim_loop's
// collision trace: given the vehicle's true kinematic state at some moment and one
// obstacle's true future (the sim's world is a function of time), it flies a family of
// jerk-limited escape manoeuvres within the planner's own limits and says whether any of
// them keeps the vehicle's sphere clear of that obstacle to the end of the horizon.
//
// The family: the acceleration goes in a straight line from its current value a0 to a
// target A at the jerk limit, then stays at A, with A = m a_max u for u over a set of
// directions on the sphere (Fibonacci points, plus straight back against the velocity)
// and m in {1, 1/2}, and A = 0 (coasting); the speed is capped at v_max and the
// altitude kept at or above z_min (an escape that would go lower stops descending).
// Only the one obstacle counts, not the others: "no escape" is a floor (no planner with
// these limits could have avoided it from that state), "an escape exists" an
// optimistic upper bound.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "dynavoid/sim/geometry.hpp"
#include "dynavoid/sim/world.hpp"

namespace dynavoid::diag {

struct EscapeLimits {
  double a_max = 6.0;   ///< m/s^2 (planner.a_max)
  double j_max = 14.0;  ///< m/s^3 (planner.j_max)
  double v_max = 4.0;   ///< m/s (planner.v_max)
  double z_min = 0.6;   ///< m (planner.z_min)
  int directions = 96;  ///< Fibonacci directions of the target acceleration
  double dt = 0.005;    ///< s, integration step
};

/// One obstacle's parts on a time grid t0, t0 + dt, ... (from the sim's World).
struct ObstaclePath {
  double t0 = 0, dt = 0.01;
  std::vector<std::vector<sim::Part>> parts;  ///< parts[k]: the parts at t0 + k dt
  double t_end() const { return t0 + dt * (parts.empty() ? 0.0 : static_cast<double>(parts.size() - 1)); }
  /// The parts at the grid time nearest t (clamped to the grid).
  const std::vector<sim::Part>& at(double t) const;
};

/// Samples obstacle `id` (1-based, World::obstacles() order) of `world` from t0 to t1.
/// The world is moved (World::update) and left at t1.
ObstaclePath sample_obstacle_path(sim::World& world, std::uint32_t id, double t0, double t1, double dt = 0.01);

struct Kinematics {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
};

/// True when some manoeuvre of the family, started at t_start from s, keeps the sphere
/// of `radius` clear (signed distance > radius) of every part of the path from t_start
/// to path.t_end(). best_clearance (optional) gets the largest minimum clearance found.
bool escape_exists(const Kinematics& s, double t_start, const ObstaclePath& path, double radius,
                   const EscapeLimits& lim, double* best_clearance = nullptr);

}  // namespace dynavoid::diag
