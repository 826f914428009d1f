#include "dynavoid/perception/dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dynavoid::perception {

namespace {
constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
constexpr std::int64_t kCellBias = 1 << 20;  // 21 bits per axis
constexpr std::uint32_t kNoCell = std::numeric_limits<std::uint32_t>::max();
// The dense grid is used while its box has at most this many cells, or this many a
// point (4 bytes each; only the occupied ones are touched per run).
constexpr std::size_t kDenseMinCells = 1 << 16;
constexpr double kDenseCellsPerPoint = 32;

inline std::int64_t cell_coord(float v, float inv_eps) {
  // Points beyond +-2^20 cells share the border cell: still exact (distances are
  // checked), only slower. Keeps the key packing valid for any finite input.
  const double c = std::clamp(static_cast<double>(v) * inv_eps, -double(kCellBias), double(kCellBias - 1));
  const auto t = static_cast<std::int64_t>(c);  // floor without the libm call
  return t - (c < static_cast<double>(t) ? 1 : 0);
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

  // 1. Cell coordinates (edge eps) and their bounding box.
  cell_xyz_.resize(3 * n);
  std::int64_t lo[3] = {kCellBias, kCellBias, kCellBias}, hi[3] = {-kCellBias, -kCellBias, -kCellBias};
  for (std::size_t i = 0; i < n; ++i) {
    const float v[3] = {points[i].x, points[i].y, points[i].z};
    for (int a = 0; a < 3; ++a) {
      const std::int64_t c = cell_coord(v[a], inv_eps);
      cell_xyz_[3 * i + a] = static_cast<std::int32_t>(c);
      lo[a] = std::min(lo[a], c);
      hi[a] = std::max(hi[a], c);
    }
  }
  // 2. One cell id per point: a dense grid over the box (padded by one empty cell on
  //    every side, so neighbour reads need no bounds check) when the box is small
  //    against the cloud, as a camera's cloud is; else the hash table.
  for (const std::uint64_t lin : dense_used_) dense_[lin] = kNoCell;  // last run's cells
  dense_used_.clear();
  cell_keys_.clear();
  cell_of_point_.resize(n);
  const std::uint64_t dim[3] = {std::uint64_t(hi[0] - lo[0] + 3), std::uint64_t(hi[1] - lo[1] + 3),
                                std::uint64_t(hi[2] - lo[2] + 3)};
  const double volume = double(dim[0]) * double(dim[1]) * double(dim[2]);
  const bool dense = volume <= std::max(double(kDenseMinCells), kDenseCellsPerPoint * double(n));
  const auto lin_of = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(x - lo[0] + 1) * dim[1] + std::uint64_t(y - lo[1] + 1)) * dim[2] +
           std::uint64_t(z - lo[2] + 1);
  };
  if (dense) {
    const auto cells = static_cast<std::size_t>(volume);
    if (dense_.size() < cells) dense_.resize(cells, kNoCell);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t* c = &cell_xyz_[3 * i];
      const std::uint64_t lin = lin_of(c[0], c[1], c[2]);
      std::uint32_t& id = dense_[lin];
      if (id == kNoCell) {
        id = static_cast<std::uint32_t>(dense_used_.size());
        dense_used_.push_back(lin);
      }
      cell_of_point_[i] = id;
    }
  } else {
    std::size_t cap = 64;
    while (cap < 2 * n) cap <<= 1;
    table_keys_.assign(cap, kEmpty);
    table_vals_.resize(cap);
    table_mask_ = cap - 1;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t* c = &cell_xyz_[3 * i];
      cell_of_point_[i] = cell_id(pack(c[0], c[1], c[2]));
    }
  }
  const std::size_t ncell = dense ? dense_used_.size() : cell_keys_.size();

  // Counting sort of the points by cell (contiguous memory per cell).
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

  // 3. The (up to) 27 neighbour cells of every occupied cell, its own first.
  nb_start_.assign(ncell + 1, 0);
  nb_cells_.clear();
  if (dense) {
    std::int64_t offset[26];
    int k = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          if (dx != 0 || dy != 0 || dz != 0)
            offset[k++] = (std::int64_t(dx) * std::int64_t(dim[1]) + dy) * std::int64_t(dim[2]) + dz;
    for (std::size_t c = 0; c < ncell; ++c) {
      const std::uint64_t lin = dense_used_[c];
      nb_cells_.push_back(static_cast<std::uint32_t>(c));
      for (const std::int64_t o : offset) {
        const std::uint32_t nb = dense_[static_cast<std::uint64_t>(std::int64_t(lin) + o)];
        if (nb != kNoCell) nb_cells_.push_back(nb);
      }
      nb_start_[c + 1] = static_cast<std::uint32_t>(nb_cells_.size());
    }
  } else {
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
        // In blocks of 16, branch-free and vectorisable inside a block, with the
        // early exit between blocks (a dense cell alone often has min_pts).
        int j = j0;
        for (; j + 16 <= e && count < need; j += 16) {
          int cnt = 0;
          for (int k = 0; k < 16; ++k) {
            const float dx = px[j + k] - x, dy = py[j + k] - y, dz = pz[j + k] - z;
            cnt += (dx * dx + dy * dy + dz * dz <= eps2) ? 1 : 0;
          }
          count += cnt;
        }
        if (count < need) {
          int cnt = 0;
          for (; j < e; ++j) {
            const float dx = px[j] - x, dy = py[j] - y, dz = pz[j] - z;
            cnt += (dx * dx + dy * dy + dz * dz <= eps2) ? 1 : 0;
          }
          count += cnt;
        }
      }
      core_[s] = count >= need ? 1 : 0;
    }
  }

  // 5. Union-find over eps-linked core pairs.
  //  a) components inside each cell; a cell whose cores then share one set is "uniform"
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
    // The cell's components by search over its cores not yet reached (each reached
    // core leaves the list, so a dense cell costs little more than one scan); every
    // member's parent is its component's seed.
    pending_.clear();
    for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s)
      if (core_[s]) pending_.push_back(s);
    if (pending_.empty()) continue;
    cell_rep_[c] = static_cast<int>(pending_.front());
    int components = 0;
    while (!pending_.empty()) {
      const std::uint32_t seed = pending_.back();
      pending_.pop_back();
      ++components;
      stack_.assign(1, seed);
      while (!stack_.empty()) {
        const std::uint32_t a = stack_.back();
        stack_.pop_back();
        for (std::size_t i = 0; i < pending_.size();) {
          const std::uint32_t q = pending_[i];
          if (!close(a, q)) {
            ++i;
            continue;
          }
          parent_[q] = static_cast<int>(seed);
          stack_.push_back(q);
          pending_[i] = pending_.back();
          pending_.pop_back();
        }
      }
    }
    cell_uniform_[c] = components == 1 ? 1 : 0;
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
