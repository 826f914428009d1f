// Parameters of the planner core (paper section 4 and Table 2). One struct with
// in-class defaults, a validate() that names the failing key, and read() that reads
// every YAML key (config/planner.yaml carries all of them with a comment each).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "dynavoid/runtime/config.hpp"

namespace dynavoid::planner {

/// How obstacles are interpreted. kDynamic is the paper's method; kStatic treats every
/// obstacle as static (velocity 0, no prediction), the paper's static baseline.
enum class PlannerMode { kDynamic, kStatic };

/// Limits of the motion-primitive solver (eq. 20), YAML mapping `solver`.
struct SolverParams {
  int max_evaluations = 60;     ///< NLopt objective evaluations per solve
  double max_time_s = 0.0005;   ///< NLopt wall-time limit per solve, s
  double xtol_rel = 1e-3;       ///< relative tolerance on t_v
  double t_v_min = 0.02;        ///< lower bound of t_v, s
  double t_v_max = 5.0;         ///< upper bound of t_v, s
  double speed_margin = 0.05;   ///< speed along the primitive <= v_max (1 + margin)
  double settle_dv = 0.2;       ///< m/s, overshoot bound of v_des (see a_end_max); 0: off
  bool settle_adaptive = true;  ///< opposing acceleration not counted against the bound (see a_end_bound)
  /// The primitive gets a settle segment that ramps a_{n+1} to zero at j_max and ends
  /// exactly at v_des (kinematics.hpp settle_primitive); |a_{n+1}| <= a_max as in the
  /// paper, settle_dv / settle_adaptive unused. false: the paper's single segment.
  bool settle_segment = true;
};

/// Waypoint front-end (heuristic angular search over static obstacles), YAML `frontend`.
struct FrontEndParams {
  bool enabled = true;          ///< false: w_p is always the mission goal
  double lookahead_m = 6.0;     ///< length of the tested segment / distance of w_p, m
  double yaw_step_deg = 10.0;   ///< angular search step in yaw, deg
  double max_yaw_deg = 90.0;    ///< largest yaw deviation from the goal direction, deg
  double pitch_step_deg = 15.0; ///< angular search step in pitch, deg
  double max_pitch_deg = 30.0;  ///< largest pitch deviation, deg (0: horizontal only)
  double margin_m = 0.2;        ///< extra inflation of static boxes on top of r_safe, m
  double w_goal = 1.0;          ///< cost weight of the angle to the goal direction
  double w_prev = 0.5;          ///< cost weight of the angle to the previous direction
};

struct PlannerParams {
  std::string mode = "dynamic";        ///< "dynamic" | "static"
  double v_max = 4.0;                  ///< m/s, speed limit, |v'_des| (Algorithm 2 line 1)
  double a_max = 6.0;                  ///< m/s^2, Table 2
  double j_max = 14.0;                 ///< m/s^3, jerk limit (eq. 16, 20)
  double eta1 = 10.0;                  ///< eq. 20 weight of t_v, Table 2
  double eta2 = 6.0;                   ///< eq. 20 weight of d_trj, Table 2
  double K = 3.0;                      ///< eq. 20 horizon factor of p_end, Table 2
  double epsilon = 0.05;               ///< m, eq. 19 safety tolerance, Table 2
  double r_uav = 0.25;                 ///< m, vehicle radius
  double t_ct = 0.01;                  ///< s, controller delay (eq. 9), Table 2
  double t_pl_fixed_s = -1.0;          ///< s, t_pl to use; < 0: measure own step time
  int max_lag_iterations = 5;          ///< Algorithm 2 lines 13-16
  double collision_horizon_s = 3.0;    ///< s, a pyramid counts only if reached within this
  double obstacle_range_m = 8.0;       ///< m, obstacles farther than this are ignored
  double obstacles_timeout_s = 0.5;    ///< s, now - obstacles stamp beyond this: stale
  double state_timeout_s = 0.2;        ///< s, now - state stamp beyond this: stale
  double goal_tolerance = 0.3;         ///< m, goal reached within this distance
  double approach_decel = 2.0;         ///< m/s^2, |v'_des| <= sqrt(2 a d_goal); 0 disables
  double escape_speed = 1.0;           ///< m/s, relative speed out of a box we are inside
  bool band_desired_velocity = true;   ///< lift v'_des when its transition leaves [z_min, z_max]
  int escape_faces = 4;                ///< 1-4 nearest faces an escape may leave by (1: least penetration)
  double z_min = 0.6;                  ///< m, lowest altitude a proposal may aim at
  bool second_level_proposals = true;  ///< project a proposal onto the pyramid it violates
  /// Check the transition itself (extension): a candidate whose transition (eq. 16-17,
  /// the path while the velocity changes) enters a kept obstacle's inflated box, moved on
  /// at its velocity, is passed over when another candidate's is clear. The pyramids
  /// test straight relative rays from p̂_n and from p̂_n + d_uav only.
  bool transition_check = true;
  double transition_check_dt = 0.04;   ///< s, sampling step of that check
  int transition_check_max = 24;       ///< candidates passed over at most, then the latest contact
  double z_max = 1e9;                  ///< m, highest altitude a proposal may aim at (extension)
  /// Evasion (extension): when the choice is an escape (the vehicle inside an inflated
  /// box), each candidate's way (its transition, then v_des) is flown for
  /// evasive_horizon_s against the kept inflated boxes moved on at their velocities, and
  /// the clearance to the nearest is its worst over that time (negative inside; the box
  /// the vehicle is in counts by how much deeper the way goes). The escape's own choice stays when that clearance
  /// is at least evasive_clearance_m; else the cheapest candidate (the selection's cost)
  /// that has it, among the selection's proposals and a ring of 26 directions at v_max and
  /// v_max / 2 and hovering; else the one with the most. The face escape (eq. 12-15 have
  /// none) knows only the box's nearest face, not where the mover takes it. false: off
  /// (the default: crossing-20 flights -0.03 +- 0.05 collisions a world on fresh seeds,
  /// the oracle +0.002 +- 0.005 over 1,200 worlds; planner README).
  bool evasive_check = false;
  /// The same check on every step a proposal is chosen: avoiding (the vehicle outside
  /// every inflated box; with or without dropped obstacles) and, while evasive_check is
  /// off, escaping (a way no deeper into the box the vehicle is in is enough); against
  /// every box, dropped ones too, with no clearance asked beyond the box (the
  /// proposals lie on the pyramids, tangent to their boxes): a choice whose way enters
  /// a box is replaced by the cheapest candidate whose way does not, else the one whose
  /// way goes least deep. On avoiding steps independent of evasive_check. crossing-20
  /// (paired, 2026-12-23): oracle 0.090 -> 0.054 collisions a world over 1,200 worlds
  /// (-0.036 +- 0.009), full pipeline 0.583 -> 0.358 on fresh seeds 2001-2240 (-0.225 +-
  /// 0.063); false: off.
  bool evasive_when_avoiding = true;
  /// The same check when no candidate is safe (kNoSafeVelocity): the brake toward the
  /// nearest obstacle's velocity is the choice checked, and the cheapest candidate whose
  /// way stays out of every box (else the least deep) becomes the brake's target.
  /// crossing-20 (paired, 2026-12-23): oracle 0.054 -> 0.050 collisions a world over
  /// 1,200 worlds (-0.004 +- 0.002), pipeline 0.358 -> 0.333 on seeds 2001-2240 (-0.025
  /// +- 0.018). false: the paper's brake (planner README, "Evasion when no velocity is safe").
  bool evasive_when_no_safe = true;
  double evasive_horizon_s = 1.5;      ///< s, how far each candidate's way is flown
  double evasive_clearance_m = 0.1;    ///< m, clearance to the inflated boxes that is enough
  double evasive_dt = 0.05;            ///< s, sampling step of the way
  /// The paper's v_rel is the CURRENT relative velocity v_n - v_obs (section 4.2, Fig. 7):
  /// also project v̂_n - v_obs onto the pyramid sides, not only v'_des - v_obs.
  bool proposals_from_current = true;
  /// Acceleration cost of a candidate v (eq. 14 is its distance from the projected
  /// velocity): w |v - v̂_n| + (1 - w) |v - v'_des|. 0: distance from v'_des only.
  double current_velocity_weight = 1.0;
  /// Keep to the previous step's choice (extension): a candidate's cost also has
  /// previous_choice_weight |v - v_des of the previous step| (when that step is at most
  /// state_timeout_s old), and that v_des is projected onto the violated pyramids as
  /// v'_des and v̂_n are, so that the choice does not jump between sides as the
  /// estimates move from frame to frame. 0: off (the paper).
  double previous_choice_weight = 2.0;
  /// The vertical part of those distances counts this many times (extension): under 1 a
  /// way over a mover is preferred to one round it (a crowd of walkers is crossed over
  /// their heads; 3, ways round first, tripled crossing-20's collisions). 1: isotropic
  /// (the paper).
  double vertical_cost_weight = 0.5;
  /// While escaping from static boxes only (inside their inflation, none a mover's) the
  /// heading is held instead of turned toward v_des (extension): the camera stays on the
  /// box, and a short back-off does not turn it round (then blind, and a look) for
  /// nothing. Out of a mover's box the heading follows v_des, toward the way out.
  bool escape_hold_yaw = true;
  double yaw_min_speed = 0.5;          ///< m/s, below this horizontal |v_des| yaw is held
  /// Blind-motion cap (extension): while the heading is more than view_half_angle_deg
  /// (horizontally) away from the direction to w_p, the camera has not looked where the
  /// vehicle is going, so |v'_des| <= blind_speed until the yaw has turned. 0 disables.
  double view_half_angle_deg = 42.6;   ///< deg, half the camera's horizontal FOV
  double blind_speed = 0.15;           ///< m/s, |v'_des| cap outside the view; 0: off
  /// Look the other way (extension): after a blind turn of at least look_min_blind_s,
  /// the heading goes on past the way by look_deg, in the turn's commanded direction
  /// (away from the side it was commanded through), and comes back (at look_rate),
  /// with |v'_des| <= blind_speed. 0: off.
  double look_deg = 30.0;
  double look_rate = 1.0;              ///< rad/s
  double look_min_blind_s = 1.0;       ///< s
  /// Yaw scan (extension): while moving, the heading sweeps a triangle wave of this
  /// amplitude about the direction of v_des, so the camera also looks to the sides,
  /// where a crosser on a collision course faster than ~0.9 |v| stays at a constant
  /// bearing outside the FOV until contact. 0 disables (camera along v_des).
  double yaw_scan_deg = 20.0;
  double yaw_scan_period_s = 1.2;      ///< s, one full sweep (left, right and back)
  /// An obstacle of class unknown that comes with a velocity (perception's
  /// report_unconfirmed_velocity: a mover not yet confirmed) is treated as dynamic
  /// (extension). false: every unknown obstacle is static, as before.
  bool unknown_with_velocity_dynamic = true;
  /// m, the boxes of dynamic obstacles that come with a covariance (perceived: an
  /// estimate; the sim's oracle reports none) are widened horizontally by this on top
  /// of r_safe (extension). 0: off.
  double dynamic_margin_m = 0.15;
  /// The velocity of a dynamic obstacle that comes with a covariance (perceived) is
  /// taken as known to within a horizontal disc of radius this many standard deviations
  /// of its horizontal velocity (the square root of the largest eigenvalue of the
  /// covariance's [vx vy] block), at most velocity_margin_max; its pyramid is widened
  /// by that disc (ForbiddenPyramid; extension). A young track's velocity is the most
  /// uncertain, and its filter says so. 0: off (the paper).
  double velocity_margin_sigmas = 2.0;
  double velocity_margin_max = 1.0;  ///< m/s, bound on that radius
  /// The same velocity disc for an obstacle of class unknown reported without a
  /// velocity (a track perception has seen but not yet measured: its filter's velocity
  /// s.d. is that of a new track), outside the static map; its velocity stays zero. A
  /// thing seen for the first time is not known to stand still (extension). false: such
  /// an obstacle is static with no margin (planner README, "A velocity disc for
  /// unknown obstacles").
  bool unknown_velocity_margin = false;
  SolverParams solver;
  FrontEndParams frontend;

  /// nullopt when valid, else the first problem with its key.
  runtime::Validation validate() const;
  /// mode as enum (valid only after validate() passed).
  PlannerMode planner_mode() const {
    return mode == "static" ? PlannerMode::kStatic : PlannerMode::kDynamic;
  }
  /// Bound on the primitive's end acceleration |a_{n+1}|: min(a_max, sqrt(2 j_max
  /// settle_dv)), i.e. ramping a_{n+1} to zero at j_max overshoots v_des by at most
  /// settle_dv. settle_dv = 0 disables it (the paper: a_max only).
  double a_end_max() const {
    return solver.settle_dv > 0 ? std::min(a_max, std::sqrt(2 * j_max * solver.settle_dv)) : a_max;
  }
  /// The bound used for one velocity change dv = v_des - v_n from acceleration a_n
  /// (`solver.settle_adaptive`): a_end_max() + max(0, -a_n . dv/|dv|), at most a_max.
  /// With a fixed bound the change is slow exactly when it is urgent: when a_n opposes
  /// dv, a_{n+1} = 2 dv / t_v - a_n is at least |a_n| along dv, so with |a_n| close to
  /// the bound the smallest feasible t_v grows without limit, the jerk is tiny and the
  /// vehicle keeps accelerating the old way for seconds (seen flying into crossers at
  /// 3.9 m/s with v_max 3). The part of a_{n+1} that only undoes the opposing
  /// acceleration is not counted against the settle bound.
  double a_end_bound(const Eigen::Vector3d& dv, const Eigen::Vector3d& a_n) const {
    const double base = a_end_max();
    if (!solver.settle_adaptive || dv.norm() < 1e-9) return base;
    const double opposing = std::max(0.0, -a_n.dot(dv) / dv.norm());
    return std::min(a_max, base + opposing);
  }
  /// r_safe = r_uav + epsilon (eq. 19).
  double r_safe() const { return r_uav + epsilon; }
};

/// Reads every key of PlannerParams from r (nested `solver` and `frontend` mappings are
/// read and finished here; call r.finish() afterwards to reject unknown top-level keys).
void read(runtime::ParamReader& r, PlannerParams& p);

}  // namespace dynavoid::planner
