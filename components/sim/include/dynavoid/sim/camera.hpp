// A ray-casting RGB-D camera (the sim's RealSense). Depth is z-depth in the optical
// frame (z forward, x right, y down), uint16 millimetres, 0 = no return; colour is
// rgb8, the obstacle colour times a Lambert term. Rendering is "rasterised ray
// casting": each part's exact screen rectangle (from its AABB in the camera frame)
// bounds the pixels whose ray is intersected with it, so cost follows screen
// coverage, and parts outside the frustum cost nothing.
#pragma once

#include <cstdint>
#include <vector>

#include "dynavoid/common/types.hpp"
#include "dynavoid/sim/params.hpp"
#include "dynavoid/sim/scenario.hpp"
#include "dynavoid/sim/world.hpp"

namespace dynavoid::sim {

/// One rendered frame. Buffers are reused frame to frame.
struct RgbdFrame {
  TimeS stamp = 0;                      ///< exposure time, s of sim time
  std::uint64_t stamp_us = 0;           ///< the same in microseconds
  std::uint32_t sequence = 0;           ///< frame counter from 0
  Intrinsics intrinsics;
  std::vector<std::uint16_t> depth_mm;  ///< row-major width*height, 0 = no return
  std::vector<std::uint8_t> rgb;        ///< row-major width*height*3
  Pose T_world_camera = Pose::Identity();  ///< true optical-frame pose at exposure
};

/// Counters of one render() call.
struct RenderStats {
  std::uint32_t parts_drawn = 0;    ///< parts whose screen rectangle was non-empty
  std::uint32_t parts_culled = 0;   ///< parts outside the frustum / range
  std::uint64_t rays_tested = 0;    ///< ray-part intersection tests
  std::uint32_t valid_pixels = 0;   ///< pixels with a depth return
};

/// Pinhole intrinsics from the field of view: fx = (w/2)/tan(hfov/2),
/// fy = (h/2)/tan(vfov/2), cx = w/2, cy = h/2. Pixel (u, v) looks along
/// ((u - cx)/fx, (v - cy)/fy, 1), so a point projects to u = fx x/z + cx.
Intrinsics intrinsics_from_fov(int width, int height, double hfov_deg, double vfov_deg);

/// Camera mounting: body FLU -> camera optical, from mount xyz / rpy (the rpy rotate
/// the camera on the body, applied to a camera looking along body +x).
Pose camera_mount(const CameraSpec& spec);

class RayCastCamera {
 public:
  RayCastCamera(const CameraSpec& spec, const RenderParams& render, std::uint64_t seed);

  const Intrinsics& intrinsics() const { return intr_; }
  const CameraSpec& spec() const { return spec_; }

  /// Renders `world` (at its current time) from T_world_camera into frame (buffers
  /// resized once). visible_pixels[i] = pixels where obstacle i is the nearest
  /// surface with a valid depth. Deterministic: depth noise is a hash of (seed,
  /// frame sequence, pixel), the same with any number of threads.
  RenderStats render(const World& world, const Pose& T_world_camera, TimeS stamp,
                     RgbdFrame& frame, std::vector<std::uint32_t>& visible_pixels);

  /// True when the AABB may intersect the view frustum between min_range and
  /// max_range (conservative plane test on the 8 corners).
  bool in_frustum(const Pose& T_world_camera, const Eigen::Vector3d& lo,
                  const Eigen::Vector3d& hi) const;

 private:
  struct Rect {
    int u0, u1, v0, v1;  // inclusive
  };
  void raster_rows(int row0, int row1);
  void shade_rows(int row0, int row1, RgbdFrame& frame, const World& world, std::uint64_t frame_seed);

  CameraSpec spec_;
  RenderParams render_;
  std::uint64_t seed_;
  Intrinsics intr_;
  double tan_h_, tan_v_;
  std::vector<double> dir_x_, dir_y_;   // per column / row ray slopes
  std::vector<float> gauss_;            // standard normal samples, 65536
  // Per-frame scratch (reused).
  std::vector<Part> cam_parts_;         // parts in the camera frame
  std::vector<Rect> rects_;
  std::vector<std::uint32_t> draw_;     // indices of parts to draw
  std::vector<float> zbuf_;
  std::vector<std::int32_t> pid_;
  std::vector<std::uint64_t> tested_per_band_;
  Eigen::Vector3d light_cam_;
  Eigen::Vector3d ground_n_cam_;        // ground plane z=0 in camera frame: n.x = ground_d_
  double ground_d_ = 0;
  Pose T_wc_ = Pose::Identity();
  std::uint32_t sequence_ = 0;
};

}  // namespace dynavoid::sim
