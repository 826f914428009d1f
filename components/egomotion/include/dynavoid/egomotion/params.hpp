// Parameters of the ego-motion core (paper section 3.3, Table 2's omega_max).
#pragma once

#include <array>

#include "dynavoid/common/types.hpp"
#include "dynavoid/runtime/config.hpp"

namespace dynavoid::egomotion {

/// Where the camera sits on the body (DESIGN.md 6 `camera.mount`), body FLU.
/// rpy_deg = [roll, pitch, yaw] in degrees: rotations about the body's x (forward),
/// y (left), z (up) axes, composed R_mount = Rz(yaw) * Ry(pitch) * Rx(roll). By the
/// right-hand rule about the left-pointing y axis, a POSITIVE pitch tilts the camera
/// DOWN (as in ROS/URDF). The optical frame then follows from the fixed FLU->optical
/// rotation: optical z = forward (x), optical x = right (-y), optical y = down (-z).
struct CameraMount {
  std::array<double, 3> xyz{0.1, 0.0, 0.0};      ///< m, optical centre in body FLU
  std::array<double, 3> rpy_deg{0.0, 0.0, 0.0};  ///< deg, see above
};

/// The fixed rotation taking optical-frame coordinates to (unmounted) FLU
/// coordinates: columns are optical x, y, z expressed in FLU = (0,-1,0), (0,0,-1), (1,0,0).
Eigen::Matrix3d flu_from_optical();

/// Camera optical frame -> body FLU (the installation matrix):
/// T = [R_mount * flu_from_optical(), xyz].
Pose body_from_optical(const CameraMount& m);

/// All parameters of Egomotion. YAML keys are the field names (config/egomotion.yaml),
/// mount as {xyz: [..], rpy_deg: [..]}.
struct EgomotionParams {
  /// rad/s, angular-rate gate (paper Table 2): clouds are dropped while any body
  /// rate component |omega_i| of the states used exceeds it.
  double omega_max = 1.5;
  /// s, a cloud is rejected when the nearest vehicle state is farther than this
  /// from the cloud stamp (either side).
  double state_max_age = 0.1;
  /// vehicle states kept (ring buffer). At 100 Hz, 64 covers 0.64 s.
  int history_length = 64;
  /// neighbour-frame overlap (paper 3.3): output Pcl_w U Pcl_{w-1}, pose = mean.
  bool overlap = true;
  /// s, the previous frame is overlapped only if it is at most this much older
  /// (after drops, a frame far in the past is not a neighbour).
  double overlap_max_gap = 0.1;
  /// eq. 8 compensation; false = use the newest state's pose as is, the latest
  /// state message whatever its time gap to the cloud (to measure the
  /// uncompensated error).
  bool compensation = true;
  CameraMount mount;

  runtime::Validation validate() const;
};

/// Reads every EgomotionParams key present in r (mount is a nested mapping whose
/// unknown keys are rejected here). Throws runtime::ConfigError on a wrong type.
/// The caller calls r.finish() after reading its own keys.
void read(runtime::ParamReader& r, EgomotionParams& p);

}  // namespace dynavoid::egomotion
