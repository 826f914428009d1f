#include "dynavoid/perception/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Eigenvalues>

namespace dynavoid::perception {

void Track::push(const TrackSample& s) {
  if (hist_size == kHistory) {
    history[hist_head] = s;
    hist_head = (hist_head + 1) % kHistory;
  } else {
    history[(hist_head + hist_size) % kHistory] = s;
    ++hist_size;
  }
}

Tracker::Tracker(const PerceptionParams& p) : p_(p), registration_(p.shape) {
  for (int i = 0; i < 6; ++i) {
    q_(i, i) = p.kf.q_diag.size() == 6 ? p.kf.q_diag[i] : 0.0;
    r_(i, i) = p.kf.r_diag.size() == 6 ? p.kf.r_diag[i] : 1.0;
    p0_(i, i) = p.kf.p0_diag.size() == 6 ? p.kf.p0_diag[i] : 1.0;
    still_q_(i, i) = p.kf.still_q_diag.size() == 6 ? p.kf.still_q_diag[i] : q_(i, i);
    still_r_(i, i) = p.kf.still_r_diag.size() == 6 ? p.kf.still_r_diag[i] : r_(i, i);
  }
  tracks_.reserve(static_cast<std::size_t>(p.max_tracks));
}

Eigen::Vector3d Tracker::control_input(Track& tr, double dt) const {
  if (carrying(tr, tr.t_filter)) return tr.carry_accel;
  if (!tr.accel.isZero() || !p_.kf.coast_brake || tr.brake.isZero() ||
      tr.cls != ObstacleClass::kDynamic)
    return tr.accel;
  // No fit this frame (kf.coast_brake): brake on at the last opposing deceleration's
  // rate, against the filter's velocity (the fit's way and the velocity differ by a
  // few degrees), down to rest and not through it.
  const Eigen::Vector3d v = tr.kf.velocity();
  const double speed = v.norm();
  // As the fit itself, only while the camera is slow and turns slowly.
  if (speed < 1e-6 || tr.brake.dot(v) >= 0 ||
      !camera_within(p_.kf.accel_max_camera_speed, p_.kf.accel_max_camera_rate)) {
    tr.brake.setZero();
    return tr.accel;
  }
  return -v / speed * std::min(tr.brake.norm(), speed / dt);
}

void Tracker::predict(TimeS t) {
  const auto before = tracks_.size();
  std::erase_if(tracks_, [&](const Track& tr) {
    if (t - tr.last_matched <= p_.t_kf) return false;
    remember_lost(tr);
    return true;
  });
  std::erase_if(lost_, [&](const Track& tr) { return t - tr.t_filter > p_.reid_time; });
  counters_.deleted_unmatched += before - tracks_.size();
  for (auto& tr : tracks_) {
    const double dt = t - tr.t_filter;
    if (dt > 0) tr.kf.predict(dt, q(tr), control_input(tr, dt));  // eq. 2, 3
    tr.accel.setZero();  // refitted at each velocity observation, else a = 0
    tr.t_filter = std::max(tr.t_filter, t);
    tr.cluster = -1;
    tr.has_velocity_obs = false;
    tr.occlusion_obs = false;
    tr.border_obs = false;
    tr.occluded_obs = false;
  }
}

void Tracker::associate(const std::vector<ClusterObservation>& clusters) {
  pairs_.clear();
  const double gate2 = p_.d_m * p_.d_m;
  for (int i = 0; i < static_cast<int>(tracks_.size()); ++i) {
    const Eigen::Vector3d pred = tracks_[i].kf.position();
    const Eigen::Vector3d last = tracks_[i].last_observed;
    for (int k = 0; k < static_cast<int>(clusters.size()); ++k) {
      double d2 = (clusters[k].position - pred).squaredNorm();
      // Also gate around the last observed position: a track whose prediction ran
      // past a sudden reversal or stop still finds its obstacle.
      if (p_.gate_last_observation) d2 = std::min(d2, (clusters[k].position - last).squaredNorm());
      if (!(d2 < gate2)) continue;
      // A dynamic track does not take a cluster lying in the static map that is much
      // bigger than its own: that is the mover merged with a mapped obstacle, and the
      // merged cluster's centre is the obstacle's, not the mover's. It coasts through.
      if (p_.static_map_veto && clusters[k].static_prior &&
          tracks_[i].cls == ObstacleClass::kDynamic && p_.max_count_change > 0 &&
          clusters[k].point_count > (1.0 + p_.max_count_change) * tracks_[i].point_count)
        continue;
      const double cost =
          p_.use_feature_vector
              ? feature_distance(tracks_[i].feature, clusters[k].feature) +
                    p_.match_position_weight * std::sqrt(d2) / p_.d_m
              : std::sqrt(d2);
      pairs_.push_back({cost, i, k});
    }
  }
  std::sort(pairs_.begin(), pairs_.end(), [&](const Pair& a, const Pair& b) {
    if (a.cost != b.cost) return a.cost < b.cost;
    if (tracks_[a.track].id != tracks_[b.track].id) return tracks_[a.track].id < tracks_[b.track].id;
    return a.cluster < b.cluster;
  });
  cluster_track_.assign(clusters.size(), -1);
  match_id_.assign(clusters.size(), 0);
  for (const auto& pr : pairs_) {
    if (cluster_track_[pr.cluster] >= 0 || tracks_[pr.track].cluster >= 0) continue;
    cluster_track_[pr.cluster] = pr.track;
    tracks_[pr.track].cluster = pr.cluster;
    match_id_[pr.cluster] = tracks_[pr.track].id;
  }
}

namespace {
void set_observation(Track& tr, const ClusterObservation& c, const Eigen::Vector3d& position) {
  tr.position = position;
  tr.last_observed = c.position;
  tr.aabb_min_offset = c.aabb_min - position;
  tr.aabb_max_offset = c.aabb_max - position;
  tr.track_point_offset = (c.has_track_point ? c.track_point : c.position) - position;
  tr.point_count = c.point_count;
  tr.feature = c.feature;
}
// Adds the cluster just set by set_observation() to the track's extent hold at t.
void hold_extent(Track& tr, TimeS t, double hold_time) {
  if (hold_time <= 0) return;
  const double w = hold_time / Track::kExtentBins;
  const auto key = static_cast<std::int64_t>(std::floor(t / w));
  auto& b = tr.extent[static_cast<std::size_t>(((key % Track::kExtentBins) + Track::kExtentBins) %
                                               Track::kExtentBins)];
  const Eigen::Vector2d lo = tr.aabb_min_offset.head<2>(), hi = tr.aabb_max_offset.head<2>();
  const double z_lo = tr.position.z() + tr.aabb_min_offset.z();
  const double z_hi = tr.position.z() + tr.aabb_max_offset.z();
  if (b.key != key) {
    b = {key, lo, hi, z_lo, z_hi};
  } else {
    b.lo = b.lo.cwiseMin(lo);
    b.hi = b.hi.cwiseMax(hi);
    b.z_lo = std::min(b.z_lo, z_lo);
    b.z_hi = std::max(b.z_hi, z_hi);
  }
  tr.extent_key = key;
}

// Acceleration (m/s^2) from a least-squares fit p(tau) = c0 + c1 tau + a tau^2 / 2
// of the samples no older than `window` and not before `since` (tau = sample time -
// t), with the variance of each axis' estimate from the fit's residuals; nullopt
// with fewer than 5 such samples or a span under window / 2.
struct AccelFit {
  Eigen::Vector3d a;
  Eigen::Vector3d var;  ///< (m/s^2)^2 per axis
  Eigen::Vector3d way;  ///< unit principal direction of the samples (the way travelled)
                        ///< (of their horizontal spread, z = 0, with `horizontal`)
};
std::optional<AccelFit> fit_acceleration(const Track& tr, TimeS t, double window, TimeS since,
                                         bool use_track_point, bool horizontal) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d rhs = Eigen::Matrix3d::Zero();  // column per axis
  int n = 0;
  double oldest = 0;
  const auto used = [&](const TrackSample& s) {
    return !(t - s.t > window + 1e-9 || s.t + 1e-9 < since);
  };
  const auto basis = [&](const TrackSample& s) {
    const double tau = s.t - t;
    return Eigen::Vector3d(1.0, tau, 0.5 * tau * tau);
  };
  const auto point = [&](const TrackSample& s) { return use_track_point ? s.track_point : s.mean; };
  for (int i = 0; i < tr.hist_size; ++i) {
    const TrackSample& s = tr.sample(i);
    if (!used(s)) continue;
    const Eigen::Vector3d b = basis(s);
    m += b * b.transpose();
    rhs += b * point(s).transpose();
    ++n;
    oldest = std::min(oldest, s.t - t);
  }
  if (n < 5 || -oldest < 0.5 * window) return std::nullopt;
  const Eigen::Matrix3d m_inv = m.inverse();
  const Eigen::Matrix3d c = m_inv * rhs;
  Eigen::Vector3d rss = Eigen::Vector3d::Zero();
  const Eigen::Vector3d mean = rhs.row(0).transpose() / n;  // the basis' first element is 1
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (int i = 0; i < tr.hist_size; ++i) {
    const TrackSample& s = tr.sample(i);
    if (!used(s)) continue;
    const Eigen::Vector3d r = point(s) - c.transpose() * basis(s);
    rss += r.cwiseProduct(r);
    spread += (point(s) - mean) * (point(s) - mean).transpose();
  }
  Eigen::Vector3d way = Eigen::Vector3d::Zero();
  if (horizontal) {
    // Of the horizontal spread: near a turn's apex the way travelled in the window is
    // short, and the track point's vertical jitter (a gait) would tilt it upright.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(spread.topLeftCorner<2, 2>());
    way.head<2>() = eig.eigenvectors().col(1);
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(spread);
    way = eig.eigenvectors().col(2);
  }
  return AccelFit{c.row(2).transpose(), rss / (n - 3) * m_inv(2, 2), way};
}

TrackSample sample_of(TimeS t, const ClusterObservation& c) {
  TrackSample s{t, c.track_point, c.overlap_mean, c.point_count, c.edge, c.edge_hidden, c.ray, {}, {}};
  s.edge_occluded = c.edge_occluded;
  s.shape = c.shape;
  return s;
}

// True when the track point moved more than `travel` between the oldest kept
// sample and the newest (dynamic_hold_travel; false when off or too few samples).
bool travelled(const Track& tr, double travel) {
  if (travel <= 0 || tr.hist_size < 2) return false;
  return (tr.sample(tr.hist_size - 1).track_point - tr.sample(0).track_point).norm() > travel;
}
}  // namespace

void Tracker::update(TimeS t, const std::vector<ClusterObservation>& clusters) {
  to_map_.clear();
  retired_.clear();
  if (cluster_track_.size() != clusters.size()) associate(clusters);
  take_over_duplicates(t, clusters);
  const double v_dy = p_.v_dy;
  for (auto& tr : tracks_) {
    if (tr.cluster < 0) {
      // Coasting (eq. 6 second branch): a dynamic track moves with its filter.
      if (tr.cls == ObstacleClass::kDynamic || (p_.unconfirmed_coast && unconfirmed_mover(tr)))
        tr.position = tr.kf.position();
      continue;
    }
    const ClusterObservation& c = clusters[tr.cluster];
    tr.last_matched = t;
    // Velocity observation from the sample closest to d_t ago.
    double obs_age = 0;
    if (c.observable) {
      // A pair whose point counts differ by more than max_count_change (relative)
      // is a merge, split or occlusion, not a displacement: no velocity observation.
      const auto count_ok = [&](const TrackSample& s) {
        if (p_.max_count_change <= 0) return true;
        if (!camera_still())
          return true;
        const double a = s.point_count, b = c.point_count;
        return std::abs(a - b) <= p_.max_count_change * std::max(a, b);
      };
      const bool after_maneuver = t - tr.t_maneuver < p_.d_t;
      // A new track's first pairs (early_velocity: t_maneuver is its birth) have their
      // own shortest window.
      const double min_window = p_.early_velocity && tr.t_maneuver == tr.born
                                    ? p_.early_velocity_min_window
                                    : p_.kf.maneuver_min_window;
      // The sample closest to d_t ago, aged [min_age, 2 d_t]; within d_t of a manoeuvre
      // the oldest sample taken since it, at least min_window old (a d_t window would
      // still span the manoeuvre). With sizes_agree, only samples the count guard
      // passes. -1: none.
      const auto pick = [&](double min_age, bool sizes_agree) {
        int sel = -1;
        double sel_err = 0;
        for (int i = 0; i < tr.hist_size; ++i) {
          const TrackSample& s = tr.sample(i);
          const double age = t - s.t;
          if (after_maneuver ? (s.t + 1e-9 < tr.t_maneuver || age < min_window)
                             : (age < min_age || age > 2.0 * p_.d_t))
            continue;
          if (sizes_agree && !count_ok(s)) continue;
          const double err = after_maneuver ? -age : std::abs(age - p_.d_t);  // samples are oldest first
          if (sel < 0 || err < sel_err) {
            sel = i;
            sel_err = err;
          }
        }
        return sel;
      };
      int best = pick(0.75 * p_.d_t, false);
      // count_guard_fallback: a dynamic track's pair that the count guard would void
      // is taken from the sample nearest d_t ago (at least d_t / 2 old; after a
      // manoeuvre the oldest since it) whose count passes: the cluster's size changed
      // after the older sample (a limb split off, more of it came out from behind an
      // occluder), not since the nearer one.
      if (p_.count_guard_fallback && tr.cls == ObstacleClass::kDynamic && best >= 0 &&
          !count_ok(tr.sample(best)))
        if (const int alt = pick(0.5 * p_.d_t, true); alt >= 0) best = alt;
      // edge_velocity: an edge hidden at either end and the other free at both.
      // occlusion_velocity: a pair the count guard rejects is used when an occluder
      // (or the border) hides one edge and the other is free: the count changed as the
      // obstacle went behind it or came out, not by a merge or split.
      const bool count_rejected = best >= 0 && !count_ok(tr.sample(best));
      const bool by_occlusion = count_rejected && p_.occlusion_velocity &&
                                camera_speed_ <= p_.occlusion_velocity_max_camera_speed;
      int free_edge = -1;
      Eigen::Vector3d across = Eigen::Vector3d::Zero();
      if (best >= 0 && p_.edge_velocity && p_.use_track_point) {
        const TrackSample& s = tr.sample(best);
        bool hidden[2];
        for (int e = 0; e < 2; ++e) {
          hidden[e] = s.edge_hidden[e] || c.edge_hidden[e];
          if (by_occlusion) hidden[e] = hidden[e] || s.edge_occluded[e] || c.edge_occluded[e];
        }
        if (hidden[0] != hidden[1]) free_edge = hidden[0] ? 1 : 0;
        // The view's horizontal across direction at the cluster: edge to edge.
        across = c.edge[1] - c.edge[0];
        across.z() = 0;
        if (across.norm() < 1e-3) free_edge = -1;
        else across.normalize();
      }
      const bool occlusion_pair = by_occlusion && free_edge >= 0;
      if (count_rejected && !occlusion_pair) ++counters_.count_change_rejected;
      if (best >= 0 && (!count_rejected || occlusion_pair)) {
        if (occlusion_pair) ++counters_.occlusion_observations;
        tr.occlusion_obs = occlusion_pair;
        const TrackSample& s = tr.sample(best);
        // At the image border at either end: an edge hidden, not by an occluder (at the
        // border mark_hidden_edges sets edge_hidden and skips the occluder scan). The
        // cluster is the visible part of an obstacle entering or leaving the view.
        const auto at_border = [](const auto& hidden, const auto& occluded) {
          return (hidden[0] && !occluded[0]) || (hidden[1] && !occluded[1]);
        };
        tr.border_obs = at_border(s.edge_hidden, s.edge_occluded) || at_border(c.edge_hidden, c.edge_occluded);
        // Only while the count guard is off (a moving or turning camera): when it is
        // on, a pair that an occluder changed is rejected or taken by its free edge.
        tr.occluded_obs = (s.edge_occluded[0] || s.edge_occluded[1] || c.edge_occluded[0] || c.edge_occluded[1]) &&
                          !camera_still();
        const Eigen::Vector3d now = p_.use_track_point ? c.track_point : c.overlap_mean;
        const Eigen::Vector3d then = p_.use_track_point ? s.track_point : s.mean;
        // shape.velocity: the surface seen at both ends laid on itself, from the track
        // point's displacement on; that displacement where it fails.
        std::optional<Eigen::Vector3d> shifted;
        if (p_.use_track_point && p_.shape.velocity && s.shape && c.shape &&
            camera_within(p_.shape.max_camera_speed, p_.shape.max_camera_rate))
          shifted = registration_.translation(*s.shape, *c.shape, now - then);
        tr.velocity_obs = (shifted ? *shifted : Eigen::Vector3d(now - then)) / (t - s.t);
        if (shifted) ++counters_.shape_observations;
        if ((!shifted || p_.shape.view_correction) && p_.use_track_point && p_.track_point_view_correction)
          // The track point lies on the visible front; the body's centre is about
          // silhouette_offset behind it along the ray. As the view turns (the obstacle
          // passes, the camera moves) the visible front slides round the body against
          // the turn: the displacement of a point that far behind on both rays (the
          // same offset at both ends) is the centre's.
          tr.velocity_obs += c.silhouette_offset * (c.ray - s.ray) / (t - s.t);
        if (free_edge >= 0 && !shifted) {
          // Across the view, the free edge moves with the obstacle; the track point's
          // bearing shifts as the hidden side uncovers or hides it. (The registration
          // leaves the uncovered part out itself: the edge on top of it was no better,
          // perception README, shape velocity.)
          const Eigen::Vector3d v_edge = (c.edge[free_edge] - s.edge[free_edge]) / (t - s.t);
          tr.velocity_obs += across * across.dot(v_edge - tr.velocity_obs);
          ++counters_.edge_observations;
        }
        // Faster than max_observed_speed: a merge, a swap or a jump of the visible part,
        // whose pairs span it for d_t, not a displacement; the position is still
        // observed. A run of them longer than 1.5 d_t is a mover that fast: taken. (A
        // run is broken by a slower observation or by d_t without any.)
        const bool fast = p_.max_observed_speed > 0 && tr.velocity_obs.norm() > p_.max_observed_speed;
        if (!fast) {
          tr.t_fast_since = -1;
        } else {
          if (tr.t_fast_since < 0 || t - tr.t_fast_last > p_.d_t) tr.t_fast_since = t;
          tr.t_fast_last = t;
        }
        if (fast && t - tr.t_fast_since < 1.5 * p_.d_t) {
          ++counters_.speed_rejected;
          tr.occlusion_obs = false;
        } else {
          tr.has_velocity_obs = true;
          obs_age = t - s.t;
        }
      }
      tr.push(sample_of(t, c));
      // From a moving or turning camera the track point's surface offset changes with
      // range and view, which the fit reads as acceleration: only while the camera is
      // slow and turns slowly. Nor from a pair clipped by the image border
      // (kf.border_guard): the visible part's centroid slows as the body leaves the view;
      // nor from one beside an occluder (kf.occlusion_guard).
      const bool camera_slow =
          camera_within(p_.kf.accel_max_camera_speed, p_.kf.accel_max_camera_rate);
      if (p_.kf.accel_input && camera_slow && tr.cls == ObstacleClass::kDynamic &&
          tr.has_velocity_obs && !(p_.kf.border_guard && tr.border_obs) &&
          !(p_.kf.occlusion_guard && tr.occluded_obs)) {
        if (auto f = fit_acceleration(tr, t, p_.kf.accel_window, tr.t_maneuver, p_.use_track_point,
                                      p_.kf.accel_horizontal)) {
          // Only the component along the way travelled (the samples' principal
          // direction, of their horizontal spread with kf.accel_horizontal): movers
          // speed up, slow down and turn round along their way, while a walker's gait
          // swings its track point across it and bobs it, which the fit would read as
          // acceleration. It is used when it stands out of the fit's own noise by
          // accel_min_snr.
          const Eigen::Vector3d& u = f->way;
          const double a_along = u.dot(f->a);
          const double sd = std::sqrt(u.cwiseProduct(u).dot(f->var));
          if (std::abs(a_along) > p_.kf.accel_min_snr * sd) {
            tr.accel = a_along * u;
            const double n = tr.accel.norm();
            if (n > p_.kf.accel_max) tr.accel *= p_.kf.accel_max / n;
          }
          tr.velocity_obs += 0.5 * obs_age * tr.accel;
        }
      }
      // reid_reversal_carry: no significant fit yet after a turn seen back, the turn's
      // acceleration (the pair's lag referred to now as with a fit's).
      if (tr.has_velocity_obs && carrying(tr, t)) {
        tr.accel = tr.carry_accel;
        tr.velocity_obs += 0.5 * obs_age * tr.accel;
      }
      // kf.coast_brake: a velocity observation renews the brake or drops it.
      if (tr.has_velocity_obs)
        tr.brake = tr.accel.dot(tr.velocity_obs) < 0 ? tr.accel : Eigen::Vector3d::Zero();
    }
    bool to_map = false;
    if (tr.has_velocity_obs) {
      const bool moving = tr.velocity_obs.norm() > v_dy;
      Vec6 z;
      z << c.position, tr.velocity_obs;  // x_t = [p^m_2, \hat{v}^m_2] (eq. 7)
      // An occlusion pair's velocity is noisier (a free edge swings with the limbs).
      Mat6 r = observation_noise(tr, c);
      if (tr.occlusion_obs) r.block<3, 3>(3, 3) *= p_.occlusion_velocity_noise;
      if (tr.border_obs && tr.cls == ObstacleClass::kDynamic)
        r.block<3, 3>(3, 3) *= p_.kf.border_velocity_noise;
      // kf.border_depth_velocity_noise: along the view's depth a border pair is the
      // visible part's nearest depth changing as the body enters or leaves the view;
      // across it the free edge holds (edge_velocity).
      if (tr.border_obs && p_.kf.border_depth_velocity_noise > 0) {
        Eigen::Vector3d u(camera_axis_.x(), camera_axis_.y(), 0.0);
        if (u.norm() > 1e-6) {
          u.normalize();
          r.block<3, 3>(3, 3) += p_.kf.border_depth_velocity_noise * r(3, 3) * u * u.transpose();
        }
      }
      // A pair shorter than kf.maneuver_min_window (a new track's first, with
      // early_velocity_min_window below it) divides the same position noise by less
      // time: its velocity noise grows as the square of the ratio.
      if (obs_age > 0 && obs_age < p_.kf.maneuver_min_window)
        r.block<3, 3>(3, 3) *= std::pow(p_.kf.maneuver_min_window / obs_age, 2);
      if (p_.kf.maneuver_nis > 0 && tr.cls == ObstacleClass::kDynamic &&
          !(p_.kf.border_guard && tr.border_obs) && !(p_.kf.occlusion_guard && tr.occluded_obs)) {
        // Manoeuvre: a velocity innovation beyond the gate (normalised innovation
        // squared, 3 dof) means the constant-velocity model broke (a turn, a stop, a
        // reversal); the filter's covariance is reset towards the initial one so that
        // it follows the observation instead of lagging behind it. Not on a pair
        // clipped by the image border (kf.border_guard) or, from a moving camera, one
        // beside an occluder (kf.occlusion_guard): there a large innovation is the
        // visible part jumping, and a reset would hand the filter that jump.
        const Eigen::Vector3d dv = tr.velocity_obs - tr.kf.velocity();
        const Eigen::Matrix3d s_vv = tr.kf.P().block<3, 3>(3, 3) + r.block<3, 3>(3, 3);
        if (dv.dot(s_vv.ldlt().solve(dv)) > p_.kf.maneuver_nis) {
          tr.kf.reset_covariance(p0_);
          tr.t_maneuver = t;
          ++counters_.maneuvers;
        }
      }
      tr.kf.update(z, r);           // eq. 4-6
      // A cluster lying mostly in the static map's occupied voxels is a static
      // obstacle; its motion is a mover merging with it or occluding part of it, so
      // it does not count towards dynamic_confirm (static_map_veto).
      const bool vetoed = p_.static_map_veto && c.static_prior && tr.cls != ObstacleClass::kDynamic;
      const bool dynamic_obs = moving && tr.kf.velocity().norm() > v_dy && !vetoed;
      if (vetoed && moving) {
        tr.static_count = 0;
        tr.dynamic_count = 0;
      } else if (dynamic_obs) {
        ++tr.dynamic_count;
        tr.static_count = 0;
      } else if (!moving) {
        ++tr.static_count;
        tr.dynamic_count = 0;
      } else {
        tr.static_count = 0;
        tr.dynamic_count = 0;
      }
      if (tr.cls != ObstacleClass::kDynamic) {
        if (tr.dynamic_count >= p_.dynamic_confirm) {
          tr.cls = ObstacleClass::kDynamic;
        } else if (!moving) {
          tr.cls = ObstacleClass::kStatic;
          to_map = tr.static_count >= p_.s_c;
        }
      } else if (p_.dynamic_release > 0 && tr.static_count >= p_.dynamic_release &&
                 !travelled(tr, p_.dynamic_hold_travel)) {
        // A dynamic track seen static dynamic_release times in a row was a static
        // obstacle (or one that stopped): back to static, and the S_c rule applies.
        tr.cls = ObstacleClass::kStatic;
        tr.dynamic_count = 0;
        to_map = tr.static_count >= p_.s_c;
      }
    }
    if (!tr.has_velocity_obs && p_.position_update_without_velocity)
      tr.kf.update_position(c.position, observation_noise(tr, c));
    set_observation(tr, c, tr.cls == ObstacleClass::kDynamic ? tr.kf.position() : c.position);
    hold_extent(tr, t, p_.size_hold_time);
    if (to_map) {
      // S_c rule: abandon the filter, forward the cluster to map fusion.
      to_map_.push_back(tr.cluster);
      Obstacle o = make_obstacle(tr);
      retired_.push_back(o);
      tr.id = 0;  // marks the track for removal below
      ++counters_.dropped_static;
    }
  }
  std::erase_if(tracks_, [](const Track& tr) { return tr.id == 0; });

  // New tracks for the unmatched clusters (Algorithm 1 line 4, and every later
  // cluster that matched no filter).
  for (int k = 0; k < static_cast<int>(clusters.size()); ++k) {
    if (cluster_track_[k] >= 0) continue;
    const ClusterObservation& c = clusters[k];
    if (reidentify(t, k, clusters[k])) continue;
    if (static_cast<int>(tracks_.size()) >= p_.max_tracks) {
      ++counters_.overflow;
      Track tmp;
      tmp.kf.init(Vec6::Zero(), p0_);
      tmp.cls = c.static_prior ? ObstacleClass::kStatic : ObstacleClass::kUnknown;
      set_observation(tmp, c, c.position);
      Obstacle o = make_obstacle(tmp);
      o.id = 0;
      retired_.push_back(o);
      continue;
    }
    Track tr;
    tr.id = next_id_++;
    if (next_id_ == 0) next_id_ = 1;
    Vec6 x0;
    x0 << c.position, Eigen::Vector3d::Zero();
    tr.kf.init(x0, p0_);
    tr.cls = c.static_prior ? ObstacleClass::kStatic : ObstacleClass::kUnknown;
    tr.t_filter = t;
    tr.last_matched = t;
    tr.born = t;
    // early_velocity: a new track's first velocity observations come from its oldest
    // sample once that is early_velocity_min_window old, as after a manoeuvre, not d_t.
    if (p_.early_velocity) tr.t_maneuver = t;
    tr.cluster = k;
    if (c.observable) tr.push(sample_of(t, c));
    set_observation(tr, c, c.position);
    hold_extent(tr, t, p_.size_hold_time);
    tracks_.push_back(tr);
    ++counters_.created;
  }
}

void Tracker::remember_lost(const Track& tr) {
  if (p_.reid_max_feature_distance <= 0 || !p_.use_feature_vector ||
      tr.cls != ObstacleClass::kDynamic)
    return;
  if (lost_.size() >= static_cast<std::size_t>(Track::kHistory)) lost_.erase(lost_.begin());
  lost_.push_back(tr);  // t_filter: the time its prediction refers to (the loss)
}

std::optional<Tracker::Turn> Tracker::turned_unseen(const Track& tr, TimeS t,
                                                     const Eigen::Vector3d& seen) const {
  const double gap = t - tr.last_matched;
  if (!p_.reid_reversal || !camera_still() || gap < 0.5 * p_.d_t) return std::nullopt;
  Eigen::Vector3d mean_v = (seen - tr.last_observed) / gap;
  mean_v.z() = 0;
  Eigen::Vector3d v = tr.kf.velocity();
  v.z() = 0;
  if (mean_v.dot(v) >= 0) return std::nullopt;  // on its way: no turn
  if (!p_.reid_reversal_accel) {
    // The mean over the gap, at most as fast as it went.
    const double n = mean_v.norm(), lim = v.norm();
    if (n > lim) mean_v *= lim / n;
    return Turn{mean_v, Eigen::Vector3d::Zero(), 0.0};
  }
  // Constant acceleration through the gap from v at the loss: the way since is
  // (v + v_now) / 2 x gap, so v_now = 2 mean - v (a turn that ends where it began
  // comes back at the speed it went; on at v, v), no faster than v (a mover seen
  // slowing into its turn is not taken to come back faster), the acceleration that
  // takes v to it bounded by kf.accel_max.
  const double speed = v.norm();
  Eigen::Vector3d v_now = 2 * mean_v - v;
  if (v_now.norm() > speed) v_now *= speed / v_now.norm();
  Eigen::Vector3d a = (v_now - v) / gap;
  if (a.norm() > p_.kf.accel_max) {
    a *= p_.kf.accel_max / a.norm();
    v_now = v + a * gap;
  }
  return Turn{v_now, a, speed};
}

bool Tracker::reidentify(TimeS t, int k, const ClusterObservation& c) {
  // Re-identification is by the feature vector: off with use_feature_vector false.
  if (p_.reid_max_feature_distance <= 0 || !p_.use_feature_vector) return false;
  // A cluster lying in the static map is the mapped obstacle (static_map_veto), not a
  // mover that passed in front of it or behind it.
  if (p_.static_map_veto && c.static_prior) return false;
  // reid_moving_max_velocity_change: from a moving camera, the way since the loss
  // agrees with the track's velocity.
  const auto way_agrees = [&](const Track& tr) {
    const double gap = t - tr.last_matched;
    if (p_.reid_moving_max_velocity_change <= 0 || camera_still() || gap <= 0.1) return true;
    Eigen::Vector3d dv = (c.position - tr.last_observed) / gap - tr.kf.velocity();
    dv.z() = 0;
    return dv.norm() <= p_.reid_moving_max_velocity_change;
  };
  // Candidates: coasting dynamic tracks (index >= 0) and lost ones (-1 - index).
  int best = 0;
  double best_d = p_.reid_max_feature_distance;
  const double gate2 = p_.reid_gate * p_.reid_gate;
  const auto consider = [&](const Track& tr, int code) {
    if (tr.cls != ObstacleClass::kDynamic) return;
    // A lost track's prediction is taken forward to t (it stopped at its loss).
    const Eigen::Vector3d pred = tr.kf.position() + tr.kf.velocity() * (t - tr.t_filter);
    const double d2 = std::min((c.position - pred).squaredNorm(),
                               (c.position - tr.last_observed).squaredNorm());
    if (!(d2 < gate2)) return;
    if (!way_agrees(tr)) return;
    const double d = feature_distance(tr.feature, c.feature);
    if (d < best_d) {
      best_d = d;
      best = code;
    }
  };
  for (int i = 0; i < static_cast<int>(tracks_.size()); ++i)
    if (tracks_[i].cluster < 0) consider(tracks_[i], i + 1);
  for (int i = 0; i < static_cast<int>(lost_.size()); ++i) consider(lost_[i], -1 - i);
  if (best == 0) return false;
  if (best < 0) {
    // Re-create the deleted track with its id.
    if (static_cast<int>(tracks_.size()) >= p_.max_tracks) return false;
    tracks_.push_back(lost_[static_cast<std::size_t>(-1 - best)]);
    lost_.erase(lost_.begin() + (-1 - best));
    best = static_cast<int>(tracks_.size());
  }
  Track& tr = tracks_[static_cast<std::size_t>(best - 1)];
  Vec6 x0;
  x0 << c.position, tr.kf.velocity();
  // reid_reversal: back against its way, it turned round unseen.
  tr.carry_until = -1e300;
  if (const auto turn = turned_unseen(tr, t, c.position)) {
    x0.tail<3>() = turn->v;
    // reid_reversal_carry: still turning as it comes back; eq. 2's input until a fit
    // of its own samples is significant, while slower than it went.
    tr.carry_accel = turn->a;
    tr.carry_until = t + p_.reid_reversal_carry;
    tr.carry_speed = turn->speed;
    ++counters_.reid_reversals;
  }
  tr.kf.init(x0, p0_);
  tr.t_filter = t;
  tr.last_matched = t;
  tr.t_maneuver = t;  // velocity from samples since now, at least maneuver_min_window old
  tr.coast_misses = 0;
  tr.static_count = 0;
  tr.hist_head = tr.hist_size = 0;  // the samples were of the old cluster
  tr.cluster = k;
  tr.has_velocity_obs = false;
  cluster_track_[k] = best - 1;
  match_id_[k] = tr.id;
  if (c.observable) tr.push(sample_of(t, c));
  set_observation(tr, c, c.position);
  hold_extent(tr, t, p_.size_hold_time);
  ++counters_.reidentified;
  return true;
}

void Tracker::take_over_duplicates(TimeS t, const std::vector<ClusterObservation>& clusters) {
  // By the feature vector, like re-identification: off with it.
  if (p_.reid_duplicate_color_distance <= 0 || !p_.use_feature_vector) return;
  // Only while the camera is slow, as the count guard: from a moving camera new
  // tracks start beside coasting ones all the time (the view clips and uncovers).
  if (!camera_still()) return;
  const double gate2 = p_.reid_gate * p_.reid_gate;
  for (int i = 0; i < static_cast<int>(tracks_.size()); ++i) {
    Track& d = tracks_[static_cast<std::size_t>(i)];
    if (d.cluster >= 0 || d.cls != ObstacleClass::kDynamic) continue;
    // A mover hidden in part (behind an occluder, split by it) comes back as a new
    // track beside its own, which wins its cluster by a fresher feature vector. Its
    // size, spread and volume are those of the part in view; its colour is its own.
    int best = -1;
    double best_d = p_.reid_duplicate_color_distance;
    for (int j = 0; j < static_cast<int>(tracks_.size()); ++j) {
      const Track& y = tracks_[static_cast<std::size_t>(j)];
      if (j == i || y.cluster < 0 || y.id == 0 || y.cls == ObstacleClass::kDynamic ||
          y.born + 1e-9 < d.last_matched)
        continue;
      const ClusterObservation& c = clusters[static_cast<std::size_t>(y.cluster)];
      if (p_.static_map_veto && c.static_prior) continue;  // the mapped obstacle, as in reidentify()
      const double d2 = std::min((c.position - d.kf.position()).squaredNorm(),
                                 (c.position - d.last_observed).squaredNorm());
      if (!(d2 < gate2)) continue;
      const double cd = color_distance(d.feature, c.feature);
      if (cd < best_d) {
        best_d = cd;
        best = j;
      }
    }
    if (best < 0) continue;
    Track& y = tracks_[static_cast<std::size_t>(best)];
    const int k = y.cluster;
    const ClusterObservation& c = clusters[static_cast<std::size_t>(k)];
    // d continues with y's samples (this body since it came back). Its old velocity
    // is that of before the occlusion (a turn hidden behind it): unknown, from y's
    // samples as after a re-identification (hover MOTA 0.905 against 0.899 with it).
    Vec6 x0;
    x0 << c.position, Eigen::Vector3d::Zero();
    d.kf.init(x0, p0_);
    d.t_filter = t;
    d.t_maneuver = y.born;
    d.coast_misses = 0;
    d.static_count = 0;
    d.history = y.history;
    d.hist_head = y.hist_head;
    d.hist_size = y.hist_size;
    d.cluster = k;
    cluster_track_[static_cast<std::size_t>(k)] = i;
    match_id_[static_cast<std::size_t>(k)] = d.id;
    y.cluster = -1;
    y.id = 0;  // removed with the dropped tracks, not remembered as lost
    ++counters_.duplicates_taken_over;
  }
}

bool Tracker::carrying(const Track& tr, TimeS t) const {
  // reid_reversal_carry: a turn seen back goes on turning, up to the speed it went,
  // while no fit of its own is significant.
  return tr.accel.isZero() && t < tr.carry_until && tr.kf.velocity().norm() < tr.carry_speed;
}

Mat6 Tracker::observation_noise(const Track& tr, const ClusterObservation& c) const {
  Mat6 r = this->r(tr);
  // kf.hidden_edge_position_noise: a dynamic track's cluster seen in part.
  if (tr.cls == ObstacleClass::kDynamic && p_.kf.hidden_edge_position_noise != 1.0 &&
      (c.edge_hidden[0] || c.edge_hidden[1] || c.edge_occluded[0] || c.edge_occluded[1]))
    r.block<3, 3>(0, 0) *= p_.kf.hidden_edge_position_noise;
  return r;
}

bool Tracker::unconfirmed_mover(const Track& tr) const {
  // dynamic_count > 0: the last velocity observation was moving (a static one resets it).
  return p_.report_unconfirmed_velocity && tr.cls == ObstacleClass::kUnknown && tr.dynamic_count > 0 &&
         (tr.has_velocity_obs || p_.unconfirmed_coast);
}

Obstacle Tracker::make_obstacle(const Track& tr) const {
  Obstacle o;
  o.id = tr.id;
  o.cls = tr.cls;
  o.position = tr.position;
  o.velocity = tr.cls == ObstacleClass::kDynamic || unconfirmed_mover(tr) ? tr.kf.velocity()
                                                                          : Eigen::Vector3d::Zero();
  o.aabb_min = tr.position + tr.aabb_min_offset;
  o.aabb_max = tr.position + tr.aabb_max_offset;
  if (tr.extent_key != INT64_MIN) {  // size_hold_time: the held extent about the position
    for (const auto& b : tr.extent) {
      if (b.key == INT64_MIN || b.key <= tr.extent_key - Track::kExtentBins) continue;
      o.aabb_min.head<2>() = o.aabb_min.head<2>().cwiseMin(tr.position.head<2>() + b.lo);
      o.aabb_max.head<2>() = o.aabb_max.head<2>().cwiseMax(tr.position.head<2>() + b.hi);
      o.aabb_min.z() = std::min(o.aabb_min.z(), b.z_lo);
      o.aabb_max.z() = std::max(o.aabb_max.z(), b.z_hi);
    }
  }
  o.track_point = tr.position + tr.track_point_offset;
  o.point_count = tr.point_count;
  o.covariance = tr.kf.P();
  return o;
}

void Tracker::report(std::vector<Obstacle>& out) const {
  for (const auto& tr : tracks_) {
    out.push_back(make_obstacle(tr));
    if (tr.cluster < 0) out.back().point_count = 0;  // predicted, not seen this frame (IDL)
  }
  for (const auto& o : retired_) out.push_back(o);
}

}  // namespace dynavoid::perception
