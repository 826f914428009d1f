// Velocity planning with forbidden pyramids: paper section 4.1, Algorithm 2.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "dynavoid/common/types.hpp"
#include "dynavoid/planner/forbidden_pyramid.hpp"
#include "dynavoid/planner/params.hpp"

namespace dynavoid::planner {

/// One obstacle as the velocity planner sees it: the raw (not inflated) AABB already
/// predicted to the planning time (eq. 10) and the velocity used for relative motion.
struct PlannerObstacle {
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();   ///< E, m
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();   ///< E, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< v_obs, m/s (0: static)
  bool dynamic = false;                                ///< false: treated as static
  /// m/s, radius of the horizontal disc the true velocity lies in about `velocity`
  /// (its uncertainty, ForbiddenPyramid); 0: exact (the paper)
  double velocity_margin = 0;
  std::uint32_t id = 0;                                ///< track id (diagnostics)
};

struct VelocityPlanInput {
  Eigen::Vector3d p_hat = Eigen::Vector3d::Zero();  ///< p̂_n, eq. 9
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();    ///< current velocity
  Eigen::Vector3d a_n = Eigen::Vector3d::Zero();    ///< current acceleration
  Eigen::Vector3d waypoint = Eigen::Vector3d::Zero();  ///< w_p
  double speed = 0;  ///< |v'_des| (v_max, or less near the goal)
  /// v_des of the previous step, when there is a recent one (previous_choice_weight).
  bool has_previous = false;
  Eigen::Vector3d v_previous = Eigen::Vector3d::Zero();
  std::span<const PlannerObstacle> obstacles;
};

enum class VelocityStatus : std::uint8_t {
  kFree,              ///< v'_des is safe: v_des = v'_des
  kAvoiding,          ///< a proposal was chosen, every obstacle kept
  kDroppedObstacles,  ///< a proposal was chosen after dropping the farthest obstacles
  kEscaping,          ///< the vehicle is inside an inflated box, pushing out
  kNoSafeVelocity,    ///< nothing feasible and reachable even with only the nearest threat
};

struct VelocityPlanResult {
  Eigen::Vector3d v_des_prime = Eigen::Vector3d::Zero();  ///< v'_des (Alg. 2 line 1)
  /// planned v_des; with kNoSafeVelocity v'_des, or with evasive_when_no_safe the brake's
  /// target (the nearest obstacle's velocity, or what evade() put in its place: evaded)
  Eigen::Vector3d v_des = Eigen::Vector3d::Zero();
  VelocityStatus status = VelocityStatus::kFree;
  bool safe = true;             ///< v_des passed the check against the kept obstacles
  bool lag_converged = true;    ///< Alg. 2 lines 13-16 ended with a safe v_des
  int considered = 0;           ///< obstacles given
  int dropped = 0;              ///< farthest obstacles excluded (Alg. 2 line 6)
  int violated = 0;             ///< pyramids violated by v'_des
  int lag_iterations = 0;       ///< shifts by d_uav / d_obs performed
  int candidates = 0;           ///< proposals evaluated (last selection)
  int transition_rejected = 0;  ///< candidates passed over for their transition (last selection)
  bool transition_clear = true; ///< the chosen v_des's transition stays out of the kept boxes
  int chosen_obstacle = -1;     ///< index (into input) of the pyramid the choice came from
  bool inside_dynamic = false;  ///< escaping, and one of the boxes the vehicle is inside is a mover's
  bool evaded = false;          ///< evade() replaced the selection's choice
  /// m, evade(): the worst clearance of the chosen way to the moving inflated boxes
  /// (negative inside); NaN when not evaluated
  double way_clearance = std::numeric_limits<double>::quiet_NaN();
  double cost = 0;              ///< |v_des - v'_des|, m/s
  bool band_lifted = false;     ///< v'_des was lifted to stay in the altitude band
  double t_v_estimate = 0;      ///< s, last lag estimate (eq. 16 / a_max closed form)
  Eigen::Vector3d d_uav = Eigen::Vector3d::Zero();  ///< eq. 17 of the last lag iteration
};

/// Algorithm 2 in full:
///  1. v'_des = speed * (w_p - p̂_n) / |w_p - p̂_n|.
///  2. Sort obstacles by distance from p̂_n to their inflated box; build a forbidden
///     pyramid for each (r_safe = r_uav + epsilon, eq. 19).
///  3. If v'_des - v_obs violates no pyramid: v_des = v'_des.
///  4. Else: proposals (eq. 12-15) from every pyramid v'_des violates (and, when
///     second_level_proposals, the projection of each proposal onto the first pyramid
///     it violates), converted to absolute v = v_p + v_obs; reachable when |v| <= v_max
///     (and it does not aim below z_min within the horizon); feasible for the nearest
///     m obstacles when it violates none of them. The paper's loop "drop the last j
///     clusters" is evaluated in one pass: each candidate's largest m is the rank of the
///     first obstacle it violates; the choice is the largest m (fewest dropped), then the
///     minimal cost a_c = |v - v'_des| (= |v_p - (v'_des - v_obs)|, eq. 14). The nearest
///     obstacle violated by v'_des is never dropped; if nothing remains: kNoSafeVelocity.
///  5. Lag compensation (Alg. 2 lines 13-16): t_v = max(eq. 16, closed-form a_max bound),
///     J from the equality of eq. 20, p̂_n + d_uav (eq. 17), obstacles + d_obs (eq. 18),
///     both from the ORIGINAL positions (fixed-point iteration, not accumulated); if
///     v_des violates a shifted pyramid, re-select (step 4 with v'_des and the current
///     v_des as references) and repeat, up to max_lag_iterations.
///  6. Extension (transition_check): in steps 3-4 a velocity is taken only when its
///     transition (the closed form of step 5) also stays out of the kept inflated
///     boxes moved on at their velocities; when no candidate's does (at most
///     transition_check_max passed over), v'_des if no pyramid forbids it, else the
///     candidate whose first contact comes latest.
///  7. Extension (evasive_check): when escaping (off by default), the worst clearance of the chosen way
///     (transition, then v_des, over evasive_horizon_s) to every kept inflated box moved
///     on at its velocity; below evasive_clearance_m the cheapest candidate whose way
///     has that clearance is taken instead (the selection's candidates, 26 directions at
///     v_max and v_max / 2, hovering), else the one whose way has the most. With
///     evasive_when_avoiding (on by default) the same on avoiding steps, and on
///     escaping ones while evasive_check is off, against every box, dropped ones too,
///     asking only that the way stay out of them (no deeper into the one it is in); with
///     evasive_when_no_safe (on by default) the same for the no-safe brake's target.
/// Allocation: buffers are members, reserved once and reused.
class VelocityPlanner {
 public:
  explicit VelocityPlanner(const PlannerParams& params);

  VelocityPlanResult plan(const VelocityPlanInput& in);

  /// Closed-form lag estimate of the single-segment primitive (eq. 16 and the a_end bound).
  double estimate_t_v(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                      const Eigen::Vector3d& v_des) const;
  /// The transition the lag compensation and the altitude band assume (from p0 = 0,
  /// t0 = 0): with solver.settle_segment the fastest settle primitive (its duration
  /// t_v + t_settle is the lag), else t_v = estimate_t_v and J from eq. 20's equality.
  MotionPrimitive transition(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                             const Eigen::Vector3d& v_des) const;

  /// The pyramids of the last plan() at the compensated positions, in distance order.
  std::span<const ForbiddenPyramid> pyramids() const { return base_; }
  /// Input index of the obstacle of rank k (distance order) of the last plan().
  int index_of_rank(int k) const { return order_[k]; }

 private:
  struct Candidate {
    Eigen::Vector3d v;  // absolute velocity
    double cost;
    int max_active;     // rank of the first violated obstacle (n if none)
    int source;         // rank of the pyramid it came from
  };
  struct Selection {
    bool found = false;
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    int active = 0;
    int source = -1;
    double cost = 0;
    bool transition_clear = true;
  };

  void build_pyramids(std::vector<ForbiddenPyramid>& out, const Eigen::Vector3d& apex,
                      double t_shift);
  int first_violated(const Eigen::Vector3d& v, int limit) const;
  bool violates(int rank, const Eigen::Vector3d& v) const;
  bool within_speed(const Eigen::Vector3d& v) const;  // |v| <= v_max
  bool in_band(const Eigen::Vector3d& v) const;  // altitude band along the transition
  bool in_band(const MotionPrimitive& tr, const Eigen::Vector3d& v) const;
  // The transition's path stays out of the inflated boxes of ranks [0, active), each
  // moved on at its velocity (ranks the vehicle is already inside are left to the escape).
  bool transition_clear(const MotionPrimitive& tr, int active) const {
    return !(transition_contact(tr, active) < 1e300);
  }
  // Time of the transition's first sample inside such a box; +inf when clear.
  double transition_contact(const MotionPrimitive& tr, int active) const;
  void add_candidate(const Eigen::Vector3d& v, int source);
  double candidate_cost(const Eigen::Vector3d& v) const;
  // evade(): the worst clearance (m, negative inside) over evasive_horizon_s of the
  // way to v (transition, then v) to the inflated boxes of every rank, moved on at their
  // velocities and grown by their velocity margins.
  // A box the vehicle is inside now counts by how much deeper the way goes (no deeper
  // reads as `need`).
  // It stops once the clearance is at most stop_at (then only that bound is exact).
  double way_clearance(const Eigen::Vector3d& v, double need,
                       double stop_at = -std::numeric_limits<double>::infinity()) const;
  // Replaces res.v_des when its way's clearance is under `need` (evasive_check,
  // evasive_when_avoiding, evasive_when_no_safe).
  void evade(VelocityPlanResult& res, double need);
  Selection select(const Eigen::Vector3d& v_prime, const Eigen::Vector3d* v_prev, int min_active);

  PlannerParams params_;
  Eigen::Vector3d apex_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_prime_ = Eigen::Vector3d::Zero();  // v'_des of this plan()
  Eigen::Vector3d v_cur_ = Eigen::Vector3d::Zero();    // v̂_n of this plan()
  Eigen::Vector3d v_last_ = Eigen::Vector3d::Zero();   // the previous step's v_des ...
  bool use_last_ = false;                              // ... given and weighted
  Eigen::Vector3d a_cur_ = Eigen::Vector3d::Zero();    // a_n of this plan()
  std::span<const PlannerObstacle> obs_;
  std::vector<int> order_;           // rank -> input index
  std::vector<double> dist_;         // input index -> distance
  std::vector<ForbiddenPyramid> base_;       // by rank, at p̂_n (no lag shift)
  std::vector<ForbiddenPyramid> shifted_;    // by rank, after the lag shift
  bool use_shifted_ = false;
  std::vector<Eigen::Vector3d> vobs_;        // by rank
  std::vector<Eigen::Vector3d> lo_, hi_;     // by rank, inflated boxes at p̂_n's time
  std::vector<Candidate> cands_;
  std::vector<int> order_cands_;  // candidate indices in selection order
  int transition_rejected_ = 0;   // of the last select()
  mutable std::vector<Eigen::Vector3d> path_;  // transition samples (transition_contact)
  std::vector<std::pair<double, Eigen::Vector3d>> evade_;  // evade(): (cost, v) in cost order
};

}  // namespace dynavoid::planner
