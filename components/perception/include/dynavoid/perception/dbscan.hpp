// DBSCAN (Ester et al. 1996; paper 3.1) on a world point cloud, on a uniform grid
// (cell edge = eps) so a neighbourhood query visits 27 cells: no O(n^2) loop. The
// grid is a dense array over the cloud's bounding box when that box is small against
// the cloud (a camera's cloud), else a hash table. All buffers are members and are reused from frame to frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dynavoid/common/types.hpp"

namespace dynavoid::perception {

inline constexpr int kNoise = -1;

/// Deterministic DBSCAN:
///  - core point: at least min_pts points (itself included) within eps
///    (squared float distance <= eps*eps);
///  - clusters are the connected components of core points (eps-linked);
///  - a border point (non-core with a core point within eps) joins the cluster of its
///    nearest core point, ties broken by the lower input index;
///  - clusters are numbered 0, 1, ... in the order of their lowest-index core point;
///  - everything else is noise (kNoise).
/// The result is therefore a function of the input alone (not of the grid order),
/// which is what the brute-force reference in tests/perception reproduces.
class Dbscan {
 public:
  /// Clusters points; returns the number of clusters. labels()[i] is the cluster
  /// of points[i] or kNoise. Non-finite coordinates must be filtered by the caller
  /// (Perception does it); eps > 0 and min_pts >= 1 are the caller's contract.
  int run(const std::vector<PointRGB>& points, float eps, int min_pts);

  const std::vector<int>& labels() const { return labels_; }
  /// is_core()[i] != 0 when points[i] is a core point.
  const std::vector<std::uint8_t>& is_core() const { return core_orig_; }
  int num_clusters() const { return num_clusters_; }

 private:
  int find(int i);
  std::uint32_t cell_id(std::uint64_t key);       // insert-or-get in the hash table
  int lookup(std::uint64_t key) const;            // -1 when absent

  std::vector<int> labels_;
  std::vector<std::uint8_t> core_orig_;
  int num_clusters_ = 0;
  // grid hash (open addressing, linear probing, power-of-two capacity)
  std::vector<std::uint64_t> table_keys_;
  std::vector<std::uint32_t> table_vals_;
  std::uint64_t table_mask_ = 0;
  std::vector<std::uint64_t> cell_keys_;
  // dense grid over the cloud's box: cell id by linear index (kNoCell when empty)
  std::vector<std::uint32_t> dense_;
  std::vector<std::uint64_t> dense_used_;  // linear index of each cell id (dense runs)
  std::vector<std::int32_t> cell_xyz_;     // per point

  std::vector<std::uint32_t> cell_of_point_;
  std::vector<std::uint32_t> cell_start_, cell_cursor_;
  std::vector<std::uint32_t> nb_start_, nb_cells_;
  // points sorted by cell (structure of arrays)
  std::vector<float> sx_, sy_, sz_;
  std::vector<std::uint32_t> orig_;
  std::vector<std::uint8_t> core_;
  std::vector<int> parent_;
  std::vector<int> cell_rep_;
  std::vector<std::uint8_t> cell_uniform_;
  std::vector<std::uint32_t> pending_, stack_;  // within-cell component search
  std::vector<int> root_label_;
};

}  // namespace dynavoid::perception
