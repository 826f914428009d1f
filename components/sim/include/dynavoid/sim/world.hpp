// The simulated world: obstacles built from solid parts, moved by their motion
// law, evaluated at any sim time. Deterministic: the state at t depends only on the
// scenario (and its seed) and t, never on the step sequence.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dynavoid/common/types.hpp"
#include "dynavoid/sim/geometry.hpp"
#include "dynavoid/sim/scenario.hpp"

namespace dynavoid::sim {

/// Turns the scenario's obstacles plus its random `crossers` into one explicit list
/// (crossers appended after the listed obstacles) with every colour filled in.
/// Each crosser reciprocates along a line across the mission path (perpendicular to
/// the first mission leg, +-25 deg), clipped to crossers.region, at a speed uniform
/// in crossers.speed, from a random phase. Everything derives from scenario.seed.
std::vector<ObstacleSpec> expand_obstacles(const Scenario& scenario);

/// Position, velocity and distance travelled of a motion law at time t (the motion
/// starts at `center`). Reciprocate: triangle wave between center and `to`;
/// waypoints: closed loop center -> points[0] -> ... -> points[n-1] -> center.
struct MotionSample {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double distance = 0;  ///< path length travelled since t = 0 (drives the human gait)
};
MotionSample sample_motion(const MotionSpec& m, const Vec3& center, TimeS t);

/// The human body of `height` x `width`, centred at the origin (mid-height), facing
/// +x, at gait phase `phase` (rad) with leg swing amplitude `swing` (rad): torso
/// (ellipsoid), head (sphere), two arms and two legs (capsules) that swing in
/// opposition. Appends 6 parts to out.
void human_parts(double height, double width, double phase, double swing, std::vector<Part>& out);

/// One obstacle's state at the last World::update().
struct ObstacleState {
  std::uint32_t id = 0;            ///< 1-based, in expand_obstacles order
  ShapeKind shape = ShapeKind::kBox;
  bool dynamic = false;            ///< it has a motion with non-zero speed
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    ///< centroid, E
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< E, m/s
  double yaw = 0;                  ///< heading, ENU rad (humans face their motion)
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_max = Eigen::Vector3d::Zero();
  std::array<std::uint8_t, 3> color{128, 128, 128};
  std::uint32_t part_begin = 0, part_end = 0;  ///< its parts in World::parts()
};

class World {
 public:
  explicit World(const Scenario& scenario);

  /// Moves every obstacle to its state at time t (parts, AABB, velocity).
  void update(TimeS t);

  TimeS time() const { return t_; }
  const std::vector<ObstacleSpec>& specs() const { return specs_; }
  const std::vector<ObstacleState>& obstacles() const { return obstacles_; }
  /// Every obstacle's parts in E; part_owner()[i] is the index into obstacles().
  const std::vector<Part>& parts() const { return parts_; }
  const std::vector<std::uint32_t>& part_owner() const { return owner_; }

  /// Smallest signed distance from p to any obstacle surface minus radius (the
  /// clearance of a sphere of that radius; < 0 = contact). nearest gets the index
  /// of that obstacle (or -1 when the world is empty: returns +inf).
  double clearance(const Eigen::Vector3d& p, double radius, int* nearest = nullptr) const;

 private:
  std::vector<ObstacleSpec> specs_;
  std::vector<ObstacleState> obstacles_;
  std::vector<Part> parts_;
  std::vector<std::uint32_t> owner_;
  TimeS t_ = -1;
};

}  // namespace dynavoid::sim
