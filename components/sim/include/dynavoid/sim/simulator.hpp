// dynavoid-sim's core: world + camera + vehicle + commander on one sim clock.
// A node drives it with step() (one fixed physics step), feeds the PX4 inputs in,
// and publishes what step() reports as due. No DDS, no wall clock.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <unordered_map>
#include <vector>

#include "dynavoid/common/types.hpp"
#include "dynavoid/sim/camera.hpp"
#include "dynavoid/sim/commander.hpp"
#include "dynavoid/sim/params.hpp"
#include "dynavoid/sim/px4.hpp"
#include "dynavoid/sim/random.hpp"
#include "dynavoid/sim/scenario.hpp"
#include "dynavoid/sim/vehicle.hpp"
#include "dynavoid/sim/world.hpp"

namespace dynavoid::sim {

/// One obstacle in the ground truth (sim/ground_truth).
struct ObstacleTruth {
  std::uint32_t id = 0;
  ShapeKind shape = ShapeKind::kBox;
  bool dynamic = false;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double yaw = 0;
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_max = Eigen::Vector3d::Zero();
  bool in_fov = false;               ///< AABB inside the frustum within max_range
  std::uint32_t visible_pixels = 0;  ///< pixels of the last frame where it is the nearest return
  bool visible = false;              ///< in_fov && visible_pixels > 0 (not fully occluded)
};

struct CollisionEvent {
  TimeS t = 0;
  std::uint32_t obstacle_id = 0;  ///< 0: the ground (the vehicle's sphere reached z = 0)
  double penetration = 0;  ///< deepest clearance (< 0) of the contact episode so far, m
};

struct GroundTruth {
  TimeS stamp = 0;
  std::uint64_t stamp_us = 0;
  VehicleState vehicle;                 ///< true state, E / body FLU
  Pose T_world_camera = Pose::Identity();
  std::vector<ObstacleTruth> obstacles;
  std::uint32_t collisions = 0;         ///< contact episodes so far
  double min_clearance = 0;             ///< over the run so far, m (vehicle sphere to surfaces)
};

/// What became due during one step(). Camera frame, ground truth and oracle are
/// members of the Simulator (reused buffers), flagged here.
struct StepOutputs {
  bool frame = false;  ///< frame(), ground_truth() and oracle() were refreshed
  std::optional<px4::VehicleOdometry> odometry;
  std::optional<px4::VehicleLocalPosition> local_position;
  std::optional<px4::VehicleStatus> status;
};

class Simulator {
 public:
  /// Validates both inputs (throws runtime::ConfigError naming the key).
  Simulator(const Scenario& scenario, const SimParams& params);

  /// Advances one physics step (1/physics_hz). Order inside a step: failsafe check,
  /// setpoint selection, vehicle integration, world update to the new time,
  /// collision check, then the outputs due at the new time. Never throws.
  StepOutputs step();

  std::uint64_t now_us() const { return now_us_; }
  TimeS now() const { return static_cast<double>(now_us_) * 1e-6; }
  std::uint64_t dt_us() const { return dt_us_; }
  /// duration_s reached.
  bool finished() const { return now_us_ >= end_us_; }

  // --- PX4 inputs (NED, as on rt/fmu/in/*), stamped on arrival with now_us().
  void on_trajectory_setpoint(const px4::TrajectorySetpoint& sp);
  void on_offboard_control_mode(const px4::OffboardControlMode& m);
  /// The ack to publish on rt/fmu/out/vehicle_command_ack (nullopt: not for us).
  std::optional<px4::VehicleCommandAck> on_vehicle_command(const px4::VehicleCommand& c);

  /// Turns the camera off (oracle runs that do not need pixels); ground truth is
  /// still produced at camera rate, with visible = in_fov.
  void set_render_enabled(bool on) { render_enabled_ = on; }

  // --- Outputs.
  const RgbdFrame& frame() const { return frame_; }
  const RenderStats& render_stats() const { return render_stats_; }
  const GroundTruth& ground_truth() const { return truth_; }
  /// Oracle perception: obstacles in the FOV within range plus those that left it
  /// less than oracle_keep_s ago (their last state); stamp = frame stamp.
  const ObstacleSet& oracle() const { return oracle_; }
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }
  double min_clearance() const { return min_clearance_; }
  const VehicleTruth& vehicle() const { return vehicle_.truth(); }
  /// The true state as the common VehicleState (E, stamp = now).
  VehicleState true_state() const;
  const World& world() const { return world_; }
  const Commander& commander() const { return commander_; }
  const RayCastCamera& camera() const { return camera_; }
  const Scenario& scenario() const { return scenario_; }
  const SimParams& params() const { return params_; }
  /// Pose of the camera (optical) in E now.
  Pose camera_pose() const;

 private:
  SetpointEnu offboard_setpoint() const;
  void emit_frame();
  px4::VehicleOdometry make_odometry();
  px4::VehicleLocalPosition make_local_position() const;
  static std::uint64_t period_us(double hz);

  Scenario scenario_;
  SimParams params_;
  World world_;
  RayCastCamera camera_;
  Pose T_body_camera_;
  VehicleModel vehicle_;
  Commander commander_;
  SplitMix64 odom_rng_;

  std::uint64_t now_us_ = 0, dt_us_ = 0, end_us_ = 0;
  std::uint64_t frame_index_ = 0;
  std::uint64_t next_odom_us_ = 0, next_lpos_us_ = 0, next_status_us_ = 0;
  std::uint64_t odom_period_us_, lpos_period_us_, status_period_us_;
  std::uint32_t seen_nav_changes_ = 0;
  bool render_enabled_ = true;

  std::optional<px4::TrajectorySetpoint> last_sp_;
  Eigen::Vector3d hold_p_;
  double hold_yaw_;
  std::deque<px4::VehicleOdometry> odom_queue_;

  RgbdFrame frame_;
  RenderStats render_stats_;
  std::vector<std::uint32_t> visible_;
  GroundTruth truth_;
  ObstacleSet oracle_;
  struct OracleTrack {
    Obstacle last;
    TimeS last_seen = 0;
    TimeS first_seen = 0;  ///< start of the current stay in the FOV (oracle_delay_s)
  };
  std::unordered_map<std::uint32_t, OracleTrack> oracle_tracks_;

  std::vector<CollisionEvent> collisions_;
  std::vector<char> in_contact_;
  bool airborne_ = false;        ///< the vehicle's sphere has been clear of the ground
  bool ground_contact_ = false;  ///< ... and touches it now (collision with id 0)
  double min_clearance_ = kNoHit;
};

}  // namespace dynavoid::sim
