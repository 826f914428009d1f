#include "dynavoid/planner/primitive_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <nlopt.h>

#include "dynavoid/planner/kinematics.hpp"

namespace dynavoid::planner {

namespace {
nlopt_opt as_opt(void* p) { return static_cast<nlopt_opt>(p); }
}  // namespace

PrimitiveSolver::PrimitiveSolver(const PlannerParams& params) : params_(params) {
  nlopt_opt opt = nlopt_create(NLOPT_LN_COBYLA, 1);
  opt_ = opt;
  if (!opt) return;  // solve() then always uses the closed-form fallback
  nlopt_set_min_objective(opt, &PrimitiveSolver::nlopt_objective, this);
  nlopt_add_inequality_constraint(opt, &PrimitiveSolver::nlopt_accel, this, 1e-9);
  nlopt_add_inequality_constraint(opt, &PrimitiveSolver::nlopt_jerk, this, 1e-9);
  nlopt_add_inequality_constraint(opt, &PrimitiveSolver::nlopt_speed, this, 1e-9);
  nlopt_set_lower_bounds1(opt, params_.solver.t_v_min);
  nlopt_set_upper_bounds1(opt, params_.solver.t_v_max);
  nlopt_set_maxeval(opt, params_.solver.max_evaluations);
  nlopt_set_maxtime(opt, params_.solver.max_time_s);
  nlopt_set_xtol_rel(opt, params_.solver.xtol_rel);
}

PrimitiveSolver::~PrimitiveSolver() {
  if (opt_) nlopt_destroy(as_opt(opt_));
}

MotionPrimitive PrimitiveSolver::make(double t_v) const {
  MotionPrimitive m;
  if (prob_.settle) {
    m = settle_primitive(prob_.v, prob_.a, prob_.v_des, t_v, params_.a_max, params_.j_max);
  } else {
    m.v0 = prob_.v;
    m.a0 = prob_.a;
    m.v_des = prob_.v_des;
    m.t_v = t_v;
    m.jerk = jerk_for(prob_.v, prob_.a, prob_.v_des, t_v);
  }
  m.p0 = prob_.p;
  return m;
}

double PrimitiveSolver::d_trj_of(const MotionPrimitive& m) const {
  if (prob_.inv_line == 0) return 0.0;
  Eigen::Vector3d p_end;
  if (prob_.settle) {
    p_end = sample(m, params_.K * m.duration()).p;  // the primitive's own p at K T
  } else {
    const double T = params_.K * m.t_v;
    p_end = prob_.p + prob_.v * T + 0.5 * prob_.a * T * T + m.jerk * T * T * T / 6.0;  // eq. 20
  }
  return (p_end - prob_.p).cross(p_end - prob_.w_p).norm() * prob_.inv_line;
}

double PrimitiveSolver::d_trj(double t_v) const { return d_trj_of(make(t_v)); }

double PrimitiveSolver::objective(double t_v) const {
  // eq. 20; with the settle segment the time to reach v_des is t_v + t_hold + t_settle.
  const MotionPrimitive m = make(t_v);
  return params_.eta1 * m.duration() + params_.eta2 * d_trj_of(m);
}

double PrimitiveSolver::accel_violation(const MotionPrimitive& m) const {
  return (m.a0 + m.jerk * m.t_v).norm() / prob_.a_end_max - 1.0;  // ||a_{n+1}|| <= a_max
}

double PrimitiveSolver::violation(double t_v) const {
  const MotionPrimitive m = make(t_v);
  const double vj = m.jerk.norm() / params_.j_max - 1.0;
  return std::max(std::max(accel_violation(m), vj), speed_violation(m));
}

double PrimitiveSolver::speed_violation(const MotionPrimitive& m) const {
  double vmax2 = 0;
  for (int k = 1; k <= 8; ++k) {
    const double t = m.t_v * k / 9.0;
    vmax2 = std::max(vmax2, (m.v0 + m.a0 * t + 0.5 * m.jerk * t * t).squaredNorm());
  }
  if (prob_.settle) {
    for (int k = 1; k <= 4; ++k)  // along hold and settle (they end at v_des)
      vmax2 = std::max(vmax2,
                       sample(m, m.t0 + m.t_v + (m.t_hold + m.t_settle) * k / 4.0).v.squaredNorm());
  } else {
    const Eigen::Vector3d a_end = m.a0 + m.jerk * m.t_v;
    const Eigen::Vector3d v_settle = prob_.v_des + a_end * (a_end.norm() / (2 * params_.j_max));
    vmax2 = std::max(vmax2, v_settle.squaredNorm());
  }
  return std::sqrt(vmax2) / prob_.v_lim - 1.0;
}

double PrimitiveSolver::nlopt_speed(unsigned, const double* x, double*, void* data) {
  const auto* self = static_cast<const PrimitiveSolver*>(data);
  return self->speed_violation(self->make(x[0]));
}

void PrimitiveSolver::set_problem(const PrimitiveStart& start, const Eigen::Vector3d& v_des,
                                  const Eigen::Vector3d& w_p) {
  prob_.p = start.p;
  prob_.v = start.v;
  prob_.a = start.a;
  prob_.v_des = v_des;
  prob_.w_p = w_p;
  const double line = (w_p - start.p).norm();
  prob_.inv_line = line > 1e-6 ? 1.0 / line : 0.0;
  prob_.settle = params_.solver.settle_segment;
  // The settle segment ends at v_des exactly: the paper's a_max bound, no settle bound.
  prob_.a_end_max = prob_.settle ? params_.a_max : params_.a_end_bound(v_des - start.v, start.a);
  prob_.v_lim = std::max({params_.v_max * (1 + params_.solver.speed_margin), v_des.norm(),
                          start.v.norm() + start.a.squaredNorm() / (2 * params_.j_max)}) *
                (1 + 1e-9);
}

double PrimitiveSolver::nlopt_objective(unsigned, const double* x, double*, void* data) {
  auto* self = static_cast<PrimitiveSolver*>(data);
  ++self->evals_;
  return self->objective(x[0]);
}

double PrimitiveSolver::nlopt_accel(unsigned, const double* x, double*, void* data) {
  const auto* self = static_cast<const PrimitiveSolver*>(data);
  return self->accel_violation(self->make(x[0]));  // ||a_{n+1}|| <= a_max
}

double PrimitiveSolver::nlopt_jerk(unsigned, const double* x, double*, void* data) {
  const auto* self = static_cast<const PrimitiveSolver*>(data);
  return self->make(x[0]).jerk.norm() / self->params_.j_max - 1.0;  // ||J|| < j_max
}

void PrimitiveSolver::fill(PrimitiveSolution& s, const PrimitiveStart& start, double t_v) const {
  MotionPrimitive& m = s.primitive;
  m = make(t_v);
  m.t0 = start.t0;
  m.waypoint = prob_.w_p;
  m.yaw = std::numeric_limits<double>::quiet_NaN();
  s.d_trj = d_trj(t_v);
  s.cost = objective(t_v);
  s.feasible = violation(t_v) <= 1e-6;
}

PrimitiveSolution PrimitiveSolver::solve(const PrimitiveStart& start, const Eigen::Vector3d& v_des,
                                         const Eigen::Vector3d& w_p) {
  const auto t_begin = std::chrono::steady_clock::now();
  PrimitiveSolution s;
  set_problem(start, v_des, w_p);
  evals_ = 0;

  const double lo = params_.solver.t_v_min, hi = params_.solver.t_v_max;
  bool fb_feasible = true;
  const double t_fb =
      prob_.settle
          ? smallest_settle_t_v(start.v, start.a, v_des, prob_.a_end_max, params_.j_max, lo, hi,
                                &fb_feasible)
          : smallest_feasible_t_v(start.v, start.a, v_des, prob_.a_end_max, params_.j_max, lo,
                                  hi, &fb_feasible);
  double t = t_fb;
  bool used_nlopt = false;
  if (opt_ && fb_feasible && start.v.allFinite() && start.a.allFinite() && v_des.allFinite()) {
    double x = std::min(std::max(t_fb, lo), hi), f = 0;
    nlopt_set_initial_step1(as_opt(opt_), std::max(0.05 * x, 1e-3));
    const nlopt_result rc = nlopt_optimize(as_opt(opt_), &x, &f);
    s.nlopt_result = static_cast<int>(rc);
    // COBYLA may end a hair outside a constraint: the optimum is often the smallest
    // feasible t_v itself (the bound of |a_{n+1}| or |J| is active), approached from the
    // infeasible side within xtol. Such an end is the boundary t_fb, not a failure.
    const double tol = std::max(1e-4, 2 * params_.solver.xtol_rel * t_fb);
    if (rc > 0 && std::isfinite(x) && violation(x) > 1e-6 && x < t_fb && t_fb - x <= tol &&
        violation(t_fb) <= 1e-6)
      x = t_fb;
    if (rc > 0 && std::isfinite(x) && violation(x) <= 1e-6) {
      used_nlopt = true;
      t = (violation(t_fb) <= 1e-6 && objective(t_fb) < objective(x)) ? t_fb : x;
    }
  }
  if (!used_nlopt) {
    s.fallback = true;
    ++fallbacks_;
  }
  fill(s, start, t);
  s.evaluations = evals_;
  s.t_opt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return s;
}

PrimitiveSolution PrimitiveSolver::solve_min_time(const PrimitiveStart& start,
                                                  const Eigen::Vector3d& v_des, bool settle) {
  const auto t_begin = std::chrono::steady_clock::now();
  PrimitiveSolution s;
  set_problem(start, v_des, start.p);
  // settle: the end-acceleration bound of solve(). With a_max the brake ends at rest with
  // |a_{n+1}| up to a_max, after which sample() drops the acceleration to zero and the
  // vehicle (which cannot drop it faster than its jerk allows) overshoots the hover point.
  // With the settle segment every primitive ends at rest in acceleration: a_max.
  const double t =
      prob_.settle
          ? smallest_settle_t_v(start.v, start.a, v_des, params_.a_max, params_.j_max,
                                params_.solver.t_v_min, params_.solver.t_v_max)
          : smallest_feasible_t_v(start.v, start.a, v_des,
                                  settle ? prob_.a_end_max : params_.a_max, params_.j_max,
                                  params_.solver.t_v_min, params_.solver.t_v_max);
  fill(s, start, t);
  s.t_opt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return s;
}

}  // namespace dynavoid::planner
