// Local static voxel map (paper Algorithm 1 line 13, "submit ob_2k for map fusion"):
// clusters confirmed static are fused into a bounded voxel map around the vehicle so
// that static obstacles out of the FOV are still reported (from_static_map = true).
#pragma once

#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "dynavoid/common/types.hpp"
#include "dynavoid/perception/fov.hpp"
#include "dynavoid/perception/params.hpp"

namespace dynavoid::perception {

/// Coarse min-depth image of the current cloud (cells of cell_px x cell_px pixels),
/// used to tell voxels seen-through (free) from occluded ones.
class DepthImage {
 public:
  /// Resizes to the view's image (capacity reused) and empties every cell.
  void reset(const Intrinsics& intr, int cell_px);
  /// Records a camera-frame point with its pixel (u, v).
  void add(float u, float v, float z) {
    const int c = cell(u, v);
    if (c >= 0 && z < depth_[c]) depth_[c] = z;
  }
  /// Smallest depth seen in the cell of pixel (u, v); +inf when empty or outside.
  float min_depth(float u, float v) const {
    const int c = cell(u, v);
    return c >= 0 ? depth_[c] : std::numeric_limits<float>::infinity();
  }

 private:
  int cell(float u, float v) const {
    if (!(u >= 0 && v >= 0)) return -1;
    const int cu = static_cast<int>(u) / cell_px_, cv = static_cast<int>(v) / cell_px_;
    if (cu >= cols_ || cv >= rows_) return -1;
    return cv * cols_ + cu;
  }
  std::vector<float> depth_;
  int cols_ = 0, rows_ = 0, cell_px_ = 1;
};

struct StaticMapCounters {
  std::uint64_t inserted = 0;      ///< voxels created
  std::uint64_t full_skipped = 0;  ///< inserts skipped because max_voxels was reached
  std::uint64_t cleared = 0;       ///< voxels cleared: seen through clear_misses times
  std::uint64_t forgotten = 0;     ///< voxels dropped by forget_time or radius
};

class StaticMap {
 public:
  explicit StaticMap(const StaticMapParams& p);

  /// Starts a frame: clears the "observed in this frame" marks. Call first.
  void begin_frame() {
    if (++frame_ == 0) frame_ = 1;
  }
  /// Map fusion: creates or refreshes (last_seen = t) the voxels of the points
  /// points[idx[0..n)]. Beyond max_voxels new voxels are skipped (counted).
  void insert(const std::vector<PointRGB>& points, const std::uint32_t* idx, std::size_t n,
              TimeS t);
  /// True when the voxel containing (x, y, z) is occupied; marks it observed in this
  /// frame and refreshes it (a current cluster covers it).
  bool touch(float x, float y, float z, TimeS t);
  bool occupied(float x, float y, float z) const;

  /// Once per frame, after insert/touch: drops voxels farther than radius from
  /// `centre` or unseen for forget_time; for voxels inside `view`: refreshed when
  /// the depth image sees a surface at their depth (+- voxel size), a miss when it
  /// sees through them (nothing nearer than the voxel, or an empty cell), untouched
  /// when occluded; cleared after clear_misses consecutive misses.
  void update_view(TimeS t, const ViewProjector& view, const Intrinsics& intr,
                   const DepthImage& depth, const Eigen::Vector3d& centre);

  /// Appends one obstacle per 26-connected component of voxels not observed in this
  /// frame (id 0, static, from_static_map, AABB of its voxels, point_count = voxel
  /// count), nearest to `centre` first, at most max_obstacles.
  void extract(const Eigen::Vector3d& centre, std::vector<Obstacle>& out);

  std::size_t size() const { return voxels_.size(); }
  const StaticMapCounters& counters() const { return counters_; }
  void clear() { voxels_.clear(); }

 private:
  struct Voxel {
    TimeS last_seen = 0;
    std::uint32_t visit = 0;     // BFS stamp of extract()
    std::uint32_t observed = 0;  // frame stamp when observed in the current frame
    std::uint16_t misses = 0;
  };
  struct Component {
    Eigen::Vector3i lo, hi;
    std::uint32_t voxels;
    double dist2;
  };
  std::uint64_t key_of(float x, float y, float z) const;

  StaticMapParams p_;
  std::unordered_map<std::uint64_t, Voxel> voxels_;
  std::vector<std::uint64_t> stack_;
  std::vector<Component> components_;
  std::uint32_t frame_ = 1;  // observed stamp of the current frame
  std::uint32_t visit_ = 0;
  StaticMapCounters counters_;
};

}  // namespace dynavoid::perception
