#include "dynavoid/sim/vehicle.hpp"

#include <algorithm>

#include "dynavoid/sim/frames.hpp"

namespace dynavoid::sim {

using Eigen::Vector3d;

SetpointEnu SetpointEnu::hold(const Vector3d& p, double yaw) {
  SetpointEnu s;
  s.position = p;
  s.velocity.setZero();
  s.acceleration.setZero();
  s.yaw = yaw;
  return s;
}

bool PositionController::update(double dt) {
  const double kp[3] = {p_.xy_p, p_.xy_p, p_.z_p};
  const double kv[3] = {p_.xy_vel_p, p_.xy_vel_p, p_.z_vel_p};
  const double ki[3] = {p_.xy_vel_i, p_.xy_vel_i, p_.z_vel_i};
  bool any = false;
  bool vel_ctrl[3];
  // Position loop (P) with velocity feed-forward.
  for (int i = 0; i < 3; ++i) {
    const double ff = std::isfinite(sp_.velocity[i]) ? sp_.velocity[i] : 0.0;
    if (std::isfinite(sp_.position[i])) {
      vel_sp_[i] = kp[i] * (sp_.position[i] - pos_[i]) + ff;
      vel_ctrl[i] = true;
    } else if (std::isfinite(sp_.velocity[i])) {
      vel_sp_[i] = sp_.velocity[i];
      vel_ctrl[i] = true;
    } else {
      vel_sp_[i] = vel_[i];
      vel_ctrl[i] = false;
    }
    any = any || vel_ctrl[i] || std::isfinite(sp_.acceleration[i]);
  }
  // Velocity limits (horizontal norm, up, down).
  const double vxy = std::hypot(vel_sp_.x(), vel_sp_.y());
  if (vxy > p_.vel_max_xy) vel_sp_.head<2>() *= p_.vel_max_xy / vxy;
  vel_sp_.z() = std::clamp(vel_sp_.z(), -p_.vel_max_down, p_.vel_max_up);
  // Velocity loop (PI) with acceleration feed-forward.
  Vector3d acc = Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(sp_.acceleration[i])) acc[i] = sp_.acceleration[i];
    if (vel_ctrl[i]) acc[i] += kv[i] * (vel_sp_[i] - vel_[i]) + vel_int_[i];
  }
  // Limits: vertical acc_max (and thrust >= 10% of g), horizontal acc_max and tilt.
  Vector3d lim = acc;
  lim.z() = std::clamp(lim.z(), std::max(-p_.acc_max, -0.9 * kGravity), p_.acc_max);
  const double tilt_cap = (kGravity + lim.z()) * std::tan(p_.tilt_max_deg * M_PI / 180.0);
  const double axy_max = std::min(p_.acc_max, tilt_cap);
  const double axy = std::hypot(lim.x(), lim.y());
  if (axy > axy_max) lim.head<2>() *= axy_max / axy;
  // Integrate the velocity error unless that axis is saturated (anti-windup).
  for (int i = 0; i < 3; ++i) {
    if (!vel_ctrl[i]) {
      vel_int_[i] = 0;
      continue;
    }
    const bool saturated = std::abs(lim[i] - acc[i]) > 1e-9;
    if (!saturated) vel_int_[i] += ki[i] * (vel_sp_[i] - vel_[i]) * dt;
    vel_int_[i] = std::clamp(vel_int_[i], -p_.acc_max, p_.acc_max);
  }
  acc_sp_ = lim;
  if (!any) acc_sp_.setZero();
  return any;
}

VehicleModel::VehicleModel(const ControllerParams& params, double dt, const Vector3d& p0, double yaw0)
    : p_(params), dt_(dt), ctrl_(params) {
  x_.p = p0;
  x_.yaw = yaw0;
  x_.q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw0, Vector3d::UnitZ()));
  sp_ = SetpointEnu::hold(p0, yaw0);
  const std::size_t n = static_cast<std::size_t>(std::lround(params.delay_s / dt));
  delay_line_.assign(n, Vector3d::Zero());
}

void VehicleModel::step() {
  Vector3d a_target;
  if (armed_) {
    ctrl_.set_state(x_.p, x_.v);
    ctrl_.set_setpoint(sp_);
    ctrl_.update(dt_);
    a_target = ctrl_.acceleration_setpoint();
  } else {
    a_target = Vector3d(0, 0, -kGravity);  // no thrust
  }
  // Controller delay t_ct.
  if (!delay_line_.empty()) {
    std::swap(delay_line_[delay_head_], a_target);  // a_target now = setpoint from n steps ago
    delay_head_ = (delay_head_ + 1) % delay_line_.size();
  }
  // First-order lag, jerk limited.
  const double tau = std::max(p_.attitude_tau_s, dt_);
  Vector3d jerk = (a_target - x_.a) / tau;
  const double jn = jerk.norm();
  if (jn > p_.jerk_max) jerk *= p_.jerk_max / jn;
  x_.a += jerk * dt_;
  x_.v += x_.a * dt_;
  x_.p += x_.v * dt_;
  if (x_.p.z() < 0) {  // the ground
    x_.p.z() = 0;
    x_.v.z() = std::max(0.0, x_.v.z());
    if (!armed_) x_.v.setZero(), x_.a.setZero();
  }
  // Yaw.
  double rate = 0;
  if (armed_) {
    const double ff = std::isfinite(sp_.yawspeed) ? sp_.yawspeed : 0.0;
    if (std::isfinite(sp_.yaw)) rate = p_.yaw_p * frames::wrap_pi(sp_.yaw - x_.yaw) + ff;
    else rate = ff;
  }
  const double rmax = p_.yaw_rate_max_deg * M_PI / 180.0;
  rate = std::clamp(rate, -rmax, rmax);
  x_.yaw = frames::wrap_pi(x_.yaw + rate * dt_);
  // Attitude from the thrust direction and yaw (PX4 bodyzToAttitude).
  Vector3d body_z = x_.a + Vector3d(0, 0, kGravity);
  if (body_z.norm() < 1e-6 || !armed_) body_z = Vector3d::UnitZ();
  body_z.normalize();
  const Vector3d y_c(-std::sin(x_.yaw), std::cos(x_.yaw), 0);
  Vector3d body_x = y_c.cross(body_z);
  if (body_x.norm() < 1e-6) body_x = Vector3d(std::cos(x_.yaw), std::sin(x_.yaw), 0);
  body_x.normalize();
  const Vector3d body_y = body_z.cross(body_x);
  Eigen::Matrix3d R;
  R.col(0) = body_x;
  R.col(1) = body_y;
  R.col(2) = body_z;
  const Eigen::Quaterniond q_new(R);
  const Eigen::AngleAxisd dq(x_.q.conjugate() * q_new);
  x_.omega = dq.axis() * (dq.angle() / dt_);
  if (dq.angle() > M_PI) x_.omega = dq.axis() * ((dq.angle() - 2 * M_PI) / dt_);
  x_.q = q_new.normalized();
}

}  // namespace dynavoid::sim
