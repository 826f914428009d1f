// The camera-ingest core: depth frame -> filtered XYZRGB cloud in the camera's
// optical frame (z forward, x right, y down; DESIGN.md 2), paper section 5.1.
//
//   FrameProcessor fp(params);            // params.validate() must pass (else throws)
//   Cloud cloud;                           // reuse across frames (keeps its capacity)
//   if (fp.process(view, cloud) == FrameStatus::kOk) publish(cloud);
//
// process() never throws and does not allocate once its buffers have grown to the
// working frame size (the first frame, or a bigger one).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dynavoid/camera/filters.hpp"
#include "dynavoid/camera/frame.hpp"
#include "dynavoid/camera/params.hpp"
#include "dynavoid/common/types.hpp"

namespace dynavoid::camera {

/// Result of process(); every value but kOk is a rejected frame.
enum class FrameStatus : std::uint8_t {
  kOk = 0,
  kBadSize,            ///< width or height <= 0, or above max_width / max_height
  kDepthSizeMismatch,  ///< depth.size() != width * height
  kColorSizeMismatch,  ///< colour present but color.size() != width * height * 3
  kBadIntrinsics,      ///< fx or fy <= 0, or fx, fy, cx, cy, depth_scale not finite / <= 0
  kUnknownEncoding,    ///< depth or colour encoding is kUnknown
  kCount
};
const char* to_string(FrameStatus s);

/// Point counts through the chain for the last processed frame (diagnostics).
struct FrameStats {
  std::size_t pixels = 0;          ///< width * height
  std::size_t depth_valid = 0;     ///< pixels with depth != 0
  std::size_t after_distance = 0;  ///< points within [min_distance, max_distance)
  std::size_t after_voxel = 0;
  std::size_t after_outlier = 0;   ///< = output size
  std::size_t skipped = 0;         ///< points the voxel/outlier filters could not place
};

/// Running counters since construction (for dynavoid/diagnostics).
struct FrameCounters {
  std::uint64_t frames = 0;        ///< process() calls
  std::uint64_t empty_output = 0;  ///< kOk frames whose output cloud is empty
  std::uint64_t skipped_points = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(FrameStatus::kCount)> by_status{};
  std::uint64_t count(FrameStatus s) const { return by_status[static_cast<std::size_t>(s)]; }
};

/// Checks a frame against the limits of p without touching pixels.
FrameStatus check_frame(const DepthFrameView& f, const CameraParams& p);

/// Deprojection (pinhole): pixel (u, v) with depth d != 0 gives
///   z = d * depth_scale,  x = (u - cx) z / fx,  y = (v - cy) z / fy
/// in the optical frame. Points whose range sqrt(x^2+y^2+z^2) is outside
/// [min_range, max_range) are dropped (pass 0 and +inf to keep all). Colour is taken
/// from the same pixel (0 when there is none). Replaces out's content. Precondition:
/// check_frame() == kOk for the frame. Returns out.size().
std::size_t deproject(const DepthFrameView& f, double min_range, double max_range,
                      std::vector<PointRGB>& out);

class FrameProcessor {
 public:
  /// Throws std::invalid_argument("key: reason") when p.validate() fails.
  explicit FrameProcessor(const CameraParams& p);

  /// Deproject -> distance filter -> voxel filter -> radius outlier filter (each
  /// filter can be disabled in CameraParams). out.stamp = frame.stamp. On a
  /// rejected frame out.points is emptied and the status is counted.
  FrameStatus process(const DepthFrameView& frame, Cloud& out);

  const CameraParams& params() const { return params_; }
  const FrameStats& last_stats() const { return stats_; }
  const FrameCounters& counters() const { return counters_; }

 private:
  CameraParams params_;
  VoxelFilter voxel_;
  RadiusOutlierFilter outlier_;
  std::vector<PointRGB> stage_;  // output of the distance / voxel stage
  std::vector<float> col_, row_;  // (u - cx) / fx and (v - cy) / fy per column / row
  FrameStats stats_;
  FrameCounters counters_;
};

}  // namespace dynavoid::camera
