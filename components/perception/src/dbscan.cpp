#include "dynavoid/perception/dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dynavoid::perception {

namespace {
constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
constexpr std::int64_t kCellBias = 1 << 20;  // 21 bits per axis

inline std::int64_t cell_coord(float v, float inv_eps) {
  const double c = std::floor(static_cast<double>(v) * inv_eps);
  // Points beyond +-2^20 cells share the border cell: still exact (distances are
  // checked), only slower. Keeps the key packing valid for any finite input.
  return static_cast<std::int64_t>(std::clamp(c, -double(kCellBias), double(kCellBias - 1)));
}
inline std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x + kCellBias) << 42) |
         (static_cast<std::uint64_t>(y + kCellBias) << 21) |
         static_cast<std::uint64_t>(z + kCellBias);
}
inline std::uint64_t hash64(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  return k;
}
}  // namespace

std::uint32_t Dbscan::cell_id(std::uint64_t key) {
  std::uint64_t h = hash64(key) & table_mask_;
  while (true) {
    if (table_keys_[h] == key) return table_vals_[h];
    if (table_keys_[h] == kEmpty) {
      table_keys_[h] = key;
      const auto id = static_cast<std::uint32_t>(cell_keys_.size());
      table_vals_[h] = id;
      cell_keys_.push_back(key);
      return id;
    }
    h = (h + 1) & table_mask_;
  }
}

int Dbscan::lookup(std::uint64_t key) const {
  std::uint64_t h = hash64(key) & table_mask_;
  while (true) {
    if (table_keys_[h] == key) return static_cast<int>(table_vals_[h]);
    if (table_keys_[h] == kEmpty) return -1;
    h = (h + 1) & table_mask_;
  }
}

int Dbscan::find(int i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];
    i = parent_[i];
  }
  return i;
}

int Dbscan::run(const std::vector<PointRGB>& points, float eps, int min_pts) {
  const std::size_t n = points.size();
  labels_.assign(n, kNoise);
  core_orig_.assign(n, 0);
  num_clusters_ = 0;
  if (n == 0) return 0;
  const float inv_eps = 1.0f / eps;
  const float eps2 = eps * eps;

  // 1. Grid hash: one cell id per point.
  std::size_t cap = 64;
  while (cap < 2 * n) cap <<= 1;
  table_keys_.assign(cap, kEmpty);
  table_vals_.resize(cap);
  table_mask_ = cap - 1;
  cell_keys_.clear();
  cell_of_point_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = points[i];
    cell_of_point_[i] = cell_id(
        pack(cell_coord(p.x, inv_eps), cell_coord(p.y, inv_eps), cell_coord(p.z, inv_eps)));
  }
  const std::size_t ncell = cell_keys_.size();

  // 2. Counting sort of the points by cell (contiguous memory per cell).
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_point_[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  sx_.resize(n);
  sy_.resize(n);
  sz_.resize(n);
  orig_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t s = cell_cursor_[cell_of_point_[i]]++;
    sx_[s] = points[i].x;
    sy_[s] = points[i].y;
    sz_[s] = points[i].z;
    orig_[s] = static_cast<std::uint32_t>(i);
  }

  // 3. The (up to) 27 neighbour cells of every occupied cell.
  nb_start_.assign(ncell + 1, 0);
  nb_cells_.clear();
  for (std::size_t c = 0; c < ncell; ++c) {
    const std::uint64_t k = cell_keys_[c];
    const std::int64_t cx = static_cast<std::int64_t>((k >> 42) & 0x1FFFFF) - kCellBias;
    const std::int64_t cy = static_cast<std::int64_t>((k >> 21) & 0x1FFFFF) - kCellBias;
    const std::int64_t cz = static_cast<std::int64_t>(k & 0x1FFFFF) - kCellBias;
    nb_cells_.push_back(static_cast<std::uint32_t>(c));  // own cell first (early exit)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const std::int64_t x = cx + dx, y = cy + dy, z = cz + dz;
          if (x < -kCellBias || x >= kCellBias || y < -kCellBias || y >= kCellBias ||
              z < -kCellBias || z >= kCellBias)
            continue;
          const int nb = lookup(pack(x, y, z));
          if (nb >= 0) nb_cells_.push_back(static_cast<std::uint32_t>(nb));
        }
    nb_start_[c + 1] = static_cast<std::uint32_t>(nb_cells_.size());
  }

  // 4. Core points (neighbour count with early exit at min_pts).
  core_.assign(n, 0);
  const int need = min_pts;
  for (std::size_t c = 0; c < ncell; ++c) {
    for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
      const float x = sx_[s], y = sy_[s], z = sz_[s];
      int count = 0;
      for (std::uint32_t b = nb_start_[c]; b < nb_start_[c + 1] && count < need; ++b) {
        const std::uint32_t cn = nb_cells_[b];
        const int j0 = static_cast<int>(cell_start_[cn]), e = static_cast<int>(cell_start_[cn + 1]);
        const float* px = sx_.data();
        const float* py = sy_.data();
        const float* pz = sz_.data();
        int cnt = 0;  // branch-free, vectorisable
        for (int j = j0; j < e; ++j) {
          const float dx = px[j] - x, dy = py[j] - y, dz = pz[j] - z;
          cnt += (dx * dx + dy * dy + dz * dz <= eps2) ? 1 : 0;
        }
        count += cnt;
      }
      core_[s] = count >= need ? 1 : 0;
    }
  }

  // 5. Union-find over eps-linked core pairs.
  //  a) pairs inside each cell; a cell whose cores then share one set is "uniform"
  //     (it stays so: sets only merge);
  //  b) pairs of neighbouring cells (each pair once): two uniform cells already in
  //     one set are skipped, two uniform cells in different sets need only one
  //     eps-close core pair (search stops at the first); otherwise every pair.
  parent_.resize(n);
  for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<int>(i);
  auto unite = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  };
  auto close = [&](std::uint32_t a, std::uint32_t b) {
    const float dx = sx_[b] - sx_[a], dy = sy_[b] - sy_[a], dz = sz_[b] - sz_[a];
    return dx * dx + dy * dy + dz * dz <= eps2;
  };
  cell_rep_.assign(ncell, -1);      // a core point of the cell, -1 when none
  cell_uniform_.assign(ncell, 0);
  for (std::size_t c = 0; c < ncell; ++c) {
    const std::uint32_t b0 = cell_start_[c], e = cell_start_[c + 1];
    for (std::uint32_t s = b0; s < e; ++s) {
      if (!core_[s]) continue;
      if (cell_rep_[c] < 0) cell_rep_[c] = static_cast<int>(s);
      int rs = find(static_cast<int>(s));
      for (std::uint32_t j = s + 1; j < e; ++j) {
        if (!core_[j] || parent_[j] == rs || !close(s, j)) continue;
        const int rj = find(static_cast<int>(j));
        if (rj == rs) continue;
        parent_[std::max(rs, rj)] = std::min(rs, rj);
        rs = std::min(rs, rj);
      }
    }
    if (cell_rep_[c] < 0) continue;
    const int r = find(cell_rep_[c]);
    bool uniform = true;
    for (std::uint32_t s = b0; s < e && uniform; ++s)
      if (core_[s] && find(static_cast<int>(s)) != r) uniform = false;
    cell_uniform_[c] = uniform ? 1 : 0;
  }
  for (std::size_t c = 0; c < ncell; ++c) {
    if (cell_rep_[c] < 0) continue;
    const std::uint32_t b0 = cell_start_[c], e0 = cell_start_[c + 1];
    for (std::uint32_t b = nb_start_[c] + 1; b < nb_start_[c + 1]; ++b) {  // skip own cell
      const std::uint32_t cn = nb_cells_[b];
      if (cn < c || cell_rep_[cn] < 0) continue;
      const std::uint32_t b1 = cell_start_[cn], e1 = cell_start_[cn + 1];
      if (cell_uniform_[c] && cell_uniform_[cn]) {
        if (find(cell_rep_[c]) == find(cell_rep_[cn])) continue;
        bool linked = false;
        for (std::uint32_t s = b0; s < e0 && !linked; ++s) {
          if (!core_[s]) continue;
          for (std::uint32_t j = b1; j < e1; ++j)
            if (core_[j] && close(s, j)) {
              unite(static_cast<int>(s), static_cast<int>(j));
              linked = true;
              break;
            }
        }
        continue;
      }
      for (std::uint32_t s = b0; s < e0; ++s) {
        if (!core_[s]) continue;
        for (std::uint32_t j = b1; j < e1; ++j)
          if (core_[j] && close(s, j)) unite(static_cast<int>(s), static_cast<int>(j));
      }
    }
  }

  // 6. Number the clusters in the order of their lowest-index core point.
  std::vector<std::uint32_t>& pos_of_orig = cell_cursor_;  // reuse as scratch
  pos_of_orig.resize(n);
  for (std::size_t s = 0; s < n; ++s) pos_of_orig[orig_[s]] = static_cast<std::uint32_t>(s);
  root_label_.assign(n, kNoise);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t s = pos_of_orig[i];
    if (!core_[s]) continue;
    core_orig_[i] = 1;
    const int r = find(static_cast<int>(s));
    if (root_label_[r] == kNoise) root_label_[r] = num_clusters_++;
    labels_[i] = root_label_[r];
  }

  // 7. Border points: the nearest core point within eps (ties: lower input index).
  for (std::size_t c = 0; c < ncell; ++c) {
    for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
      if (core_[s]) continue;
      const float x = sx_[s], y = sy_[s], z = sz_[s];
      float best = std::numeric_limits<float>::infinity();
      std::uint32_t best_orig = 0;
      int best_s = -1;
      for (std::uint32_t b = nb_start_[c]; b < nb_start_[c + 1]; ++b) {
        const std::uint32_t cn = nb_cells_[b];
        const std::uint32_t e = cell_start_[cn + 1];
        for (std::uint32_t j = cell_start_[cn]; j < e; ++j) {
          if (!core_[j]) continue;
          const float dx = sx_[j] - x, dy = sy_[j] - y, dz = sz_[j] - z;
          const float d2 = dx * dx + dy * dy + dz * dz;
          if (d2 > eps2) continue;
          if (d2 < best || (d2 == best && orig_[j] < best_orig)) {
            best = d2;
            best_orig = orig_[j];
            best_s = static_cast<int>(j);
          }
        }
      }
      if (best_s >= 0) labels_[orig_[s]] = root_label_[find(best_s)];
    }
  }
  return num_clusters_;
}

}  // namespace dynavoid::perception
