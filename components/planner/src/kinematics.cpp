#include "dynavoid/planner/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dynavoid::planner {

Eigen::Vector3d compensate_position(const Eigen::Vector3d& p_n, const Eigen::Vector3d& v_n,
                                    const Eigen::Vector3d& a_n, double tau) {
  return p_n + tau * v_n + 0.5 * tau * tau * a_n;  // eq. 9
}

Eigen::Vector3d predict_obstacle(const Eigen::Vector3d& p_obs, const Eigen::Vector3d& v_obs,
                                 double tau_obs) {
  return p_obs + tau_obs * v_obs;  // eq. 10
}

Eigen::Vector3d jerk_for(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                         const Eigen::Vector3d& v_des, double t_v) {
  return 2.0 * (v_des - v_n - a_n * t_v) / (t_v * t_v);
}

namespace {
// Positive roots of c2 t^2 + c1 t + c0 = 0 appended to out (at most 2).
int positive_roots(double c2, double c1, double c0, double* out) {
  int n = 0;
  if (std::abs(c2) < 1e-300) {
    if (std::abs(c1) > 1e-300) {
      const double t = -c0 / c1;
      if (t > 0) out[n++] = t;
    }
    return n;
  }
  const double disc = c1 * c1 - 4 * c2 * c0;
  if (disc < 0) return 0;
  const double sq = std::sqrt(disc);
  // Numerically stable form.
  const double q = -0.5 * (c1 + (c1 >= 0 ? sq : -sq));
  const double r1 = q / c2;
  const double r2 = std::abs(q) > 1e-300 ? c0 / q : r1;
  if (r1 > 0) out[n++] = r1;
  if (r2 > 0 && r2 != r1) out[n++] = r2;
  return n;
}
}  // namespace

double lag_time_eq16(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                     const Eigen::Vector3d& v_des, double j_max) {
  const Eigen::Vector3d dv = v_des - v_n;
  // Per axis i: j_max t^2 = 2 |dv_i - a_i t|  <=>  j_max t^2 -/+ 2 (dv_i - a_i t) = 0.
  double cand[12];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    n += positive_roots(j_max, 2 * a_n[i], -2 * dv[i], cand + n);
    n += positive_roots(j_max, -2 * a_n[i], 2 * dv[i], cand + n);
  }
  for (int i = 1; i < n; ++i)  // insertion sort (n <= 12)
    for (int k = i; k > 0 && cand[k] < cand[k - 1]; --k) std::swap(cand[k], cand[k - 1]);
  for (int k = 0; k < n; ++k) {
    const double t = cand[k];
    const double jinf = jerk_for(v_n, a_n, v_des, t).cwiseAbs().maxCoeff();
    if (jinf <= j_max * (1 + 1e-9)) return t;
  }
  return 0.0;
}

double min_t_for_accel(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                       const Eigen::Vector3d& v_des, double a_max) {
  // With s = 1/t: ||2 dv s - a||^2 <= a_max^2, a convex quadratic in s:
  // 4|dv|^2 s^2 - 4 (dv.a) s + |a|^2 - a_max^2 <= 0.
  const Eigen::Vector3d dv = v_des - v_n;
  const double A = 4 * dv.squaredNorm();
  const double B = -4 * dv.dot(a_n);
  const double C = a_n.squaredNorm() - a_max * a_max;
  const double inf = std::numeric_limits<double>::infinity();
  if (A < 1e-18) return C <= 0 ? 0.0 : inf;
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return inf;
  const double s2 = (-B + std::sqrt(disc)) / (2 * A);  // largest feasible s
  if (s2 <= 0) return inf;
  return 1.0 / s2;
}

double smallest_feasible_t_v(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                             const Eigen::Vector3d& v_des, double a_max, double j_max,
                             double t_lo, double t_hi, bool* feasible) {
  auto viol = [&](double t) {
    const Eigen::Vector3d J = jerk_for(v_n, a_n, v_des, t);
    const double va = (a_n + J * t).norm() / a_max - 1.0;
    const double vj = J.norm() / j_max - 1.0;
    return std::max(va, vj);
  };
  const double ta = min_t_for_accel(v_n, a_n, v_des, a_max);
  double t = std::max(t_lo, std::isfinite(ta) ? ta * (1 + 1e-9) : t_lo);
  if (t > t_hi) t = t_hi;
  if (viol(t) <= 1e-9) {
    if (feasible) *feasible = true;
    return t;
  }
  // Geometric scan for the first feasible t, then bisection on [prev, t].
  double prev = t, best_t = t, best_v = viol(t);
  bool ok = false;
  for (int k = 0; k < 200 && t < t_hi; ++k) {
    prev = t;
    t = std::min(t * 1.15, t_hi);
    const double v = viol(t);
    if (v < best_v) best_v = v, best_t = t;
    if (v <= 1e-9) {
      ok = true;
      break;
    }
  }
  if (!ok) {
    // Infeasible: the fastest jerk-limited primitive, smallest t with ||J||_2 <= j_max.
    if (feasible) *feasible = false;
    (void)best_t;
    auto vj = [&](double tt) { return jerk_for(v_n, a_n, v_des, tt).norm() / j_max - 1.0; };
    double lo2 = t_lo, hi2 = t_lo;
    while (vj(hi2) > 0 && hi2 < t_hi) lo2 = hi2, hi2 = std::min(hi2 * 1.15, t_hi);
    if (vj(hi2) > 0) return t_hi;
    for (int k = 0; k < 40 && hi2 > lo2; ++k) {
      const double mid = 0.5 * (lo2 + hi2);
      if (vj(mid) <= 0) hi2 = mid;
      else lo2 = mid;
    }
    return hi2;
  }
  double lo = prev, hi = t;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (viol(mid) <= 1e-9) hi = mid;
    else lo = mid;
  }
  if (feasible) *feasible = true;
  return hi;
}

Eigen::Vector3d displacement_eq17(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                                  const Eigen::Vector3d& jerk, double t_v) {
  return v_n * t_v + 0.5 * a_n * t_v * t_v + jerk * t_v * t_v * t_v / 6.0;  // eq. 17
}

MotionPrimitive settle_primitive(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                                 const Eigen::Vector3d& v_des, double t_v, double a_max,
                                 double j_max) {
  MotionPrimitive m;
  m.v0 = v_n;
  m.a0 = a_n;
  m.v_des = v_des;
  m.t_v = t_v;
  const Eigen::Vector3d r = v_des - v_n - 0.5 * a_n * t_v;
  const double rn = r.norm();
  // |a_e| solves s^2 + j t s - 2 j |r| = 0; this form has no cancellation for small |r|.
  double s = rn > 0 ? 4.0 * rn / (t_v + std::sqrt(t_v * t_v + 8.0 * rn / j_max)) : 0.0;
  if (s > a_max) {  // hold at a_max: s (t_v / 2 + t_hold + s / (2 j)) = |r|
    s = a_max;
    m.t_hold = std::max(0.0, rn / a_max - 0.5 * t_v - 0.5 * a_max / j_max);
  }
  const Eigen::Vector3d a_e = rn > 0 ? Eigen::Vector3d(r * (s / rn)) : Eigen::Vector3d::Zero();
  m.jerk = (a_e - a_n) / t_v;
  m.t_settle = s / j_max;
  if (s > 0) m.settle_jerk = -a_e * (j_max / s);
  return m;
}

double settle_violation(const MotionPrimitive& m, double a_max, double j_max) {
  const double va = (m.a0 + m.jerk * m.t_v).norm() / a_max - 1.0 - 1e-9;
  const double vj = m.jerk.norm() / j_max - 1.0;
  return std::max(va, vj);
}

double smallest_settle_t_v(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                           const Eigen::Vector3d& v_des, double a_max, double j_max,
                           double t_lo, double t_hi, bool* feasible) {
  auto viol = [&](double t) {
    return settle_violation(settle_primitive(v_n, a_n, v_des, t, a_max, j_max), a_max, j_max);
  };
  auto bisect = [](double lo, double hi, auto&& ok) {
    for (int k = 0; k < 30 && hi - lo > 1e-4 * hi; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (ok(mid)) hi = mid;
      else lo = mid;
    }
    return hi;
  };
  auto ok = [&](double t) { return viol(t) <= 1e-9; };
  if (ok(t_lo)) {
    if (feasible) *feasible = true;
    return t_lo;
  }
  double prev = t_lo, t = t_lo;
  while (t < t_hi) {
    prev = t;
    t = std::min(t * 1.4, t_hi);
    if (ok(t)) {
      if (feasible) *feasible = true;
      return bisect(prev, t, ok);
    }
  }
  // Infeasible (|a_n| > a_max): the fastest jerk-limited primitive.
  if (feasible) *feasible = false;
  auto jerk_ok = [&](double tt) {
    return settle_primitive(v_n, a_n, v_des, tt, a_max, j_max).jerk.norm() <= j_max * (1 + 1e-9);
  };
  if (jerk_ok(t_lo)) return t_lo;
  prev = t = t_lo;
  while (t < t_hi) {
    prev = t;
    t = std::min(t * 1.4, t_hi);
    if (jerk_ok(t)) return bisect(prev, t, jerk_ok);
  }
  return t_hi;
}

}  // namespace dynavoid::planner
