#include "dynavoid/common/convert.hpp"

#include <cmath>

namespace dynavoid::convert {

namespace {
template <class Arr>
Eigen::Vector3d v3(const Arr& a) {
  return {a[0], a[1], a[2]};
}
template <class Arr>
void set3(Arr& a, const Eigen::Vector3d& v) {
  a[0] = v.x();
  a[1] = v.y();
  a[2] = v.z();
}
}  // namespace

void push3(std::vector<float>& s, const Eigen::Vector3d& v) {
  s.push_back(static_cast<float>(v.x()));
  s.push_back(static_cast<float>(v.y()));
  s.push_back(static_cast<float>(v.z()));
}

Eigen::Vector3d at3(const std::vector<float>& s, std::size_t i) {
  return {s[3 * i], s[3 * i + 1], s[3 * i + 2]};
}

void to_msg(TimeS t, msg::Time& m) {
  double sec = std::floor(t);
  double ns = std::round((t - sec) * 1e9);
  if (ns >= 1e9) {
    sec += 1;
    ns -= 1e9;
  }
  m.sec(static_cast<std::int32_t>(sec));
  m.nanosec(static_cast<std::uint32_t>(ns));
}

TimeS from_msg(const msg::Time& m) {
  return static_cast<double>(m.sec()) + 1e-9 * static_cast<double>(m.nanosec());
}

void to_msg(const VehicleState& s, msg::VehicleState& m) {
  to_msg(s.stamp, m.header().stamp());
  m.header().frame_id("E");
  set3(m.position(), s.p);
  set3(m.velocity(), s.v);
  set3(m.acceleration(), s.a);
  m.orientation() = {s.q.w(), s.q.x(), s.q.y(), s.q.z()};
  set3(m.angular_velocity(), s.omega);
}

VehicleState from_msg(const msg::VehicleState& m) {
  VehicleState s;
  s.stamp = from_msg(m.header().stamp());
  s.p = v3(m.position());
  s.v = v3(m.velocity());
  s.a = v3(m.acceleration());
  if (!s.a.allFinite()) s.a.setZero();  // NaN = not provided
  const auto& q = m.orientation();
  s.q = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  if (s.q.norm() > 1e-9) s.q.normalize();
  else s.q.setIdentity();
  s.omega = v3(m.angular_velocity());
  return s;
}

void to_msg(const ObstacleSet& s, msg::ObstacleArray& m) {
  to_msg(s.stamp, m.header().stamp());
  m.header().frame_id("E");
  const std::size_t n = s.obstacles.size();
  m.count(static_cast<std::uint32_t>(n));
  m.id().clear();
  m.classification().clear();
  m.from_static_map().clear();
  m.position().clear();
  m.velocity().clear();
  m.aabb_min().clear();
  m.aabb_max().clear();
  m.track_point().clear();
  m.point_count().clear();
  m.covariance().clear();
  for (const auto& o : s.obstacles) {
    m.id().push_back(o.id);
    m.classification().push_back(static_cast<std::uint8_t>(o.cls));
    m.from_static_map().push_back(o.from_static_map);
    push3(m.position(), o.position);
    push3(m.velocity(), o.velocity);
    push3(m.aabb_min(), o.aabb_min);
    push3(m.aabb_max(), o.aabb_max);
    push3(m.track_point(), o.track_point);
    m.point_count().push_back(o.point_count);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) m.covariance().push_back(static_cast<float>(o.covariance(r, c)));
  }
}

bool from_msg(const msg::ObstacleArray& m, ObstacleSet& out) {
  const std::size_t n = m.count();
  if (m.id().size() != n || m.classification().size() != n || m.position().size() != 3 * n ||
      m.velocity().size() != 3 * n || m.aabb_min().size() != 3 * n ||
      m.aabb_max().size() != 3 * n)
    return false;
  const bool has_static = m.from_static_map().size() == n;
  const bool has_tp = m.track_point().size() == 3 * n;
  const bool has_pc = m.point_count().size() == n;
  const bool has_cov = m.covariance().size() == 36 * n;
  out.stamp = from_msg(m.header().stamp());
  out.obstacles.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Obstacle& o = out.obstacles[i];
    o.id = m.id()[i];
    const auto c = m.classification()[i];
    o.cls = c == 1 ? ObstacleClass::kStatic : c == 2 ? ObstacleClass::kDynamic : ObstacleClass::kUnknown;
    o.from_static_map = has_static ? m.from_static_map()[i] : false;
    o.position = at3(m.position(), i);
    o.velocity = at3(m.velocity(), i);
    o.aabb_min = at3(m.aabb_min(), i);
    o.aabb_max = at3(m.aabb_max(), i);
    o.track_point = has_tp ? at3(m.track_point(), i) : o.position;
    o.point_count = has_pc ? m.point_count()[i] : 0;
    if (has_cov)
      for (int r = 0; r < 6; ++r)
        for (int cc = 0; cc < 6; ++cc) o.covariance(r, cc) = m.covariance()[36 * i + 6 * r + cc];
    else
      o.covariance.setZero();
  }
  return true;
}

void to_msg(const MotionPrimitive& p, msg::MotionPrimitive& m) {
  to_msg(p.t0, m.header().stamp());
  m.header().frame_id("E");
  set3(m.p0(), p.p0);
  set3(m.v0(), p.v0);
  set3(m.a0(), p.a0);
  set3(m.jerk(), p.jerk);
  m.t_v(p.t_v);
  set3(m.v_des(), p.v_des);
  set3(m.waypoint(), p.waypoint);
  m.yaw(p.yaw);
  m.t_hold(p.t_hold);
  set3(m.settle_jerk(), p.settle_jerk);
  m.t_settle(p.t_settle);
}

MotionPrimitive from_msg(const msg::MotionPrimitive& m) {
  MotionPrimitive p;
  p.t0 = from_msg(m.header().stamp());
  p.p0 = v3(m.p0());
  p.v0 = v3(m.v0());
  p.a0 = v3(m.a0());
  p.jerk = v3(m.jerk());
  p.t_v = m.t_v();
  p.v_des = v3(m.v_des());
  p.waypoint = v3(m.waypoint());
  p.yaw = m.yaw();
  p.t_hold = m.t_hold();
  p.settle_jerk = v3(m.settle_jerk());
  p.t_settle = m.t_settle();
  return p;
}

void points_to_msg(const std::vector<PointRGB>& pts, std::vector<float>& xyz,
                   std::vector<std::uint32_t>& rgb) {
  xyz.resize(3 * pts.size());
  rgb.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    xyz[3 * i] = pts[i].x;
    xyz[3 * i + 1] = pts[i].y;
    xyz[3 * i + 2] = pts[i].z;
    rgb[i] = pack_rgb(pts[i].r, pts[i].g, pts[i].b);
  }
}

bool points_from_msg(const std::vector<float>& xyz, const std::vector<std::uint32_t>& rgb,
                     std::vector<PointRGB>& out) {
  out.clear();
  if (xyz.size() % 3 != 0) return false;
  const std::size_t n = xyz.size() / 3;
  if (!rgb.empty() && rgb.size() != n) return false;
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    PointRGB& p = out[i];
    p.x = xyz[3 * i];
    p.y = xyz[3 * i + 1];
    p.z = xyz[3 * i + 2];
    const std::uint32_t c = rgb.empty() ? 0x808080u : rgb[i];
    p.r = static_cast<std::uint8_t>((c >> 16) & 0xff);
    p.g = static_cast<std::uint8_t>((c >> 8) & 0xff);
    p.b = static_cast<std::uint8_t>(c & 0xff);
  }
  return true;
}

void pose_to_arrays(const Pose& T, std::array<double, 3>& p, std::array<double, 4>& q) {
  const Eigen::Vector3d t = T.translation();
  p = {t.x(), t.y(), t.z()};
  const Eigen::Quaterniond qq(T.rotation());
  q = {qq.w(), qq.x(), qq.y(), qq.z()};
}

Pose pose_from_arrays(const std::array<double, 3>& p, const std::array<double, 4>& q) {
  Eigen::Quaterniond qq(q[0], q[1], q[2], q[3]);
  if (qq.norm() < 1e-9) qq.setIdentity();
  qq.normalize();
  Pose T = Pose::Identity();
  T.linear() = qq.toRotationMatrix();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

}  // namespace dynavoid::convert
