// The planner core: one step = latency compensation (eq. 9, 10) + waypoint front-end +
// velocity planning (Algorithm 2) + motion primitive (eq. 20). Data in, data out, no DDS.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "dynavoid/common/types.hpp"
#include "dynavoid/planner/params.hpp"
#include "dynavoid/planner/primitive_solver.hpp"
#include "dynavoid/planner/velocity_planner.hpp"
#include "dynavoid/planner/waypoint_front_end.hpp"

namespace dynavoid::planner {

enum class PlanStatus : std::uint8_t {
  kFree,              ///< v'_des toward w_p was safe
  kAvoiding,          ///< a proposal from a forbidden pyramid was chosen
  kDroppedObstacles,  ///< ... after dropping the farthest obstacles
  kEscaping,          ///< inside an inflated box: pushing out
  kNoSafeVelocity,    ///< no feasible reachable velocity: braking toward the nearest
                      ///< threat's velocity (zero relative velocity) at full a_max, or
                      ///< (evasive_when_no_safe, `evaded`) toward the evasive check's target
  kStale,             ///< obstacles or state too old: braking to hover
  kGoalReached,       ///< within goal_tolerance: hover
  kInvalidInput,      ///< non-finite vehicle state: hold the last valid position
};
const char* to_string(PlanStatus s);

/// Summary of one step (Ceres-style): what was planned and whether it is usable.
struct PlanResult {
  MotionPrimitive primitive;      ///< to publish on dynavoid/trajectory
  Eigen::Vector3d v_des = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_des_prime = Eigen::Vector3d::Zero();  ///< v'_des before avoidance
  Eigen::Vector3d waypoint = Eigen::Vector3d::Zero();     ///< w_p
  Eigen::Vector3d p_hat = Eigen::Vector3d::Zero();        ///< compensated position, eq. 9
  bool safe = false;              ///< a safe v_des was found
  PlanStatus status = PlanStatus::kFree;
  int obstacles_considered = 0;   ///< given to the velocity planner
  int obstacles_dropped = 0;      ///< excluded by Alg. 2 (farthest first)
  int obstacles_out_of_range = 0; ///< ignored: farther than obstacle_range_m
  int obstacles_invalid = 0;      ///< skipped: non-finite or degenerate box
  int lag_iterations = 0;
  bool lag_converged = true;
  double t_pl = 0, t_ct = 0, t_pm = 0, t_dp = 0;  ///< latency terms used, s (DESIGN 3)
  double step_time_s = 0;         ///< wall time of this step
  double solver_time_s = 0;       ///< t_opt, wall time of the primitive solve
  bool fallback_used = false;     ///< closed-form t_v used instead of NLopt
  bool evaded = false;            ///< the evasive check replaced the selection's choice
  int solver_evaluations = 0;
  bool waypoint_direct = true;    ///< front-end found the goal direction free
};

/// Cumulative counters since construction (for dynavoid/diagnostics).
struct PlannerCounters {
  std::uint64_t steps = 0, stale = 0, no_safe = 0, invalid_state = 0, invalid_obstacles = 0,
                fallbacks = 0, dropped_steps = 0, lag_not_converged = 0;
};

class Planner {
 public:
  /// params must be valid (validate()); invalid parameters are not re-checked here.
  explicit Planner(const PlannerParams& params);

  /// One planning step at time now. t_pl is the previous step's measured compute time
  /// (or params.t_pl_fixed_s when >= 0).
  PlanResult step(const VehicleState& state, const ObstacleSet& obstacles,
                  const Eigen::Vector3d& goal, TimeS now);
  /// Same with an explicit t_pl (s), e.g. in simulation time.
  PlanResult step(const VehicleState& state, const ObstacleSet& obstacles,
                  const Eigen::Vector3d& goal, TimeS now, double t_pl);
  /// Same, re-planning from a reference primitive (the one the flight controller is
  /// tracking): the start state at t0 = stamp + t_pl + t_ct + t_pm is the reference
  /// sampled at t0 with its own jerk, instead of eq. 9's constant-acceleration
  /// propagation of `state` (which is then used for the stale/goal checks and yaw
  /// only). Sampling the reference at the state stamp and propagating it by eq. 9
  /// instead loses the jerk over tau every step (and, when the re-plan period is
  /// shorter than tau, samples it before its own t0, where it is held): the
  /// reference's acceleration then barely follows its jerk. nullptr: as above.
  PlanResult step(const VehicleState& state, const ObstacleSet& obstacles,
                  const Eigen::Vector3d& goal, TimeS now, double t_pl,
                  const MotionPrimitive* reference);

  const PlannerCounters& counters() const { return counters_; }
  const PlannerParams& params() const { return params_; }
  /// The obstacles as given to the velocity planner in the last step (eq. 10 applied).
  const std::vector<PlannerObstacle>& prepared_obstacles() const { return prepared_; }
  /// Resets the front-end memory (new goal).
  void reset() { frontend_.reset(); }
  /// The goal_tolerance within which it hovers at the goal (the session's mission).
  void set_goal_tolerance(double m) { params_.goal_tolerance = m; }

 private:
  PlanResult step_impl(const VehicleState& state, const ObstacleSet& obstacles,
                       const Eigen::Vector3d& goal, TimeS now, double t_pl,
                       const MotionPrimitive* reference);
  double yaw_for(const Eigen::Vector3d& v_des, const VehicleState& state) const;
  /// The yaw scan's offset at time t (rad): a triangle wave of amplitude yaw_scan_deg.
  double yaw_scan_offset(TimeS t) const;

  PlannerParams params_;
  PlannerMode mode_;
  VelocityPlanner velocity_;
  PrimitiveSolver solver_;
  WaypointFrontEnd frontend_;
  std::vector<PlannerObstacle> prepared_;
  PlannerCounters counters_;
  double last_step_time_s_ = 0;
  TimeS blind_since_ = -1;   // start of the current blind phase; < 0: not blind
  double turn_sign_ = 1;     // the blind turn as commanded (+: counter-clockwise)
  TimeS look_start_ = -1e300;
  double look_sign_ = 1;
  Eigen::Vector3d last_v_des_ = Eigen::Vector3d::Zero();  // the previous step's v_des ...
  TimeS last_v_des_t_ = -1e300;                           // ... and when it was planned
  Eigen::Vector3d last_valid_p_ = Eigen::Vector3d::Zero();
};

}  // namespace dynavoid::planner
