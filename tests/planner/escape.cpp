#include "escape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dynavoid::diag {

const std::vector<sim::Part>& ObstaclePath::at(double t) const {
  static const std::vector<sim::Part> kNone;
  if (parts.empty()) return kNone;
  const double k = std::round((t - t0) / dt);
  const auto i = static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(parts.size() - 1)));
  return parts[i];
}

ObstaclePath sample_obstacle_path(sim::World& world, std::uint32_t id, double t0, double t1, double dt) {
  ObstaclePath path;
  path.t0 = t0;
  path.dt = dt;
  if (id < 1 || id > world.obstacles().size() || !(dt > 0) || t1 < t0) return path;
  const auto n = static_cast<std::size_t>(std::floor((t1 - t0) / dt + 1e-9)) + 1;
  path.parts.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    world.update(t0 + dt * static_cast<double>(k));
    const sim::ObstacleState& o = world.obstacles()[id - 1];
    path.parts.emplace_back(world.parts().begin() + o.part_begin, world.parts().begin() + o.part_end);
  }
  return path;
}

namespace {

double clearance(const std::vector<sim::Part>& parts, const Eigen::Vector3d& p, double radius) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& part : parts) d = std::min(d, sim::signed_distance(part, p) - radius);
  return d;
}

// The minimum clearance along one manoeuvre toward target acceleration A; stops early
// once it is no longer positive.
double fly(const Kinematics& s, const Eigen::Vector3d& A, double t_start, const ObstaclePath& path, double radius,
           const EscapeLimits& lim) {
  Eigen::Vector3d p = s.p, v = s.v, a = s.a;
  const double z_floor = std::min(lim.z_min, s.p.z());
  const double da = lim.j_max * lim.dt;
  double worst = clearance(path.at(t_start), p, radius);
  for (double t = t_start + lim.dt; t <= path.t_end() + 1e-9 && worst > 0; t += lim.dt) {
    const Eigen::Vector3d to = A - a;
    const double n = to.norm();
    a = n <= da ? A : Eigen::Vector3d(a + to * (da / n));
    v += a * lim.dt;
    const double speed = v.norm();
    if (speed > lim.v_max) v *= lim.v_max / speed;
    p += v * lim.dt;
    if (p.z() < z_floor) p.z() = z_floor, v.z() = std::max(0.0, v.z());
    worst = std::min(worst, clearance(path.at(t), p, radius));
  }
  return worst;
}

}  // namespace

bool escape_exists(const Kinematics& s, double t_start, const ObstaclePath& path, double radius,
                   const EscapeLimits& lim, double* best_clearance) {
  std::vector<Eigen::Vector3d> targets;
  targets.emplace_back(Eigen::Vector3d::Zero());
  if (s.v.norm() > 1e-6) targets.emplace_back(-lim.a_max * s.v.normalized());
  const int n = std::max(1, lim.directions);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d u(r * std::cos(golden * i), r * std::sin(golden * i), z);
    for (double m : {1.0, 0.5}) targets.emplace_back(m * lim.a_max * u);
  }
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& A : targets) {
    best = std::max(best, fly(s, A, t_start, path, radius, lim));
    if (best > 0 && !best_clearance) break;
  }
  if (best_clearance) *best_clearance = best;
  return best > 0;
}

}  // namespace dynavoid::diag
