#include "dynavoid/egomotion/params.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace dynavoid::egomotion {

Eigen::Matrix3d flu_from_optical() {
  Eigen::Matrix3d m;
  // columns: optical x (right) = -y_flu, optical y (down) = -z_flu, optical z = x_flu
  m << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return m;
}

Pose body_from_optical(const CameraMount& m) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const Eigen::Matrix3d r_mount =
      (Eigen::AngleAxisd(m.rpy_deg[2] * kDeg, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(m.rpy_deg[1] * kDeg, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(m.rpy_deg[0] * kDeg, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  Pose t = Pose::Identity();
  t.linear() = r_mount * flu_from_optical();
  t.translation() = Eigen::Vector3d(m.xyz[0], m.xyz[1], m.xyz[2]);
  return t;
}

runtime::Validation EgomotionParams::validate() const {
  using namespace runtime;
  if (auto v = first_invalid({require_positive("omega_max", omega_max),
                              require_positive("state_max_age", state_max_age),
                              require_range("history_length", history_length, 2, 100000),
                              require_positive("overlap_max_gap", overlap_max_gap)}))
    return v;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(mount.xyz[i]))
      return Invalid{"mount.xyz", "must be finite"};
    if (!(std::fabs(mount.rpy_deg[i]) <= 360.0))
      return Invalid{"mount.rpy_deg", "must be finite, in [-360, 360] deg (got " +
                                          std::to_string(mount.rpy_deg[i]) + ")"};
  }
  return std::nullopt;
}

void read(runtime::ParamReader& r, EgomotionParams& p) {
  r.get("omega_max", p.omega_max);
  r.get("state_max_age", p.state_max_age);
  r.get("history_length", p.history_length);
  r.get("overlap", p.overlap);
  r.get("overlap_max_gap", p.overlap_max_gap);
  r.get("compensation", p.compensation);
  runtime::ParamReader m = r.child("mount");
  m.get("xyz", p.mount.xyz);
  m.get("rpy_deg", p.mount.rpy_deg);
  m.finish();
}

}  // namespace dynavoid::egomotion
