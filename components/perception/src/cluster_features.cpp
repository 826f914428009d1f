#include "dynavoid/perception/cluster_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace dynavoid::perception {

double feature_distance(const FeatureVector& a, const FeatureVector& b) {
  double s = 0;
  for (int i = 0; i < kFeatureSize; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

double color_distance(const FeatureVector& a, const FeatureVector& b) {
  double s = 0;
  for (int i = 5; i < 8; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

namespace {
inline double clip01(double v) { return v < 0 ? 0 : (v > 1 ? 1 : v); }
}  // namespace

void ClusterFeatureExtractor::compute(const std::vector<PointRGB>& points,
                                      const std::vector<Eigen::Vector3f>& cam,
                                      const std::vector<std::uint8_t>& overlap,
                                      const std::uint32_t* idx, std::size_t count,
                                      const Eigen::Vector3d& camera_centre,
                                      ClusterObservation& out) {
  out = ClusterObservation{};
  out.point_count = static_cast<std::uint32_t>(count);
  if (count == 0) return;
  const bool use_overlap = p_.use_fov_overlap;

  // Pass 1: means, AABB, overlap share.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_ov = Eigen::Vector3d::Zero();
  Eigen::Vector3d csum = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  std::size_t n_ov = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const auto& q = points[idx[k]];
    const Eigen::Vector3d p(q.x, q.y, q.z);
    sum += p;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    csum += Eigen::Vector3d(q.r, q.g, q.b);
    if (!use_overlap || overlap[idx[k]]) {
      sum_ov += p;
      ++n_ov;
    }
  }
  const double n = static_cast<double>(count);
  out.mean = sum / n;
  out.aabb_min = lo;
  out.aabb_max = hi;
  out.overlap_fraction = static_cast<double>(n_ov) / n;
  out.overlap_mean = n_ov > 0 ? Eigen::Vector3d(sum_ov / static_cast<double>(n_ov)) : out.mean;
  const Eigen::Vector3d cmean = csum / n;

  // Pass 2: variances, and the image-plane AABB (normalised coordinates x/z, y/z).
  Eigen::Vector3d var = Eigen::Vector3d::Zero(), cvar = Eigen::Vector3d::Zero();
  float ulo = std::numeric_limits<float>::infinity(), uhi = -ulo, vlo = ulo, vhi = -ulo;
  std::uint32_t i_ulo = idx[0], i_uhi = idx[0];
  double zsum = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const auto& q = points[idx[k]];
    var += (Eigen::Vector3d(q.x, q.y, q.z) - out.mean).cwiseAbs2();
    cvar += (Eigen::Vector3d(q.r, q.g, q.b) - cmean).cwiseAbs2();
    const Eigen::Vector3f& c = cam[idx[k]];
    zsum += c.z();
    if (c.z() > 0) {
      const float u = c.x() / c.z(), v = c.y() / c.z();
      if (u < ulo) ulo = u, i_ulo = idx[k];
      if (u > uhi) uhi = u, i_uhi = idx[k];
      vlo = std::min(vlo, v);
      vhi = std::max(vhi, v);
    }
  }
  var /= n;
  cvar /= n;
  out.u_lo = ulo;
  out.u_hi = uhi;
  out.v_lo = vlo;
  out.v_hi = vhi;
  out.position = out.mean;
  if (p_.position_vertical_from_aabb) out.position.z() = 0.5 * (lo.z() + hi.z());
  if (p_.occlusion_completion > 0 && uhi >= ulo) {
    const Eigen::Vector3d ray = out.position - camera_centre;
    const double range = ray.norm();
    // mean camera depth of the cluster: the depth at which the image extent is metric
    const double depth = zsum / n;
    if (range > 1e-6 && depth > 1e-6) {
      const double half_width = 0.5 * static_cast<double>(uhi - ulo) * depth;
      out.position += (p_.occlusion_completion * half_width / range) * ray;
    }
  }
  const Eigen::Vector3d ext = hi - lo;
  const auto& f = p_.feature;
  out.feature[0] = clip01(n / f.max_points);
  for (int i = 0; i < 3; ++i) out.feature[1 + i] = clip01(var[i] / f.max_variance);
  out.feature[4] = clip01(ext.prod() / f.max_volume);
  for (int i = 0; i < 3; ++i) out.feature[5 + i] = clip01(cmean[i] / 255.0);
  for (int i = 0; i < 3; ++i) out.feature[8 + i] = clip01(cvar[i] / (255.0 * 255.0 / 4.0));

  // Track point: middle part = image AABB shrunk by alpha about its centre; the
  // n_c candidates with the smallest camera z (ties: lower index).
  candidates_.clear();
  if (uhi >= ulo) {
    const float a = static_cast<float>(p_.alpha);
    float uc = 0.5f * (ulo + uhi), vc = 0.5f * (vlo + vhi);
    float hu = 0.5f * a * (uhi - ulo), hv = 0.5f * a * (vhi - vlo);
    const double q = p_.track_point_window_quantile;
    if (q > 0) {
      // The image extent from the q and 1 - q quantiles, widened by 1 / (1 - 2q) (a
      // uniform spread gives the AABB's): the AABB's edges are a swinging hand or
      // foot, and a window that jumps with them changes the depth points.
      us_.clear();
      vs_.clear();
      for (std::size_t k = 0; k < count; ++k) {
        const Eigen::Vector3f& c = cam[idx[k]];
        if (!(c.z() > 0)) continue;
        us_.push_back(c.x() / c.z());
        vs_.push_back(c.y() / c.z());
      }
      if (us_.size() >= 5) {
        const auto quantile = [](std::vector<float>& x, double f) {
          const auto i = static_cast<std::size_t>(f * static_cast<double>(x.size() - 1));
          std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(i), x.end());
          return x[i];
        };
        const float u1 = quantile(us_, q), u2 = quantile(us_, 1 - q);
        const float v1 = quantile(vs_, q), v2 = quantile(vs_, 1 - q);
        const float widen = static_cast<float>(1.0 / (1.0 - 2.0 * q));
        uc = 0.5f * (u1 + u2);
        vc = 0.5f * (v1 + v2);
        hu = 0.5f * a * (u2 - u1) * widen;
        hv = 0.5f * a * (v2 - v1) * widen;
      }
    }
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t i = idx[k];
      if (use_overlap && !overlap[i]) continue;
      const Eigen::Vector3f& c = cam[i];
      if (!(c.z() > 0)) continue;
      const float u = c.x() / c.z(), v = c.y() / c.z();
      if (std::abs(u - uc) <= hu && std::abs(v - vc) <= hv) candidates_.emplace_back(c.z(), i);
    }
  }
  if (!candidates_.empty()) {
    const std::size_t m = std::min<std::size_t>(candidates_.size(), static_cast<std::size_t>(p_.n_c));
    // Depth points: the n_c closest, or the closest track_point_depth_fraction of
    // the candidates when that is more (nth_element on the larger count leaves the
    // n_c closest among them unsorted, so they are selected again inside).
    const std::size_t md = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::ceil(p_.track_point_depth_fraction *
                                           static_cast<double>(candidates_.size()))),
        m, candidates_.size());
    std::nth_element(candidates_.begin(), candidates_.begin() + (md - 1), candidates_.end());
    if (md > m) std::nth_element(candidates_.begin(), candidates_.begin() + (m - 1), candidates_.begin() + md);
    Eigen::Vector3d tp = Eigen::Vector3d::Zero();
    double z_closest = 0;
    for (std::size_t k = 0; k < m; ++k) {
      const auto& q = points[candidates_[k].second];
      tp += Eigen::Vector3d(q.x, q.y, q.z);
    }
    for (std::size_t k = 0; k < md; ++k) z_closest += candidates_[k].first;
    out.track_point = tp / static_cast<double>(m);
    z_closest /= static_cast<double>(md);
    if (p_.track_point_bearing != TrackPointBearing::kClosest) {
      // Bearing from a centroid, depth (camera z) from the n_c closest points: the
      // centroid moved along its viewing ray to the closest points' depth. On a flat
      // face the n_c closest points are a random subset (depth-noise ties) whose
      // lateral mean jitters; a centroid of many points does not. kMiddle: the
      // middle part's candidates; kCluster: the cluster's overlap points.
      // The centroid of the points `use` keeps (of the middle part's candidates or of
      // the cluster's overlap points), moved along its ray to camera depth z (their own
      // mean depth without z); nullopt without n_min of them.
      const auto on_ray = [&](bool middle, auto&& use, std::optional<double> z,
                              double n_min) -> std::optional<Eigen::Vector3d> {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        double zc = 0, nm = 0;
        if (middle) {
          for (const auto& [zi, i] : candidates_) {
            if (!use(i)) continue;
            const auto& q = points[i];
            c += Eigen::Vector3d(q.x, q.y, q.z);
            zc += zi;
            nm += 1;
          }
        } else {
          for (std::size_t k = 0; k < count; ++k) {
            const std::uint32_t i = idx[k];
            if ((use_overlap && !overlap[i]) || !use(i)) continue;
            const auto& q = points[i];
            c += Eigen::Vector3d(q.x, q.y, q.z);
            zc += cam[i].z();
            nm += 1;
          }
        }
        if (nm < std::max(n_min, 1.0)) return std::nullopt;
        c /= nm;
        zc /= nm;
        if (!(zc > 0)) return std::nullopt;
        return Eigen::Vector3d(camera_centre + (z.value_or(zc) / zc) * (c - camera_centre));
      };
      const bool middle = p_.track_point_bearing == TrackPointBearing::kMiddle;
      if (const auto tp = on_ray(middle, [](std::uint32_t) { return true; }, z_closest, 1)) {
        out.track_point = *tp;
        // track_point_band: across the view and in depth, a tall cluster's track point
        // is its top's centroid at the top's own depth (a person's head and shoulders,
        // which the limbs swing below: the middle part's nearest depth is a swinging
        // hand or thigh); its height stays the whole cluster's, so that a cluster
        // growing past the minimum height (out from behind an occluder) does not jump.
        const double height = hi.z() - lo.z();
        if (p_.track_point_band > 0 && height >= p_.track_point_band_min_height) {
          const double z_min = hi.z() - p_.track_point_band * height;
          if (const auto top = on_ray(false, [&](std::uint32_t i) { return points[i].z >= z_min; },
                                      std::nullopt, p_.n_c))
            out.track_point.head<2>() = top->head<2>();
        }
      }
    }
    out.has_track_point = true;
    out.near_depth = static_cast<float>(z_closest);
    // Silhouette edges at the track point's depth.
    const std::uint32_t ends[2] = {i_ulo, i_uhi};
    double z_edges = 0;
    for (int e = 0; e < 2; ++e) {
      const auto& q = points[ends[e]];
      const double ze = cam[ends[e]].z();
      z_edges += 0.5 * ze;
      if (ze > 0)
        out.edge[e] = camera_centre + (z_closest / ze) * (Eigen::Vector3d(q.x, q.y, q.z) - camera_centre);
    }
    // Silhouette depth: a convex body's outline lies about as deep as its centre, its
    // front (the track point) nearer; bounded by the body's half width across the view.
    const double half_width = 0.5 * (out.edge[1] - out.edge[0]).norm();
    out.silhouette_offset = std::clamp(z_edges - z_closest, 0.0, half_width);
    const Eigen::Vector3d ray = out.track_point - camera_centre;
    if (ray.norm() > 1e-6) out.ray = ray.normalized();
  }
  const bool overlap_ok = !use_overlap || out.overlap_fraction >= p_.min_overlap_fraction;
  out.observable = overlap_ok && (out.has_track_point || !p_.use_track_point) && n_ov > 0;
}

}  // namespace dynavoid::perception
