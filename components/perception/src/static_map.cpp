#include "dynavoid/perception/static_map.hpp"

#include <algorithm>
#include <cmath>

namespace dynavoid::perception {

namespace {
constexpr std::int64_t kBias = 1 << 20;
inline std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x + kBias) << 42) |
         (static_cast<std::uint64_t>(y + kBias) << 21) | static_cast<std::uint64_t>(z + kBias);
}
inline Eigen::Vector3i unpack(std::uint64_t k) {
  return {static_cast<int>(static_cast<std::int64_t>((k >> 42) & 0x1FFFFF) - kBias),
          static_cast<int>(static_cast<std::int64_t>((k >> 21) & 0x1FFFFF) - kBias),
          static_cast<int>(static_cast<std::int64_t>(k & 0x1FFFFF) - kBias)};
}
}  // namespace

void DepthImage::reset(const Intrinsics& intr, int cell_px) {
  cell_px_ = std::max(1, cell_px);
  cols_ = std::max(0, (intr.width + cell_px_ - 1) / cell_px_);
  rows_ = std::max(0, (intr.height + cell_px_ - 1) / cell_px_);
  depth_.assign(static_cast<std::size_t>(cols_) * rows_, std::numeric_limits<float>::infinity());
}

StaticMap::StaticMap(const StaticMapParams& p) : p_(p) {
  voxels_.reserve(static_cast<std::size_t>(std::max(1, p.max_voxels)));
}

std::uint64_t StaticMap::key_of(float x, float y, float z) const {
  const double inv = 1.0 / p_.voxel_size;
  auto c = [&](float v) {
    return static_cast<std::int64_t>(
        std::clamp(std::floor(v * inv), -double(kBias), double(kBias - 1)));
  };
  return pack(c(x), c(y), c(z));
}

void StaticMap::insert(const std::vector<PointRGB>& points, const std::uint32_t* idx,
                       std::size_t n, TimeS t) {
  for (std::size_t k = 0; k < n; ++k) {
    const auto& q = points[idx[k]];
    const std::uint64_t key = key_of(q.x, q.y, q.z);
    auto it = voxels_.find(key);
    if (it == voxels_.end()) {
      if (static_cast<int>(voxels_.size()) >= p_.max_voxels) {
        ++counters_.full_skipped;
        continue;
      }
      it = voxels_.emplace(key, Voxel{}).first;
      ++counters_.inserted;
    }
    it->second.last_seen = t;
    it->second.misses = 0;
    it->second.observed = frame_;
  }
}

bool StaticMap::touch(float x, float y, float z, TimeS t) {
  const auto it = voxels_.find(key_of(x, y, z));
  if (it == voxels_.end()) return false;
  it->second.last_seen = t;
  it->second.misses = 0;
  it->second.observed = frame_;
  return true;
}

bool StaticMap::occupied(float x, float y, float z) const {
  return voxels_.count(key_of(x, y, z)) > 0;
}

void StaticMap::update_view(TimeS t, const ViewProjector& view, const Intrinsics& intr,
                            const DepthImage& depth, const Eigen::Vector3d& centre) {
  const double vs = p_.voxel_size;
  const double r2 = p_.radius * p_.radius;
  const float margin_px = static_cast<float>(p_.depth_cell_px);
  for (auto it = voxels_.begin(); it != voxels_.end();) {
    Voxel& v = it->second;
    const Eigen::Vector3i c = unpack(it->first);
    const Eigen::Vector3d w = (c.cast<double>() + Eigen::Vector3d::Constant(0.5)) * vs;
    if ((w - centre).squaredNorm() > r2 || t - v.last_seen > p_.forget_time) {
      it = voxels_.erase(it);
      ++counters_.forgotten;
      continue;
    }
    if (v.observed != frame_) {
      const Eigen::Vector3f pc = view.to_camera(w.cast<float>());
      if (pc.z() > 0.1f && pc.z() < view.max_range() - static_cast<float>(vs)) {
        const Eigen::Vector2f uv = view.project(pc);
        if (uv.x() >= margin_px && uv.y() >= margin_px && uv.x() < intr.width - margin_px &&
            uv.y() < intr.height - margin_px) {
          const float d = depth.min_depth(uv.x(), uv.y());
          const float tol = static_cast<float>(vs) + 0.02f * pc.z() * pc.z();
          if (d >= pc.z() - tol && d <= pc.z() + tol) {
            v.last_seen = t;  // a surface at the voxel's depth: still there
            v.misses = 0;
            v.observed = frame_;
          } else if (d > pc.z() + tol) {  // seen through (or empty cell): free
            if (++v.misses >= p_.clear_misses) {
              it = voxels_.erase(it);
              ++counters_.cleared;
              continue;
            }
          }  // else occluded: leave it
        }
      }
    }
    ++it;
  }
}

void StaticMap::extract(const Eigen::Vector3d& centre, std::vector<Obstacle>& out) {
  components_.clear();
  ++visit_;
  const double vs = p_.voxel_size;
  for (auto& [key, vox] : voxels_) {
    if (vox.visit == visit_ || vox.observed == frame_) continue;
    vox.visit = visit_;
    Component comp{unpack(key), unpack(key), 0, 0};
    stack_.clear();
    stack_.push_back(key);
    while (!stack_.empty()) {
      const std::uint64_t k = stack_.back();
      stack_.pop_back();
      const Eigen::Vector3i c = unpack(k);
      comp.lo = comp.lo.cwiseMin(c);
      comp.hi = comp.hi.cwiseMax(c);
      ++comp.voxels;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            if (!dx && !dy && !dz) continue;
            const auto it = voxels_.find(pack(c.x() + dx, c.y() + dy, c.z() + dz));
            if (it == voxels_.end() || it->second.visit == visit_ || it->second.observed == frame_)
              continue;
            it->second.visit = visit_;
            stack_.push_back(it->first);
          }
    }
    const Eigen::Vector3d lo = comp.lo.cast<double>() * vs;
    const Eigen::Vector3d hi = (comp.hi.cast<double>() + Eigen::Vector3d::Ones()) * vs;
    const Eigen::Vector3d nearest = centre.cwiseMax(lo).cwiseMin(hi);
    comp.dist2 = (nearest - centre).squaredNorm();
    components_.push_back(comp);
  }
  const std::size_t keep =
      std::min(components_.size(), static_cast<std::size_t>(std::max(0, p_.max_obstacles)));
  std::partial_sort(components_.begin(), components_.begin() + keep, components_.end(),
                    [](const Component& a, const Component& b) { return a.dist2 < b.dist2; });
  for (std::size_t i = 0; i < keep; ++i) {
    const auto& comp = components_[i];
    Obstacle o;
    o.id = 0;
    o.cls = ObstacleClass::kStatic;
    o.from_static_map = true;
    o.aabb_min = comp.lo.cast<double>() * vs;
    o.aabb_max = (comp.hi.cast<double>() + Eigen::Vector3d::Ones()) * vs;
    o.position = 0.5 * (o.aabb_min + o.aabb_max);
    o.track_point = o.position;
    o.point_count = comp.voxels;
    const double s2 = vs * vs / 12.0;  // voxel quantisation variance
    o.covariance.diagonal() << s2, s2, s2, 0, 0, 0;
    out.push_back(o);
  }
}

}  // namespace dynavoid::perception
