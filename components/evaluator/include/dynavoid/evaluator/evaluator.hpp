// Evaluator: the recorder-facing facade. Feed it the run's time-stamped records
// in arrival order; finish() computes every figure of report.json, write_outputs()
// writes report.json, report.md and the CSV time series (README "outputs").
#pragma once

#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dynavoid/evaluator/clear_mot.hpp"
#include "dynavoid/evaluator/flight_metrics.hpp"
#include "dynavoid/evaluator/params.hpp"
#include "dynavoid/evaluator/records.hpp"
#include "dynavoid/evaluator/report.hpp"

namespace dynavoid::evaluator {

class Evaluator {
 public:
  /// params must be valid (EvaluatorParams::validate()).
  explicit Evaluator(const EvaluatorParams& params = {});

  void set_run_info(const RunInfo& info) { info_ = info; }

  /// A `sim/ground_truth` frame (stamps increasing; others are counted and skipped).
  /// Feeds the clearance, the obstacle paths and (trajectory_source ground_truth) the
  /// flight metrics; scores the perception frames it makes decidable.
  void add_ground_truth(const GroundTruthFrame& gt);
  /// A `dynavoid/obstacles` frame. Scored by CLEAR MOT against the ground-truth frame
  /// nearest its stamp, within half a ground-truth period, as soon as that frame is
  /// known (frames are buffered; one older than a scored frame is skipped).
  void add_perception(const PerceptionFrame& frame);
  /// Used only with trajectory_source "samples".
  void add_trajectory_sample(const TrajectorySample& s);
  void add_collision(const CollisionEvent& e);
  void add_clearance(const ClearanceSample& c);
  void add_waypoint_reached(const WaypointEvent& w);
  /// Flight window for a_mean / v_mean / l_traj (defaults: first / last sample).
  void set_mission_start(TimeS t) { mission_start_ = t; }
  void set_mission_end(TimeS t) { mission_end_ = t; }
  /// One compute time of a stage (ms): "camera", "egomotion", "perception", "planner",
  /// "t_opt" give the keys of DESIGN.md 7; any other name adds "<name>_p50/_p99".
  void add_timing_ms(const std::string& stage, double ms);
  /// One end-to-end latency (ms): trajectory publish time - stamp of the camera frame used.
  void add_e2e_latency_ms(double ms) { add_timing_ms("e2e", ms); }
  void set_process_stats(const std::string& process, const ProcessStats& s) {
    processes_[process] = s;
  }

  /// Scores the perception frames still buffered and returns all figures. May be
  /// called more than once (later records are then included).
  Report finish();

  /// Writes report.json, report.md, vehicle_path.csv, obstacles_true.csv,
  /// perception_error.csv, perception_matches.csv, collisions.csv into dir (created if
  /// missing).
  /// Returns "" on success, else the reason (file and error).
  std::string write_outputs(const std::string& dir, const Report& report) const;

  const ClearMot& clear_mot() const { return mot_; }
  const FlightMetrics& flight() const { return flight_; }

 private:
  double gt_tolerance();
  void score_pending(bool flush);
  void score(const GroundTruthFrame& gt, const PerceptionFrame& pf);

  struct ObstacleRow {
    TimeS t;
    std::uint32_t id;
    bool dynamic, in_fov;
    Eigen::Vector3d p, v;
  };
  struct FrameRow {
    TimeS t;
    int targets, hypotheses, matches, fn, fp, mismatches, fp_static;
    double dist_sum, vel_sum;
  };
  struct MatchRow {
    TimeS t;
    MotMatch m;
  };
  /// Where the sim's collision counter went up: the vehicle's true position and the
  /// obstacle nearest to it then (0: the ground, as the sim counts it).
  struct CollisionRow {
    TimeS t;
    int count;
    Eigen::Vector3d p;
    std::uint32_t nearest_id;
    double clearance_m;
  };

  EvaluatorParams params_;
  RunInfo info_;
  ClearMot mot_;
  FlightMetrics flight_;
  std::deque<GroundTruthFrame> gt_;
  std::deque<PerceptionFrame> pending_;
  std::vector<double> intervals_;
  std::optional<TimeS> last_scored_;
  std::optional<TimeS> mission_start_, mission_end_;
  std::vector<WaypointEvent> waypoints_, gt_waypoints_;
  std::map<std::uint32_t, TimeS> last_collision_;
  int collision_episodes_ = 0;
  std::optional<double> min_clearance_reported_, min_clearance_aabb_;
  int sim_collisions_ = -1, sim_waypoints_ = -1;
  std::map<std::string, std::vector<double>> timing_;
  std::map<std::string, ProcessStats> processes_;
  std::map<std::string, long> errors_;
  std::optional<TimeS> last_obstacle_row_t_;
  std::vector<ObstacleRow> obstacle_rows_;
  std::vector<FrameRow> frame_rows_;
  std::vector<MatchRow> match_rows_;
  std::vector<CollisionRow> collision_rows_;
};

}  // namespace dynavoid::evaluator
