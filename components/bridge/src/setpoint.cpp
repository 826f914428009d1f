#include "dynavoid/bridge/setpoint.hpp"

#include <algorithm>
#include <cmath>

#include "dynavoid/bridge/frames.hpp"
#include "dynavoid/bridge/px4_time.hpp"

namespace dynavoid::bridge {

namespace {
constexpr double kMaxYawDt = 0.2;  // s: a longer gap between updates does not turn faster
}

void SetpointGenerator::reset(double yaw_enu, TimeS now) {
  yaw_ = std::isfinite(yaw_enu) ? frames::wrap_pi(yaw_enu) : 0.0;
  yaw_initial_ = yaw_;
  last_t_ = now;
  has_time_ = true;
  brake_duration_ = 0;
}

double SetpointGenerator::hold_target() const {
  if (params_.yaw_mode == YawMode::kFixed)
    return std::isfinite(params_.yaw_fixed) ? params_.yaw_fixed : yaw_initial_;
  return yaw_;
}

void SetpointGenerator::step_yaw(double target_enu, TimeS now) {
  double dt = has_time_ ? now - last_t_ : 0.0;
  dt = std::clamp(dt, 0.0, kMaxYawDt);
  last_t_ = now;
  has_time_ = true;
  const double max_step = params_.max_yaw_rate * dt;
  const double err = frames::wrap_pi(target_enu - yaw_);
  const double step = std::clamp(err, -max_step, max_step);
  yaw_ = frames::wrap_pi(yaw_ + step);
  sp_.yaw = static_cast<float>(frames::yaw_enu_to_ned(yaw_));
  // Yaw rate about ENU +z (up) is minus the rate about NED +z (down).
  sp_.yawspeed = dt > 0 ? static_cast<float>(-step / dt) : 0.0f;
}

const Px4TrajectorySetpoint& SetpointGenerator::track(const MotionPrimitive& m, TimeS now,
                                                      double offset_s) {
  const KinematicState s = sample(m, now + params_.t_ct);  // eq. 20 at now + t_ct (eq. 9)
  sp_.timestamp = time_to_px4_us(now, offset_s);
  sp_.position = frames::to_array(frames::enu_to_ned(s.p));
  sp_.velocity = frames::to_array(frames::enu_to_ned(s.v));
  sp_.acceleration = frames::to_array(frames::enu_to_ned(s.a));
  sp_.jerk = frames::to_array(frames::enu_to_ned(s.j));
  double target = hold_target();
  if (params_.yaw_mode == YawMode::kVelocity) {
    if (std::isfinite(m.yaw))
      target = m.yaw;
    else if (std::hypot(s.v.x(), s.v.y()) > params_.yaw_velocity_threshold)
      target = std::atan2(s.v.y(), s.v.x());
  }
  step_yaw(target, now);
  return sp_;
}

const Px4TrajectorySetpoint& SetpointGenerator::hold(const Eigen::Vector3d& p_enu, TimeS now,
                                                     double offset_s) {
  sp_.timestamp = time_to_px4_us(now, offset_s);
  sp_.position = frames::to_array(frames::enu_to_ned(p_enu));
  sp_.velocity = {0.0f, 0.0f, 0.0f};
  sp_.acceleration = {kNaNf, kNaNf, kNaNf};
  sp_.jerk = {kNaNf, kNaNf, kNaNf};
  step_yaw(hold_target(), now);
  return sp_;
}

void SetpointGenerator::start_brake(const Eigen::Vector3d& v_enu, TimeS now) {
  brake_v0_ = v_enu.allFinite() ? v_enu : Eigen::Vector3d::Zero();
  brake_t0_ = now;
  brake_duration_ = brake_v0_.norm() / params_.a_max;
}

const Px4TrajectorySetpoint& SetpointGenerator::brake(TimeS now, double offset_s) {
  sp_.timestamp = time_to_px4_us(now, offset_s);
  sp_.position = {kNaNf, kNaNf, kNaNf};
  sp_.jerk = {kNaNf, kNaNf, kNaNf};
  const double t = now - brake_t0_;
  if (brake_duration_ > 0 && t < brake_duration_) {
    const double tc = std::max(t, 0.0);
    const Eigen::Vector3d v = brake_v0_ * (1.0 - tc / brake_duration_);
    const Eigen::Vector3d a = -brake_v0_ / brake_duration_;  // |a| = a_max
    sp_.velocity = frames::to_array(frames::enu_to_ned(v));
    sp_.acceleration = frames::to_array(frames::enu_to_ned(a));
  } else {
    sp_.velocity = {0.0f, 0.0f, 0.0f};
    sp_.acceleration = {0.0f, 0.0f, 0.0f};
  }
  step_yaw(hold_target(), now);
  return sp_;
}

}  // namespace dynavoid::bridge
