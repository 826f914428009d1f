#include "dynavoid/egomotion/egomotion.hpp"

#include <cmath>
#include <stdexcept>

namespace dynavoid::egomotion {

const char* to_string(EgoStatus s) {
  switch (s) {
    case EgoStatus::kOk: return "ok";
    case EgoStatus::kNoState: return "no_state";
    case EgoStatus::kStaleState: return "stale_state";
    case EgoStatus::kOutOfOrder: return "out_of_order";
    case EgoStatus::kAngularRateGate: return "angular_rate_gate";
    case EgoStatus::kCount: break;
  }
  return "invalid_status";
}

VehicleState propagate(const VehicleState& s, double t_gap) {
  VehicleState o = s;
  o.stamp = s.stamp + t_gap;
  o.p = s.p + s.v * t_gap + 0.5 * s.a * t_gap * t_gap;  // eq. 8
  o.v = s.v + s.a * t_gap;
  const Eigen::Vector3d rot = s.omega * t_gap;  // body frame rotation vector
  const double angle = rot.norm();
  if (angle > 1e-12)
    o.q = (s.q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, rot / angle))).normalized();
  return o;
}

Pose body_pose(const VehicleState& s) {
  Pose t = Pose::Identity();
  t.linear() = s.q.normalized().toRotationMatrix();
  t.translation() = s.p;
  return t;
}

namespace {
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }
bool rates_ok(const VehicleState& s, double omega_max) {
  return (s.omega.array().abs() <= omega_max).all();
}
Pose mean_pose(const Pose& a, const Pose& b) {
  Pose m = Pose::Identity();
  m.translation() = 0.5 * (a.translation() + b.translation());
  m.linear() = Eigen::Quaterniond(a.rotation()).slerp(0.5, Eigen::Quaterniond(b.rotation()))
                   .toRotationMatrix();
  return m;
}
}  // namespace

Egomotion::Egomotion(const EgomotionParams& p) : params_(p) {
  if (auto v = p.validate()) throw std::invalid_argument(v->key + ": " + v->reason);
  body_from_optical_ = body_from_optical(p.mount);
  ring_.resize(static_cast<std::size_t>(p.history_length));
}

bool Egomotion::add_state(const VehicleState& s) {
  ++counters_.states;
  const double qn = s.q.coeffs().norm();
  if (!std::isfinite(s.stamp) || !finite(s.p) || !finite(s.v) || !finite(s.a) ||
      !finite(s.omega) || !std::isfinite(qn) || qn < 1e-6 ||
      (count_ > 0 && !(s.stamp > at(count_ - 1).stamp))) {
    ++counters_.states_rejected;
    return false;
  }
  VehicleState n = s;
  n.q.normalize();
  if (count_ < ring_.size()) {
    ring_[(head_ + count_) % ring_.size()] = n;
    ++count_;
  } else {  // overwrite the oldest
    ring_[head_] = n;
    head_ = (head_ + 1) % ring_.size();
  }
  return true;
}

Pose Egomotion::camera_from_body_state(const VehicleState& s) const {
  return body_pose(s) * body_from_optical_;
}

EgoStatus Egomotion::camera_pose_at(TimeS stamp, CameraPoseEstimate& out) const {
  if (count_ == 0) return EgoStatus::kNoState;
  // Newest state at or before the stamp (index `before`), and the one after it.
  std::size_t after = count_;  // first state with stamp > stamp
  while (after > 0 && at(after - 1).stamp > stamp) --after;
  const bool has_before = after > 0;
  const bool has_after = after < count_;
  const VehicleState* s0 = has_before ? &at(after - 1) : nullptr;
  const VehicleState* s1 = has_after ? &at(after) : nullptr;

  // Staleness: the nearest state in time.
  double nearest = 1e300;
  if (s0) nearest = std::min(nearest, stamp - s0->stamp);
  if (s1) nearest = std::min(nearest, s1->stamp - stamp);
  if (nearest > params_.state_max_age) return EgoStatus::kStaleState;

  const VehicleState& base = s0 ? *s0 : *s1;  // closest before, else oldest after
  out.state_stamp = base.stamp;
  out.t_gap = stamp - base.stamp;
  out.interpolated = false;

  if (!params_.compensation) {
    // What a pipeline without eq. 8 does: the latest vehicle state message as is,
    // whatever its time gap to the cloud (the paper's t_gap is cloud stamp minus the
    // stamp of that latest state).
    const VehicleState& latest = at(count_ - 1);
    out.state_stamp = latest.stamp;
    out.t_gap = stamp - latest.stamp;
    if (!rates_ok(latest, params_.omega_max)) return EgoStatus::kAngularRateGate;
    out.camera_pose = camera_from_body_state(latest);
    return EgoStatus::kOk;
  }

  if (!rates_ok(base, params_.omega_max)) return EgoStatus::kAngularRateGate;
  const VehicleState p0 = propagate(base, out.t_gap);  // eq. 8
  if (s0 && s1) {
    if (!rates_ok(*s1, params_.omega_max)) return EgoStatus::kAngularRateGate;
    const VehicleState p1 = propagate(*s1, stamp - s1->stamp);  // eq. 8, backwards
    const double w = (stamp - s0->stamp) / (s1->stamp - s0->stamp);
    VehicleState m = p0;
    m.p = (1.0 - w) * p0.p + w * p1.p;
    m.q = p0.q.slerp(w, p1.q);
    out.camera_pose = camera_from_body_state(m);
    out.interpolated = true;
  } else {
    out.camera_pose = camera_from_body_state(p0);
  }
  return EgoStatus::kOk;
}

EgoStatus Egomotion::process(const Cloud& camera_cloud, WorldCloud& out) {
  ++counters_.clouds;
  out.cloud.points.clear();
  out.cloud.stamp = camera_cloud.stamp;
  out.cloud_stamp = camera_cloud.stamp;
  out.overlapped = false;
  out.current_points = out.previous_points = 0;
  auto reject = [&](EgoStatus s) {
    ++counters_.by_status[static_cast<std::size_t>(s)];
    return s;
  };
  const TimeS stamp = camera_cloud.stamp;
  if (!std::isfinite(stamp) || (has_last_cloud_ && !(stamp > last_cloud_stamp_)))
    return reject(EgoStatus::kOutOfOrder);
  has_last_cloud_ = true;
  last_cloud_stamp_ = stamp;

  CameraPoseEstimate est;
  const EgoStatus st = camera_pose_at(stamp, est);
  if (st != EgoStatus::kOk) return reject(st);

  // Transform this frame into E.
  const Eigen::Matrix3f r = est.camera_pose.rotation().cast<float>();
  const Eigen::Vector3f t = est.camera_pose.translation().cast<float>();
  const bool overlap = params_.overlap && has_prev_frame_ &&
                       stamp - prev_frame_stamp_ <= params_.overlap_max_gap;
  auto& pts = out.cloud.points;
  const std::size_t need = camera_cloud.points.size() + (overlap ? prev_points_.size() : 0);
  if (pts.capacity() < need) pts.reserve(need);
  for (const PointRGB& p : camera_cloud.points) {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
      ++counters_.nan_points;
      continue;
    }
    const Eigen::Vector3f w = r * Eigen::Vector3f(p.x, p.y, p.z) + t;
    pts.push_back(PointRGB{w.x(), w.y(), w.z(), p.r, p.g, p.b});
  }
  out.current_points = pts.size();
  out.frame_pose = est.camera_pose;
  out.camera_pose = est.camera_pose;
  if (overlap) {  // Pcl_w U Pcl_{w-1}, pose = mean of the two
    pts.insert(pts.end(), prev_points_.begin(), prev_points_.end());
    out.previous_points = prev_points_.size();
    out.camera_pose = mean_pose(prev_frame_pose_, est.camera_pose);
    out.overlapped = true;
  }
  out.t_gap = est.t_gap;
  out.state_stamp = est.state_stamp;
  out.interpolated = est.interpolated;
  out.has_previous = has_prev_output_;
  out.previous_pose = prev_output_pose_;
  out.previous_stamp = prev_output_stamp_;

  // Remember this frame (its own points and pose) and this output.
  prev_points_.assign(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(out.current_points));
  has_prev_frame_ = true;
  prev_frame_stamp_ = stamp;
  prev_frame_pose_ = est.camera_pose;
  has_prev_output_ = true;
  prev_output_stamp_ = stamp;
  prev_output_pose_ = out.camera_pose;
  ++counters_.by_status[static_cast<std::size_t>(EgoStatus::kOk)];
  return EgoStatus::kOk;
}

}  // namespace dynavoid::egomotion
