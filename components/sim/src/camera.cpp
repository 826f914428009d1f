#include "dynavoid/sim/camera.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "dynavoid/sim/random.hpp"

namespace dynavoid::sim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Intrinsics intrinsics_from_fov(int width, int height, double hfov_deg, double vfov_deg) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = (width / 2.0) / std::tan(hfov_deg * M_PI / 360.0);
  k.fy = (height / 2.0) / std::tan(vfov_deg * M_PI / 360.0);
  k.cx = width / 2.0;
  k.cy = height / 2.0;
  return k;
}

Pose camera_mount(const CameraSpec& spec) {
  // Optical axes expressed in a camera body that looks along FLU +x:
  // z_opt = +x, x_opt = -y, y_opt = -z.
  Matrix3d R_body_opt;
  R_body_opt << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const double d2r = M_PI / 180;
  const Matrix3d R_rpy = (Eigen::AngleAxisd(spec.mount_rpy_deg[2] * d2r, Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(spec.mount_rpy_deg[1] * d2r, Vector3d::UnitY()) *
                          Eigen::AngleAxisd(spec.mount_rpy_deg[0] * d2r, Vector3d::UnitX()))
                             .toRotationMatrix();
  Pose T = Pose::Identity();
  T.linear() = R_rpy * R_body_opt;
  T.translation() = Vector3d(spec.mount_xyz[0], spec.mount_xyz[1], spec.mount_xyz[2]);
  return T;
}

RayCastCamera::RayCastCamera(const CameraSpec& spec, const RenderParams& render, std::uint64_t seed)
    : spec_(spec), render_(render), seed_(seed) {
  intr_ = intrinsics_from_fov(spec.width, spec.height, spec.hfov_deg, spec.vfov_deg);
  tan_h_ = std::tan(spec.hfov_deg * M_PI / 360.0);
  tan_v_ = std::tan(spec.vfov_deg * M_PI / 360.0);
  dir_x_.resize(spec.width);
  dir_y_.resize(spec.height);
  for (int u = 0; u < spec.width; ++u) dir_x_[u] = (u - intr_.cx) / intr_.fx;
  for (int v = 0; v < spec.height; ++v) dir_y_[v] = (v - intr_.cy) / intr_.fy;
  SplitMix64 rng(mix64(seed ^ 0x6A055u));
  gauss_.resize(65536);
  for (float& g : gauss_) g = static_cast<float>(rng.gaussian());
  const std::size_t n = static_cast<std::size_t>(spec.width) * spec.height;
  zbuf_.resize(n);
  pid_.resize(n);
}

bool RayCastCamera::in_frustum(const Pose& T_world_camera, const Vector3d& lo,
                               const Vector3d& hi) const {
  const Pose T_cw = T_world_camera.inverse();
  // Planes as (a, b, c, d): inside when a x + b y + c z + d >= 0.
  const double planes[6][4] = {{0, 0, 1, -render_.min_range}, {0, 0, -1, spec_.max_range},
                               {-1, 0, tan_h_, 0},           {1, 0, tan_h_, 0},
                               {0, -1, tan_v_, 0},           {0, 1, tan_v_, 0}};
  Vector3d corners[8];
  for (int i = 0; i < 8; ++i)
    corners[i] = T_cw * Vector3d(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  for (const auto& p : planes) {
    bool all_out = true;
    for (const Vector3d& c : corners)
      if (p[0] * c.x() + p[1] * c.y() + p[2] * c.z() + p[3] >= 0) {
        all_out = false;
        break;
      }
    if (all_out) return false;
  }
  return true;
}

namespace {

// Unit-sphere entry for a quadric (sphere / ellipsoid) given its local origin o and
// local direction d.
inline double quadric_t(const Vector3d& o, const Vector3d& d, double oo1) {
  const double a = d.dot(d), b = o.dot(d);
  const double disc = b * b - a * oo1;
  if (disc < 0) return kNoHit;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t >= 0) return t;
  return oo1 <= 0 ? 0.0 : kNoHit;
}

inline double slab_t(const Vector3d& o, const Vector3d& d, const Vector3d& h) {
  double tmin = 0, tmax = kNoHit;
  for (int i = 0; i < 3; ++i) {
    const double inv = 1.0 / d[i];  // +-inf when d[i] == 0: handled by IEEE compares
    double t1 = (-h[i] - o[i]) * inv, t2 = (h[i] - o[i]) * inv;
    if (std::isnan(t1) || std::isnan(t2)) {
      if (o[i] < -h[i] || o[i] > h[i]) return kNoHit;
      continue;
    }
    if (t1 > t2) std::swap(t1, t2);
    tmin = std::max(tmin, t1);
    tmax = std::min(tmax, t2);
    if (tmin > tmax) return kNoHit;
  }
  return tmin;
}

}  // namespace

void RayCastCamera::raster_rows(int row0, int row1) {
  const int W = spec_.width;
  std::uint64_t tested = 0;
  for (const std::uint32_t idx : draw_) {
    const Part& p = cam_parts_[idx];
    const Rect& r = rects_[idx];
    const int v0 = std::max(r.v0, row0), v1 = std::min(r.v1, row1 - 1);
    if (v0 > v1) continue;
    tested += static_cast<std::uint64_t>(v1 - v0 + 1) * (r.u1 - r.u0 + 1);
    const std::int32_t id = static_cast<std::int32_t>(idx);
    if (p.kind == PartKind::kSphere || p.kind == PartKind::kEllipsoid) {
      // Local frame scaled to the unit sphere: o' = -M c, d' = M d, M = diag(1/a) R^T.
      const Matrix3d M = p.half.cwiseInverse().asDiagonal() * p.R.transpose();
      const Vector3d o = -(M * p.c);
      const double oo1 = o.dot(o) - 1.0;
      for (int v = v0; v <= v1; ++v) {
        const Vector3d drow = M.col(1) * dir_y_[v] + M.col(2);
        float* z = &zbuf_[static_cast<std::size_t>(v) * W];
        std::int32_t* pid = &pid_[static_cast<std::size_t>(v) * W];
        for (int u = r.u0; u <= r.u1; ++u) {
          const Vector3d d = M.col(0) * dir_x_[u] + drow;
          const double t = quadric_t(o, d, oo1);
          if (t < z[u]) z[u] = static_cast<float>(t), pid[u] = id;
        }
      }
    } else if (p.kind == PartKind::kBox) {
      const Matrix3d Rt = p.R.transpose();
      const Vector3d o = -(Rt * p.c);
      for (int v = v0; v <= v1; ++v) {
        const Vector3d drow = Rt.col(1) * dir_y_[v] + Rt.col(2);
        float* z = &zbuf_[static_cast<std::size_t>(v) * W];
        std::int32_t* pid = &pid_[static_cast<std::size_t>(v) * W];
        for (int u = r.u0; u <= r.u1; ++u) {
          const double t = slab_t(o, Rt.col(0) * dir_x_[u] + drow, p.half);
          if (t < z[u]) z[u] = static_cast<float>(t), pid[u] = id;
        }
      }
    } else {
      const Vector3d origin = Vector3d::Zero();
      for (int v = v0; v <= v1; ++v) {
        float* z = &zbuf_[static_cast<std::size_t>(v) * W];
        std::int32_t* pid = &pid_[static_cast<std::size_t>(v) * W];
        for (int u = r.u0; u <= r.u1; ++u) {
          const double t = intersect(p, origin, Vector3d(dir_x_[u], dir_y_[v], 1.0));
          if (t < z[u]) z[u] = static_cast<float>(t), pid[u] = id;
        }
      }
    }
  }
  tested_per_band_[static_cast<std::size_t>(row0)] = tested;
}

void RayCastCamera::shade_rows(int row0, int row1, RgbdFrame& frame, const World& world,
                               std::uint64_t frame_seed) {
  const int W = spec_.width;
  const auto& owner = world.part_owner();
  const auto& obstacles = world.obstacles();
  const float min_r = static_cast<float>(render_.min_range);
  const float max_r = static_cast<float>(spec_.max_range);
  const double k_noise = spec_.depth_noise;
  const Vector3d tz_row(T_wc_.linear().row(2).transpose());
  const double cam_h = T_wc_.translation().z();
  for (int v = row0; v < row1; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const Vector3d d(dir_x_[u], dir_y_[v], 1.0);
      float z = zbuf_[i];
      std::int32_t id = pid_[i];
      if (render_.ground) {
        const double den = tz_row.dot(d);
        if (den < 0) {
          const double tg = -cam_h / den;
          if (tg >= 0 && tg < z) z = static_cast<float>(tg), id = -2, zbuf_[i] = z, pid_[i] = -2;
        }
      }
      std::uint8_t* rgb = &frame.rgb[3 * i];
      if (id == -1) {
        frame.depth_mm[i] = 0;
        // Sky: a light vertical gradient.
        const int g = 200 - v * 40 / spec_.height;
        rgb[0] = static_cast<std::uint8_t>(g - 25), rgb[1] = static_cast<std::uint8_t>(g - 5),
        rgb[2] = static_cast<std::uint8_t>(g + 30);
        continue;
      }
      // Depth with noise sigma = depth_noise * z^2.
      float zn = z;
      if (k_noise > 0)
        zn = z + static_cast<float>(k_noise * z * z) * gauss_[mix64(frame_seed + i) & 0xFFFF];
      if (z < min_r || zn > max_r || zn <= 0) {
        frame.depth_mm[i] = 0;
      } else {
        const double mm = std::round(zn * 1000.0);
        frame.depth_mm[i] = static_cast<std::uint16_t>(std::clamp(mm, 1.0, 65535.0));
      }
      double base[3];
      Vector3d n;
      if (id == -2) {
        const Vector3d pw = T_wc_ * (static_cast<double>(z) * d);  // the hit point in E: the checker is the world's
        const bool odd = (static_cast<long>(std::floor(pw.x())) + static_cast<long>(std::floor(pw.y()))) & 1;
        for (int c = 0; c < 3; ++c) base[c] = render_.ground_color[c] * (odd ? 0.85 : 1.0);
        n = ground_n_cam_;
      } else {
        const auto& col = obstacles[owner[static_cast<std::size_t>(id)]].color;
        for (int c = 0; c < 3; ++c) base[c] = col[c];
        n = normal_at(cam_parts_[static_cast<std::size_t>(id)], static_cast<double>(z) * d);
      }
      const double shade = 0.3 + 0.7 * std::max(0.0, n.dot(light_cam_));
      for (int c = 0; c < 3; ++c)
        rgb[c] = static_cast<std::uint8_t>(std::clamp(base[c] * shade, 0.0, 255.0));
    }
  }
}

RenderStats RayCastCamera::render(const World& world, const Pose& T_world_camera, TimeS stamp,
                                  RgbdFrame& frame, std::vector<std::uint32_t>& visible_pixels) {
  RenderStats stats;
  const int W = spec_.width, H = spec_.height;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  frame.stamp = stamp;
  frame.stamp_us = static_cast<std::uint64_t>(std::llround(stamp * 1e6));
  frame.sequence = sequence_;
  frame.intrinsics = intr_;
  frame.T_world_camera = T_world_camera;
  frame.depth_mm.resize(n);
  frame.rgb.resize(3 * n);
  T_wc_ = T_world_camera;
  const Pose T_cw = T_world_camera.inverse();
  light_cam_ = T_cw.linear() * Vector3d(-0.35, 0.25, 0.9).normalized();
  ground_n_cam_ = T_cw.linear() * Vector3d::UnitZ();

  // Parts to camera frame; screen rectangles from their camera-frame AABB.
  const auto& parts = world.parts();
  cam_parts_.resize(parts.size());
  rects_.resize(parts.size());
  draw_.clear();
  const double far = spec_.max_range * 1.2 + 0.5;  // margin for noise
  for (std::size_t k = 0; k < parts.size(); ++k) {
    cam_parts_[k] = transformed(parts[k], T_cw);
    Vector3d lo, hi;
    part_aabb(cam_parts_[k], lo, hi);
    if (hi.z() < render_.min_range || lo.z() > far) {
      ++stats.parts_culled;
      continue;
    }
    Rect r{0, W - 1, 0, H - 1};
    if (lo.z() > 1e-3) {
      double umin = kNoHit, umax = -kNoHit, vmin = kNoHit, vmax = -kNoHit;
      for (int c = 0; c < 8; ++c) {
        const Vector3d q(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
        const double uu = intr_.fx * q.x() / q.z() + intr_.cx, vv = intr_.fy * q.y() / q.z() + intr_.cy;
        umin = std::min(umin, uu), umax = std::max(umax, uu);
        vmin = std::min(vmin, vv), vmax = std::max(vmax, vv);
      }
      if (umax < 0 || vmax < 0 || umin > W - 1 || vmin > H - 1) {
        ++stats.parts_culled;
        continue;
      }
      r.u0 = std::max(0, static_cast<int>(std::floor(umin)));
      r.u1 = std::min(W - 1, static_cast<int>(std::ceil(umax)));
      r.v0 = std::max(0, static_cast<int>(std::floor(vmin)));
      r.v1 = std::min(H - 1, static_cast<int>(std::ceil(vmax)));
    }
    rects_[k] = r;
    draw_.push_back(static_cast<std::uint32_t>(k));
  }
  stats.parts_drawn = static_cast<std::uint32_t>(draw_.size());

  std::fill(zbuf_.begin(), zbuf_.end(), static_cast<float>(kNoHit));
  std::fill(pid_.begin(), pid_.end(), -1);
  tested_per_band_.assign(static_cast<std::size_t>(H) + 1, 0);
  const std::uint64_t frame_seed = mix64(seed_ ^ (0xD1B54A32D192ED03ull * (sequence_ + 1)));
  auto band = [&](int r0, int r1) {
    raster_rows(r0, r1);
    shade_rows(r0, r1, frame, world, frame_seed);
  };
  const int threads = std::clamp(render_.threads, 1, H);
  if (threads == 1) {
    band(0, H);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    for (int k = 1; k < threads; ++k) pool.emplace_back(band, k * H / threads, (k + 1) * H / threads);
    band(0, H / threads);
    for (auto& th : pool) th.join();
  }
  for (std::uint64_t t : tested_per_band_) stats.rays_tested += t;

  visible_pixels.assign(world.obstacles().size(), 0);
  const auto& owner = world.part_owner();
  for (std::size_t i = 0; i < n; ++i) {
    if (frame.depth_mm[i] == 0) continue;
    ++stats.valid_pixels;
    if (pid_[i] >= 0) ++visible_pixels[owner[static_cast<std::size_t>(pid_[i])]];
  }
  ++sequence_;
  return stats;
}

}  // namespace dynavoid::sim
