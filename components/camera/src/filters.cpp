#include "dynavoid/camera/filters.hpp"

#include <cmath>

namespace dynavoid::camera {

namespace {
// floor() for values already known to be finite and small (|v| < 2^20).
inline std::int64_t fast_floor(float v) {
  const auto i = static_cast<std::int64_t>(v);
  return (v < static_cast<float>(i)) ? i - 1 : i;
}
inline bool in_grid(float v) {  // false for NaN too
  return std::fabs(v) < static_cast<float>(kCellCoordLimit - 1);
}
inline std::uint8_t mean_u8(std::uint32_t sum, std::uint32_t n) {
  return static_cast<std::uint8_t>((sum + n / 2) / n);
}
}  // namespace

// ------------------------------------------------------------------ VoxelFilter

void VoxelFilter::set_voxel_size(double voxel_size) {
  voxel_size_ = voxel_size;
  inv_size_ = static_cast<float>(1.0 / voxel_size);
}

void VoxelFilter::begin(std::size_t max_points) {
  map_.reserve(max_points);
  if (acc_.capacity() < max_points) acc_.reserve(max_points);
  acc_.clear();
  max_voxels_ = map_.capacity_keys();
  last_key_ = ~std::uint64_t{0};
  last_id_ = 0;
  skipped_ = 0;
}

bool VoxelFilter::add(float x, float y, float z, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const float gx = x * inv_size_, gy = y * inv_size_, gz = z * inv_size_;
  if (!(in_grid(gx) && in_grid(gy) && in_grid(gz))) {
    ++skipped_;
    return false;
  }
  const std::uint64_t key = pack_cell(fast_floor(gx), fast_floor(gy), fast_floor(gz));
  std::uint32_t id;
  if (key == last_key_) {
    id = last_id_;  // neighbouring pixels mostly fall in the same voxel
  } else {
    if (acc_.size() >= max_voxels_ && map_.find(key) == CellHashMap::kNone) {
      ++skipped_;
      return false;
    }
    bool inserted = false;
    id = map_.find_or_insert(key, static_cast<std::uint32_t>(acc_.size()), &inserted);
    if (inserted) acc_.push_back(Accum{0, 0, 0, 0, 0, 0, 0});
    last_key_ = key;
    last_id_ = id;
  }
  Accum& a = acc_[id];
  a.sx += x;
  a.sy += y;
  a.sz += z;
  a.sr += r;
  a.sg += g;
  a.sb += b;
  ++a.n;
  return true;
}

void VoxelFilter::finish(std::vector<PointRGB>& out) {
  out.resize(acc_.size());
  for (std::size_t i = 0; i < acc_.size(); ++i) {
    const Accum& a = acc_[i];
    const float inv_n = 1.f / static_cast<float>(a.n);
    out[i] = PointRGB{a.sx * inv_n,         a.sy * inv_n,         a.sz * inv_n,
                      mean_u8(a.sr, a.n), mean_u8(a.sg, a.n), mean_u8(a.sb, a.n)};
  }
}

std::size_t VoxelFilter::apply(std::span<const PointRGB> in, std::vector<PointRGB>& out) {
  begin(in.size());
  for (const PointRGB& p : in) add(p.x, p.y, p.z, p.r, p.g, p.b);
  finish(out);
  return out.size();
}

// --------------------------------------------------------- RadiusOutlierFilter

void RadiusOutlierFilter::set(double radius, int min_neighbours) {
  radius_ = radius;
  r2_ = static_cast<float>(radius * radius);
  inv_cell_ = static_cast<float>(1.0 / radius);
  min_neighbours_ = min_neighbours;
}

bool RadiusOutlierFilter::cell_coords(float x, float y, float z, std::int64_t c[3]) const {
  const float gx = x * inv_cell_, gy = y * inv_cell_, gz = z * inv_cell_;
  // One cell of margin so that the 26 neighbours are packable too.
  if (!(in_grid(gx + 2.f) && in_grid(gy + 2.f) && in_grid(gz + 2.f) && in_grid(gx - 2.f) &&
        in_grid(gy - 2.f) && in_grid(gz - 2.f)))
    return false;
  c[0] = fast_floor(gx);
  c[1] = fast_floor(gy);
  c[2] = fast_floor(gz);
  return true;
}

namespace {
// Collects the ids of the existing cells among the 27 around (cx, cy, cz), own first.
inline int neighbour_cells(const CellHashMap& cells, std::uint32_t own, const std::int32_t* c,
                           std::uint32_t out[27]) {
  int n = 0;
  out[n++] = own;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const std::uint32_t id = cells.find(pack_cell(c[0] + dx, c[1] + dy, c[2] + dz));
        if (id != CellHashMap::kNone) out[n++] = id;
      }
  return n;
}
}  // namespace

int RadiusOutlierFilter::count_in_neighbourhood(std::uint32_t cell, std::uint32_t self_pos,
                                                int cap) const {
  std::uint32_t nb[27];
  const int nn = neighbour_cells(cells_, cell, &cell_xyz_[3 * cell], nb);
  const float* s = &sorted_xyz_[3 * self_pos];
  int count = 0;
  for (int k = 0; k < nn; ++k) {
    for (std::uint32_t q = cell_start_[nb[k]]; q < cell_start_[nb[k] + 1]; ++q) {
      const float dx = sorted_xyz_[3 * q] - s[0];
      const float dy = sorted_xyz_[3 * q + 1] - s[1];
      const float dz = sorted_xyz_[3 * q + 2] - s[2];
      if (q != self_pos && dx * dx + dy * dy + dz * dz <= r2_ && ++count >= cap) return count;
    }
  }
  return count;
}

std::size_t RadiusOutlierFilter::apply(std::span<const PointRGB> in, std::vector<PointRGB>& out) {
  const std::size_t n = in.size();
  skipped_ = 0;
  out.clear();
  cells_.reserve(n);
  cell_xyz_.clear();
  cell_start_.clear();
  point_cell_.resize(n);
  sorted_pos_.resize(n);
  keep_.assign(n, 0);

  // 1. Cell of every point, cell populations.
  std::uint32_t ncells = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t c[3];
    if (!cell_coords(in[i].x, in[i].y, in[i].z, c)) {
      point_cell_[i] = CellHashMap::kNone;
      ++skipped_;
      continue;
    }
    bool inserted = false;
    const std::uint32_t id = cells_.find_or_insert(pack_cell(c[0], c[1], c[2]), ncells, &inserted);
    if (inserted) {
      ++ncells;
      cell_xyz_.push_back(static_cast<std::int32_t>(c[0]));
      cell_xyz_.push_back(static_cast<std::int32_t>(c[1]));
      cell_xyz_.push_back(static_cast<std::int32_t>(c[2]));
      cell_start_.push_back(0);
    }
    point_cell_[i] = id;
    ++cell_start_[id];
  }
  // 2. Prefix sums (cell_start_[c] = first sorted slot of cell c), scatter by cell.
  cell_start_.push_back(0);
  std::uint32_t acc = 0;
  for (std::uint32_t c = 0; c <= ncells; ++c) {
    const std::uint32_t cnt = cell_start_[c];
    cell_start_[c] = acc;
    acc += cnt;
  }
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  sorted_xyz_.resize(3 * static_cast<std::size_t>(acc));
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = point_cell_[i];
    if (c == CellHashMap::kNone) continue;
    const std::uint32_t pos = fill_[c]++;
    sorted_pos_[i] = pos;
    sorted_xyz_[3 * pos] = in[i].x;
    sorted_xyz_[3 * pos + 1] = in[i].y;
    sorted_xyz_[3 * pos + 2] = in[i].z;
  }
  // 3. Count neighbours cell by cell (neighbour cells looked up once per cell),
  //    stopping at min_neighbours. keep_ is indexed by sorted slot here.
  std::vector<std::uint8_t>& keep_sorted = keep_;
  for (std::uint32_t c = 0; c < ncells; ++c) {
    std::uint32_t nb[27];
    const int nn = neighbour_cells(cells_, c, &cell_xyz_[3 * c], nb);
    for (std::uint32_t p = cell_start_[c]; p < cell_start_[c + 1]; ++p) {
      const float px = sorted_xyz_[3 * p], py = sorted_xyz_[3 * p + 1], pz = sorted_xyz_[3 * p + 2];
      int count = 0;
      if (count >= min_neighbours_) {
        keep_sorted[p] = 1;
        continue;
      }
      for (int k = 0; k < nn; ++k) {
        const std::uint32_t end = cell_start_[nb[k] + 1];
        for (std::uint32_t q = cell_start_[nb[k]]; q < end; ++q) {
          const float dx = sorted_xyz_[3 * q] - px;
          const float dy = sorted_xyz_[3 * q + 1] - py;
          const float dz = sorted_xyz_[3 * q + 2] - pz;
          if (dx * dx + dy * dy + dz * dz <= r2_ && q != p) ++count;
        }
        if (count >= min_neighbours_) break;
      }
      keep_sorted[p] = count >= min_neighbours_ ? 1 : 0;
    }
  }
  // 4. Output in input order.
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (point_cell_[i] != CellHashMap::kNone && keep_sorted[sorted_pos_[i]]) out.push_back(in[i]);
  return out.size();
}

int RadiusOutlierFilter::count_neighbours(std::size_t i, int cap) const {
  if (i >= point_cell_.size() || point_cell_[i] == CellHashMap::kNone) return 0;
  return count_in_neighbourhood(point_cell_[i], sorted_pos_[i], cap);
}

}  // namespace dynavoid::camera
