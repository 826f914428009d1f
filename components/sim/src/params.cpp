#include "dynavoid/sim/params.hpp"

namespace dynavoid::sim {

using namespace runtime;

Validation SimParams::validate() const {
  const ControllerParams& c = controller;
  return first_invalid({
      require_range("physics_hz", physics_hz, 100, 2000),
      require_non_negative("oracle_keep_s", oracle_keep_s),
      require_non_negative("oracle_delay_s", oracle_delay_s),
      require_non_negative("oracle_velocity_scale", oracle_velocity_scale),
      require_positive("controller.xy_p", c.xy_p),
      require_positive("controller.z_p", c.z_p),
      require_positive("controller.xy_vel_p", c.xy_vel_p),
      require_non_negative("controller.xy_vel_i", c.xy_vel_i),
      require_positive("controller.z_vel_p", c.z_vel_p),
      require_non_negative("controller.z_vel_i", c.z_vel_i),
      require_positive("controller.vel_max_xy", c.vel_max_xy),
      require_positive("controller.vel_max_up", c.vel_max_up),
      require_positive("controller.vel_max_down", c.vel_max_down),
      require_range("controller.acc_max", c.acc_max, 0.1, 9.0),
      require_positive("controller.jerk_max", c.jerk_max),
      require_range("controller.tilt_max_deg", c.tilt_max_deg, 1, 89),
      require_range("controller.attitude_tau_s", c.attitude_tau_s, 0, 1),
      require_range("controller.delay_s", c.delay_s, 0, 1),
      require_positive("controller.yaw_p", c.yaw_p),
      require_positive("controller.yaw_rate_max_deg", c.yaw_rate_max_deg),
      require_positive("px4.com_of_loss_t", px4.com_of_loss_t),
      require_positive("px4.offboard_min_rate_hz", px4.offboard_min_rate_hz),
      require_range("px4.offboard_rate_window_s", px4.offboard_rate_window_s, 0.2, 5),
      require_range("px4.system_id", px4.system_id, 1, 255),
      require_range("px4.odometry_hz", px4.odometry_hz, 1, physics_hz),
      require_range("px4.local_position_hz", px4.local_position_hz, 1, physics_hz),
      require_range("px4.status_hz", px4.status_hz, 0.1, physics_hz),
      require_non_negative("odometry.position_noise", odometry.position_noise),
      require_non_negative("odometry.velocity_noise", odometry.velocity_noise),
      require_range("odometry.latency_s", odometry.latency_s, 0, 1),
      require_range("render.threads", render.threads, 1, 64),
      require_range("render.min_range", render.min_range, 0, 5),
      require_range("render.ground_color[0]", render.ground_color[0], 0, 255),
      require_range("render.ground_color[1]", render.ground_color[1], 0, 255),
      require_range("render.ground_color[2]", render.ground_color[2], 0, 255),
  });
}

void read(ParamReader& r, SimParams& p) {
  r.get("physics_hz", p.physics_hz);
  r.get("oracle_keep_s", p.oracle_keep_s);
  r.get("oracle_delay_s", p.oracle_delay_s);
  r.get("oracle_velocity_scale", p.oracle_velocity_scale);
  {
    ParamReader c = r.child("controller");
    ControllerParams& k = p.controller;
    c.get("xy_p", k.xy_p);
    c.get("z_p", k.z_p);
    c.get("xy_vel_p", k.xy_vel_p);
    c.get("xy_vel_i", k.xy_vel_i);
    c.get("z_vel_p", k.z_vel_p);
    c.get("z_vel_i", k.z_vel_i);
    c.get("vel_max_xy", k.vel_max_xy);
    c.get("vel_max_up", k.vel_max_up);
    c.get("vel_max_down", k.vel_max_down);
    c.get("acc_max", k.acc_max);
    c.get("jerk_max", k.jerk_max);
    c.get("tilt_max_deg", k.tilt_max_deg);
    c.get("attitude_tau_s", k.attitude_tau_s);
    c.get("delay_s", k.delay_s);
    c.get("yaw_p", k.yaw_p);
    c.get("yaw_rate_max_deg", k.yaw_rate_max_deg);
    c.finish();
  }
  {
    ParamReader x = r.child("px4");
    x.get("com_of_loss_t", p.px4.com_of_loss_t);
    x.get("offboard_min_rate_hz", p.px4.offboard_min_rate_hz);
    x.get("offboard_rate_window_s", p.px4.offboard_rate_window_s);
    x.get("system_id", p.px4.system_id);
    x.get("start_armed", p.px4.start_armed);
    x.get("odometry_hz", p.px4.odometry_hz);
    x.get("local_position_hz", p.px4.local_position_hz);
    x.get("status_hz", p.px4.status_hz);
    x.finish();
  }
  {
    ParamReader o = r.child("odometry");
    o.get("position_noise", p.odometry.position_noise);
    o.get("velocity_noise", p.odometry.velocity_noise);
    o.get("latency_s", p.odometry.latency_s);
    o.finish();
  }
  {
    ParamReader g = r.child("render");
    g.get("ground", p.render.ground);
    g.get("ground_color", p.render.ground_color);
    g.get("threads", p.render.threads);
    g.get("min_range", p.render.min_range);
    g.finish();
  }
  r.finish();
}

SimParams load_sim_params(const std::string& path) {
  ParamReader r = ParamReader::from_file(path);
  SimParams p;
  read(r, p);
  throw_if_invalid(p.validate(), path);
  return p;
}

}  // namespace dynavoid::sim
