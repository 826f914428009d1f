// The ego-motion core (paper section 3.3): puts each camera-frame cloud into frame E
// with the camera pose compensated to the cloud's stamp (eq. 8), and overlaps it
// with the previous frame (Pcl_w U Pcl_{w-1}).
//
//   Egomotion ego(params);           // params.validate() must pass (else throws)
//   ego.add_state(state);            // every dynavoid/vehicle_state sample
//   WorldCloud wc;                   // reuse across frames (keeps its capacity)
//   if (ego.process(camera_cloud, wc) == EgoStatus::kOk) publish(wc);
//
// Neither add_state() nor process() throws; a cloud that cannot be placed with a
// measured state is rejected with a status, never transformed with a guess.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dynavoid/common/types.hpp"
#include "dynavoid/egomotion/params.hpp"

namespace dynavoid::egomotion {

enum class EgoStatus : std::uint8_t {
  kOk = 0,
  kNoState,          ///< no vehicle state received yet
  kStaleState,       ///< nearest state is more than state_max_age from the cloud stamp
  kOutOfOrder,       ///< cloud stamp <= the previous cloud's stamp, or not finite
  kAngularRateGate,  ///< a body rate component of a state used exceeds omega_max
  kCount
};
const char* to_string(EgoStatus s);

/// The camera pose at one instant and where it came from.
struct CameraPoseEstimate {
  Pose camera_pose = Pose::Identity();  ///< optical -> E
  double t_gap = 0;                     ///< s, cloud stamp - state_stamp (eq. 8)
  TimeS state_stamp = 0;                ///< the base state: closest before the stamp
                                        ///< (or the oldest after it, if none is before)
  bool interpolated = false;            ///< blended with the next newer state
};

/// One output of process() (the content of dynavoid/cloud_world).
struct WorldCloud {
  Cloud cloud;  ///< points in E, stamp = cloud stamp; this frame's points first,
                ///< then the previous frame's when overlapped
  Pose camera_pose = Pose::Identity();  ///< optical -> E; the mean of the two frames'
                                        ///< poses when overlapped, else frame_pose
  Pose frame_pose = Pose::Identity();   ///< this frame's own compensated pose
  bool has_previous = false;            ///< an earlier output exists
  Pose previous_pose = Pose::Identity();  ///< camera_pose of the previous output
  TimeS previous_stamp = 0;               ///< cloud stamp of the previous output
  double t_gap = 0;                       ///< s, cloud_stamp - state_stamp
  TimeS cloud_stamp = 0;
  TimeS state_stamp = 0;
  bool interpolated = false;
  bool overlapped = false;              ///< previous frame's points are included
  std::size_t current_points = 0;       ///< points of this frame in cloud
  std::size_t previous_points = 0;      ///< points of the previous frame in cloud
};

struct EgoCounters {
  std::uint64_t clouds = 0;            ///< process() calls
  std::uint64_t states = 0;            ///< add_state() calls
  std::uint64_t states_rejected = 0;   ///< non-finite or not newer than the newest
  std::uint64_t nan_points = 0;        ///< non-finite input points skipped
  std::array<std::uint64_t, static_cast<std::size_t>(EgoStatus::kCount)> by_status{};
  std::uint64_t count(EgoStatus s) const { return by_status[static_cast<std::size_t>(s)]; }
};

/// Constant-acceleration translation (eq. 8: p + v t + a t^2 / 2, v + a t) and
/// constant body-rate rotation (q * exp(omega t), omega in body FLU) over t_gap
/// (negative t_gap propagates backwards).
VehicleState propagate(const VehicleState& s, double t_gap);

/// Body pose (FLU -> E) of a state.
Pose body_pose(const VehicleState& s);

class Egomotion {
 public:
  /// Throws std::invalid_argument("key: reason") when p.validate() fails.
  explicit Egomotion(const EgomotionParams& p);

  /// Adds one vehicle state to the history. Returns false (and counts) when it has
  /// a non-finite field, a zero quaternion, or a stamp not newer than the newest.
  bool add_state(const VehicleState& s);

  /// Camera pose at `stamp` from the history, without the out-of-order check and
  /// without counting: with compensation, the closest state before the stamp is
  /// propagated forward (eq. 8) and, when a newer state exists, blended with it
  /// propagated backward (weight (stamp - t0) / (t1 - t0), translation linear,
  /// rotation slerp) — exact for constant-acceleration motion; without a newer
  /// state, extrapolated from the newest. With compensation off, the pose of the
  /// newest state in the history as is (the latest state message, whatever its
  /// gap to the cloud stamp: what an uncompensated pipeline uses). Returns
  /// kNoState, kStaleState or kAngularRateGate when it cannot.
  EgoStatus camera_pose_at(TimeS stamp, CameraPoseEstimate& out) const;

  /// Places a camera-frame cloud in E (see WorldCloud). On a rejection out.cloud is
  /// emptied and the status counted; the previous frame is kept for overlap.
  EgoStatus process(const Cloud& camera_cloud, WorldCloud& out);

  const EgomotionParams& params() const { return params_; }
  const EgoCounters& counters() const { return counters_; }
  std::size_t history_size() const { return count_; }

 private:
  const VehicleState& at(std::size_t i) const {  // 0 = oldest
    return ring_[(head_ + i) % ring_.size()];
  }
  Pose camera_from_body_state(const VehicleState& s) const;

  EgomotionParams params_;
  Pose body_from_optical_;
  std::vector<VehicleState> ring_;
  std::size_t head_ = 0, count_ = 0;
  bool has_last_cloud_ = false;
  TimeS last_cloud_stamp_ = 0;
  // previous accepted frame (its own points in E and its own pose) for overlap
  bool has_prev_frame_ = false;
  TimeS prev_frame_stamp_ = 0;
  Pose prev_frame_pose_ = Pose::Identity();
  std::vector<PointRGB> prev_points_;
  // previous output, for WorldCloud::previous_pose
  bool has_prev_output_ = false;
  TimeS prev_output_stamp_ = 0;
  Pose prev_output_pose_ = Pose::Identity();
  EgoCounters counters_;
};

}  // namespace dynavoid::egomotion
