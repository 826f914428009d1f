// Closed-form kinematics used by the planner: latency compensation (eq. 9, 10), the
// lag estimate of the time to reach v_des (eq. 16) and the displacements during it
// (eq. 17, 18), and the constraint algebra of the primitive (eq. 20).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynavoid/common/types.hpp"

namespace dynavoid::planner {

/// Eq. 9: p̂_n = p_n + tau v_n + 1/2 tau^2 a_n with tau = t_pl + t_ct + t_pm.
Eigen::Vector3d compensate_position(const Eigen::Vector3d& p_n, const Eigen::Vector3d& v_n,
                                    const Eigen::Vector3d& a_n, double tau);

/// Eq. 10: p̂^m_2 = p^m_2 + tau_obs v̂^m_2 with tau_obs = t_pl + t_ct + t_pm + t_dp.
Eigen::Vector3d predict_obstacle(const Eigen::Vector3d& p_obs, const Eigen::Vector3d& v_obs,
                                 double tau_obs);

/// Jerk that meets v_n + a_n t + 1/2 J t^2 = v_des (the equality constraint of eq. 20):
/// J(t) = 2 (v_des - v_n - a_n t) / t^2.
Eigen::Vector3d jerk_for(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                         const Eigen::Vector3d& v_des, double t_v);

/// Eq. 16: the smallest t_v > 0 with ||2 (v_des - v_n - a_n t_v) / t_v^2||_inf = j_max,
/// solved per axis as quadratics (closed form). Returns 0 when v_des = v_n and a_n = 0.
double lag_time_eq16(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                     const Eigen::Vector3d& v_des, double j_max);

/// The a_max part of eq. 20 in closed form: smallest t with
/// ||a_n + J(t) t||_2 = ||2 (v_des - v_n) / t - a_n||_2 <= a_max. Returns 0 when any
/// t > 0 is feasible, +inf when none is (|a_n| > a_max and no crossing).
double min_t_for_accel(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                       const Eigen::Vector3d& v_des, double a_max);

/// Smallest t_v >= t_lo meeting both inequality constraints of eq. 20
/// (||a_{n+1}||_2 <= a_max, ||J||_2 <= j_max): the a_max bound in closed form, then the
/// first t (geometric scan + bisection) where the jerk bound holds. This is the
/// primitive solver's fallback and the planner's lag estimate. `feasible` is set false
/// when no t in [t_lo, t_hi] meets the constraints; then the smallest t with
/// ||J||_2 <= j_max is returned (ramp a_n down as fast as the jerk limit allows).
double smallest_feasible_t_v(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                             const Eigen::Vector3d& v_des, double a_max, double j_max,
                             double t_lo, double t_hi, bool* feasible = nullptr);

/// Eq. 17: d_uav = v_n t_v + 1/2 a_n t_v^2 + 1/6 J_n t_v^3.
Eigen::Vector3d displacement_eq17(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                                  const Eigen::Vector3d& jerk, double t_v);

/// Eq. 18: d_obs = v̂^m_2 t_v.
inline Eigen::Vector3d displacement_eq18(const Eigen::Vector3d& v_obs, double t_v) {
  return v_obs * t_v;
}

/// The settle-segment primitive (solver.settle_segment, an extension of eq. 20): a
/// constant-jerk phase of t_v that ends at a_{n+1} = a_e, then a settle segment that
/// ramps a_e to zero at j_max (t_settle = |a_e| / j_max), ending exactly at v_des with
/// zero acceleration. The equality of eq. 20 becomes
///   v_n + (a_n + a_e) t_v / 2 + a_e |a_e| / (2 j_max) = v_des,
/// so a_e is parallel to r = v_des - v_n - a_n t_v / 2 with
///   |a_e| = 4 |r| / (t_v + sqrt(t_v^2 + 8 |r| / j_max)),
/// and J_n = (a_e - a_n) / t_v. When that |a_e| exceeds a_max, a_e = a_max r/|r| and
/// a hold at a_e of t_hold = |r| / a_max - t_v / 2 - a_max / (2 j_max) > 0 makes up
/// the rest (the jerk / constant acceleration / jerk profile of a time-optimal
/// velocity change), so |a_{n+1}| <= a_max always holds and only |J_n| <= j_max
/// depends on t_v. Returns the primitive from p0 = 0 at t0 = 0 (t_v > 0).
MotionPrimitive settle_primitive(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                                 const Eigen::Vector3d& v_des, double t_v, double a_max,
                                 double j_max);

/// Violation of the paper's inequalities by a settle primitive:
/// max(|a_{n+1}| / a_max, |J_n| / j_max) - 1 (<= 0: feasible).
double settle_violation(const MotionPrimitive& m, double a_max, double j_max);

/// Smallest t_v in [t_lo, t_hi] whose settle primitive meets |a_{n+1}| <= a_max and
/// |J_n| <= j_max (geometric scan, then bisection). `feasible` is set false when none
/// does; then the smallest t_v with |J_n| <= j_max is returned (or t_hi).
double smallest_settle_t_v(const Eigen::Vector3d& v_n, const Eigen::Vector3d& a_n,
                           const Eigen::Vector3d& v_des, double a_max, double j_max,
                           double t_lo, double t_hi, bool* feasible = nullptr);

}  // namespace dynavoid::planner
