// Motion primitive optimisation, paper section 4.2, eq. 20.
//
//   min_{J, t_v}  eta1 t_v + eta2 d_trj
//   s.t.  v_des = v_n + a_n t_v + 1/2 J t_v^2       (fixes J(t_v) = 2(v_des - v_n - a_n t_v)/t_v^2)
//         a_{n+1} = a_n + J t_v,  ||a_{n+1}||_2 <= a_max,  ||J||_2 <= j_max,  t_v > 0
//         p_end = p̂_n + v_n K t_v + 1/2 a_n (K t_v)^2 + 1/6 J (K t_v)^3
//         d_trj = ||(p_end - p̂_n) x (p_end - w_p)|| / ||w_p - p̂_n||  (distance of p_end
//                 to the path line p̂_n -> w_p, the paper's formula)
//
// With the equality eliminated this is a 1-D problem in t_v with two inequality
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
  /// feasible t_v, no NLopt, not counted as a fallback.
  PrimitiveSolution solve_min_time(const PrimitiveStart& start, const Eigen::Vector3d& v_des);

  /// Objective of eq. 20 at t_v (for tests and benchmarks).
  double objective(double t_v) const;
  /// Total number of fallbacks since construction.
  std::uint64_t fallbacks() const { return fallbacks_; }

  // NLopt callbacks (C API).
  static double nlopt_objective(unsigned n, const double* x, double* grad, void* data);
  static double nlopt_accel(unsigned n, const double* x, double* grad, void* data);
  static double nlopt_jerk(unsigned n, const double* x, double* grad, void* data);

 private:
  struct Problem {
    Eigen::Vector3d p, v, a, v_des, w_p;
    double inv_line = 0;  // 1 / |w_p - p̂_n| (0: no line)
  };
  double d_trj(double t_v) const;
  double violation(double t_v) const;
  void fill(PrimitiveSolution& s, const PrimitiveStart& start, double t_v) const;

  PlannerParams params_;
  void* opt_ = nullptr;  // nlopt_opt
  Problem prob_;
  int evals_ = 0;
  std::uint64_t fallbacks_ = 0;
};

}  // namespace dynavoid::planner
