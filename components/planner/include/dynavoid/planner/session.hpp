// A planning session: the mission (waypoints in order, repeated), the inputs as they
// arrive (vehicle state, obstacle sets), the reference primitive the flight controller
// is tracking, and the memory of held obstacles, around one Planner. This is what the
// dynavoid-planner node runs between its topics, and what an in-process closed loop
// runs without DDS (tests/planner/sim_loop.cpp), so both fly the same logic.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "dynavoid/common/types.hpp"
#include "dynavoid/planner/params.hpp"
#include "dynavoid/planner/planner.hpp"

namespace dynavoid::planner {

/// Everything in config/planner.yaml: the core's parameters and the session's own.
struct SessionParams {
  PlannerParams core;
  double rate_hz = 50;                          ///< minimum re-plan rate from state updates
  std::vector<std::array<double, 3>> mission;   ///< used until a goal arrives
  int mission_repeat = 1;
  double mission_tolerance = 0.3;               ///< m
  double status_log_period_s = 1.0;             ///< s between status lines (node log); 0 = every step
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
  /// Dynamic obstacles that drop out of the input (e.g. left the camera's FOV beside the
  /// vehicle) are kept this long after their last appearance, moved on at their last
  /// velocity (extension; perception's own t_kf memory comes first). 0: off.
  double obstacle_memory_s = 2.0;
  /// m, a waypoint counts as reached (the next one taken, or the hover at the last)
  /// once the estimated position is this much closer than the mission tolerance (at
  /// most half of it): the sim and the evaluator judge the tolerance on the true
  /// position, which the estimate is a little off. 0: at the tolerance itself (the
  /// default: 0.05 m cost v_mean on crossing-20, components/planner/README.md).
  double waypoint_margin_m = 0.0;

  runtime::Validation validate() const;
};

/// Reads every key of config/planner.yaml (call r.finish() afterwards).
void read(runtime::ParamReader& r, SessionParams& p);

/// Why an input was not taken.
enum class InputStatus : std::uint8_t { kAccepted, kInvalid, kOutOfOrder };

struct SessionStep {
  PlanResult result;
  bool reference_reset = false;      ///< the reference disagreed with the state: re-planned from the state
  int waypoints_reached = 0;         ///< waypoints passed in this step
  std::size_t current_waypoint = 0;  ///< index into waypoints() after this step
};

struct SessionCounters {
  std::uint64_t held_obstacles_extrapolated = 0, remembered_obstacles = 0, reference_resets = 0,
                waypoints_reached = 0,
                invalid_state = 0, out_of_order_state = 0, invalid_obstacles = 0,
                out_of_order_obstacles = 0;
};

class Session {
 public:
  explicit Session(const SessionParams& params);

  /// Replaces the mission: waypoints w repeated `repeat` times, tolerance tol (m).
  void set_mission(const std::vector<Eigen::Vector3d>& w, int repeat, double tol);
  /// Non-finite states are rejected, as are states older than the newest.
  InputStatus on_state(const VehicleState& s);
  /// Sets older than the newest are rejected; held obstacles are extrapolated.
  InputStatus on_obstacles(ObstacleSet s);
  /// A mission, a state and an obstacle set have arrived.
  bool ready() const { return state_ && !waypoints_.empty() && have_obstacles_; }
  /// The timer's test: no step for 0.9 / rate_hz.
  bool due(TimeS now) const { return now - last_step_ >= 0.9 / params_.rate_hz; }
  /// One planning step at now (nullopt when not ready()).
  std::optional<SessionStep> plan(TimeS now);

  const std::vector<Eigen::Vector3d>& waypoints() const { return waypoints_; }
  std::size_t current_waypoint() const { return current_; }
  const ObstacleSet& obstacles() const { return obstacles_; }
  const std::optional<VehicleState>& state() const { return state_; }
  const SessionCounters& counters() const { return counters_; }
  const Planner& planner() const { return planner_; }
  const SessionParams& params() const { return params_; }

 private:
  struct HeldTrack {
    Eigen::Vector3d position, velocity, aabb_min;
    TimeS since = 0;  ///< stamp of the first set that carried this state
  };
  void extrapolate_held(ObstacleSet& s);
  void use_tolerance(double tol);

  SessionParams params_;
  Planner planner_;
  std::vector<Eigen::Vector3d> waypoints_;
  double tolerance_ = 0.3;  ///< m, the mission tolerance less waypoint_margin_m
  std::size_t current_ = 0;
  std::optional<VehicleState> state_;
  ObstacleSet obstacles_;
  bool have_obstacles_ = false;
  MotionPrimitive reference_;
  bool have_reference_ = false;
  double t_pl_ = 0;
  TimeS last_step_ = -1e9;
  std::unordered_map<std::uint32_t, HeldTrack> held_, held_next_;
  struct Remembered {
    Obstacle last;  ///< as last received (after extrapolate_held)
    TimeS stamp = 0;
  };
  std::unordered_map<std::uint32_t, Remembered> memory_;
  void add_remembered(ObstacleSet& s);
  SessionCounters counters_;
};

}  // namespace dynavoid::planner
