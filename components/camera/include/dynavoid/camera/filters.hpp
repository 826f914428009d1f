// The point cloud filters of the paper's section 5.1 (Fig. 3: distance -> voxel ->
// outlier), written for a per-frame loop: every buffer is a member that is reused,
// neighbour search is grid-based (no O(n^2)), nothing throws, bad points (NaN,
// out of the grid's range) are skipped and counted.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "dynavoid/camera/spatial_hash.hpp"
#include "dynavoid/common/types.hpp"

namespace dynavoid::camera {

/// Voxel filter: "keeps only one point in one fixed-size (0.1 m) voxel" (paper 5.1).
/// Voxel (i, j, k) is the cube [i s, (i+1) s) x [j s, (j+1) s) x [k s, (k+1) s) of the
/// input frame (s = voxel_size, grid anchored at the frame origin). The point kept
/// is the CENTROID of the voxel's points, with the MEAN colour (rounded to nearest),
/// like pcl::VoxelGrid. Output order: voxels in order of their first point.
class VoxelFilter {
 public:
  explicit VoxelFilter(double voxel_size = 0.1) { set_voxel_size(voxel_size); }
  /// Precondition: voxel_size > 0 (CameraParams::validate checks it).
  void set_voxel_size(double voxel_size);
  double voxel_size() const { return voxel_size_; }

  /// Streaming use: begin(n) with an upper bound of the points to come, then add()
  /// each point, then finish(). The hash table is sized by the most voxels seen in
  /// a frame so far (not by n) and grows only when a frame opens more, so a steady
  /// frame loop does not allocate. `columns` > 0 enables add(..., column).
  void begin(std::size_t max_points, int columns = 0);
  /// Adds one point; returns false (point skipped, counted in skipped()) when it is
  /// not finite, lies outside the grid's range (|coord| >= 2^20 voxels), or would
  /// open a voxel beyond max_points of them.
  bool add(float x, float y, float z, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    return add_cached(x, y, z, r, g, b, nullptr);
  }
  /// Same, for a point deprojected from image column `column` (0 <= column <
  /// columns): remembers each column's voxel of the previous row, so most points of
  /// a depth image skip the hash table (result identical to add() without column).
  bool add(float x, float y, float z, std::uint8_t r, std::uint8_t g, std::uint8_t b, int column) {
    return add_cached(x, y, z, r, g, b, &column_cache_[static_cast<std::size_t>(column)]);
  }
  /// Replaces out's content with one point per voxel.
  void finish(std::vector<PointRGB>& out);

  /// One-shot: out = voxel filter of in. Returns out.size().
  std::size_t apply(std::span<const PointRGB> in, std::vector<PointRGB>& out);

  /// Points skipped since the last begin().
  std::size_t skipped() const { return skipped_; }

 private:
  struct Accum {
    float sx, sy, sz;
    std::uint32_t sr, sg, sb, n;
  };
  struct KeyId {
    std::uint64_t key = ~std::uint64_t{0};
    std::uint32_t id = 0;
  };
  static bool in_grid(float v) { return std::fabs(v) < static_cast<float>(kCellCoordLimit - 1); }
  static std::int64_t fast_floor(float v) {  // v finite, |v| < 2^20
    const auto i = static_cast<std::int64_t>(v);
    return (v < static_cast<float>(i)) ? i - 1 : i;
  }
  // The id of key's voxel, opening it if needed (kNone: table full, point skipped).
  std::uint32_t open_voxel(std::uint64_t key);
  bool add_cached(float x, float y, float z, std::uint8_t r, std::uint8_t g, std::uint8_t b,
                  KeyId* above) {
    const float gx = x * inv_size_, gy = y * inv_size_, gz = z * inv_size_;
    if (!(in_grid(gx) && in_grid(gy) && in_grid(gz))) {
      ++skipped_;
      return false;
    }
    const std::uint64_t key = pack_cell(fast_floor(gx), fast_floor(gy), fast_floor(gz));
    if (key != last_.key) {  // neighbouring pixels mostly fall in the same voxel
      if (above != nullptr && above->key == key) {
        last_ = *above;
      } else {
        const std::uint32_t id = open_voxel(key);
        if (id == CellHashMap::kNone) {
          ++skipped_;
          return false;
        }
        last_ = KeyId{key, id};
      }
    }
    if (above != nullptr) *above = last_;
    Accum& a = acc_[last_.id];
    a.sx += x;
    a.sy += y;
    a.sz += z;
    a.sr += r;
    a.sg += g;
    a.sb += b;
    ++a.n;
    return true;
  }
  double voxel_size_ = 0.1;
  float inv_size_ = 10.f;
  CellHashMap map_;
  std::vector<Accum> acc_;
  std::size_t max_points_ = 0;
  std::size_t most_voxels_ = 0;  // largest voxel count of any frame so far
  KeyId last_;
  std::vector<KeyId> column_cache_;  // per image column: voxel of the previous row
  std::size_t skipped_ = 0;
};

/// Radius outlier filter (paper 5.1): "removes the point that does not have enough
/// neighbors (<= 13) in a certain radius (0.25 m)". Exactly: point p of the input
/// is KEPT iff #{ q in input, q != p (by index), |q - p| <= radius } >= min_neighbours.
/// Neighbours are counted among the filter's input (in the pipeline: the voxelised
/// cloud), including points that are themselves removed. Non-finite points are
/// removed (counted in skipped()). Output keeps input order.
///
/// Search: a hash grid of cubic cells of edge `radius`; each point looks at its own
/// cell and the 26 around it (nearest first) and stops counting as soon as it has
/// min_neighbours; a cell whose 27-cell neighbourhood holds fewer than
/// min_neighbours + 1 points is rejected whole without any distance test.
class RadiusOutlierFilter {
 public:
  RadiusOutlierFilter(double radius = 0.25, int min_neighbours = 14) { set(radius, min_neighbours); }
  /// Preconditions: radius > 0, min_neighbours >= 0.
  void set(double radius, int min_neighbours);

  /// out = the points of in that are kept. Returns out.size(). in and out must differ.
  std::size_t apply(std::span<const PointRGB> in, std::vector<PointRGB>& out);

  /// Number of neighbours of in[i] as defined above, capped at `cap` (test helper;
  /// valid after apply(in, ...) on the same in).
  int count_neighbours(std::size_t i, int cap) const;

  std::size_t skipped() const { return skipped_; }

 private:
  bool cell_coords(float x, float y, float z, std::int64_t c[3]) const;
  int count_in_neighbourhood(std::uint32_t cell, std::uint32_t self_pos, int cap) const;

  double radius_ = 0.25;
  float r2_ = 0.0625f;
  float inv_cell_ = 4.f;
  int min_neighbours_ = 14;
  CellHashMap cells_;
  std::vector<std::int32_t> cell_xyz_;      // 3 per cell: integer cell coordinates
  std::vector<std::uint32_t> cell_start_;   // ncells + 1 prefix sums into sorted arrays
  std::vector<std::uint32_t> point_cell_;   // per input point: its cell (kNone = invalid)
  std::vector<float> xs_, ys_, zs_;         // point coordinates, grouped by cell
  std::vector<std::uint32_t> sorted_pos_;   // per input point: its index in the sorted arrays
  std::vector<std::uint32_t> fill_;         // scatter cursor per cell
  std::vector<std::uint8_t> keep_;
  std::size_t skipped_ = 0;
};

}  // namespace dynavoid::camera
