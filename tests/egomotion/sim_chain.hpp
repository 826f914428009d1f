// In-process sim -> camera -> egomotion chain (no DDS) for accuracy measurements:
// the same cores the nodes run (dynavoid_sim_core, dynavoid_camera_core,
// dynavoid_egomotion_core), stepped deterministically in sim time, faster than
// real time. Used by test_egomotion_sim (issue 7: static points vs true surfaces)
// and bench_perception_scene (issue 8: perception accuracy replays).
//
// Timing model: the sim renders a frame at its stamp t_f. The chain holds it for
// `camera_latency_s` of sim time (the camera/USB/ingest delay), feeding the vehicle
// states produced meanwhile (every `state_period_s`, true state) to the egomotion
// core, plus the state of the processing instant, then processes it: so the newest
// state is camera_latency_s newer than the frame, as on a vehicle whose camera
// frames arrive late.
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include "dynavoid/camera/frame_processor.hpp"
#include "dynavoid/egomotion/egomotion.hpp"
#include "dynavoid/sim/simulator.hpp"

namespace dynavoid::testing {

/// The sim's rendered frame as the camera core takes it (what the camera node receives
/// on camera/rgbd): the buffers are copied into `out`, which keeps its capacity.
inline void to_depth_frame(const sim::RgbdFrame& f, camera::DepthFrame& out) {
  out.stamp = f.stamp;
  out.intrinsics = f.intrinsics;
  out.depth = f.depth_mm;
  out.color = f.rgb;
  out.color_encoding = camera::ColorEncoding::kRgb8;
}

struct SimChainOptions {
  double camera_latency_s = 0.0;  ///< sim time between a frame's stamp and its processing
  double state_period_s = 0.01;   ///< vehicle state rate fed to egomotion (100 Hz)
  /// Velocity setpoint (E, m/s) flown in offboard from offboard_after_s on; nullopt = hover.
  std::optional<Eigen::Vector3d> velocity_e;
  double offboard_after_s = 1.2;
  /// Heading sweep while flying velocity_e: a triangle wave of this amplitude (deg)
  /// and period (s) about the start heading, as the planner's yaw scan; 0: held.
  double yaw_scan_deg = 0.0;
  double yaw_scan_period_s = 1.2;
};

/// One processed frame: the camera cloud, the egomotion output and the sim's ground
/// truth at the frame's exposure.
struct ChainFrame {
  camera::FrameStatus camera_status = camera::FrameStatus::kOk;
  egomotion::EgoStatus ego_status = egomotion::EgoStatus::kOk;
  Cloud camera_cloud;
  egomotion::WorldCloud world;
  sim::GroundTruth truth;       ///< at the frame stamp
  Pose true_camera_pose = Pose::Identity();
};

class SimChain {
 public:
  SimChain(const sim::Scenario& scenario, const sim::SimParams& sp, const camera::CameraParams& cp,
           const egomotion::EgomotionParams& ep, const SimChainOptions& o)
      : sim_(scenario, sp), camera_(cp), ego_(ep), o_(o) {}

  sim::Simulator& sim() { return sim_; }
  const egomotion::Egomotion& ego() const { return ego_; }

  /// Steps the sim until the next frame has been processed (true) or the scenario
  /// ends (false).
  bool next(ChainFrame& out) {
    while (!sim_.finished()) {
      const sim::StepOutputs due = sim_.step();
      const TimeS t = sim_.now();
      command(t);
      if (t + 1e-9 >= next_state_t_) {
        add_state();
        next_state_t_ = t + o_.state_period_s;
      }
      if (due.frame) {
        // A new frame was rendered in this step: hold it for the camera latency
        // (a frame still held is replaced, i.e. dropped, as a KEEP_LAST 1 reader would).
        const auto& f = sim_.frame();
        to_depth_frame(f, held_);
        held_truth_ = sim_.ground_truth();
        held_pose_ = f.T_world_camera;
        holding_ = true;
      }
      if (holding_ && t + 1e-9 >= held_.stamp + o_.camera_latency_s) {
        holding_ = false;
        // The state of this instant arrives just before the frame: the newest state
        // is then exactly camera_latency_s newer than the frame.
        if (o_.camera_latency_s > 0 && t > last_state_t_) add_state();
        out.truth = held_truth_;
        out.true_camera_pose = held_pose_;
        out.camera_status = camera_.process(held_.view(), out.camera_cloud);
        if (out.camera_status != camera::FrameStatus::kOk) return true;
        out.ego_status = ego_.process(out.camera_cloud, out.world);
        return true;
      }
    }
    return false;
  }

 private:
  void add_state() {
    ego_.add_state(sim_.true_state());
    last_state_t_ = sim_.now();
  }

  void command(TimeS t) {
    if (!o_.velocity_e) return;
    // Offboard heartbeat at 50 Hz, velocity setpoints (NED), then the mode switch.
    if (t + 1e-9 < next_cmd_t_) return;
    next_cmd_t_ = t + 0.02;
    const auto us = sim_.now_us();
    sim::px4::OffboardControlMode m;
    m.timestamp = us;
    m.velocity = true;
    sim_.on_offboard_control_mode(m);
    sim::px4::TrajectorySetpoint sp;
    sp.timestamp = us;
    const Eigen::Vector3d& v = *o_.velocity_e;
    sp.velocity = {static_cast<float>(v.y()), static_cast<float>(v.x()), static_cast<float>(-v.z())};
    double yaw_deg = sim_.scenario().vehicle_yaw_deg;
    if (o_.yaw_scan_deg > 0) {
      const double ph = t / o_.yaw_scan_period_s - std::floor(t / o_.yaw_scan_period_s);
      yaw_deg += o_.yaw_scan_deg * (ph < 0.25 ? 4 * ph : ph < 0.75 ? 2 - 4 * ph : 4 * ph - 4);
    }
    sp.yaw = static_cast<float>(M_PI / 2 - yaw_deg * M_PI / 180.0);
    sim_.on_trajectory_setpoint(sp);
    if (!offboard_sent_ && t >= o_.offboard_after_s) {
      sim::px4::VehicleCommand c;
      c.timestamp = us;
      c.command = sim::px4::VehicleCommand::VEHICLE_CMD_DO_SET_MODE;
      c.param1 = 1;
      c.param2 = 6;
      c.target_system = static_cast<std::uint8_t>(sim_.params().px4.system_id);
      sim_.on_vehicle_command(c);
      offboard_sent_ = true;
    }
  }

  sim::Simulator sim_;
  camera::FrameProcessor camera_;
  egomotion::Egomotion ego_;
  SimChainOptions o_;
  double next_state_t_ = 0, next_cmd_t_ = 0, last_state_t_ = -1;
  bool offboard_sent_ = false;
  bool holding_ = false;
  camera::DepthFrame held_;
  sim::GroundTruth held_truth_;
  Pose held_pose_ = Pose::Identity();
};

}  // namespace dynavoid::testing
