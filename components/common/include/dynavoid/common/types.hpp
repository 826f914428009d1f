// Plain C++ types shared by the component cores (no DDS). Frame E is ENU, metres;
// times are seconds as double on the clock every process shares (DESIGN.md 2).
// The DDS nodes convert between these and the flat IDL messages.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dynavoid {

/// Seconds on the dynavoid clock (system clock, or sim clock when use_sim_time).
using TimeS = double;

/// The vehicle's estimated state in frame E (body FLU), as published on
/// dynavoid/vehicle_state.
struct VehicleState {
  TimeS stamp = 0;                                      ///< time of the estimate
  Eigen::Vector3d p = Eigen::Vector3d::Zero();          ///< position, E, m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();          ///< velocity, E, m/s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();          ///< acceleration, E, m/s^2
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< body FLU -> E
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();      ///< body rates, FLU, rad/s
};

enum class ObstacleClass : std::uint8_t { kUnknown = 0, kStatic = 1, kDynamic = 2 };

/// One obstacle as perception (or the sim's oracle) reports it, frame E.
struct Obstacle {
  std::uint32_t id = 0;                                 ///< track id (0 = untracked static)
  ObstacleClass cls = ObstacleClass::kUnknown;
  bool from_static_map = false;                         ///< out-of-FOV static map entry
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   ///< filtered centre, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();   ///< m/s (0 for static)
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero();   ///< axis-aligned box, m
  Eigen::Vector3d aabb_max = Eigen::Vector3d::Zero();
  Eigen::Vector3d track_point = Eigen::Vector3d::Zero();  ///< velocity measurement point
  std::uint32_t point_count = 0;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();  ///< [p v]
};

struct ObstacleSet {
  TimeS stamp = 0;  ///< stamp of the cloud the set was computed from
  std::vector<Obstacle> obstacles;
};

/// A jerk-limited motion primitive (paper eq. 20): from the start state at t0,
/// constant jerk j for t in [t0, t0 + t_v], then constant velocity v_des.
struct MotionPrimitive {
  TimeS t0 = 0;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d a0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();
  double t_v = 0;                                       ///< s, duration of the jerk phase
  Eigen::Vector3d v_des = Eigen::Vector3d::Zero();
  Eigen::Vector3d waypoint = Eigen::Vector3d::Zero();
  double yaw = 0;                                       ///< rad, ENU (0 = +x), NaN = free
  /// Optional segments after the jerk phase: a hold at a_{n+1} = a0 + jerk t_v for
  /// t_hold seconds, then a settle segment, constant jerk settle_jerk for t_settle
  /// seconds, which takes the acceleration down to zero (both 0: the paper's single
  /// segment).
  double t_hold = 0;                                    ///< s, >= 0
  Eigen::Vector3d settle_jerk = Eigen::Vector3d::Zero();
  double t_settle = 0;                                  ///< s, >= 0
  /// Time from t0 to the end of the last segment.
  double duration() const { return t_v + t_hold + t_settle; }
};

/// Kinematic state sampled from a primitive at time t (see sample()).
struct KinematicState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d j = Eigen::Vector3d::Zero();
};

/// Samples the primitive at absolute time t. Before t0 it is held at the start
/// state; in [t0, t0+t_v] the constant-jerk formulas of eq. 20; then t_hold at the
/// acceleration reached; then the settle segment (constant jerk settle_jerk for
/// t_settle, which takes the acceleration to zero); after that the state moves on at
/// the velocity it has reached (v_des when the solver met its constraint) with zero
/// acceleration. With t_hold = t_settle = 0 (the paper's primitive) the end
/// acceleration a_{n+1} = a0 + j t_v, in general not zero, is dropped at t0+t_v.
inline KinematicState sample(const MotionPrimitive& m, TimeS t) {
  KinematicState s;
  const double tau = t - m.t0;
  if (tau <= 0) {
    s.p = m.p0;
    s.v = m.v0;
    s.a = m.a0;
    s.j = m.jerk;
    return s;
  }
  const double tj = tau < m.t_v ? tau : m.t_v;
  s.p = m.p0 + m.v0 * tj + 0.5 * m.a0 * tj * tj + m.jerk * tj * tj * tj / 6.0;
  s.v = m.v0 + m.a0 * tj + 0.5 * m.jerk * tj * tj;
  s.a = m.a0 + m.jerk * tj;
  s.j = m.jerk;
  if (tau > m.t_v) {
    const double t_hold = m.t_hold > 0 ? m.t_hold : 0.0;
    const double t_settle = m.t_settle > 0 ? m.t_settle : 0.0;
    double rest = tau - m.t_v;
    const double th = rest < t_hold ? rest : t_hold;
    if (th > 0) {
      s.p += s.v * th + 0.5 * s.a * th * th;
      s.v += s.a * th;
      s.j.setZero();
    }
    rest -= th;
    const double ts = rest < t_settle ? rest : t_settle;
    if (ts > 0) {
      s.p += s.v * ts + 0.5 * s.a * ts * ts + m.settle_jerk * ts * ts * ts / 6.0;
      s.v += s.a * ts + 0.5 * m.settle_jerk * ts * ts;
      s.a += m.settle_jerk * ts;
      s.j = m.settle_jerk;
    }
    rest -= ts;
    if (rest > 0) {
      s.p += s.v * rest;
      s.a.setZero();
      s.j.setZero();
    }
  }
  return s;
}

/// A point with colour (the cores' natural point type).
struct PointRGB {
  float x = 0, y = 0, z = 0;
  std::uint8_t r = 0, g = 0, b = 0;
};

/// A point cloud with a stamp. frame says which frame the points are in.
struct Cloud {
  TimeS stamp = 0;
  std::vector<PointRGB> points;
};

/// Camera intrinsics (pinhole, no distortion), pixels.
struct Intrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

/// Rigid transform helpers.
using Pose = Eigen::Isometry3d;

}  // namespace dynavoid
