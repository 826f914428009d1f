// The point cloud filters of the paper's section 5.1 (Fig. 3: distance -> voxel ->
// outlier), written for a per-frame loop: every buffer is a member that is reused,
// neighbour search is grid-based (no O(n^2)), nothing throws, bad points (NaN,
// out of the grid's range) are skipped and counted.
#pragma once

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
  /// each point, then finish(). begin() may grow the table (only when n exceeds
  /// every earlier n), so a steady frame loop does not allocate.
  void begin(std::size_t max_points);
  /// Adds one point; returns false (point skipped, counted in skipped()) when it is
  /// not finite, lies outside the grid's range (|coord| >= 2^20 voxels), or more
  /// than max_points distinct voxels were opened.
  bool add(float x, float y, float z, std::uint8_t r, std::uint8_t g, std::uint8_t b);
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
  double voxel_size_ = 0.1;
  float inv_size_ = 10.f;
  CellHashMap map_;
  std::vector<Accum> acc_;
  std::size_t max_voxels_ = 0;
  std::uint64_t last_key_ = ~std::uint64_t{0};
  std::uint32_t last_id_ = 0;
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
/// cell and the 26 around it, and stops counting as soon as it has min_neighbours.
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
  std::vector<float> sorted_xyz_;           // 3 per point, grouped by cell
  std::vector<std::uint32_t> sorted_pos_;   // per input point: its index in the sorted arrays
  std::vector<std::uint32_t> fill_;         // scatter cursor per cell
  std::vector<std::uint8_t> keep_;
  std::size_t skipped_ = 0;
};

}  // namespace dynavoid::camera
