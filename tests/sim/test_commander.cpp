// PX4 offboard rules: no offboard without the heartbeat stream, accepted after it,
// failsafe hold after the stream stops for COM_OF_LOSS_T; arming; targets.
#include <gtest/gtest.h>

#include "dynavoid/sim/simulator.hpp"

using namespace dynavoid::sim;
using Ack = px4::VehicleCommandAck;
using Status = px4::VehicleStatus;

namespace {
px4::VehicleCommand set_offboard() {
  px4::VehicleCommand c;
  c.command = px4::VehicleCommand::VEHICLE_CMD_DO_SET_MODE;
  c.param1 = 1;
  c.param2 = 6;
  c.target_system = 1;
  c.source_system = 255;
  c.source_component = 190;
  return c;
}
px4::VehicleCommand arm(float p1, float p2 = 0) {
  px4::VehicleCommand c;
  c.command = px4::VehicleCommand::VEHICLE_CMD_COMPONENT_ARM_DISARM;
  c.param1 = p1;
  c.param2 = p2;
  c.target_system = 1;
  return c;
}
constexpr std::uint64_t ms = 1000;
}  // namespace

TEST(SimCommander, NoOffboardWithoutTheHeartbeatStream) {
  Commander c{Px4Params{}};
  const auto ack = c.on_vehicle_command(set_offboard(), 5000 * ms);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->result, Ack::VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED);
  EXPECT_EQ(ack->command, 176u);
  EXPECT_EQ(ack->target_system, 255);
  EXPECT_EQ(ack->target_component, 190);
  EXPECT_EQ(c.nav_state(), Status::NAVIGATION_STATE_AUTO_LOITER);
  // Two messages in the last second is 2 Hz, not above 2 Hz: still rejected.
  c.on_offboard_control_mode({}, 5100 * ms);
  c.on_offboard_control_mode({}, 5600 * ms);
  EXPECT_EQ(c.on_vehicle_command(set_offboard(), 5700 * ms)->result,
            Ack::VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED);
  // A stream that stopped long ago does not count either.
  for (int i = 0; i < 10; ++i) c.on_offboard_control_mode({}, (6000 + 100 * i) * ms);
  EXPECT_EQ(c.on_vehicle_command(set_offboard(), 9000 * ms)->result,
            Ack::VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED);
}

TEST(SimCommander, AcceptedAfterTheStreamAndFailsafeHoldAfterLoss) {
  Commander c{Px4Params{}};
  for (int i = 0; i <= 10; ++i) c.on_offboard_control_mode({}, i * 100 * ms);  // 10 Hz
  const auto ack = c.on_vehicle_command(set_offboard(), 1000 * ms);
  EXPECT_EQ(ack->result, Ack::VEHICLE_CMD_RESULT_ACCEPTED);
  EXPECT_TRUE(c.offboard());
  EXPECT_EQ(c.status(1000 * ms).nav_state, Status::NAVIGATION_STATE_OFFBOARD);
  // The stream stops at t = 1.0 s: still offboard at 1.99 s, hold after 2.0 s.
  EXPECT_FALSE(c.update(1990 * ms));
  EXPECT_TRUE(c.offboard());
  EXPECT_TRUE(c.update(2010 * ms));
  EXPECT_FALSE(c.offboard());
  EXPECT_EQ(c.nav_state(), Status::NAVIGATION_STATE_AUTO_LOITER);
  EXPECT_TRUE(c.failsafe());
}

TEST(SimCommander, ArmingRulesAndTargets) {
  Px4Params p;
  p.start_armed = false;
  Commander c{p};
  EXPECT_FALSE(c.armed());
  EXPECT_EQ(c.on_vehicle_command(arm(1), 100)->result, Ack::VEHICLE_CMD_RESULT_ACCEPTED);
  EXPECT_TRUE(c.armed());
  EXPECT_EQ(c.status(200).arming_state, Status::ARMING_STATE_ARMED);
  // In the air a disarm is denied unless forced (param2 21196).
  EXPECT_EQ(c.on_vehicle_command(arm(0), 300)->result, Ack::VEHICLE_CMD_RESULT_DENIED);
  EXPECT_TRUE(c.armed());
  EXPECT_EQ(c.on_vehicle_command(arm(0, 21196), 400)->result, Ack::VEHICLE_CMD_RESULT_ACCEPTED);
  EXPECT_FALSE(c.armed());
  // Another system's command gets no answer; an unknown command is UNSUPPORTED.
  auto other = arm(1);
  other.target_system = 7;
  EXPECT_FALSE(c.on_vehicle_command(other, 500).has_value());
  px4::VehicleCommand takeoff;
  takeoff.command = 22;
  EXPECT_EQ(c.on_vehicle_command(takeoff, 600)->result, Ack::VEHICLE_CMD_RESULT_UNSUPPORTED);
}

TEST(SimCommander, SimulatorHoldsPositionAfterTheStreamStops) {
  // GIVEN the vehicle flying east at 1 m/s in offboard
  Simulator sim(load_scenario_from_string("name: c\nduration_s: 60\n"), SimParams{});
  px4::TrajectorySetpoint sp;
  sp.velocity = {0.0f, 1.0f, 0.0f};
  px4::OffboardControlMode m;
  m.velocity = true;
  auto stream = [&](double seconds) {
    const double end = sim.now() + seconds;
    while (sim.now() < end) {
      if (sim.now_us() % 100000 == 0) {
        sim.on_offboard_control_mode(m);
        sim.on_trajectory_setpoint(sp);
      }
      sim.step();
    }
  };
  // Before the stream: rejected, and the vehicle hovers at its start.
  EXPECT_EQ(sim.on_vehicle_command(set_offboard())->result, Ack::VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED);
  stream(1.0);
  EXPECT_LT(sim.vehicle().v.norm(), 1e-9);
  ASSERT_EQ(sim.on_vehicle_command(set_offboard())->result, Ack::VEHICLE_CMD_RESULT_ACCEPTED);
  stream(4.0);
  EXPECT_NEAR(sim.vehicle().v.x(), 1.0, 0.1);
  // WHEN the stream stops
  const double t_stop = sim.now();
  bool saw_failsafe_status = false;
  while (sim.now() < t_stop + 0.9) {
    const auto o = sim.step();
    if (o.status && o.status->failsafe) saw_failsafe_status = true;
  }
  // THEN it is still in offboard (and flying) before COM_OF_LOSS_T
  EXPECT_TRUE(sim.commander().offboard());
  EXPECT_NEAR(sim.vehicle().v.x(), 1.0, 0.1);
  while (sim.now() < t_stop + 1.2) {
    const auto o = sim.step();
    if (o.status && o.status->failsafe) saw_failsafe_status = true;
  }
  // AND after it, in hold with failsafe, reported in vehicle_status at once
  EXPECT_FALSE(sim.commander().offboard());
  EXPECT_TRUE(sim.commander().failsafe());
  EXPECT_TRUE(saw_failsafe_status);
  // AND it stops and stays near where the failsafe caught it
  const Eigen::Vector3d p_hold = sim.vehicle().p;
  while (sim.now() < t_stop + 8) sim.step();
  EXPECT_LT(sim.vehicle().v.norm(), 0.05);
  EXPECT_LT((sim.vehicle().p - p_hold).head<2>().norm(), 1.0);
  EXPECT_NEAR(sim.vehicle().p.z(), 1.2, 0.05);
  const Eigen::Vector3d p1 = sim.vehicle().p;
  while (sim.now() < t_stop + 10) sim.step();
  EXPECT_LT((sim.vehicle().p - p1).norm(), 0.01);
}
