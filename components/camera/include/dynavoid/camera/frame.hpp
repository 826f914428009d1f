// RGB-D frames as the camera core sees them, and the pluggable frame source.
//
// A DepthFrameView borrows the pixel buffers (no copy): whoever produced it (a DDS
// reader, the sim, a test) keeps them alive until process() returns. DepthFrame
// is the owning variant for tests, benchmarks and file/sim sources.
#pragma once

#include <chrono>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "dynavoid/common/types.hpp"

namespace dynavoid::camera {

/// Depth pixel encodings the core accepts.
enum class DepthEncoding : std::uint8_t {
  kUnknown = 0,
  kZ16 = 1,  ///< uint16 per pixel, depth along the optical axis (z), in depth_scale units
};

/// Colour pixel encodings the core accepts. Colour must be registered (aligned) to
/// the depth image: same width and height, pixel (u, v) of both is the same ray.
enum class ColorEncoding : std::uint8_t {
  kUnknown = 0,
  kNone = 1,  ///< no colour: points get r = g = b = 0
  kRgb8 = 2,  ///< 3 bytes per pixel, R G B
  kBgr8 = 3,  ///< 3 bytes per pixel, B G R
};

/// Maps an encoding string to the enum: "16UC1", "mono16", "z16", "Z16" -> kZ16 (as
/// ROS / RealSense spell them); anything else -> kUnknown.
DepthEncoding parse_depth_encoding(std::string_view s);
/// "rgb8" -> kRgb8, "bgr8" -> kBgr8, "" or "none" -> kNone, else kUnknown.
ColorEncoding parse_color_encoding(std::string_view s);

/// A borrowed RGB-D frame. intrinsics.width / height are the image size (px);
/// fx, fy, cx, cy the pinhole model (px, no distortion; pixel (u, v) has its centre
/// at integer coordinates, as librealsense's rs2_deproject_pixel_to_point).
struct DepthFrameView {
  TimeS stamp = 0;  ///< exposure time (DESIGN.md 1, camera/rgbd)
  Intrinsics intrinsics;
  DepthEncoding depth_encoding = DepthEncoding::kZ16;
  double depth_scale = 0.001;            ///< m per depth unit (1 mm for a RealSense Z16)
  std::span<const std::uint16_t> depth;  ///< row-major, width*height values, 0 = no data
  ColorEncoding color_encoding = ColorEncoding::kNone;
  std::span<const std::uint8_t> color;   ///< row-major, width*height*3 bytes, or empty

  int width() const { return intrinsics.width; }
  int height() const { return intrinsics.height; }
};

/// An owning RGB-D frame (tests, benchmarks, sims). view() borrows its buffers.
struct DepthFrame {
  TimeS stamp = 0;
  Intrinsics intrinsics;
  DepthEncoding depth_encoding = DepthEncoding::kZ16;
  double depth_scale = 0.001;
  std::vector<std::uint16_t> depth;
  ColorEncoding color_encoding = ColorEncoding::kNone;
  std::vector<std::uint8_t> color;

  DepthFrameView view() const {
    return DepthFrameView{stamp, intrinsics, depth_encoding, depth_scale, depth, color_encoding,
                          color};
  }
};

/// Something that yields frames: the pluggable input of the camera node. The DDS
/// source (camera/rgbd reader) implements it in the node; a RealSense SDK source, a
/// bag/file replay or the sim's renderer can implement it the same way.
///
/// Contract: next() blocks at most `timeout`, returns true and fills `out` when a
/// frame is available. The buffers `out` points to stay valid until the next call
/// of next() (or until the source is destroyed). Returns false on timeout or when
/// the source is closed (closed() then tells which). next() does not throw.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual bool next(DepthFrameView& out, std::chrono::milliseconds timeout) = 0;
  /// true once the source will never yield another frame (end of file, shut down).
  virtual bool closed() const = 0;
};

/// A FrameSource that replays a list of owned frames once, in order (tests, replay).
class MemoryFrameSource final : public FrameSource {
 public:
  explicit MemoryFrameSource(std::vector<DepthFrame> frames) : frames_(std::move(frames)) {}
  bool next(DepthFrameView& out, std::chrono::milliseconds /*timeout*/) override {
    if (next_ >= frames_.size()) return false;
    out = frames_[next_++].view();
    return true;
  }
  bool closed() const override { return next_ >= frames_.size(); }

 private:
  std::vector<DepthFrame> frames_;
  std::size_t next_ = 0;
};

}  // namespace dynavoid::camera
