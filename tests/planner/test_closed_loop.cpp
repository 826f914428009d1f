// Closed-loop miniature of the paper's planner test: a point mass that follows the
// primitives exactly flies (0,0,1.2) -> (20,0,1.2) -> back through crossing ellipsoids
// (0.5 x 0.5 x 1.8 m) with known constant velocities. The planner sees the exact
// obstacles (AABB of the ellipsoid) clipped to a camera FOV of 85.2 x 58 deg, 8 m,
// facing along the vehicle's velocity. Collision: the vehicle centre within r_uav of
// the true ellipsoid, tested conservatively as inside the ellipsoid with semi-axes
// grown by r_uav (which contains the ellipsoid's r_uav-neighbourhood).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "dynavoid/planner/planner.hpp"

using namespace dynavoid;
using namespace dynavoid::planner;
using Eigen::Vector3d;

namespace {

struct Crosser {
  Vector3d c0, v;
  Vector3d semi{0.25, 0.25, 0.9};
  Vector3d at(double t) const { return c0 + v * t; }
};

struct FlightStats {
  int collisions = 0;          // steps (substeps) in collision
  int unseen_collisions = 0;   // of those, with a crosser the camera never saw
  double min_clearance = 1e9;  // min of (normalised ellipsoid distance - 1), rough
  double sim_time = 0;
  int legs_done = 0;
  double a_sum = 0, v_sum = 0;
  int samples = 0;
  int no_safe = 0, fallbacks = 0;
  double max_step_ms = 0;
};

bool in_fov(const Vector3d& cam, double yaw, const Vector3d& pt) {
  const Vector3d w = pt - cam;
  if (w.norm() > 8.0) return false;
  const Vector3d fwd(std::cos(yaw), std::sin(yaw), 0), left(-std::sin(yaw), std::cos(yaw), 0);
  const double x = w.dot(fwd);
  if (x <= 0.05) return false;
  const double deg = M_PI / 180.0;
  return std::abs(std::atan2(w.dot(left), x)) <= 42.6 * deg &&
         std::abs(std::atan2(w.z(), x)) <= 29.0 * deg;
}

bool visible(const Vector3d& cam, double yaw, const Crosser& c, double t) {
  const Vector3d ctr = c.at(t);
  if (in_fov(cam, yaw, ctr)) return true;
  for (int k = 0; k < 8; ++k) {
    const Vector3d s((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
    if (in_fov(cam, yaw, ctr + s.cwiseProduct(c.semi))) return true;
  }
  return false;
}

// Normalised distance of p from the grown ellipsoid (< 1: collision).
double ellipsoid_metric(const Vector3d& p, const Crosser& c, double t, double r) {
  const Vector3d d = (p - c.at(t)).cwiseQuotient(c.semi + Vector3d::Constant(r));
  return d.norm();
}

// memory_s: an obstacle seen within the last memory_s stays in the planner's input, as
// planner::Session's obstacle_memory_s keeps it in the node (these crossers move at
// constant velocity, so the session's extrapolation is exact).
FlightStats fly(const std::vector<Crosser>& crossers, const PlannerParams& params, int legs,
                bool verbose = false, double memory_s = 2.0) {
  Planner planner(params);
  std::vector<double> last_seen(crossers.size(), -1e9);
  const double dt = 1.0 / 30.0;
  const Vector3d a_pt(0, 0, 1.2), b_pt(20, 0, 1.2);
  VehicleState st;
  st.p = a_pt;
  double yaw = 0, t = 0;
  FlightStats fs;
  int leg = 0;
  while (leg < legs && t < 40.0 * legs) {
    const Vector3d goal = (leg % 2 == 0) ? b_pt : a_pt;
    st.stamp = t;
    st.q = Eigen::AngleAxisd(yaw, Vector3d::UnitZ());
    ObstacleSet obs;
    obs.stamp = t;
    for (std::size_t i = 0; i < crossers.size(); ++i) {
      const Crosser& c = crossers[i];
      if (visible(st.p, yaw, c, t)) last_seen[i] = t;
      if (t - last_seen[i] > memory_s) continue;
      Obstacle o;
      o.id = static_cast<std::uint32_t>(i + 1);
      o.cls = ObstacleClass::kDynamic;
      o.position = c.at(t);
      o.velocity = c.v;
      o.aabb_min = o.position - c.semi;
      o.aabb_max = o.position + c.semi;
      obs.obstacles.push_back(o);
    }
    const PlanResult r = planner.step(st, obs, goal, t, 0.0);
    if (verbose && std::getenv("PLANNER_TRACE"))
      std::printf("t=%.3f p=(%.2f %.2f %.2f) v=(%.2f %.2f %.2f) a=(%.2f %.2f %.2f) %s vd=(%.2f %.2f %.2f) "
                  "nobs=%zu drop=%d lag=%d conv=%d tv=%.2f\n",
                  t, st.p.x(), st.p.y(), st.p.z(), st.v.x(), st.v.y(), st.v.z(), st.a.x(), st.a.y(),
                  st.a.z(), to_string(r.status), r.v_des.x(), r.v_des.y(), r.v_des.z(),
                  obs.obstacles.size(), r.obstacles_dropped, r.lag_iterations, r.lag_converged,
                  r.primitive.t_v);
    fs.max_step_ms = std::max(fs.max_step_ms, r.step_time_s * 1e3);
    if (r.status == PlanStatus::kNoSafeVelocity) ++fs.no_safe;
    if (r.fallback_used) ++fs.fallbacks;
    if (r.status == PlanStatus::kGoalReached) {
      ++leg;
      planner.reset();
    }
    // Follow the primitive for one period, checking collisions on substeps.
    for (int k = 1; k <= 4; ++k) {
      const double ts = t + dt * k / 4.0;
      const KinematicState ks = sample(r.primitive, ts);
      for (std::size_t i = 0; i < crossers.size(); ++i) {
        const Crosser& c = crossers[i];
        const double m = ellipsoid_metric(ks.p, c, ts, params.r_uav);
        fs.min_clearance = std::min(fs.min_clearance, m);
        if (m < 1.0) {
          ++fs.collisions;
          const bool unseen = last_seen[i] < -1e8;
          if (unseen) ++fs.unseen_collisions;
          if (verbose)
            std::printf("collision t=%.2f p=(%.2f %.2f %.2f) status=%s crosser %zu%s\n", ts,
                        ks.p.x(), ks.p.y(), ks.p.z(), to_string(r.status), i,
                        unseen ? " never seen" : "");
        }
      }
    }
    const KinematicState next = sample(r.primitive, t + dt);
    st.p = next.p;
    st.v = next.v;
    st.a = next.a;
    // The camera turns toward the commanded yaw at the bridge's rate limit (1.2 rad/s).
    if (std::isfinite(r.primitive.yaw)) {
      const double err = std::remainder(r.primitive.yaw - yaw, 2 * M_PI);
      yaw = std::remainder(yaw + std::clamp(err, -1.2 * dt, 1.2 * dt), 2 * M_PI);
    }
    fs.a_sum += st.a.norm();
    fs.v_sum += st.v.norm();
    ++fs.samples;
    t += dt;
  }
  fs.sim_time = t;
  fs.legs_done = leg;
  return fs;
}

// Crossers timed to meet the straight path: crossing point x_c, speed s, side +-1,
// meeting time = nominal arrival of the vehicle (accelerating from rest) plus an offset.
std::vector<Crosser> random_crossers(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(3.0, 17.0), us(1.0, 3.0), uoff(-0.6, 0.6), uside(0, 1);
  std::vector<Crosser> out;
  for (int i = 0; i < count; ++i) {
    const double xc = ux(rng), s = us(rng), off = uoff(rng);
    const double side = uside(rng) < 0.5 ? -1.0 : 1.0;
    const double t_meet = 0.5 + xc / 3.0 + off;
    Crosser c;
    c.v = Vector3d(0, -side * s, 0);
    c.c0 = Vector3d(xc, side * s * t_meet, 0.9);
    out.push_back(c);
  }
  return out;
}

PlannerParams loop_params() {
  PlannerParams p;
  p.t_pl_fixed_s = 0.0;
  if (const char* e = std::getenv("PL_SETTLE")) p.solver.settle_dv = std::atof(e);
  if (const char* e = std::getenv("PL_JMAX")) p.j_max = std::atof(e);
  if (const char* e = std::getenv("PL_HORIZON")) p.collision_horizon_s = std::atof(e);
  if (const char* e = std::getenv("PL_CURRENT_W")) p.current_velocity_weight = std::atof(e);
  if (const char* e = std::getenv("PL_FROM_CURRENT")) p.proposals_from_current = std::atoi(e) != 0;
  if (const char* e = std::getenv("PL_SETTLE_ADAPTIVE")) p.solver.settle_adaptive = std::atoi(e) != 0;
  if (const char* e = std::getenv("PL_ZMIN")) p.z_min = std::atof(e);
  if (const char* e = std::getenv("PL_SETTLE_SEGMENT")) p.solver.settle_segment = std::atoi(e) != 0;
  if (const char* e = std::getenv("PL_BLIND")) p.blind_speed = std::atof(e);
  if (const char* e = std::getenv("PL_YAW_SCAN")) p.yaw_scan_deg = std::atof(e);
  return p;
}
double loop_memory() {
  if (const char* e = std::getenv("PL_MEMORY")) return std::atof(e);
  return 2.0;
}

}  // namespace

TEST(PlannerClosedLoop, ThreeCrossersNoCollision) {
  // GIVEN three crossers timed to hit the straight path
  std::vector<Crosser> cs(3);
  cs[0].c0 = Vector3d(6, -5, 0.9), cs[0].v = Vector3d(0, 2, 0);     // meets (6,0) at 2.5 s
  cs[1].c0 = Vector3d(11, 9, 0.9), cs[1].v = Vector3d(0, -2.5, 0);  // meets (11,0) at 3.6 s
  cs[2].c0 = Vector3d(15, -4.5, 0.9), cs[2].v = Vector3d(0, 1, 0);  // meets (15,0) at 4.5 s
  const FlightStats fs = fly(cs, loop_params(), 2, true);
  std::printf("3 crossers: legs %d, t %.1f s, min metric %.3f, a_mean %.2f, v_mean %.2f\n",
              fs.legs_done, fs.sim_time, fs.min_clearance, fs.a_sum / fs.samples,
              fs.v_sum / fs.samples);
  EXPECT_EQ(fs.collisions, 0);
  EXPECT_EQ(fs.legs_done, 2);
}

TEST(PlannerClosedLoop, RandomCrossersNoCollision) {
  // GIVEN 12 seeded worlds of 6 timed crossers each, one round trip per world
  int total_collisions = 0, worlds_failed = 0, legs = 0, fallbacks = 0, no_safe = 0, unseen = 0;
  double a_sum = 0, v_sum = 0;
  int samples = 0;
  const unsigned n_seeds = std::getenv("PL_SEEDS") ? std::atoi(std::getenv("PL_SEEDS")) : 12;
  const int n_cross = std::getenv("PL_COUNT") ? std::atoi(std::getenv("PL_COUNT")) : 6;
  for (unsigned seed = 1; seed <= n_seeds; ++seed) {
    const auto cs = random_crossers(seed, n_cross);
    const FlightStats fs = fly(cs, loop_params(), 2, false, loop_memory());
    total_collisions += fs.collisions;
    unseen += fs.unseen_collisions;
    worlds_failed += fs.collisions > fs.unseen_collisions ? 1 : 0;
    legs += fs.legs_done;
    a_sum += fs.a_sum, v_sum += fs.v_sum, samples += fs.samples;
    fallbacks += fs.fallbacks, no_safe += fs.no_safe;
    if (fs.collisions > 0) {
      std::printf("seed %u: %d collision substeps\n", seed, fs.collisions);
      if (std::getenv("PLANNER_TRACE")) fly(cs, loop_params(), 2, true, loop_memory());
    }
  }
  std::printf("random worlds: collisions %d (with never-seen crossers %d), legs %d/%u, a_mean %.2f, v_mean %.2f, steps %d, "
              "fallbacks %d, no_safe %d\n",
              total_collisions, unseen, legs, 2 * n_seeds, a_sum / samples, v_sum / samples, samples,
              fallbacks, no_safe);
  // THEN the vehicle touches no crosser. A side-on crosser faster than about 0.92 times
  // the vehicle's speed keeps a constant bearing outside the 42.6 deg half-FOV until
  // contact; the yaw scan (planner.yaw_scan_deg) brings those into view. With j_max 20
  // (PL_JMAX=20) and PL_YAW_SCAN=0 these worlds have 17 collision substeps, every one
  // with a crosser never seen; with j_max 20 and the scan, or the default 14 either
  // way, none (these crossers are timed for the nominal schedule).
  EXPECT_EQ(total_collisions, 0);
  EXPECT_EQ(unseen, 0);
  EXPECT_EQ(worlds_failed, 0);
  EXPECT_EQ(legs, static_cast<int>(2 * n_seeds));
}
