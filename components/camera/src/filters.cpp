#include "dynavoid/camera/filters.hpp"

#include <algorithm>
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
inline std::uint8_t mean_u8(std::uint32_t sum, float inv_n) {  // rounded to nearest
  return static_cast<std::uint8_t>(std::min(255.f, static_cast<float>(sum) * inv_n + 0.5f));
}
}  // namespace

// ------------------------------------------------------------------ VoxelFilter

void VoxelFilter::set_voxel_size(double voxel_size) {
  voxel_size_ = voxel_size;
  inv_size_ = static_cast<float>(1.0 / voxel_size);
}

void VoxelFilter::begin(std::size_t max_points, int columns) {
  // The table is sized for the voxels expected (the most seen so far + 25 %), not for
  // max_points: a small table stays in cache. It grows when a frame needs more.
  map_.reserve(std::min(max_points, std::max<std::size_t>(4096, most_voxels_ + most_voxels_ / 4)));
  if (acc_.capacity() < max_points) acc_.reserve(max_points);
  acc_.clear();
  column_cache_.assign(static_cast<std::size_t>(std::max(columns, 0)), KeyId{});
  max_points_ = max_points;
  last_ = KeyId{};
  skipped_ = 0;
}

std::uint32_t VoxelFilter::open_voxel(std::uint64_t key) {
  if (map_.size() >= map_.capacity_keys()) {  // load factor 0.5 reached
    if (acc_.size() < max_points_) {
      map_.grow();
    } else {
      return map_.find(key);  // more points than begin() announced: no new voxel
    }
  }
  bool inserted = false;
  const std::uint32_t id =
      map_.find_or_insert(key, static_cast<std::uint32_t>(acc_.size()), &inserted);
  if (inserted) acc_.push_back(Accum{0, 0, 0, 0, 0, 0, 0});
  return id;
}

void VoxelFilter::finish(std::vector<PointRGB>& out) {
  most_voxels_ = std::max(most_voxels_, acc_.size());
  out.resize(acc_.size());
  for (std::size_t i = 0; i < acc_.size(); ++i) {
    const Accum& a = acc_[i];
    const float inv_n = 1.f / static_cast<float>(a.n);
    out[i] = PointRGB{a.sx * inv_n,         a.sy * inv_n,         a.sz * inv_n,
                      mean_u8(a.sr, inv_n), mean_u8(a.sg, inv_n), mean_u8(a.sb, inv_n)};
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
// The 26 neighbour offsets, nearest first (6 faces, 12 edges, 8 corners): the cells
// most likely to hold neighbours are scanned first, so counting stops earlier.
struct Offsets {
  std::int8_t d[26][3];
  constexpr Offsets() : d{} {
    int n = 0;
    for (int manhattan = 1; manhattan <= 3; ++manhattan)
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int m = (dx != 0) + (dy != 0) + (dz != 0);
            if (m != manhattan) continue;
            d[n][0] = static_cast<std::int8_t>(dx);
            d[n][1] = static_cast<std::int8_t>(dy);
            d[n][2] = static_cast<std::int8_t>(dz);
            ++n;
          }
  }
};
constexpr Offsets kOffsets;

// Collects the ids of the existing cells among the 27 around cell c, own first.
// Returns their number; *population = total points in them.
inline int neighbour_cells(const CellHashMap& cells, std::uint32_t own, const std::int32_t* c,
                           const std::uint32_t* cell_start, std::uint32_t out[27],
                           std::uint32_t* population) {
  int n = 0;
  out[n++] = own;
  std::uint32_t pop = cell_start[own + 1] - cell_start[own];
  for (const auto& o : kOffsets.d) {
    const std::uint32_t id = cells.find(pack_cell(c[0] + o[0], c[1] + o[1], c[2] + o[2]));
    if (id != CellHashMap::kNone) {
      out[n++] = id;
      pop += cell_start[id + 1] - cell_start[id];
    }
  }
  *population = pop;
  return n;
}

// Points of sorted slots [b, e) within r2 of (px, py, pz), the query itself included.
inline int count_within(const float* xs, const float* ys, const float* zs, std::uint32_t b,
                        std::uint32_t e, float px, float py, float pz, float r2) {
  int count = 0;
  for (std::uint32_t q = b; q < e; ++q) {
    const float dx = xs[q] - px, dy = ys[q] - py, dz = zs[q] - pz;
    count += (dx * dx + dy * dy + dz * dz <= r2) ? 1 : 0;
  }
  return count;
}
}  // namespace

int RadiusOutlierFilter::count_in_neighbourhood(std::uint32_t cell, std::uint32_t self_pos,
                                                int cap) const {
  std::uint32_t nb[27], pop = 0;
  const int nn = neighbour_cells(cells_, cell, &cell_xyz_[3 * cell], cell_start_.data(), nb, &pop);
  int count = -1;  // the query point counts itself once
  for (int k = 0; k < nn && count < cap; ++k)
    count += count_within(xs_.data(), ys_.data(), zs_.data(), cell_start_[nb[k]],
                          cell_start_[nb[k] + 1], xs_[self_pos], ys_[self_pos], zs_[self_pos],
                          r2_);
  return std::min(count, cap);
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
  xs_.resize(acc);
  ys_.resize(acc);
  zs_.resize(acc);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = point_cell_[i];
    if (c == CellHashMap::kNone) continue;
    const std::uint32_t pos = fill_[c]++;
    sorted_pos_[i] = pos;
    xs_[pos] = in[i].x;
    ys_[pos] = in[i].y;
    zs_[pos] = in[i].z;
  }
  // 3. Count neighbours cell by cell (neighbour cells looked up once per cell),
  //    stopping as soon as min_neighbours is reached. keep_ is by sorted slot here.
  const int need = min_neighbours_ + 1;  // the point itself is counted once
  for (std::uint32_t c = 0; c < ncells; ++c) {
    std::uint32_t nb[27], pop = 0;
    const int nn = neighbour_cells(cells_, c, &cell_xyz_[3 * c], cell_start_.data(), nb, &pop);
    if (static_cast<int>(pop) < need) continue;  // too few points around: all outliers
    for (std::uint32_t p = cell_start_[c]; p < cell_start_[c + 1]; ++p) {
      int count = 0;
      for (int k = 0; k < nn && count < need; ++k)
        count += count_within(xs_.data(), ys_.data(), zs_.data(), cell_start_[nb[k]],
                              cell_start_[nb[k] + 1], xs_[p], ys_[p], zs_[p], r2_);
      keep_[p] = count >= need ? 1 : 0;
    }
  }
  // 4. Output in input order.
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (point_cell_[i] != CellHashMap::kNone && keep_[sorted_pos_[i]]) out.push_back(in[i]);
  return out.size();
}

int RadiusOutlierFilter::count_neighbours(std::size_t i, int cap) const {
  if (i >= point_cell_.size() || point_cell_[i] == CellHashMap::kNone) return 0;
  return count_in_neighbourhood(point_cell_[i], sorted_pos_[i], cap);
}

}  // namespace dynavoid::camera
