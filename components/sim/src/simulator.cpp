#include "dynavoid/sim/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "dynavoid/sim/frames.hpp"

namespace dynavoid::sim {

using Eigen::Vector3d;

namespace {
Vector3d V(const Vec3& a) { return {a[0], a[1], a[2]}; }
Vector3d from_f(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<float, 3> to_f(const Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
const Scenario& checked(const Scenario& s) {
  runtime::throw_if_invalid(s.validate(), "scenario " + s.name);
  return s;
}
const SimParams& checked(const SimParams& p) {
  runtime::throw_if_invalid(p.validate(), "sim params");
  return p;
}
}  // namespace

std::uint64_t Simulator::period_us(double hz) { return static_cast<std::uint64_t>(std::llround(1e6 / hz)); }

Simulator::Simulator(const Scenario& scenario, const SimParams& params)
    : scenario_(checked(scenario)),
      params_(checked(params)),
      world_(scenario_),
      camera_(scenario_.camera, params_.render, scenario_.seed),
      T_body_camera_(camera_mount(scenario_.camera)),
      vehicle_(params_.controller, 1.0 / params_.physics_hz, V(scenario_.vehicle_start),
               scenario_.vehicle_yaw_deg * M_PI / 180),
      commander_(params_.px4),
      odom_rng_(mix64(scenario_.seed ^ 0x0D0Bu)) {
  dt_us_ = period_us(params_.physics_hz);
  end_us_ = static_cast<std::uint64_t>(std::llround(scenario_.duration_s * 1e6));
  odom_period_us_ = period_us(params_.px4.odometry_hz);
  lpos_period_us_ = period_us(params_.px4.local_position_hz);
  status_period_us_ = period_us(params_.px4.status_hz);
  // Every output on its own grid k * period, k >= 1 (the first step is at dt).
  next_odom_us_ = odom_period_us_;
  next_lpos_us_ = lpos_period_us_;
  next_status_us_ = status_period_us_;
  frame_index_ = 1;
  hold_p_ = V(scenario_.vehicle_start);
  hold_yaw_ = scenario_.vehicle_yaw_deg * M_PI / 180;
  vehicle_.set_armed(commander_.armed());
  in_contact_.assign(world_.obstacles().size(), 0);
  truth_.obstacles.resize(world_.obstacles().size());
  visible_.assign(world_.obstacles().size(), 0);
  oracle_.obstacles.reserve(world_.obstacles().size());
  min_clearance_ = world_.clearance(vehicle_.truth().p, scenario_.vehicle_radius);
}

void Simulator::on_trajectory_setpoint(const px4::TrajectorySetpoint& sp) {
  last_sp_ = sp;
  commander_.on_trajectory_setpoint(now_us_);
}

void Simulator::on_offboard_control_mode(const px4::OffboardControlMode& m) {
  commander_.on_offboard_control_mode(m, now_us_);
}

std::optional<px4::VehicleCommandAck> Simulator::on_vehicle_command(const px4::VehicleCommand& c) {
  auto ack = commander_.on_vehicle_command(c, now_us_);
  vehicle_.set_armed(commander_.armed());
  return ack;
}

SetpointEnu Simulator::offboard_setpoint() const {
  const SetpointEnu hold = SetpointEnu::hold(hold_p_, hold_yaw_);
  if (!last_sp_) return hold;
  const px4::OffboardControlMode& m = commander_.last_control_mode();
  const bool use_p = m.position, use_v = use_p || m.velocity, use_a = use_v || m.acceleration;
  if (!use_a) return hold;  // attitude / rate / actuator offboard is not simulated
  SetpointEnu s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.position = use_p ? frames::ned_to_enu(from_f(last_sp_->position)) : Vector3d::Constant(nan);
  s.velocity = use_v ? frames::ned_to_enu(from_f(last_sp_->velocity)) : Vector3d::Constant(nan);
  s.acceleration = frames::ned_to_enu(from_f(last_sp_->acceleration));
  s.yaw = std::isfinite(last_sp_->yaw) ? frames::yaw_ned_to_enu(last_sp_->yaw) : nan;
  s.yawspeed = std::isfinite(last_sp_->yawspeed) ? -static_cast<double>(last_sp_->yawspeed) : nan;
  // A setpoint with nothing finite in it controls nothing: hold instead.
  if (!s.position.array().isFinite().any() && !s.velocity.array().isFinite().any() &&
      !s.acceleration.array().isFinite().any())
    return hold;
  return s;
}

Pose Simulator::camera_pose() const {
  Pose T_wb = Pose::Identity();
  T_wb.linear() = vehicle_.truth().q.toRotationMatrix();
  T_wb.translation() = vehicle_.truth().p;
  return T_wb * T_body_camera_;
}

VehicleState Simulator::true_state() const {
  VehicleState s;
  const VehicleTruth& x = vehicle_.truth();
  s.stamp = now();
  s.p = x.p;
  s.v = x.v;
  s.a = x.a;
  s.q = x.q;
  s.omega = x.omega;
  return s;
}

StepOutputs Simulator::step() {
  StepOutputs out;
  // Commander: failsafe, and re-capture the hold point on every mode change.
  const bool armed_before = commander_.armed();
  commander_.update(now_us_);
  if (commander_.nav_state_changes() != seen_nav_changes_) {
    seen_nav_changes_ = commander_.nav_state_changes();
    if (!commander_.offboard()) {
      hold_p_ = vehicle_.truth().p;
      hold_yaw_ = vehicle_.truth().yaw;
    }
    out.status = commander_.status(now_us_);
  }
  vehicle_.set_armed(commander_.armed());
  vehicle_.set_setpoint(commander_.offboard() ? offboard_setpoint()
                                              : SetpointEnu::hold(hold_p_, hold_yaw_));
  vehicle_.step();
  now_us_ += dt_us_;
  world_.update(now());

  // Collisions: one event per contact episode per obstacle.
  const Vector3d& p = vehicle_.truth().p;
  const double r = scenario_.vehicle_radius;
  const auto& obs = world_.obstacles();
  const auto& parts = world_.parts();
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const Vector3d q = p.cwiseMax(obs[i].aabb_min).cwiseMin(obs[i].aabb_max);
    double d = kNoHit;
    if ((p - q).norm() < r + 1e-9)
      for (std::uint32_t k = obs[i].part_begin; k < obs[i].part_end; ++k)
        d = std::min(d, signed_distance(parts[k], p) - r);
    min_clearance_ = std::min(min_clearance_, d);
    const bool contact = d < 0;
    if (contact && !in_contact_[i]) collisions_.push_back({now(), obs[i].id, d});
    if (contact && in_contact_[i])
      for (auto it = collisions_.rbegin(); it != collisions_.rend(); ++it)
        if (it->obstacle_id == obs[i].id) {
          it->penetration = std::min(it->penetration, d);
          break;
        }
    in_contact_[i] = contact;
  }
  {
    const double c = world_.clearance(p, r);
    min_clearance_ = std::min(min_clearance_, c);
  }
  // The ground (z = 0) is an obstacle too, id 0: a vehicle that has been airborne and
  // brings its sphere down to the ground has crashed, once per contact episode.
  {
    const double d = p.z() - r;
    if (d >= 0) airborne_ = true;
    const bool contact = airborne_ && d < 0;
    if (contact && !ground_contact_) collisions_.push_back({now(), 0, d});
    if (contact && ground_contact_)
      for (auto it = collisions_.rbegin(); it != collisions_.rend(); ++it)
        if (it->obstacle_id == 0) {
          it->penetration = std::min(it->penetration, d);
          break;
        }
    if (contact) min_clearance_ = std::min(min_clearance_, d);
    ground_contact_ = contact;
  }

  // Outputs due at the new time.
  const auto frame_due = [&] {
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(frame_index_) * 1e6 /
                                                   scenario_.camera.fps));
  };
  if (now_us_ >= frame_due()) {
    while (frame_due() <= now_us_) ++frame_index_;
    emit_frame();
    out.frame = true;
  }
  if (now_us_ >= next_odom_us_) {
    next_odom_us_ += odom_period_us_;
    odom_queue_.push_back(make_odometry());  // sampled now, published after latency_s
  }
  while (!odom_queue_.empty() && odom_queue_.front().timestamp <= now_us_) {
    out.odometry = odom_queue_.front();
    odom_queue_.pop_front();
  }
  if (now_us_ >= next_lpos_us_) {
    next_lpos_us_ += lpos_period_us_;
    out.local_position = make_local_position();
  }
  if (now_us_ >= next_status_us_ || commander_.armed() != armed_before) {
    if (now_us_ >= next_status_us_) next_status_us_ += status_period_us_;
    out.status = commander_.status(now_us_);
  }
  if (out.status) out.status->timestamp = now_us_;
  return out;
}

px4::VehicleOdometry Simulator::make_odometry() {
  const VehicleTruth& x = vehicle_.truth();
  const OdometryParams& n = params_.odometry;
  Vector3d pos = x.p, vel = x.v;
  if (n.position_noise > 0)
    pos += n.position_noise * Vector3d(odom_rng_.gaussian(), odom_rng_.gaussian(), odom_rng_.gaussian());
  if (n.velocity_noise > 0)
    vel += n.velocity_noise * Vector3d(odom_rng_.gaussian(), odom_rng_.gaussian(), odom_rng_.gaussian());
  px4::VehicleOdometry o;
  o.timestamp_sample = now_us_;
  o.timestamp = now_us_ + static_cast<std::uint64_t>(std::llround(n.latency_s * 1e6));
  o.position = to_f(frames::enu_to_ned(pos));
  const Eigen::Quaterniond q = frames::q_enu_flu_to_ned_frd(x.q);
  o.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  o.velocity = to_f(frames::enu_to_ned(vel));
  o.angular_velocity = to_f(frames::flu_to_frd(x.omega));
  const float pv = static_cast<float>(std::max(n.position_noise * n.position_noise, 1e-6));
  const float vv = static_cast<float>(std::max(n.velocity_noise * n.velocity_noise, 1e-6));
  o.position_variance = {pv, pv, pv};
  o.velocity_variance = {vv, vv, vv};
  o.orientation_variance = {1e-6f, 1e-6f, 1e-6f};
  return o;
}

px4::VehicleLocalPosition Simulator::make_local_position() const {
  const VehicleTruth& x = vehicle_.truth();
  px4::VehicleLocalPosition l;
  l.timestamp = now_us_;
  l.timestamp_sample = now_us_;
  const Vector3d p = frames::enu_to_ned(x.p), v = frames::enu_to_ned(x.v), a = frames::enu_to_ned(x.a);
  l.x = static_cast<float>(p.x()), l.y = static_cast<float>(p.y()), l.z = static_cast<float>(p.z());
  l.vx = static_cast<float>(v.x()), l.vy = static_cast<float>(v.y()), l.vz = static_cast<float>(v.z());
  l.z_deriv = l.vz;
  l.ax = static_cast<float>(a.x()), l.ay = static_cast<float>(a.y()), l.az = static_cast<float>(a.z());
  l.heading = static_cast<float>(frames::yaw_enu_to_ned(x.yaw));
  l.dist_bottom = static_cast<float>(std::max(0.0, x.p.z()));
  l.eph = static_cast<float>(std::max(params_.odometry.position_noise, 0.01));
  l.epv = l.eph;
  l.evh = static_cast<float>(std::max(params_.odometry.velocity_noise, 0.01));
  l.evv = l.evh;
  return l;
}

void Simulator::emit_frame() {
  const Pose T_wc = camera_pose();
  if (render_enabled_) {
    render_stats_ = camera_.render(world_, T_wc, now(), frame_, visible_);
  } else {
    std::fill(visible_.begin(), visible_.end(), 0u);
  }
  truth_.stamp = now();
  truth_.stamp_us = now_us_;
  truth_.vehicle = true_state();
  truth_.T_world_camera = T_wc;
  truth_.collisions = static_cast<std::uint32_t>(collisions_.size());
  truth_.min_clearance = min_clearance_;
  const auto& obs = world_.obstacles();
  oracle_.stamp = now();
  oracle_.obstacles.clear();
  for (std::size_t i = 0; i < obs.size(); ++i) {
    ObstacleTruth& t = truth_.obstacles[i];
    const ObstacleState& o = obs[i];
    t.id = o.id;
    t.shape = o.shape;
    t.dynamic = o.dynamic;
    t.centroid = o.center;
    t.velocity = o.velocity;
    t.yaw = o.yaw;
    t.aabb_min = o.aabb_min;
    t.aabb_max = o.aabb_max;
    t.in_fov = camera_.in_frustum(T_wc, o.aabb_min, o.aabb_max);
    t.visible_pixels = visible_[i];
    t.visible = t.in_fov && (render_enabled_ ? visible_[i] > 0 : true);
    if (t.in_fov) {
      Obstacle ob;
      ob.id = o.id;
      ob.cls = o.dynamic ? ObstacleClass::kDynamic : ObstacleClass::kStatic;
      ob.position = o.center;
      ob.velocity = o.dynamic ? Vector3d(params_.oracle_velocity_scale * o.velocity) : Vector3d::Zero();
      ob.aabb_min = o.aabb_min;
      ob.aabb_max = o.aabb_max;
      ob.track_point = o.center;
      ob.point_count = visible_[i];
      const auto known = oracle_tracks_.find(o.id);
      const TimeS first = known == oracle_tracks_.end() ? now() : known->second.first_seen;
      oracle_tracks_[o.id] = {ob, now(), first};
    }
  }
  for (auto it = oracle_tracks_.begin(); it != oracle_tracks_.end();) {
    if (now() - it->second.last_seen > params_.oracle_keep_s + 1e-9) {
      it = oracle_tracks_.erase(it);
    } else {
      if (it->second.last_seen - it->second.first_seen + 1e-9 >= params_.oracle_delay_s)
        oracle_.obstacles.push_back(it->second.last);
      ++it;
    }
  }
  std::sort(oracle_.obstacles.begin(), oracle_.obstacles.end(),
            [](const Obstacle& a, const Obstacle& b) { return a.id < b.id; });
}

}  // namespace dynavoid::sim
