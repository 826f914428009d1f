// Time-stamped records the evaluator is fed by dynavoid-run's recorder (no DDS).
// Frame E (ENU, m), SI units, times in seconds on the run's clock (sim time when
// use_sim_time). The recorder converts the DDS samples into these.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynavoid/common/types.hpp"

namespace dynavoid::evaluator {

/// One obstacle as the sim knows it (from `sim/ground_truth`).
struct GtObstacle {
  std::uint32_t id = 0;                                 ///< stable obstacle id
  bool is_dynamic = false;                              ///< the obstacle has a motion ("moving")
  bool in_fov_visible = false;                          ///< in the camera frustum/range, not fully occluded
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();   ///< m, E
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();   ///< m/s, E
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero();   ///< m, E
  Eigen::Vector3d aabb_max = Eigen::Vector3d::Zero();   ///< m, E
};

/// One `sim/ground_truth` sample: the true vehicle state and every obstacle.
struct GroundTruthFrame {
  TimeS stamp = 0;                                      ///< sim time of the state
  Eigen::Vector3d p = Eigen::Vector3d::Zero();          ///< vehicle true position, m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();          ///< m/s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();          ///< m/s^2
  std::vector<GtObstacle> obstacles;
  /// The sim's own counters (GroundTruth.collisions / min_clearance /
  /// waypoints_reached); negative / NaN = not reported.
  int sim_collisions = -1;
  double sim_min_clearance_m = std::numeric_limits<double>::quiet_NaN();
  int sim_waypoints_reached = -1;
};

/// A perception output frame is the common ObstacleSet (`dynavoid/obstacles`):
/// stamp = cloud stamp; each obstacle's id, cls, position, velocity are used.
using PerceptionFrame = ObstacleSet;

/// One sample of the vehicle's trajectory (true or estimated state).
struct TrajectorySample {
  TimeS t = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();          ///< m, E
  Eigen::Vector3d v = Eigen::Vector3d::Zero();          ///< m/s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();          ///< m/s^2
};

/// The vehicle touched an obstacle at time t (one event per contact or per
/// frame in contact: events of one obstacle closer than collision_merge_s merge).
struct CollisionEvent {
  TimeS t = 0;
  std::uint32_t obstacle_id = 0;
};

/// A clearance the sim reported at time t (vehicle surface to nearest obstacle surface).
struct ClearanceSample {
  TimeS t = 0;
  double clearance_m = 0;
};

/// A waypoint of the mission was reached (index into the flown waypoint list).
struct WaypointEvent {
  TimeS t = 0;
  std::uint32_t index = 0;
};

/// Resource usage of one process over the run.
struct ProcessStats {
  double cpu_s = 0;        ///< user + system CPU seconds
  double max_rss_mb = 0;   ///< MiB, peak resident set
  int restarts = 0;
};

/// What the run was, for the report header.
struct RunInfo {
  std::string scenario;
  bool completed = false;                 ///< the mission finished (all waypoints) before the hard stop
  double sim_time_s = 0;                  ///< sim time at the end of the run
  bool perception_oracle = false;         ///< perception: oracle => perception figures are null
};

inline bool finite(const Eigen::Vector3d& x) { return x.allFinite(); }

}  // namespace dynavoid::evaluator
