#include "dynavoid/perception/shape_registration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dynavoid::perception {

std::optional<Eigen::Vector3d> ShapeRegistration::translation(
    const std::vector<Eigen::Vector3f>& from, const std::vector<Eigen::Vector3f>& to,
    const Eigen::Vector3d& guess) {
  inlier_share_ = 0;
  if (from.empty() || to.empty() || !guess.allFinite() || !(p_.cell > 0)) return std::nullopt;
  // Grid over `from`'s box, one cell of margin; a bound on its size (a wide cluster
  // gets coarser cells, never a huge table).
  // Non-finite points (never from Perception, which drops them first) are skipped.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (const auto& q : from)
    if (q.allFinite()) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  if (!(lo.array() <= hi.array()).all()) return std::nullopt;
  float cell = static_cast<float>(p_.cell);
  constexpr double kMaxCells = 1 << 16;
  const auto cells_for = [&](float c) {
    const Eigen::Vector3f n = ((hi - lo) / c).array().floor() + 3.0f;
    return static_cast<double>(n.x()) * n.y() * n.z();
  };
  while (cells_for(cell) > kMaxCells) cell *= 1.5f;
  origin_ = lo - Eigen::Vector3f::Constant(cell);
  dims_ = (((hi - lo) / cell).array().floor() + 3.0f).cast<int>();
  const std::size_t n_cells = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  const float inv = 1.0f / cell;
  const auto cell_of = [&](const Eigen::Vector3f& q, Eigen::Vector3i& c) {
    if (!q.allFinite()) return false;
    c = ((q - origin_) * inv).array().floor().cast<int>();
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  };
  const auto index = [&](const Eigen::Vector3i& c) {
    return (static_cast<std::size_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  };
  start_.assign(n_cells + 1, 0);
  Eigen::Vector3i c;
  for (const auto& q : from)
    if (cell_of(q, c)) ++start_[index(c) + 1];
  for (std::size_t i = 0; i < n_cells; ++i) start_[i + 1] += start_[i];
  order_.resize(from.size());
  cursor_.assign(start_.begin(), start_.end() - 1);
  for (std::uint32_t i = 0; i < from.size(); ++i)
    if (cell_of(from[i], c)) order_[cursor_[index(c)]++] = i;

  // Calls f(j) for every index j of `from` in the 27 cells around q; false when q is
  // off the grid.
  const auto for_each_near = [&](const Eigen::Vector3f& q, auto&& f) {
    Eigen::Vector3i qc;
    if (!cell_of(q, qc)) return false;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i nc = qc + Eigen::Vector3i(dx, dy, dz);
          if ((nc.array() < 0).any() || (nc.array() >= dims_.array()).any()) continue;
          const std::size_t k = index(nc);
          for (std::uint32_t j = start_[k]; j < start_[k + 1]; ++j) f(order_[j]);
        }
    return true;
  };

  Eigen::Vector3d d = guess;
  const int rounds = std::max(1, p_.iterations);
  const double shrink = rounds > 1 ? std::pow(p_.inlier_end / p_.inlier_start, 1.0 / (rounds - 1)) : 1.0;
  double inlier = std::min(p_.inlier_start, static_cast<double>(cell));
  std::size_t paired = 0;
  for (int r = 0; r < rounds; ++r, inlier = std::max(p_.inlier_end, inlier * shrink)) {
    const Eigen::Vector3f df = d.cast<float>();
    const float lim2 = static_cast<float>(inlier * inlier);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    paired = 0;
    for (const auto& q : to) {
      const Eigen::Vector3f qs = q - df;  // q's partner is looked for in `from`'s frame
      float best = lim2;
      std::int64_t bi = -1;
      for_each_near(qs, [&](std::uint32_t j) {
        const float e = (from[j] - qs).squaredNorm();
        if (e < best) best = e, bi = j;
      });
      if (bi < 0) continue;
      sum += (qs - from[static_cast<std::size_t>(bi)]).cast<double>();
      ++paired;
    }
    if (paired == 0) return std::nullopt;
    const Eigen::Vector3d step = sum / static_cast<double>(paired);
    d += step;
    if (step.norm() < 1e-3 && inlier <= p_.inlier_end + 1e-9) break;
  }
  inlier_share_ = static_cast<double>(paired) / static_cast<double>(to.size());
  if (inlier_share_ < p_.min_inlier_share) return std::nullopt;

  // The common surface's centroids: the pairs' mean offset snaps to the voxel lattice.
  const Eigen::Vector3f df = d.cast<float>();
  const float lim2 = static_cast<float>(p_.common_radius * p_.common_radius);
  used_.assign(from.size(), 0);
  Eigen::Vector3d sum_to = Eigen::Vector3d::Zero(), sum_from = Eigen::Vector3d::Zero();
  std::size_t n_to = 0, n_from = 0;
  for (const auto& q : to) {
    const Eigen::Vector3f qs = q - df;
    bool any = false;
    for_each_near(qs, [&](std::uint32_t j) {
      if ((from[j] - qs).squaredNorm() >= lim2) return;
      any = true;
      if (!used_[j]) {
        used_[j] = 1;
        sum_from += from[j].cast<double>();
        ++n_from;
      }
    });
    if (any) {
      sum_to += q.cast<double>();
      ++n_to;
    }
  }
  if (n_to > 0 && n_from > 0)
    d = sum_to / static_cast<double>(n_to) - sum_from / static_cast<double>(n_from);
  return d;
}

}  // namespace dynavoid::perception
