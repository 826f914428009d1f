#include "dynavoid/perception/perception.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace dynavoid::perception {

namespace {
using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point& t0) {
  const auto t1 = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  t0 = t1;
  return ms;
}
// edge_hidden of a cluster (edge_velocity): a side is hidden when its image edge is
// within one depth cell of the image border, or when a return nearer than the
// cluster's front by `margin` lies in the depth cells just beyond it, along its height.
// occluders: a nearer surface hides an edge (edge_occluders); scan: look for one at
// all (edge_occluders or occlusion_velocity, which reads edge_occluded).
void mark_hidden_edges(ClusterObservation& c, const Intrinsics& k, const DepthImage& depth,
                       int cell_px, float margin, bool occluders, bool scan) {
  c.edge_hidden = {false, false};
  c.edge_occluded = {false, false};
  if (!(c.u_hi >= c.u_lo) || !c.has_track_point) return;
  const float cell = static_cast<float>(cell_px);
  const float fx = static_cast<float>(k.fx), fy = static_cast<float>(k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  const float w = static_cast<float>(k.width);
  const float v0 = fy * c.v_lo + cy, v1 = fy * c.v_hi + cy;
  const float z_front = c.near_depth - margin;
  const float u_edge[2] = {fx * c.u_lo + cx, fx * c.u_hi + cx};
  for (int e = 0; e < 2; ++e) {
    const float u = u_edge[e];
    if (e == 0 ? u < cell : u > w - cell) {
      c.edge_hidden[e] = true;
      continue;
    }
    if (!scan) continue;
    const float dir = e == 0 ? -1.0f : 1.0f;
    bool hidden = false;
    for (float v = v0; v <= v1 + cell && !hidden; v += cell) {
      const float vv = std::min(v, v1);
      hidden = depth.min_depth(u + dir, vv) < z_front || depth.min_depth(u + dir * cell, vv) < z_front;
    }
    c.edge_occluded[e] = hidden;
    c.edge_hidden[e] = occluders && hidden;
  }
}

const PerceptionParams& checked(const PerceptionParams& p) {
  if (const auto v = p.validate()) throw std::invalid_argument(v->key + ": " + v->reason);
  return p;
}
}  // namespace

Perception::Perception(const PerceptionParams& p)
    : p_(checked(p)), features_(p_), tracker_(p_), map_(p_.static_map) {
  out_.obstacles.reserve(256);
}

const CameraView& Perception::previous_view(TimeS t, const CameraView& current) const {
  // The view closest to d_t ago (Pcl_t1 of the paper); the oldest one kept while
  // less than d_t has elapsed; the current view on the first frame.
  int best = -1;
  double best_err = 0;
  for (int i = 0; i < views_size_; ++i) {
    const StampedView& s = views_[(views_head_ + i) % kViews];
    const double err = std::abs((t - s.t) - p_.d_t);
    if (best < 0 || err < best_err) {
      best = i;
      best_err = err;
    }
  }
  return best < 0 ? current : views_[(views_head_ + best) % kViews].view;
}

int Perception::split_merged_clusters(TimeS t, int nc) {
  if (!p_.merge_split || nc == 0) return nc;
  // The tracks matched in the previous frame (their cluster index is still set until
  // predict()), at their last cluster's mean moved on at their velocity.
  seeds_.clear();
  for (const Track& tr : tracker_.tracks()) {
    if (tr.cluster < 0 || tr.hist_size == 0) continue;
    const TrackSample& s = tr.sample(tr.hist_size - 1);
    const bool dynamic = tr.cls == ObstacleClass::kDynamic;
    Eigen::Vector3d p = s.mean;
    if (dynamic && t > s.t) p += tr.kf.velocity() * (t - s.t);
    seeds_.push_back({p.head<2>().cast<float>(), s.point_count, dynamic});
  }
  if (seeds_.size() < 2) return nc;
  const float inf = std::numeric_limits<float>::infinity();
  box_lo_.assign(static_cast<std::size_t>(nc), Eigen::Vector2f::Constant(inf));
  box_hi_.assign(static_cast<std::size_t>(nc), Eigen::Vector2f::Constant(-inf));
  box_count_.assign(static_cast<std::size_t>(nc), 0);
  for (std::size_t i = 0; i < labels_.size(); ++i) {
    const int l = labels_[i];
    if (l < 0) continue;
    const Eigen::Vector2f xy(points_[i].x, points_[i].y);
    box_lo_[l] = box_lo_[l].cwiseMin(xy);
    box_hi_[l] = box_hi_[l].cwiseMax(xy);
    ++box_count_[l];
  }
  const float margin = 0.5f * static_cast<float>(p_.dbscan.eps);
  const double min_sep2 = p_.merge_split_min_separation * p_.merge_split_min_separation;
  const int nc0 = nc;
  for (int c = 0; c < nc0; ++c) {
    members_.clear();
    bool any_dynamic = false;
    std::uint32_t largest = 0;
    for (const SplitSeed& s : seeds_) {
      if ((s.xy.array() < box_lo_[c].array() - margin).any() ||
          (s.xy.array() > box_hi_[c].array() + margin).any())
        continue;
      members_.push_back(s);
      any_dynamic = any_dynamic || s.dynamic;
      largest = std::max(largest, s.count);
    }
    if (members_.size() < 2 || !any_dynamic) continue;
    if (box_count_[c] <= (1.0 + p_.max_count_change) * largest) continue;
    // The cluster's points, then k-means in the horizontal plane from the predictions.
    split_idx_.clear();
    for (std::size_t i = 0; i < labels_.size(); ++i)
      if (labels_[i] == c) split_idx_.push_back(static_cast<std::uint32_t>(i));
    const std::size_t k = members_.size();
    const auto nearest = [&](std::uint32_t i) {
      const Eigen::Vector2f xy(points_[i].x, points_[i].y);
      std::size_t best = 0;
      float bd = inf;
      for (std::size_t j = 0; j < k; ++j) {
        const float d = (members_[j].xy - xy).squaredNorm();
        if (d < bd) bd = d, best = j;
      }
      return best;
    };
    bool ok = true;
    for (int round = 0; round <= p_.merge_split_iterations && ok; ++round) {
      centre_sum_.assign(k, Eigen::Vector2d::Zero());
      centre_n_.assign(k, 0);
      for (std::uint32_t i : split_idx_) {
        const std::size_t j = nearest(i);
        centre_sum_[j] += Eigen::Vector2d(points_[i].x, points_[i].y);
        ++centre_n_[j];
      }
      for (std::size_t j = 0; j < k && ok; ++j) {
        if (centre_n_[j] < static_cast<std::uint32_t>(p_.dbscan.min_pts)) ok = false;
        else if (round < p_.merge_split_iterations)
          members_[j].xy = (centre_sum_[j] / static_cast<double>(centre_n_[j])).cast<float>();
      }
    }
    // The last round counted the parts of the final centres.
    for (std::size_t a = 0; a < k && ok; ++a)
      for (std::size_t b = a + 1; b < k && ok; ++b)
        if ((members_[a].xy - members_[b].xy).cast<double>().squaredNorm() < min_sep2) ok = false;
    if (!ok) continue;
    for (std::uint32_t i : split_idx_) {
      const std::size_t j = nearest(i);
      if (j > 0) labels_[i] = nc + static_cast<int>(j) - 1;
    }
    nc += static_cast<int>(k) - 1;
    ++counters_.merges_split;
  }
  return nc;
}

const ObstacleSet& Perception::process(const Cloud& world_cloud, const Pose& camera_pose,
                                       const Intrinsics& intr, double max_range) {
  auto t_start = Clock::now();
  auto t0 = t_start;
  ++counters_.frames;
  timings_ = PerceptionTimings{};
  const TimeS t = world_cloud.stamp;
  CameraView cur{camera_pose, intr, max_range, p_.min_depth};
  if (!std::isfinite(t) || !valid_view(cur)) {
    ++counters_.invalid_frames;
    return out_;
  }
  if (have_last_ && !(t > last_stamp_)) {
    ++counters_.out_of_order_frames;
    return out_;
  }

  // --- FOV stage: drop NaN / too deep points, camera coordinates, overlap mask.
  const ViewProjector curp(cur);
  const ViewProjector prevp(previous_view(t, cur));
  if (world_cloud.points.empty()) ++counters_.empty_clouds;
  points_.clear();
  cam_.clear();
  overlap_.clear();
  const bool map_on = p_.static_map.enabled;
  const bool depth_on = map_on || p_.coast_clear_misses > 0 || p_.edge_velocity;
  if (depth_on) depth_.reset(intr, p_.static_map.depth_cell_px);
  const float zmax = static_cast<float>(max_range);
  for (const PointRGB& q : world_cloud.points) {
    if (!(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z))) {
      ++counters_.nan_points;
      continue;
    }
    const Eigen::Vector3f pw(q.x, q.y, q.z);
    const Eigen::Vector3f pc = curp.to_camera(pw);
    if (pc.z() > zmax) {
      ++counters_.out_of_range_points;
      continue;
    }
    const bool in_cur = curp.contains_camera(pc);
    if (depth_on && in_cur) {
      const Eigen::Vector2f uv = curp.project(pc);
      depth_.add(uv.x(), uv.y(), pc.z());
    }
    const bool in_overlap = !p_.use_fov_overlap || (in_cur && prevp.contains_world(pw));
    points_.push_back(q);
    cam_.push_back(pc);
    overlap_.push_back(in_overlap ? 1 : 0);
    counters_.points_in_overlap += in_overlap ? 1 : 0;
  }
  counters_.points_used += points_.size();
  timings_.fov_ms = ms_since(t0);

  // --- DBSCAN.
  int nc = dbscan_.run(points_, static_cast<float>(p_.dbscan.eps), p_.dbscan.min_pts);
  labels_.assign(dbscan_.labels().begin(), dbscan_.labels().end());
  nc = split_merged_clusters(t, nc);
  timings_.dbscan_ms = ms_since(t0);

  // --- Cluster features (counting sort of the point indices by label).
  const auto& labels = labels_;
  cluster_start_.assign(static_cast<std::size_t>(nc) + 1, 0);
  for (int l : labels)
    if (l >= 0) ++cluster_start_[l + 1];
  for (int c = 0; c < nc; ++c) cluster_start_[c + 1] += cluster_start_[c];
  cursor_.assign(cluster_start_.begin(), cluster_start_.end() - 1);
  cluster_idx_.resize(cluster_start_[nc]);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] >= 0) cluster_idx_[cursor_[labels[i]]++] = static_cast<std::uint32_t>(i);
  counters_.noise_points += points_.size() - cluster_start_[nc];
  counters_.clusters += static_cast<std::uint64_t>(nc);
  map_.begin_frame();
  clusters_.resize(static_cast<std::size_t>(nc));
  for (int c = 0; c < nc; ++c) {
    const std::uint32_t* idx = cluster_idx_.data() + cluster_start_[c];
    const std::size_t n = cluster_start_[c + 1] - cluster_start_[c];
    features_.compute(points_, cam_, overlap_, idx, n, camera_pose.translation(), clusters_[c]);
    if (p_.shape.velocity && p_.use_track_point) {
      // The tracker keeps it in its samples: a fresh vector per cluster and frame.
      const auto cap = static_cast<std::size_t>(p_.shape.max_points);
      const std::size_t stride = std::max<std::size_t>(1, (n + cap - 1) / cap);
      auto shape = std::make_shared<std::vector<Eigen::Vector3f>>();
      shape->reserve(n / stride + 1);
      for (std::size_t k = 0; k < n; k += stride) {
        const auto& q = points_[idx[k]];
        shape->emplace_back(q.x, q.y, q.z);
      }
      clusters_[c].shape = std::move(shape);
    }
    if (p_.edge_velocity)
      mark_hidden_edges(clusters_[c], intr, depth_, p_.static_map.depth_cell_px,
                        static_cast<float>(p_.edge_occluder_margin), p_.edge_occluders,
                        p_.edge_occluders || p_.occlusion_velocity);
    if (map_on && map_.size() > 0) {
      // Static-map prior: sample up to 64 points; touching refreshes the voxels.
      const std::size_t stride = std::max<std::size_t>(1, n / 64);
      std::size_t hit = 0, tried = 0;
      for (std::size_t k = 0; k < n; k += stride, ++tried) {
        const auto& q = points_[idx[k]];
        hit += map_.touch(q.x, q.y, q.z, t) ? 1 : 0;
      }
      clusters_[c].static_prior = 2 * hit >= tried && tried > 0;
    }
  }
  timings_.features_ms = ms_since(t0);

  // --- Tracking: predict (eq. 2-3), match, observe / classify / update (eq. 4-7).
  // The camera's motion since the previous frame (the gates of the count guard, the
  // acceleration input and the coast brake).
  if (views_size_ > 0) {  // the newest kept view is the previous frame's
    const StampedView& last = views_[(views_head_ + views_size_ - 1) % kViews];
    const Pose& before = last.view.camera_to_world;
    const double dt = t - last.t;
    const Eigen::AngleAxisd turn(before.rotation().transpose() * camera_pose.rotation());
    tracker_.set_camera_motion((camera_pose.translation() - before.translation()).norm() / dt,
                               std::abs(turn.angle()) / dt);
  } else {
    tracker_.set_camera_motion(0.0, 0.0);
  }
  tracker_.set_camera_axis(camera_pose.rotation().col(2));
  tracker_.predict(t);
  double kf_ms = ms_since(t0);
  tracker_.associate(clusters_);
  timings_.matching_ms = ms_since(t0);
  tracker_.update(t, clusters_);
  // A coasting track is a ghost when the camera sees through where it should be:
  // in view, and the nearest return in its depth-image cell (or none) lies more
  // than coast_clear_depth_margin behind its predicted position.
  tracker_.clear_seen_through([&](const Eigen::Vector3d& pos) {
    const Eigen::Vector3f pc = curp.to_camera(pos.cast<float>());
    if (!curp.contains_camera(pc)) return false;
    const Eigen::Vector2f uv = curp.project(pc);
    return depth_.min_depth(uv.x(), uv.y()) >
           pc.z() + static_cast<float>(p_.coast_clear_depth_margin);
  });
  timings_.kf_ms = kf_ms + ms_since(t0);

  // --- Output + static map fusion.
  out_.stamp = t;
  out_.obstacles.clear();
  tracker_.report(out_.obstacles);
  if (map_on) {
    for (int c : tracker_.to_static_map()) {
      map_.insert(points_, cluster_idx_.data() + cluster_start_[c],
                  cluster_start_[c + 1] - cluster_start_[c], t);
    }
    const Eigen::Vector3d centre = camera_pose.translation();
    map_.update_view(t, curp, intr, depth_, centre);
    map_.extract(centre, out_.obstacles);
  }
  timings_.map_ms = ms_since(t0);

  // Keep this view for the FOV overlap of later frames.
  const StampedView sv{t, cur};
  if (views_size_ < kViews) {
    views_[(views_head_ + views_size_++) % kViews] = sv;
  } else {
    views_[views_head_] = sv;
    views_head_ = (views_head_ + 1) % kViews;
  }
  while (views_size_ > 1 && t - views_[views_head_].t > 2.0 * p_.d_t) {
    views_head_ = (views_head_ + 1) % kViews;
    --views_size_;
  }
  have_last_ = true;
  last_stamp_ = t;
  timings_.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_start).count();
  return out_;
}

}  // namespace dynavoid::perception
