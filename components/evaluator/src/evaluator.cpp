#include "dynavoid/evaluator/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "dynavoid/evaluator/stats.hpp"

namespace dynavoid::evaluator {

Evaluator::Evaluator(const EvaluatorParams& params)
    : params_(params), mot_(params), flight_(params.max_sample_gap_s) {}

void Evaluator::add_ground_truth(const GroundTruthFrame& gt) {
  if (!std::isfinite(gt.stamp) || (!gt_.empty() && !(gt.stamp > gt_.back().stamp))) {
    ++errors_["ground_truth_frames_skipped"];
    return;
  }
  gt_.push_back(gt);

  // Sim counters; waypoint counter increments become waypoint events (used when the
  // recorder gives no explicit ones).
  if (gt.sim_waypoints_reached >= 0) {
    for (int k = std::max(sim_waypoints_, 0); k < gt.sim_waypoints_reached; ++k)
      gt_waypoints_.push_back({gt.stamp, static_cast<std::uint32_t>(k)});
    sim_waypoints_ = std::max(sim_waypoints_, gt.sim_waypoints_reached);
  }
  if (gt.sim_collisions > std::max(sim_collisions_, 0) && finite(gt.p)) {
    // The counter went up: mark where, and what was nearest (the ground when it is
    // nearer than every obstacle's AABB).
    std::uint32_t nearest = 0;
    double clearance = gt.p.z() - params_.vehicle_radius_m;
    for (const auto& o : gt.obstacles) {
      if (!finite(o.aabb_min) || !finite(o.aabb_max)) continue;
      const double c = distance_to_aabb(gt.p, o.aabb_min, o.aabb_max) - params_.vehicle_radius_m;
      if (c < clearance) clearance = c, nearest = o.id;
    }
    for (int k = std::max(sim_collisions_, 0); k < gt.sim_collisions; ++k)
      collision_rows_.push_back({gt.stamp, k + 1, gt.p, nearest, clearance});
  }
  if (gt.sim_collisions >= 0) sim_collisions_ = std::max(sim_collisions_, gt.sim_collisions);
  if (std::isfinite(gt.sim_min_clearance_m))
    min_clearance_reported_ =
        std::min(min_clearance_reported_.value_or(gt.sim_min_clearance_m), gt.sim_min_clearance_m);

  // Computed clearance: vehicle centre to each obstacle's AABB, minus r_uav.
  const bool record_rows =
      !last_obstacle_row_t_ || gt.stamp - *last_obstacle_row_t_ >= params_.csv_period_s - 1e-9;
  if (record_rows) last_obstacle_row_t_ = gt.stamp;
  if (finite(gt.p)) {
    for (const auto& o : gt.obstacles) {
      if (!finite(o.aabb_min) || !finite(o.aabb_max)) continue;
      const double c = distance_to_aabb(gt.p, o.aabb_min, o.aabb_max) - params_.vehicle_radius_m;
      min_clearance_aabb_ = std::min(min_clearance_aabb_.value_or(c), c);
    }
  }
  if (record_rows)
    for (const auto& o : gt.obstacles)
      if (finite(o.centroid) && finite(o.velocity))
        obstacle_rows_.push_back({gt.stamp, o.id, o.is_dynamic, o.in_fov_visible, o.centroid,
                                  o.velocity});

  if (params_.trajectory_source == "ground_truth") flight_.add_sample({gt.stamp, gt.p, gt.v, gt.a});

  score_pending(false);
  // Forget frames no late perception frame may still need.
  while (gt_.size() > 2 && gt_.front().stamp < gt_.back().stamp - params_.gt_history_s)
    gt_.pop_front();
}

void Evaluator::add_perception(const PerceptionFrame& frame) {
  if (info_.perception_oracle) {
    ++errors_["perception_frames_ignored_oracle"];
    return;
  }
  if (!std::isfinite(frame.stamp) || (last_scored_ && frame.stamp <= *last_scored_)) {
    ++errors_["perception_frames_out_of_order"];
    return;
  }
  // Keep pending sorted by stamp (frames normally arrive in order: append).
  auto it = pending_.end();
  while (it != pending_.begin() && std::prev(it)->stamp > frame.stamp) --it;
  pending_.insert(it, frame);
  score_pending(false);
}

void Evaluator::add_trajectory_sample(const TrajectorySample& s) {
  if (params_.trajectory_source != "samples") return;
  flight_.add_sample(s);
}

void Evaluator::add_collision(const CollisionEvent& e) {
  if (!std::isfinite(e.t)) {
    ++errors_["collision_events_skipped"];
    return;
  }
  const auto it = last_collision_.find(e.obstacle_id);
  if (it == last_collision_.end() || std::abs(e.t - it->second) > params_.collision_merge_s)
    ++collision_episodes_;
  last_collision_[e.obstacle_id] = e.t;
}

void Evaluator::add_clearance(const ClearanceSample& c) {
  if (!std::isfinite(c.clearance_m)) {
    ++errors_["clearance_samples_skipped"];
    return;
  }
  min_clearance_reported_ = std::min(min_clearance_reported_.value_or(c.clearance_m), c.clearance_m);
}

void Evaluator::add_waypoint_reached(const WaypointEvent& w) {
  if (!std::isfinite(w.t)) {
    ++errors_["waypoint_events_skipped"];
    return;
  }
  waypoints_.push_back(w);
}

void Evaluator::add_timing_ms(const std::string& stage, double ms) {
  if (!std::isfinite(ms) || ms < 0) {
    ++errors_["timing_samples_skipped"];
    return;
  }
  timing_[stage].push_back(ms);
}

double Evaluator::gt_tolerance() {
  if (params_.gt_period_s > 0) return 0.5 * params_.gt_period_s;
  if (gt_.size() < 2) return 0.0;  // unknown period: exact stamps only
  intervals_.clear();
  for (size_t i = 1; i < gt_.size(); ++i) intervals_.push_back(gt_[i].stamp - gt_[i - 1].stamp);
  auto mid = intervals_.begin() + static_cast<long>(intervals_.size() / 2);
  std::nth_element(intervals_.begin(), mid, intervals_.end());
  return 0.5 * *mid;
}

void Evaluator::score_pending(bool flush) {
  if (pending_.empty()) return;
  // The period is not known before two frames: wait for the second (or the flush).
  if (!flush && params_.gt_period_s <= 0 && gt_.size() < 2) return;
  const double tol = gt_tolerance();
  const double slack = 1e-9 + 1e-6 * tol;
  while (!pending_.empty()) {
    const PerceptionFrame& pf = pending_.front();
    if (!flush && (gt_.empty() || gt_.back().stamp < pf.stamp + tol)) break;
    // Nearest ground-truth frame by stamp.
    const auto it = std::lower_bound(gt_.begin(), gt_.end(), pf.stamp,
                                     [](const GroundTruthFrame& g, TimeS t) { return g.stamp < t; });
    const GroundTruthFrame* best = nullptr;
    double best_dt = std::numeric_limits<double>::infinity();
    if (it != gt_.end()) {
      best = &*it;
      best_dt = std::abs(it->stamp - pf.stamp);
    }
    if (it != gt_.begin() && std::abs(std::prev(it)->stamp - pf.stamp) < best_dt) {
      best = &*std::prev(it);
      best_dt = std::abs(best->stamp - pf.stamp);
    }
    if (best && best_dt <= tol + slack) {
      score(*best, pf);
      last_scored_ = pf.stamp;
    } else {
      ++errors_["perception_frames_without_ground_truth"];
    }
    pending_.pop_front();
  }
}

void Evaluator::score(const GroundTruthFrame& gt, const PerceptionFrame& pf) {
  const MotFrameResult& r = mot_.add_frame(gt, pf);
  frame_rows_.push_back({pf.stamp, r.targets, r.hypotheses, r.matches, r.fn, r.fp, r.mismatches,
                         r.fp_static, r.distance_sum_m, r.vel_err_sum_mps});
  for (const auto& m : r.pairs) match_rows_.push_back({pf.stamp, m});
}

Report Evaluator::finish() {
  score_pending(true);
  Report r;
  r.scenario = info_.scenario;
  r.completed = info_.completed;
  r.sim_time_s = info_.sim_time_s;
  r.collisions = std::max(collision_episodes_, sim_collisions_);
  r.min_clearance_aabb_m = min_clearance_aabb_;
  r.min_clearance_m = min_clearance_reported_ ? min_clearance_reported_ : min_clearance_aabb_;
  const auto& wps = waypoints_.empty() ? gt_waypoints_ : waypoints_;
  r.waypoints_reached = std::max(static_cast<int>(wps.size()), sim_waypoints_);
  r.flight = flight_.compute(mission_start_, mission_end_, wps);
  r.perception_available = !info_.perception_oracle;
  r.perception = mot_.totals();
  // DESIGN.md 7 timing keys (null without samples), then every stage's p50 / p99.
  for (const char* k : {"camera_p50", "egomotion_p50", "perception_p50", "perception_p99",
                        "planner_p50", "planner_p99", "t_opt_p50", "e2e_p50", "e2e_p99"})
    r.timing_ms[k] = std::nullopt;
  for (auto& [stage, values] : timing_) {
    r.timing_ms[stage + "_p50"] = percentile_nearest_rank(values, 50);
    r.timing_ms[stage + "_p99"] = percentile_nearest_rank(values, 99);
    r.timing_counts[stage] = static_cast<long>(values.size());
  }
  r.processes = processes_;
  r.input_errors = errors_;
  if (r.flight.skipped_samples > 0) r.input_errors["trajectory_samples_skipped"] = r.flight.skipped_samples;
  if (r.perception.skipped_obstacles > 0)
    r.input_errors["obstacles_with_nan_skipped"] = r.perception.skipped_obstacles;
  return r;
}

namespace {
std::string open_error(const std::filesystem::path& p) { return p.string() + ": cannot write"; }
}  // namespace

std::string Evaluator::write_outputs(const std::string& dir, const Report& report) const {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return dir + ": " + ec.message();
  const fs::path d(dir);
  auto write = [&](const char* name, auto&& body) -> std::string {
    const fs::path p = d / name;
    std::ofstream f(p);
    if (!f) return open_error(p);
    f.precision(9);
    body(f);
    f.flush();
    return f ? "" : open_error(p);
  };
  std::string err;
  auto chain = [&](std::string e) {
    if (err.empty()) err = std::move(e);
  };
  chain(write("report.json", [&](std::ofstream& f) { f << to_json_string(report); }));
  chain(write("report.md", [&](std::ofstream& f) { f << to_markdown(report); }));
  chain(write("vehicle_path.csv", [&](std::ofstream& f) {
    f << "t,x,y,z,vx,vy,vz,speed,acc\n";
    std::optional<TimeS> last;
    for (const auto& s : flight_.samples()) {
      if (last && s.t - *last < params_.csv_period_s - 1e-9) continue;
      last = s.t;
      f << s.t << ',' << s.p.x() << ',' << s.p.y() << ',' << s.p.z() << ',' << s.v.x() << ','
        << s.v.y() << ',' << s.v.z() << ',' << s.v.norm() << ',' << s.a.norm() << '\n';
    }
  }));
  chain(write("obstacles_true.csv", [&](std::ofstream& f) {
    f << "t,id,dynamic,in_fov,x,y,z,vx,vy,vz\n";
    for (const auto& o : obstacle_rows_)
      f << o.t << ',' << o.id << ',' << int(o.dynamic) << ',' << int(o.in_fov) << ',' << o.p.x()
        << ',' << o.p.y() << ',' << o.p.z() << ',' << o.v.x() << ',' << o.v.y() << ',' << o.v.z()
        << '\n';
  }));
  chain(write("perception_error.csv", [&](std::ofstream& f) {
    f << "t,targets,hypotheses,matches,fn,fp,mismatches,fp_static,mean_dist_m,mean_vel_err_mps\n";
    for (const auto& r : frame_rows_) {
      f << r.t << ',' << r.targets << ',' << r.hypotheses << ',' << r.matches << ',' << r.fn << ','
        << r.fp << ',' << r.mismatches << ',' << r.fp_static << ',';
      if (r.matches > 0) f << r.dist_sum / r.matches << ',' << r.vel_sum / r.matches;
      else f << ',';
      f << '\n';
    }
  }));
  chain(write("collisions.csv", [&](std::ofstream& f) {
    f << "t,count,x,y,z,nearest_id,clearance_m\n";
    for (const auto& c : collision_rows_)
      f << c.t << ',' << c.count << ',' << c.p.x() << ',' << c.p.y() << ',' << c.p.z() << ','
        << c.nearest_id << ',' << c.clearance_m << '\n';
  }));
  chain(write("perception_matches.csv", [&](std::ofstream& f) {
    f << "t,target_id,hypothesis_id,dist_m,vel_err_mps,mismatch,true_x,true_y,true_z,est_x,est_y,"
         "est_z,true_vx,true_vy,true_vz,est_vx,est_vy,est_vz\n";
    for (const auto& [t, m] : match_rows_) {
      f << t << ',' << m.target_id << ',' << m.hypothesis_id << ',' << m.distance_m << ','
        << m.vel_err_mps << ',' << int(m.mismatch);
      for (const auto* v : {&m.true_position, &m.reported_position, &m.true_velocity,
                            &m.reported_velocity})
        f << ',' << v->x() << ',' << v->y() << ',' << v->z();
      f << '\n';
    }
  }));
  return err;
}

}  // namespace dynavoid::evaluator
