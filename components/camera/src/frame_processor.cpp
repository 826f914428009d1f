#include "dynavoid/camera/frame_processor.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dynavoid::camera {

const char* to_string(FrameStatus s) {
  switch (s) {
    case FrameStatus::kOk: return "ok";
    case FrameStatus::kBadSize: return "bad_size";
    case FrameStatus::kDepthSizeMismatch: return "depth_size_mismatch";
    case FrameStatus::kColorSizeMismatch: return "color_size_mismatch";
    case FrameStatus::kBadIntrinsics: return "bad_intrinsics";
    case FrameStatus::kUnknownEncoding: return "unknown_encoding";
    case FrameStatus::kCount: break;
  }
  return "invalid_status";
}

FrameStatus check_frame(const DepthFrameView& f, const CameraParams& p) {
  const Intrinsics& k = f.intrinsics;
  if (k.width <= 0 || k.height <= 0 || k.width > p.max_width || k.height > p.max_height)
    return FrameStatus::kBadSize;
  if (f.depth_encoding == DepthEncoding::kUnknown || f.color_encoding == ColorEncoding::kUnknown)
    return FrameStatus::kUnknownEncoding;
  const std::size_t pixels = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height);
  if (f.depth.size() != pixels) return FrameStatus::kDepthSizeMismatch;
  if (f.color_encoding != ColorEncoding::kNone && f.color.size() != 3 * pixels)
    return FrameStatus::kColorSizeMismatch;
  if (!(std::isfinite(k.fx) && k.fx > 0 && std::isfinite(k.fy) && k.fy > 0 &&
        std::isfinite(k.cx) && std::isfinite(k.cy) && std::isfinite(f.depth_scale) &&
        f.depth_scale > 0))
    return FrameStatus::kBadIntrinsics;
  return FrameStatus::kOk;
}

namespace {

// Calls sink(x, y, z, r, g, b, u) for every pixel with depth != 0 whose range is in
// [sqrt(min_r2), sqrt(max_r2)). col[u] = (u - cx) / fx, row[v] = (v - cy) / fy.
// Returns the number of pixels with depth != 0.
template <class Sink>
std::size_t for_each_point(const DepthFrameView& f, const float* col, const float* row,
                           float min_r2, float max_r2, Sink&& sink) {
  const int w = f.width(), h = f.height();
  const float scale = static_cast<float>(f.depth_scale);
  const std::uint16_t* depth = f.depth.data();
  const std::uint8_t* rgb = f.color_encoding == ColorEncoding::kNone ? nullptr : f.color.data();
  const bool bgr = f.color_encoding == ColorEncoding::kBgr8;
  std::size_t valid = 0;
  for (int v = 0; v < h; ++v) {
    const std::uint16_t* drow = depth + static_cast<std::size_t>(v) * w;
    const float ry = row[v];
    for (int u = 0; u < w; ++u) {
      const std::uint16_t d = drow[u];
      if (d == 0) continue;
      ++valid;
      const float z = static_cast<float>(d) * scale;  // depth along the optical axis
      const float x = col[u] * z;
      const float y = ry * z;
      const float r2 = x * x + y * y + z * z;
      if (!(r2 >= min_r2 && r2 < max_r2)) continue;
      std::uint8_t r = 0, g = 0, b = 0;
      if (rgb) {
        const std::uint8_t* c = rgb + 3 * (static_cast<std::size_t>(v) * w + u);
        r = bgr ? c[2] : c[0];
        g = c[1];
        b = bgr ? c[0] : c[2];
      }
      sink(x, y, z, r, g, b, u);
    }
  }
  return valid;
}

void fill_tables(const Intrinsics& k, std::vector<float>& col, std::vector<float>& row) {
  col.resize(static_cast<std::size_t>(k.width));
  row.resize(static_cast<std::size_t>(k.height));
  for (int u = 0; u < k.width; ++u) col[u] = static_cast<float>((u - k.cx) / k.fx);
  for (int v = 0; v < k.height; ++v) row[v] = static_cast<float>((v - k.cy) / k.fy);
}

float sq_limit(double r) {
  return std::isfinite(r) ? static_cast<float>(r * r) : std::numeric_limits<float>::infinity();
}

}  // namespace

std::size_t deproject(const DepthFrameView& f, double min_range, double max_range,
                      std::vector<PointRGB>& out) {
  std::vector<float> col, row;
  fill_tables(f.intrinsics, col, row);
  out.clear();
  for_each_point(f, col.data(), row.data(), sq_limit(min_range), sq_limit(max_range),
                 [&](float x, float y, float z, std::uint8_t r, std::uint8_t g, std::uint8_t b,
                     int) { out.push_back(PointRGB{x, y, z, r, g, b}); });
  return out.size();
}

FrameProcessor::FrameProcessor(const CameraParams& p) : params_(p) {
  if (auto v = p.validate()) throw std::invalid_argument(v->key + ": " + v->reason);
  voxel_.set_voxel_size(p.voxel_size);
  outlier_.set(p.outlier_radius, p.outlier_min_neighbours);
}

FrameStatus FrameProcessor::process(const DepthFrameView& frame, Cloud& out) {
  ++counters_.frames;
  stats_ = FrameStats{};
  out.stamp = frame.stamp;
  out.points.clear();
  const FrameStatus st = check_frame(frame, params_);
  ++counters_.by_status[static_cast<std::size_t>(st)];
  if (st != FrameStatus::kOk) return st;

  const Intrinsics& k = frame.intrinsics;
  stats_.pixels = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height);
  // Lookup tables: reuse members (sized once for the working resolution).
  fill_tables(k, col_, row_);
  const float min_r2 = params_.enable_distance_filter ? sq_limit(params_.min_distance) : 0.f;
  const float max_r2 = params_.enable_distance_filter ? sq_limit(params_.max_distance)
                                                      : std::numeric_limits<float>::infinity();
  std::size_t kept = 0;
  if (params_.enable_voxel_filter) {
    voxel_.begin(stats_.pixels, k.width);
    stats_.depth_valid = for_each_point(
        frame, col_.data(), row_.data(), min_r2, max_r2,
        [&](float x, float y, float z, std::uint8_t r, std::uint8_t g, std::uint8_t b, int u) {
          ++kept;
          voxel_.add(x, y, z, r, g, b, u);
        });
    voxel_.finish(stage_);
    stats_.skipped += voxel_.skipped();
    stats_.after_distance = kept;
    stats_.after_voxel = stage_.size();
  } else {
    if (stage_.capacity() < stats_.pixels) stage_.reserve(stats_.pixels);
    stage_.clear();
    stats_.depth_valid = for_each_point(
        frame, col_.data(), row_.data(), min_r2, max_r2,
        [&](float x, float y, float z, std::uint8_t r, std::uint8_t g, std::uint8_t b, int) {
          stage_.push_back(PointRGB{x, y, z, r, g, b});
        });
    stats_.after_distance = stage_.size();
    stats_.after_voxel = stage_.size();
  }
  if (params_.enable_outlier_filter) {
    outlier_.apply(stage_, out.points);
    stats_.skipped += outlier_.skipped();
  } else {
    out.points.assign(stage_.begin(), stage_.end());
  }
  stats_.after_outlier = out.points.size();
  counters_.skipped_points += stats_.skipped;
  if (out.points.empty()) ++counters_.empty_output;
  return FrameStatus::kOk;
}

}  // namespace dynavoid::camera
