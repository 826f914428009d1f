#include "dynavoid/sim/world.hpp"

#include <algorithm>
#include <cmath>

#include "dynavoid/sim/random.hpp"

namespace dynavoid::sim {

using Eigen::Vector3d;

namespace {

Vector3d V(const Vec3& a) { return {a[0], a[1], a[2]}; }

std::array<int, 3> seeded_color(std::uint64_t seed, std::uint32_t id) {
  // A saturated colour from a hashed hue, so neighbouring obstacles differ.
  const std::uint64_t h = mix64(seed * 0x9E3779B97F4A7C15ull + id * 0x632BE59BD9B4E019ull + 17);
  const double hue = static_cast<double>(h & 0xFFFF) / 65536.0 * 6.0;
  const double s = 0.45 + 0.4 * static_cast<double>((h >> 16) & 0xFF) / 255.0;
  const double v = 0.55 + 0.4 * static_cast<double>((h >> 24) & 0xFF) / 255.0;
  const int i = static_cast<int>(hue);
  const double f = hue - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i % 6) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  return {static_cast<int>(r * 255), static_cast<int>(g * 255), static_cast<int>(b * 255)};
}

double speed_of(const MotionSpec& m) {
  switch (m.type) {
    case MotionKind::kStatic: return 0;
    case MotionKind::kLine: return V(m.velocity).norm();
    default: return m.speed;
  }
}

}  // namespace

std::vector<ObstacleSpec> expand_obstacles(const Scenario& s) {
  std::vector<ObstacleSpec> out = s.obstacles;
  if (s.crossers && s.crossers->count > 0) {
    const CrossersSpec& c = *s.crossers;
    // Mission direction: first leg, else the start heading.
    Eigen::Vector2d dir(std::cos(s.vehicle_yaw_deg * M_PI / 180), std::sin(s.vehicle_yaw_deg * M_PI / 180));
    if (!s.mission_waypoints.empty()) {
      const Eigen::Vector2d leg(s.mission_waypoints[0][0] - s.vehicle_start[0],
                                s.mission_waypoints[0][1] - s.vehicle_start[1]);
      if (leg.norm() > 1e-6) dir = leg.normalized();
    }
    const Eigen::Vector2d across(-dir.y(), dir.x());
    SplitMix64 rng(mix64(s.seed ^ 0xC7055E75ull));
    const Eigen::Vector2d lo(c.region_min[0], c.region_min[1]), hi(c.region_max[0], c.region_max[1]);
    for (int i = 0; i < c.count; ++i) {
      ObstacleSpec o = c.shape;
      // The crossing point: a random point of the region moved onto the mission line
      // (when that lies inside the region), so every crosser does cross the path.
      Eigen::Vector2d P(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
      const Eigen::Vector2d start(s.vehicle_start[0], s.vehicle_start[1]);
      const Eigen::Vector2d on_path = P - (P - start).dot(across) * across;
      if ((on_path.array() >= lo.array()).all() && (on_path.array() <= hi.array()).all()) P = on_path;
      const double z = rng.uniform(c.region_min[2], c.region_max[2] + 1e-12);
      const double dev = rng.uniform(-25.0, 25.0) * M_PI / 180;
      Eigen::Vector2d u(std::cos(dev) * across.x() - std::sin(dev) * across.y(),
                        std::sin(dev) * across.x() + std::cos(dev) * across.y());
      if (rng.uniform() < 0.5) u = -u;
      // Clip the line P + s u to the region's across extent only (the slab of the axis
      // nearest the across direction): every crosser runs from one side of the region
      // to the other and turns round at its edges, never beside the path. Clipping by
      // the along-path slab as well put the turnaround of a slanted line near the
      // region's ends within a metre of the path, an obstacle that reverses beside
      // the vehicle instead of crossing its way, which the paper's test does not have.
      const int k_across = std::abs(across.x()) >= std::abs(across.y()) ? 0 : 1;
      double s0 = -1e9, s1 = 1e9;
      for (int k = 0; k < 2; ++k) {
        if (k != k_across || std::abs(u[k]) < 1e-12) continue;
        double a = (lo[k] - P[k]) / u[k], b = (hi[k] - P[k]) / u[k];
        if (a > b) std::swap(a, b);
        s0 = std::max(s0, a);
        s1 = std::min(s1, b);
      }
      const Eigen::Vector2d A = P + s0 * u, B = P + s1 * u;
      o.center = {A.x(), A.y(), z};
      o.motion.type = MotionKind::kReciprocate;
      o.motion.to = {B.x(), B.y(), z};
      o.motion.speed = rng.uniform(c.speed[0], c.speed[1]);
      o.motion.phase = rng.uniform();
      if ((B - A).norm() < 1e-3) o.motion = MotionSpec{};  // degenerate region: stand still
      out.push_back(o);
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!out[i].color) out[i].color = seeded_color(s.seed, static_cast<std::uint32_t>(i + 1));
  return out;
}

MotionSample sample_motion(const MotionSpec& m, const Vec3& center, TimeS t) {
  MotionSample out;
  const Vector3d c = V(center);
  out.p = c;
  switch (m.type) {
    case MotionKind::kStatic:
      break;
    case MotionKind::kLine:
      out.v = V(m.velocity);
      out.p = c + out.v * t;
      out.distance = out.v.norm() * t;
      break;
    case MotionKind::kReciprocate: {
      const Vector3d span = V(m.to) - c;
      const double L = span.norm();
      if (L <= 0) break;
      const Vector3d u = span / L;
      if (m.turn_accel > 0) {
        // Trapezoidal speed profile per leg: from rest at one end, accelerate at
        // turn_accel to speed (or to sqrt(a L) on a leg too short to reach it),
        // cruise, decelerate to rest at the other end. Leg time T, cycle 2 T.
        const double a = m.turn_accel;
        const double vp = std::min(m.speed, std::sqrt(a * L));
        const double ta = vp / a, da = 0.5 * vp * ta, tc = (L - 2 * da) / vp;
        const double T = 2 * ta + tc;
        // Path length s and speed along one leg at time tau in [0, T].
        const auto leg = [&](double tau, double& ds) {
          if (tau < ta) {
            ds = a * tau;
            return 0.5 * a * tau * tau;
          }
          if (tau < ta + tc) {
            ds = vp;
            return da + vp * (tau - ta);
          }
          const double r = std::max(T - tau, 0.0);
          ds = a * r;
          return L - 0.5 * a * r * r;
        };
        // Path length travelled from the cycle's start to time x >= 0.
        const auto path = [&](double x) {
          double ds = 0;
          const double legs = std::floor(x / T);
          return legs * L + leg(x - legs * T, ds);
        };
        const double t0 = m.phase * 2 * T;
        const double tt = std::max(t + t0, 0.0);
        const double tau_cycle = std::fmod(tt, 2 * T);
        double ds = 0;
        if (tau_cycle < T) {
          const double s = leg(tau_cycle, ds);
          out.p = c + u * s;
          out.v = u * ds;
        } else {
          const double s = leg(tau_cycle - T, ds);
          out.p = c + u * (L - s);
          out.v = -u * ds;
        }
        out.distance = path(tt) - path(t0);
        break;
      }
      const double s_total = m.speed * t + m.phase * 2 * L;
      const double s = std::fmod(std::max(s_total, 0.0), 2 * L);
      if (s < L) {
        out.p = c + u * s;
        out.v = u * m.speed;
      } else {
        out.p = c + u * (2 * L - s);
        out.v = -u * m.speed;
      }
      out.distance = m.speed * t;
      break;
    }
    case MotionKind::kWaypoints: {
      // Closed polygon center -> points -> center.
      double perimeter = 0;
      const std::size_t n = m.points.size() + 1;
      auto vertex = [&](std::size_t i) { return i % n == 0 ? c : V(m.points[i % n - 1]); };
      for (std::size_t i = 0; i < n; ++i) perimeter += (vertex(i + 1) - vertex(i)).norm();
      if (perimeter <= 0) break;
      double s = std::fmod(std::max(m.speed * t + m.phase * perimeter, 0.0), perimeter);
      for (std::size_t i = 0; i < n; ++i) {
        const Vector3d a = vertex(i), b = vertex(i + 1);
        const double l = (b - a).norm();
        if (s <= l || i + 1 == n) {
          const Vector3d u = l > 0 ? Vector3d((b - a) / l) : Vector3d::Zero();
          out.p = a + u * std::min(s, l);
          out.v = u * m.speed;
          break;
        }
        s -= l;
      }
      out.distance = m.speed * t;
      break;
    }
  }
  return out;
}

void human_parts(double H, double W, double phase, double swing, std::vector<Part>& out) {
  const double bottom = -0.5 * H;
  const double r_leg = 0.13 * W, r_arm = 0.1 * W;
  const double hip_z = bottom + 0.53 * H, shoulder_z = bottom + 0.82 * H;
  const double leg_len = 0.53 * H - r_leg, arm_len = 0.36 * H - r_arm;
  const double s = std::sin(phase);
  const double leg = swing * s, arm = 0.6 * swing * s;
  // Torso and head.
  out.push_back(Part::ellipsoid({0, 0, bottom + 0.68 * H}, {0.24 * W, 0.3 * W, 0.17 * H}));
  const double r_head = 0.065 * H;
  out.push_back(Part::sphere({0, 0, bottom + H - r_head}, r_head));
  // Legs (left +y swings forward with sin(phase), right opposite).
  for (int side : {1, -1}) {
    const double th = side * leg;
    const Vector3d hip(0, side * 0.2 * W, hip_z);
    out.push_back(Part::capsule(hip, hip + leg_len * Vector3d(std::sin(th), 0, -std::cos(th)), r_leg));
  }
  // Arms swing opposite to the leg on the same side.
  for (int side : {1, -1}) {
    const double th = -side * arm;
    const Vector3d sh(0, side * (0.3 * W + r_arm), shoulder_z - r_arm);
    out.push_back(Part::capsule(sh, sh + arm_len * Vector3d(std::sin(th), 0, -std::cos(th)), r_arm));
  }
}

World::World(const Scenario& scenario) : specs_(expand_obstacles(scenario)) {
  obstacles_.resize(specs_.size());
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    ObstacleState& o = obstacles_[i];
    o.id = static_cast<std::uint32_t>(i + 1);
    o.shape = specs_[i].shape;
    o.dynamic = speed_of(specs_[i].motion) > 0;
    const auto& c = *specs_[i].color;
    o.color = {static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
               static_cast<std::uint8_t>(c[2])};
  }
  parts_.reserve(specs_.size() * 6);
  owner_.reserve(specs_.size() * 6);
  update(0);
}

void World::update(TimeS t) {
  if (t == t_) return;
  t_ = t;
  parts_.clear();
  owner_.clear();
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const ObstacleSpec& s = specs_[i];
    ObstacleState& o = obstacles_[i];
    const MotionSample m = sample_motion(s.motion, s.center, t);
    o.center = m.p;
    o.velocity = m.v;
    o.yaw = s.yaw_deg * M_PI / 180;
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(o.yaw, Vector3d::UnitZ()).toRotationMatrix();
    o.part_begin = static_cast<std::uint32_t>(parts_.size());
    switch (s.shape) {
      case ShapeKind::kBox:
        parts_.push_back(Part::box(m.p, 0.5 * V(s.size), Rz));
        break;
      case ShapeKind::kEllipsoid:
        parts_.push_back(Part::ellipsoid(m.p, 0.5 * V(s.size), Rz));
        break;
      case ShapeKind::kCylinder:
        parts_.push_back(Part::cylinder(m.p, s.radius, s.height));
        break;
      case ShapeKind::kSphere:
        parts_.push_back(Part::sphere(m.p, s.radius));
        break;
      case ShapeKind::kHuman: {
        const double speed = m.v.norm();
        if (std::hypot(m.v.x(), m.v.y()) > 1e-9) o.yaw = std::atan2(m.v.y(), m.v.x());
        // Gait: one stride (two steps) per H (0.55 + 0.2 v) metres, so cadence and
        // swing grow with speed (walking ~0.9 Hz, running ~1.4 Hz for H = 1.75 m).
        const double stride = s.height * (0.55 + 0.2 * std::min(speed, 4.0));
        const double phase = 2 * M_PI * m.distance / stride;
        const double swing = speed > 0 ? 0.35 + 0.08 * std::min(speed, 4.0) : 0.0;
        const std::size_t first = parts_.size();
        human_parts(s.height, s.width, phase, swing, parts_);
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.translation() = m.p;
        T.linear() = Eigen::AngleAxisd(o.yaw, Vector3d::UnitZ()).toRotationMatrix();
        for (std::size_t k = first; k < parts_.size(); ++k) parts_[k] = transformed(parts_[k], T);
        break;
      }
    }
    o.part_end = static_cast<std::uint32_t>(parts_.size());
    o.aabb_min = Vector3d::Constant(kNoHit);
    o.aabb_max = Vector3d::Constant(-kNoHit);
    for (std::uint32_t k = o.part_begin; k < o.part_end; ++k) {
      Vector3d lo, hi;
      part_aabb(parts_[k], lo, hi);
      o.aabb_min = o.aabb_min.cwiseMin(lo);
      o.aabb_max = o.aabb_max.cwiseMax(hi);
      owner_.push_back(static_cast<std::uint32_t>(i));
    }
  }
}

double World::clearance(const Vector3d& p, double radius, int* nearest) const {
  double best = kNoHit;
  int who = -1;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const ObstacleState& o = obstacles_[i];
    // The AABB distance is a lower bound of the true distance: skip far obstacles.
    const double box_d = (p - p.cwiseMax(o.aabb_min).cwiseMin(o.aabb_max)).norm();
    if (box_d - radius >= best) continue;
    for (std::uint32_t k = o.part_begin; k < o.part_end; ++k) {
      const double d = signed_distance(parts_[k], p) - radius;
      if (d < best) best = d, who = static_cast<int>(i);
    }
  }
  if (nearest) *nearest = who;
  return best;
}

}  // namespace dynavoid::sim
