// Motion primitive optimisation, paper section 4.2, eq. 20.
//
//   min_{J, t_v}  eta1 t_v + eta2 d_trj
//   s.t.  v_des = v_n + a_n t_v + 1/2 J t_v^2       (fixes J(t_v) = 2(v_des - v_n - a_n t_v)/t_v^2)
//         a_{n+1} = a_n + J t_v,  ||a_{n+1}||_2 <= a_max,  ||J||_2 <= j_max,  t_v > 0
//         p_end = p̂_n + v_n K t_v + 1/2 a_n (K t_v)^2 + 1/6 J (K t_v)^3
//         d_trj = ||(p_end - p̂_n) x (p_end - w_p)|| / ||w_p - p̂_n||  (distance of p_end
//                 to the path line p̂_n -> w_p, the paper's formula)
//
// Extension (not in the paper): the speed along the jerk phase is bounded,
// max_t |v(t)| <= v_lim = max(v_max (1 + solver.speed_margin), |v_des|,
// |v_n| + |a_n|^2 / (2 j_max)) (sampled at 8 points). Without it a long t_v with a_n
// aligned to the motion overshoots v_max by far (v(t) is a parabola), which in closed
// loop re-planned at 30 Hz made the vehicle fly at 4.8 m/s with v_max = 3.
//
// Extension 2: the velocity reached after ramping a_{n+1} to zero at
// j_max, v_des + a_{n+1} |a_{n+1}| / (2 j_max), must also respect v_lim: the paper's
// primitive may end at full a_max; re-planned at 30 Hz the vehicle then arrives at
// v_des with a_max and overshoots it by a_max^2 / (2 j_max) (0.9 m/s here).
// Extension 3 (solver.settle_dv > 0, default 0.2 m/s): |a_{n+1}| <= sqrt(2 j_max
// settle_dv) (2.83 m/s^2) bounds that overshoot in every direction. It makes large
// velocity changes slower (t_v >= 2 |dv| / 2.83) but was the setting that kept the
// closed-loop crossing test collision-free (README, performance).
// Extension 4 (solver.settle_segment, default): the primitive gets a second segment
// that ramps a_{n+1} to zero at j_max, and the equality targets v_des at its end
// (kinematics.hpp settle_primitive). The overshoot that extensions 2 and 3 bound is
// then zero by construction, so |a_{n+1}| <= a_max (the paper's bound) replaces the
// settle bound, and a hold at a_max covers changes a single jerk phase cannot (the
// accelerating the wrong way at a_max case, where eq. 20 has no feasible t_v at all);
// the time term of the cost is the time to reach v_des, T = t_v + t_hold + t_settle,
// and p_end is the primitive's own position at K T. The unknown is still t_v alone.
// Without it a large velocity change ran at about half the settle bound
// (t_v >= 2 |dv| / 2.83 s): a reversal of 4 m/s took 2.8 s; with it, 1.3 s.
// When no t_v meets the constraints (e.g. |a_n| > a_max, or v_n = v_des with a large
// a_n) the fallback is the smallest t_v with ||J|| <= j_max: ramp a_n down as fast as
// the jerk limit allows.
//
// With the equality eliminated this is a 1-D problem in t_v with three inequality
// constraints. It is solved with NLopt LN_COBYLA (derivative-free, handles inequality
// constraints natively, ~10-40 evaluations in 1-D) inside bounds [t_v_min, t_v_max],
// started from the closed-form smallest feasible t_v. The C API is used (no
// exceptions); the nlopt object is created once and reused. If NLopt fails or returns
// an infeasible point the closed-form smallest feasible t_v is used (fallback, counted).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "dynavoid/common/types.hpp"
#include "dynavoid/planner/params.hpp"

namespace dynavoid::planner {

/// The (compensated) start state of a primitive.
struct PrimitiveStart {
  TimeS t0 = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< p̂_n
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< v_n
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< a_n
};

struct PrimitiveSolution {
  MotionPrimitive primitive;      ///< start state, jerk, t_v, v_des, waypoint (yaw NaN)
  double cost = 0;                ///< eta1 t_v + eta2 d_trj at the solution
  double d_trj = 0;               ///< m
  bool feasible = true;           ///< constraints of eq. 20 hold at the solution
  bool fallback = false;          ///< closed-form t_v used because NLopt failed
  int evaluations = 0;            ///< objective evaluations
  int nlopt_result = 0;           ///< nlopt_result code (0 when NLopt was not run)
  double t_opt_s = 0;             ///< wall time of the solve, s
};

class PrimitiveSolver {
 public:
  explicit PrimitiveSolver(const PlannerParams& params);
  ~PrimitiveSolver();
  PrimitiveSolver(const PrimitiveSolver&) = delete;
  PrimitiveSolver& operator=(const PrimitiveSolver&) = delete;

  /// Solves eq. 20 for v_des with waypoint w_p.
  PrimitiveSolution solve(const PrimitiveStart& start, const Eigen::Vector3d& v_des,
                          const Eigen::Vector3d& w_p);

  /// The fastest feasible primitive to v_des (braking, hover): closed-form smallest
  /// feasible t_v under the paper's a_max / j_max only (no settle or speed bound: braking
  /// is at full a_max), no NLopt, not counted as a fallback.
  /// settle: bound |a_{n+1}| by params.a_end_max() (as solve() does) instead of a_max,
  /// for a brake that should come to rest where it ends (hover at the goal); without it
  /// (emergency brakes) the primitive may end at rest with |a_{n+1}| up to a_max.
  PrimitiveSolution solve_min_time(const PrimitiveStart& start, const Eigen::Vector3d& v_des,
                                   bool settle = false);

  /// Objective of eq. 20 at t_v (for tests and benchmarks).
  double objective(double t_v) const;
  /// Total number of fallbacks since construction.
  std::uint64_t fallbacks() const { return fallbacks_; }

  // NLopt callbacks (C API).
  static double nlopt_objective(unsigned n, const double* x, double* grad, void* data);
  static double nlopt_accel(unsigned n, const double* x, double* grad, void* data);
  static double nlopt_jerk(unsigned n, const double* x, double* grad, void* data);
  static double nlopt_speed(unsigned n, const double* x, double* grad, void* data);

 private:
  struct Problem {
    Eigen::Vector3d p, v, a, v_des, w_p;
    double inv_line = 0;  // 1 / |w_p - p̂_n| (0: no line)
    double v_lim = 0;     // speed bound along the primitive (extension, see solve())
    double a_end_max = 0; // bound on |a_{n+1}|, PlannerParams::a_end_max
    bool settle = false;  // solver.settle_segment
  };
  /// The primitive of the current problem at t_v (one or two segments).
  MotionPrimitive make(double t_v) const;
  double d_trj(double t_v) const;
  double d_trj_of(const MotionPrimitive& m) const;
  double violation(double t_v) const;
  double accel_violation(const MotionPrimitive& m) const;
  double speed_violation(const MotionPrimitive& m) const;
  void set_problem(const PrimitiveStart& start, const Eigen::Vector3d& v_des,
                   const Eigen::Vector3d& w_p);
  void fill(PrimitiveSolution& s, const PrimitiveStart& start, double t_v) const;

  PlannerParams params_;
  void* opt_ = nullptr;  // nlopt_opt
  Problem prob_;
  int evals_ = 0;
  std::uint64_t fallbacks_ = 0;
};

}  // namespace dynavoid::planner
