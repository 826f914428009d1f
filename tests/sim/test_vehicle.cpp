// PositionController by hand, and the vehicle reaching / holding a position setpoint
// and following a velocity setpoint through the PX4 interface.
#include <cmath>

#include <gtest/gtest.h>

#include "dynavoid/sim/frames.hpp"
#include "dynavoid/sim/simulator.hpp"

using namespace dynavoid::sim;
using Eigen::Vector3d;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fixture helper: a sim in offboard, driving it with a heartbeat at 20 Hz.
struct OffboardSim {
  Simulator sim;
  explicit OffboardSim(const SimParams& p = SimParams{})
      : sim(load_scenario_from_string("name: v\nduration_s: 100\nvehicle: {start: [0, 0, 1.2]}\n"), p) {}
  void heartbeat(bool position, bool velocity) {
    px4::OffboardControlMode m;
    m.timestamp = sim.now_us();
    m.position = position;
    m.velocity = velocity;
    sim.on_offboard_control_mode(m);
  }
  // Runs for `seconds`, re-sending the setpoint and heartbeat every 50 ms.
  void run(double seconds, const px4::TrajectorySetpoint& sp, bool pos, bool vel,
           double* max_acc = nullptr, double* max_tilt = nullptr) {
    const double end = sim.now() + seconds;
    while (sim.now() < end) {
      if (sim.now_us() % 50000 == 0) {
        heartbeat(pos, vel);
        sim.on_trajectory_setpoint(sp);
      }
      sim.step();
      if (max_acc) *max_acc = std::max(*max_acc, sim.vehicle().a.head<2>().norm());
      if (max_tilt) {
        const Vector3d z = sim.vehicle().q * Vector3d::UnitZ();
        *max_tilt = std::max(*max_tilt, std::acos(std::clamp(z.z(), -1.0, 1.0)));
      }
    }
  }
  bool enter_offboard(const px4::TrajectorySetpoint& sp, bool pos, bool vel) {
    run(0.6, sp, pos, vel);
    px4::VehicleCommand c;
    c.command = px4::VehicleCommand::VEHICLE_CMD_DO_SET_MODE;
    c.param1 = 1;
    c.param2 = 6;
    c.target_system = 1;
    const auto ack = sim.on_vehicle_command(c);
    return ack && ack->result == px4::VehicleCommandAck::VEHICLE_CMD_RESULT_ACCEPTED;
  }
};

px4::TrajectorySetpoint position_sp_ned(const Vector3d& enu, double yaw_enu) {
  px4::TrajectorySetpoint sp;
  const Vector3d n = frames::enu_to_ned(enu);
  sp.position = {float(n.x()), float(n.y()), float(n.z())};
  sp.yaw = float(frames::yaw_enu_to_ned(yaw_enu));
  return sp;
}
}  // namespace

TEST(SimVehicle, CascadeGainsByHand) {
  // GIVEN the PX4 default gains, 1 m x error, 0.5 m z error, at rest
  PositionController c{ControllerParams{}};
  c.set_state({0, 0, 0}, {0, 0, 0});
  SetpointEnu sp;
  sp.position = {1, 0, 0.5};
  c.set_setpoint(sp);
  ASSERT_TRUE(c.update(0.002));
  // THEN v_sp = (0.95, 0, 0.5) and a_sp = (1.8 * 0.95, 0, 4.0 * 0.5) = (1.71, 0, 2.0)
  EXPECT_NEAR(c.velocity_setpoint().x(), 0.95, 1e-12);
  EXPECT_NEAR(c.velocity_setpoint().z(), 0.5, 1e-12);
  EXPECT_NEAR(c.acceleration_setpoint().x(), 1.71, 1e-12);
  EXPECT_NEAR(c.acceleration_setpoint().z(), 2.0, 1e-12);
  // WHEN the error is 100 m: v_sp is limited to 12 m/s and a_sp to 6 m/s^2
  sp.position = {100, 0, 0};
  c.set_setpoint(sp);
  c.reset_integral();
  c.update(0.002);
  EXPECT_NEAR(c.velocity_setpoint().x(), 12.0, 1e-12);
  EXPECT_NEAR(c.acceleration_setpoint().x(), 6.0, 1e-12);
  // AND velocity-only with acceleration feed-forward adds the feed-forward
  SetpointEnu v;
  v.velocity = {1, kNaN, kNaN};
  v.acceleration = {0.5, 0, 0};
  c.set_setpoint(v);
  c.reset_integral();
  c.update(0.002);
  EXPECT_NEAR(c.acceleration_setpoint().x(), 0.5 + 1.8 * 1.0, 1e-12);
  // AND with nothing controlled it reports false (hover)
  c.set_setpoint(SetpointEnu{});
  EXPECT_FALSE(c.update(0.002));
  EXPECT_TRUE(c.acceleration_setpoint().isZero());
}

TEST(SimVehicle, ReachesAndHoldsAPositionSetpoint) {
  OffboardSim f;
  const auto sp = position_sp_ned({3, 2, 2}, M_PI / 2);
  ASSERT_TRUE(f.enter_offboard(sp, true, false));
  double max_acc = 0, max_tilt = 0;
  f.run(10.0, sp, true, false, &max_acc, &max_tilt);
  EXPECT_LT((f.sim.vehicle().p - Vector3d(3, 2, 2)).norm(), 0.05);
  EXPECT_LT(f.sim.vehicle().v.norm(), 0.05);
  EXPECT_NEAR(f.sim.vehicle().yaw, M_PI / 2, 0.01);
  EXPECT_LE(max_acc, 6.0 + 1e-6);
  EXPECT_LE(max_tilt, 35.0 * M_PI / 180 + 1e-3);
  // Holds it: another 5 s, still there.
  f.run(5.0, sp, true, false);
  EXPECT_LT((f.sim.vehicle().p - Vector3d(3, 2, 2)).norm(), 0.02);
}

TEST(SimVehicle, FollowsAVelocitySetpoint) {
  OffboardSim f;
  px4::TrajectorySetpoint sp;
  sp.velocity = {0.0f, 1.5f, 0.0f};  // NED: 1.5 m/s east
  ASSERT_TRUE(f.enter_offboard(sp, false, true));
  f.run(4.0, sp, false, true);
  // PX4's velocity integrator (MPC_XY_VEL_I_ACC 0.4) winds up during the step and
  // bleeds off with a ~4 s time constant: within 8 % after 4 s, 1 % after 20 s.
  EXPECT_NEAR(f.sim.vehicle().v.x(), 1.5, 0.12);
  f.run(16.0, sp, false, true);
  EXPECT_NEAR(f.sim.vehicle().v.x(), 1.5, 0.015);
  EXPECT_NEAR(f.sim.vehicle().v.y(), 0.0, 0.02);
  EXPECT_NEAR(f.sim.vehicle().v.z(), 0.0, 0.02);
  EXPECT_NEAR(f.sim.vehicle().p.z(), 1.2, 0.05);
  // The published odometry says the same in NED.
  const double x0 = f.sim.vehicle().p.x();
  f.run(2.0, sp, false, true);
  EXPECT_NEAR(f.sim.vehicle().p.x() - x0, 3.0, 0.05);
}

TEST(SimVehicle, ControllerDelayDelaysTheResponse) {
  // GIVEN a 0.1 s delay, the acceleration stays ~0 for 0.1 s after a velocity step.
  SimParams p;
  p.controller.delay_s = 0.1;
  OffboardSim f(p);
  px4::TrajectorySetpoint hold;
  hold.velocity = {0, 0, 0};
  ASSERT_TRUE(f.enter_offboard(hold, false, true));
  px4::TrajectorySetpoint sp;
  sp.velocity = {0.0f, 1.0f, 0.0f};
  f.run(0.09, sp, false, true);
  EXPECT_LT(std::abs(f.sim.vehicle().a.x()), 1e-6);
  f.run(0.05, sp, false, true);
  EXPECT_GT(f.sim.vehicle().a.x(), 0.1);
}

TEST(SimVehicle, OutputsAtTheirRatesWithMicrosecondStamps) {
  OffboardSim f;
  int frames = 0, odom = 0, lpos = 0, status = 0;
  std::uint64_t last_odom = 0;
  while (f.sim.now() < 1.0 - 1e-9) {
    const StepOutputs o = f.sim.step();
    frames += o.frame;
    if (o.odometry) {
      ++odom;
      EXPECT_EQ(o.odometry->timestamp_sample % 10000, 0u);
      EXPECT_EQ(o.odometry->timestamp, f.sim.now_us());
      last_odom = o.odometry->timestamp_sample;
      // Hovering at ENU z = 1.2 is NED z = -1.2.
      EXPECT_NEAR(o.odometry->position[2], -1.2f, 1e-5);
    }
    lpos += o.local_position.has_value();
    status += o.status.has_value();
  }
  EXPECT_EQ(frames, 30);
  EXPECT_EQ(odom, 100);
  EXPECT_EQ(lpos, 50);
  EXPECT_EQ(status, 5);
  EXPECT_EQ(last_odom, 1000000u);
}

TEST(SimVehicle, OdometryLatencyDelaysPublication) {
  SimParams p;
  p.odometry.latency_s = 0.03;
  OffboardSim f(p);
  while (f.sim.now() < 0.5) {
    const StepOutputs o = f.sim.step();
    if (o.odometry) {
      EXPECT_EQ(o.odometry->timestamp - o.odometry->timestamp_sample, 30000u);
    }
  }
}
