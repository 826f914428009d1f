#include "dynavoid/planner/velocity_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dynavoid/planner/kinematics.hpp"

namespace dynavoid::planner {

namespace {
double box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
}
}  // namespace

VelocityPlanner::VelocityPlanner(const PlannerParams& params) : params_(params) {
  constexpr std::size_t kReserve = 256;
  order_.reserve(kReserve);
  dist_.reserve(kReserve);
  base_.reserve(kReserve);
  shifted_.reserve(kReserve);
  vobs_.reserve(kReserve);
  cands_.reserve(16 * kReserve);
  order_cands_.reserve(16 * kReserve);
  path_.reserve(kReserve);
  if (params_.evasive_check || params_.evasive_when_avoiding || params_.evasive_when_no_safe)
    evade_.reserve(16 * kReserve + 64);
}

double VelocityPlanner::estimate_t_v(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                                     const Eigen::Vector3d& v_des) const {
  const double t16 = lag_time_eq16(v_n, a_n, v_des, params_.j_max);  // eq. 16
  const double ta = min_t_for_accel(v_n, a_n, v_des, params_.a_end_bound(v_des - v_n, a_n));
  double t = std::max(t16, std::isfinite(ta) ? ta : t16);
  return std::min(t, params_.solver.t_v_max);
}

MotionPrimitive VelocityPlanner::transition(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                                            const Eigen::Vector3d& v_des) const {
  if (params_.solver.settle_segment) {
    const double t = smallest_settle_t_v(v_n, a_n, v_des, params_.a_max, params_.j_max,
                                         params_.solver.t_v_min, params_.solver.t_v_max);
    return settle_primitive(v_n, a_n, v_des, t, params_.a_max, params_.j_max);
  }
  MotionPrimitive m;
  m.v0 = v_n;
  m.a0 = a_n;
  m.v_des = v_des;
  m.t_v = estimate_t_v(v_n, a_n, v_des);
  if (m.t_v > 0) m.jerk = jerk_for(v_n, a_n, v_des, m.t_v);
  return m;
}

void VelocityPlanner::build_pyramids(std::vector<ForbiddenPyramid>& out,
                                     const Eigen::Vector3d& apex, double t_shift) {
  const double r = params_.r_safe();  // eq. 19
  const Eigen::Vector3d inflate = Eigen::Vector3d::Constant(r);
  out.resize(order_.size());
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const PlannerObstacle& o = obs_[order_[k]];
    const Eigen::Vector3d d_obs = displacement_eq18(vobs_[k], t_shift);  // eq. 18
    out[k].build(apex, o.box_min - inflate + d_obs, o.box_max + inflate + d_obs,
                 params_.escape_speed, params_.escape_faces, o.velocity_margin);
  }
}

bool VelocityPlanner::violates(int k, const Eigen::Vector3d& v) const {
  const Eigen::Vector3d v_rel = v - vobs_[k];
  const double h = params_.collision_horizon_s;
  if (base_[k].violated(v_rel, h)) return true;
  return use_shifted_ && shifted_[k].violated(v_rel, h);
}

int VelocityPlanner::first_violated(const Eigen::Vector3d& v, int limit) const {
  for (int k = 0; k < limit; ++k)
    if (violates(k, v)) return k;
  return limit;
}

bool VelocityPlanner::within_speed(const Eigen::Vector3d& v) const {
  return v.norm() <= params_.v_max * (1 + 1e-9);  // reachable set (Fig. 7)
}

bool VelocityPlanner::in_band(const Eigen::Vector3d& v) const {
  return in_band(transition(v_cur_, a_cur_, v), v);
}

double VelocityPlanner::transition_contact(const MotionPrimitive& tr, int active) const {
  constexpr double kClear = std::numeric_limits<double>::infinity();
  const double T = tr.duration();
  if (!(T > 0)) return kClear;
  const int steps = std::max(1, static_cast<int>(std::ceil(T / params_.transition_check_dt)));
  path_.resize(static_cast<std::size_t>(steps));
  double reach = 0;  // farthest sample from p̂_n
  for (int i = 0; i < steps; ++i) {
    path_[i] = sample(tr, T * (i + 1) / steps).p;
    reach = std::max(reach, path_[i].norm());
  }
  double first = kClear;
  for (int k = 0; k < active; ++k) {
    if (base_[k].kind() != ForbiddenPyramid::Kind::kPyramid) continue;
    // Out of reach: the box, moving at most |v_obs| T, cannot meet the path.
    if (dist_[order_[k]] > reach + (vobs_[k].norm() + base_[k].velocity_margin()) * T) continue;
    for (int i = 0; i < steps; ++i) {
      const double t = T * (i + 1) / steps;
      if (!(t < first)) break;
      const Eigen::Vector3d q = apex_ + path_[i] - vobs_[k] * t;  // the box moved on by v_obs t
      // ... and grown by how far the velocity's uncertainty may have taken it
      const double g = base_[k].velocity_margin() * t;
      const Eigen::Vector3d grow(g, g, 0);
      if ((q.array() > (lo_[k] - grow).array()).all() && (q.array() < (hi_[k] + grow).array()).all()) {
        first = t;
        break;
      }
    }
  }
  return first;
}

bool VelocityPlanner::in_band(const MotionPrimitive& tr, const Eigen::Vector3d& v) const {
  // Altitude band [z_min, z_max]: along the transition to v (the lag of eq. 16-17, the
  // same closed form as the lag compensation) and then at v over the horizon.
  const double t_v = tr.duration();
  double z_lo = apex_.z(), z_hi = apex_.z();
  for (int k = 1; k <= 4; ++k) {
    const double z = apex_.z() + sample(tr, t_v * k / 4.0).p.z();
    z_lo = std::min(z_lo, z);
    z_hi = std::max(z_hi, z);
  }
  const double z_end = apex_.z() + sample(tr, t_v).p.z();
  const double rest = std::max(0.0, params_.collision_horizon_s - t_v);
  z_lo = std::min(z_lo, z_end + std::min(0.0, v.z()) * rest);
  z_hi = std::max(z_hi, z_end + std::max(0.0, v.z()) * rest);
  // Already outside the band: only velocities that do not make it worse.
  if (z_lo < params_.z_min && z_lo < apex_.z() - 1e-9) return false;
  if (z_hi > params_.z_max && z_hi > apex_.z() + 1e-9) return false;
  return true;
}

double VelocityPlanner::candidate_cost(const Eigen::Vector3d& v) const {
  const double w = params_.current_velocity_weight, kz = params_.vertical_cost_weight;
  const auto dist = [kz](const Eigen::Vector3d& d) { return std::hypot(d.x(), d.y(), kz * d.z()); };
  double cost = w * dist(v - v_cur_) + (1 - w) * dist(v - v_prime_);
  if (use_last_) cost += params_.previous_choice_weight * dist(v - v_last_);
  return cost;
}

void VelocityPlanner::add_candidate(const Eigen::Vector3d& v, int source) {
  // The reachable set's speed bound here; its altitude band (a transition per
  // candidate, the costly part) only for the candidates the selection reaches.
  if (!within_speed(v)) return;
  const int n = static_cast<int>(order_.size());
  cands_.push_back(Candidate{v, candidate_cost(v), first_violated(v, n), source});
}

double VelocityPlanner::way_clearance(const Eigen::Vector3d& v, double need, double stop_at) const {
  const MotionPrimitive tr = transition(v_cur_, a_cur_, v);
  const double T = std::max(0.0, tr.duration());
  const Eigen::Vector3d p_T = T > 0 ? sample(tr, T).p : Eigen::Vector3d::Zero();
  const double H = params_.evasive_horizon_s;
  const int steps = std::max(1, static_cast<int>(std::ceil(H / params_.evasive_dt)));
  path_.resize(static_cast<std::size_t>(steps) + 1);
  for (int i = 0; i <= steps; ++i) {
    const double t = H * i / steps;
    path_[static_cast<std::size_t>(i)] = t < T ? sample(tr, t).p : Eigen::Vector3d(p_T + v * (t - T));
  }
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < order_.size(); ++k) {
    auto signed_distance = [&](double t, const Eigen::Vector3d& q_rel) {
      const double g = base_[k].velocity_margin() * t;
      const Eigen::Vector3d grow(g, g, 0);
      const Eigen::Vector3d q = apex_ + q_rel - vobs_[k] * t;  // the box moved on by v_obs t
      const Eigen::Vector3d out = (lo_[k] - grow - q).cwiseMax(q - hi_[k] - grow);  // > 0: outside on that axis
      return out.maxCoeff() > 0 ? out.cwiseMax(0.0).norm() : out.maxCoeff();
    };
    // A box the vehicle is inside now (escaping) counts by how much deeper the way
    // goes: no deeper than now reads as the clearance that is enough.
    const double d0 = signed_distance(0.0, Eigen::Vector3d::Zero());
    const double offset = d0 < 0 ? need - d0 : 0.0;
    // Out of reach: the box, moving at most |v_obs| + margin, cannot come within the
    // needed clearance of a way at most v_max fast.
    const double reach =
        (params_.v_max * (1 + params_.solver.speed_margin) + vobs_[k].norm() + base_[k].velocity_margin()) * H;
    if (d0 > reach + need) continue;
    for (int i = 0; i <= steps; ++i)
      worst = std::min(worst, signed_distance(H * i / steps, path_[static_cast<std::size_t>(i)]) + offset);
    if (worst <= stop_at) return worst;  // the caller needs no more than "at most stop_at"
  }
  return worst;
}

void VelocityPlanner::evade(VelocityPlanResult& res, double need) {
  res.way_clearance = way_clearance(res.v_des, need);
  if (res.way_clearance >= need) return;
  evade_.clear();
  for (const Candidate& c : cands_) evade_.emplace_back(c.cost, c.v);
  static const std::array<Eigen::Vector3d, 26> kRing = [] {
    std::array<Eigen::Vector3d, 26> r;
    int i = 0;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          if (x || y || z) r[static_cast<std::size_t>(i++)] = Eigen::Vector3d(x, y, z).normalized();
    return r;
  }();
  for (const Eigen::Vector3d& d : kRing)
    for (double s : {params_.v_max, 0.5 * params_.v_max}) evade_.emplace_back(candidate_cost(s * d), s * d);
  evade_.emplace_back(candidate_cost(Eigen::Vector3d::Zero()), Eigen::Vector3d::Zero());
  std::stable_sort(evade_.begin(), evade_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  double most = res.way_clearance;
  Eigen::Vector3d pick = res.v_des;
  for (const auto& [cost, v] : evade_) {
    if (!within_speed(v) || !in_band(v)) continue;
    // A way no better than the best so far is neither taken nor enough (most < need):
    // its clearance is wanted only up to that.
    const double c = way_clearance(v, need, most);
    if (c > most) most = c, pick = v;
    if (c >= need) break;  // the cheapest with enough clearance
  }
  if (pick != res.v_des) {
    res.v_des = pick;
    res.way_clearance = most;
    res.evaded = true;
  }
}

VelocityPlanner::Selection VelocityPlanner::select(const Eigen::Vector3d& v_prime,
                                                   const Eigen::Vector3d* v_prev,
                                                   int min_active) {
  const int n = static_cast<int>(order_.size());
  Selection sel;
  cands_.clear();
  transition_rejected_ = 0;
  // v'_des itself is safe (and, with transition_check, so is the way to it).
  const bool prime_safe = first_violated(v_prime, n) == n;
  if (prime_safe && (!params_.transition_check ||
                     transition_clear(transition(v_cur_, a_cur_, v_prime), n))) {
    sel.found = true;
    sel.v = v_prime;
    sel.active = n;
    return sel;
  }
  std::array<PyramidProposal, 4> props;
  const double h = params_.collision_horizon_s;
  // Level 1: proposals from every pyramid violated by a reference velocity: v'_des,
  // the current v̂_n (the paper's v_rel), the previous choice in lag iterations, and
  // the previous step's v_des (previous_choice_weight; not a candidate itself: a
  // vehicle that keeps what it was doing drifts slow in the crossers' band).
  const Eigen::Vector3d* refs[4] = {&v_prime, params_.proposals_from_current ? &v_cur_ : nullptr, v_prev,
                                    use_last_ ? &v_last_ : nullptr};
  for (int k = 0; k < n; ++k) {
    for (const Eigen::Vector3d* ref : refs) {
      if (!ref) continue;
      const Eigen::Vector3d v_rel = *ref - vobs_[k];
      for (int set = 0; set < (use_shifted_ ? 2 : 1); ++set) {
        const ForbiddenPyramid& P = set == 0 ? base_[k] : shifted_[k];
        if (!P.violated(v_rel, h)) continue;
        const int np = P.proposals(v_rel, props);  // eq. 12-15
        for (int i = 0; i < np; ++i) {
          Eigen::Vector3d v = props[i].v_rel + vobs_[k];
          if (P.kind() == ForbiddenPyramid::Kind::kInside && v.norm() > params_.v_max) {
            // Escape: keep the exit component, shrink the rest to reach |v| = v_max.
            const Eigen::Vector3d& n = props[i].exit_normal;
            const double along = v.dot(n);
            const Eigen::Vector3d tang = v - along * n;
            const double room = params_.v_max * params_.v_max - along * along;
            if (room > 0 && tang.norm() > 1e-9)
              v = along * n + tang * std::min(1.0, std::sqrt(room) / tang.norm() * (1 - 1e-9));
          }
          add_candidate(v, k);
        }
      }
    }
  }
  // Level 2: project a proposal onto the first pyramid it violates.
  if (params_.second_level_proposals) {
    const std::size_t n1 = cands_.size();
    for (std::size_t c = 0; c < n1; ++c) {
      const int k = cands_[c].max_active;
      if (k >= n) continue;
      const Eigen::Vector3d v_rel = cands_[c].v - vobs_[k];
      const ForbiddenPyramid& P =
          base_[k].violated(v_rel, h) || !use_shifted_ ? base_[k] : shifted_[k];
      const int np = P.proposals(v_rel, props);
      const int src = std::max(k, cands_[c].source);
      for (int i = 0; i < np; ++i) add_candidate(props[i].v_rel + vobs_[k], src);
    }
  }
  // Fewest dropped obstacles first, then the minimal acceleration cost; the first in
  // that order that is also reachable (in the altitude band).
  order_cands_.clear();
  for (std::size_t c = 0; c < cands_.size(); ++c)
    if (cands_[c].max_active >= min_active) order_cands_.push_back(static_cast<int>(c));
  std::sort(order_cands_.begin(), order_cands_.end(), [&](int a, int b) {
    const Candidate &ca = cands_[a], &cb = cands_[b];
    if (ca.max_active != cb.max_active) return ca.max_active > cb.max_active;
    if (ca.cost != cb.cost) return ca.cost < cb.cost;
    return a < b;
  });
  // With transition_check, the first whose transition is also clear; when none is,
  // v'_des if no pyramid forbids it, else the one whose first contact comes latest.
  const Candidate* best = nullptr;
  const Candidate* latest = nullptr;  // in the band, latest first contact of its transition
  double latest_t = -1;
  for (int c : order_cands_) {
    const MotionPrimitive tr = transition(v_cur_, a_cur_, cands_[c].v);
    if (!in_band(tr, cands_[c].v)) continue;
    if (!params_.transition_check) {
      best = &cands_[c];
      break;
    }
    const double tc = transition_contact(tr, cands_[c].max_active);
    if (!(tc < 1e300)) {
      best = &cands_[c];
      break;
    }
    if (tc > latest_t) {
      latest_t = tc;
      latest = &cands_[c];
    }
    if (++transition_rejected_ >= params_.transition_check_max) break;  // bounded work
  }
  sel.transition_clear = best != nullptr;
  if (!best && prime_safe) {
    sel.found = true;
    sel.v = v_prime;
    sel.active = n;
    return sel;
  }
  if (!best) best = latest;
  if (best) {
    sel.found = true;
    sel.v = best->v;
    sel.active = best->max_active;
    sel.source = best->source;
    sel.cost = best->cost;
  }
  return sel;
}

VelocityPlanResult VelocityPlanner::plan(const VelocityPlanInput& in) {
  VelocityPlanResult res;
  obs_ = in.obstacles;
  apex_ = in.p_hat;
  use_shifted_ = false;
  const int n = static_cast<int>(obs_.size());
  res.considered = n;

  // Alg. 2 line 1.
  const Eigen::Vector3d to_wp = in.waypoint - in.p_hat;
  const double d_wp = to_wp.norm();
  res.v_des_prime = d_wp > 1e-9 ? Eigen::Vector3d(in.speed * to_wp / d_wp)
                                : Eigen::Vector3d::Zero();
  v_cur_ = in.v_n;
  a_cur_ = in.a_n;
  use_last_ = in.has_previous && params_.previous_choice_weight > 0 && in.v_previous.allFinite();
  v_last_ = in.v_previous;
  // v'_des must keep the vehicle in the altitude band too (extension): a vehicle
  // descending toward a waypoint that reverses its horizontal direction cannot arrest
  // the descent within the shared t_v; lift v'_des (same speed) until its transition
  // stays above z_min.
  if (params_.band_desired_velocity && in.speed > 0 && !in_band(res.v_des_prime)) {
    const double speed = res.v_des_prime.norm();
    const Eigen::Vector3d h(res.v_des_prime.x(), res.v_des_prime.y(), 0);
    for (int k = 1; k <= 16; ++k) {
      const double vz = res.v_des_prime.z() + (speed - res.v_des_prime.z()) * k / 16.0;
      const double hn = std::sqrt(std::max(0.0, speed * speed - vz * vz));
      const Eigen::Vector3d v = (h.norm() > 1e-9 ? Eigen::Vector3d(h * (hn / h.norm())) : Eigen::Vector3d::Zero()) +
                                Eigen::Vector3d(0, 0, vz);
      if (in_band(v)) {
        res.v_des_prime = v;
        res.band_lifted = true;
        break;
      }
    }
  }
  res.v_des = res.v_des_prime;
  v_prime_ = res.v_des_prime;

  // Line 4: sort by distance to the inflated box.
  const double r = params_.r_safe();
  const Eigen::Vector3d inflate = Eigen::Vector3d::Constant(r);
  dist_.resize(n);
  order_.resize(n);
  for (int i = 0; i < n; ++i) {
    dist_[i] = box_distance(in.p_hat, obs_[i].box_min - inflate, obs_[i].box_max + inflate);
    order_[i] = i;
  }
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return dist_[a] < dist_[b]; });
  vobs_.resize(n);
  lo_.resize(n);
  hi_.resize(n);
  for (int k = 0; k < n; ++k) {
    vobs_[k] = obs_[order_[k]].velocity;
    lo_[k] = obs_[order_[k]].box_min - inflate;
    hi_[k] = obs_[order_[k]].box_max + inflate;
  }
  build_pyramids(base_, in.p_hat, 0.0);

  // Line 2: collision check of v'_des.
  const int first = first_violated(res.v_des_prime, n);
  for (int k = 0; k < n; ++k) res.violated += violates(k, res.v_des_prime) ? 1 : 0;
  if (first == n && !params_.transition_check) {
    res.status = VelocityStatus::kFree;
    return res;
  }
  const int min_active = first == n ? n : first + 1;  // never drop the nearest threat

  // With transition_check, select() takes v'_des at once when the way to it is clear
  // too, and keeps it when no proposal's way is.
  Selection sel = select(res.v_des_prime, nullptr, min_active);
  res.candidates = static_cast<int>(cands_.size());
  res.transition_rejected = transition_rejected_;
  res.transition_clear = sel.transition_clear;
  if (first == n && sel.found && sel.v == res.v_des_prime) {
    res.status = VelocityStatus::kFree;
    return res;
  }
  if (!sel.found) {
    res.status = VelocityStatus::kNoSafeVelocity;
    res.safe = false;
    res.lag_converged = false;
    if (params_.evasive_when_no_safe) {
      // The planner's brake: toward the nearest obstacle's velocity (zero relative
      // velocity), at most v_max; evade() checks its way and may give another target.
      Eigen::Vector3d v = n > 0 ? vobs_[0] : Eigen::Vector3d::Zero();
      if (v.norm() > params_.v_max) v *= params_.v_max / v.norm();
      res.v_des = v;
      evade(res, 0.0);
    }
    return res;
  }

  // Lines 13-16: lag compensation.
  bool converged = params_.max_lag_iterations == 0;
  for (int it = 0; it < params_.max_lag_iterations; ++it) {
    // eq. 16-17 (with the settle segment: its whole duration and displacement)
    const MotionPrimitive tr = transition(in.v_n, in.a_n, sel.v);
    const double t_v = tr.duration();
    res.t_v_estimate = t_v;
    res.d_uav = sample(tr, t_v).p;
    res.lag_iterations = it + 1;
    build_pyramids(shifted_, in.p_hat + res.d_uav, t_v);
    use_shifted_ = true;
    if (first_violated(sel.v, sel.active) == sel.active) {
      converged = true;
      break;
    }
    const Eigen::Vector3d v_prev = sel.v;
    int min_act = std::min(min_active, n);
    Selection again = select(res.v_des_prime, &v_prev, min_act);
    res.candidates = static_cast<int>(cands_.size());
    if (!again.found) break;  // keep the previous choice
    sel = again;
    res.transition_clear = sel.transition_clear;
    res.transition_rejected = transition_rejected_;
  }

  res.v_des = sel.v;
  res.lag_converged = converged;
  res.safe = true;
  res.dropped = n - sel.active;
  res.cost = (sel.v - res.v_des_prime).norm();
  res.chosen_obstacle = sel.source >= 0 ? order_[sel.source] : -1;
  res.status = res.dropped > 0 ? VelocityStatus::kDroppedObstacles : VelocityStatus::kAvoiding;
  for (int k = 0; k < sel.active; ++k)
    if (base_[k].kind() == ForbiddenPyramid::Kind::kInside) {
      res.status = VelocityStatus::kEscaping;
      if (obs_[order_[k]].dynamic) res.inside_dynamic = true;
    }
  if (params_.evasive_check && res.status == VelocityStatus::kEscaping) evade(res, params_.evasive_clearance_m);
  else if (params_.evasive_when_avoiding) evade(res, 0.0);
  return res;
}

}  // namespace dynavoid::planner
