#include "dynavoid/planner/forbidden_pyramid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dynavoid::planner {

namespace {
constexpr double kPush = 1e-6;  // proposals sit this far outside their plane, m/s
}

ForbiddenPyramid::Kind ForbiddenPyramid::build(const Eigen::Vector3d& apex,
                                               const Eigen::Vector3d& box_min,
                                               const Eigen::Vector3d& box_max,
                                               double escape_speed, int escape_faces,
                                               double velocity_margin) {
  apex_ = apex;
  escape_speed_ = escape_speed;
  margin_ = std::isfinite(velocity_margin) ? std::max(0.0, velocity_margin) : 0.0;
  shift_.fill(0);
  f_shift_ = 0;
  kind_ = Kind::kInvalid;
  if (!apex.allFinite() || !box_min.allFinite() || !box_max.allFinite()) return kind_;
  if ((box_max - box_min).minCoeff() <= 0) return kind_;

  // Apex inside the inflated box: escape along the face of least penetration (or one
  // of the nearest faces, escape_faces > 1).
  if ((apex.array() > box_min.array()).all() && (apex.array() < box_max.array()).all()) {
    std::array<std::pair<double, Eigen::Vector3d>, 6> faces;
    for (int i = 0; i < 3; ++i) {
      faces[2 * i] = {box_max[i] - apex[i], Eigen::Vector3d::Unit(i)};
      faces[2 * i + 1] = {apex[i] - box_min[i], -Eigen::Vector3d::Unit(i)};
    }
    std::stable_sort(faces.begin(), faces.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    exit_n_ = faces[0].second;
    n_exits_ = 0;
    const int limit = std::clamp(escape_faces, 1, 4);
    for (const auto& [depth, n] : faces)
      if (n_exits_ < limit && (n_exits_ == 0 || depth <= 2 * faces[0].first + 0.1)) exits_[n_exits_++] = n;
    kind_ = Kind::kInside;
    return kind_;
  }

  const Eigen::Vector3d c = 0.5 * (box_min + box_max);
  std::array<Eigen::Vector3d, 8> w;  // corners relative to the apex
  for (int k = 0; k < 8; ++k)
    w[k] = Eigen::Vector3d((k & 1) ? box_max.x() : box_min.x(), (k & 2) ? box_max.y() : box_min.y(),
                           (k & 4) ? box_max.z() : box_min.z()) -
           apex;
  const Eigen::Vector3d closest = apex.cwiseMax(box_min).cwiseMin(box_max);
  const double d_closest = (closest - apex).norm();

  // Forward = line of sight to the centre; fall back to the closest point direction
  // when a corner would be (nearly) behind the apex.
  f_ = (c - apex).normalized();
  double min_depth = std::numeric_limits<double>::infinity();
  for (const auto& wk : w) min_depth = std::min(min_depth, wk.dot(f_));
  if (min_depth < 0.2 * d_closest) {
    f_ = (closest - apex) / d_closest;
    min_depth = std::numeric_limits<double>::infinity();
    for (const auto& wk : w) min_depth = std::min(min_depth, wk.dot(f_));
  }
  near_depth_ = std::max(0.0, min_depth);

  Eigen::Vector3d r = f_.cross(Eigen::Vector3d::UnitZ());
  if (r.norm() < 1e-6) r = f_.cross(Eigen::Vector3d::UnitX());
  r.normalize();
  const Eigen::Vector3d u = r.cross(f_);

  // Central projection of the corners: tangent extents along right and up.
  double r_lo = std::numeric_limits<double>::infinity(), r_hi = -r_lo, u_lo = r_lo, u_hi = -r_lo;
  for (const auto& wk : w) {
    const double depth = wk.dot(f_);
    const double tr = wk.dot(r) / depth, tu = wk.dot(u) / depth;
    r_lo = std::min(r_lo, tr), r_hi = std::max(r_hi, tr);
    u_lo = std::min(u_lo, tu), u_hi = std::max(u_hi, tu);
  }
  // Base plane through the centre perpendicular to f (eq. 11 vertices).
  const double d_c = (c - apex).dot(f_);
  vt_[0] = apex + d_c * (f_ + r_hi * r + u_hi * u);
  vt_[1] = apex + d_c * (f_ + r_lo * r + u_hi * u);
  vt_[2] = apex + d_c * (f_ + r_lo * r + u_lo * u);
  vt_[3] = apex + d_c * (f_ + r_hi * r + u_lo * u);

  const Eigen::Vector3d inside_dir =
      f_ + 0.5 * (r_lo + r_hi) * r + 0.5 * (u_lo + u_hi) * u;  // axis of the pyramid
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d e1 = vt_[i] - apex, e2 = vt_[(i + 1) % 4] - apex;
    // Eq. 12: C^p = (vt_1 - p_0) x (vt_2 - p_0), written component-wise in the paper.
    Eigen::Vector3d C(e1.y() * e2.z() - e2.y() * e1.z(), e1.z() * e2.x() - e2.z() * e1.x(),
                      e1.x() * e2.y() - e2.x() * e1.y());
    if (C.dot(inside_dir) > 0) C = -C;  // orient outward
    C_[i] = C;
    n_[i] = C.normalized();
    cd_[i] = -C.dot(apex);  // eq. 13
    shift_[i] = margin_ * n_[i].head<2>().norm();
  }
  f_shift_ = margin_ * f_.head<2>().norm();
  kind_ = Kind::kPyramid;
  return kind_;
}

bool ForbiddenPyramid::contains(const Eigen::Vector3d& v_rel) const {
  switch (kind_) {
    case Kind::kPyramid:
      for (int i = 0; i < 4; ++i)
        if (n_[i].dot(v_rel) - shift_[i] >= -1e-9) return false;
      return true;
    case Kind::kInside:
      for (int i = 0; i < n_exits_; ++i)
        if (v_rel.dot(exits_[i]) >= escape_speed_ - 1e-9) return false;
      return true;
    default:
      return false;
  }
}

bool ForbiddenPyramid::violated(const Eigen::Vector3d& v_rel, double horizon_s) const {
  if (!contains(v_rel)) return false;
  if (kind_ == Kind::kInside) return true;
  return (v_rel.dot(f_) + f_shift_) * horizon_s >= near_depth_;
}

int ForbiddenPyramid::proposals(const Eigen::Vector3d& v_rel,
                                std::array<PyramidProposal, 4>& out) const {
  if (kind_ == Kind::kInside) {
    for (int i = 0; i < n_exits_; ++i) {
      const double along = v_rel.dot(exits_[i]);
      out[i].v_rel = v_rel + exits_[i] * (escape_speed_ + kPush - along);
      out[i].cost = std::abs(escape_speed_ - along);
      out[i].exit_normal = exits_[i];
    }
    return n_exits_;
  }
  if (kind_ != Kind::kPyramid) return 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& C = C_[i];
    const double cn = C.norm();
    // C^p (v_rel + p̂_n)^T + c^p_d, less the plane's outward move by the margin
    const double s = C.dot(v_rel + apex_) + cd_[i] - shift_[i] * cn;
    out[i].cost = std::abs(s) / cn;                          // eq. 14
    out[i].v_rel = v_rel - C * (s / (cn * cn)) + n_[i] * kPush;  // eq. 15 (+ push)
  }
  return 4;
}

}  // namespace dynavoid::planner
