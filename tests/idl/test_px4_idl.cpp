// px4_msgs IDL types (idl/px4/*.idl): serialise/deserialise round trips with the
// generated PubSubTypes, DDS type names, and the XCDR1 byte layout of TrajectorySetpoint_,
// VehicleOdometry_ and VehicleCommand_ pinned against hand-computed offsets.
//
// XCDR1 (plain CDR, @final): a 4-byte encapsulation header {0x00, 0x01 (CDR_LE), 0, 0},
// then the fields in IDL order, each aligned to its own size (8 for uint64/double, 4 for
// float/int32, 2 for uint16, 1 for uint8/bool) relative to the first byte AFTER the header;
// arrays of primitives are their elements back to back.
#include <cstdint>
#include <cstring>
#include <type_traits>

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "px4/OffboardControlModePubSubTypes.h"
#include "px4/TrajectorySetpointPubSubTypes.h"
#include "px4/VehicleCommandAckPubSubTypes.h"
#include "px4/VehicleCommandPubSubTypes.h"
#include "px4/VehicleLocalPositionPubSubTypes.h"
#include "px4/VehicleOdometryPubSubTypes.h"
#include "px4/VehicleStatusPubSubTypes.h"

using namespace px4_msgs::msg::dds_;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

constexpr std::size_t kHeader = 4;  // encapsulation

template <class PubSub, class T>
SerializedPayload_t serialise(T& sample) {
  PubSub type;
  const uint32_t size = type.getSerializedSizeProvider(&sample)();
  SerializedPayload_t payload(size);
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return payload;
}

template <class PubSub, class T>
T round_trip(T& sample) {
  SerializedPayload_t payload = serialise<PubSub>(sample);
  PubSub type;
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

template <class V>
V read_at(const SerializedPayload_t& p, std::size_t offset) {
  static_assert(std::is_trivially_copyable_v<V>);
  V v{};
  EXPECT_LE(kHeader + offset + sizeof(V), p.length) << "offset " << offset;
  if (kHeader + offset + sizeof(V) <= p.length) std::memcpy(&v, p.data + kHeader + offset, sizeof(V));
  return v;
}

void expect_le_encapsulation(const SerializedPayload_t& p) {
  ASSERT_GE(p.length, 4u);
  EXPECT_EQ(p.data[0], 0x00);
  EXPECT_EQ(p.data[1], 0x01);  // CDR_LE
  EXPECT_EQ(p.data[2], 0x00);
  EXPECT_EQ(p.data[3], 0x00);
}

}  // namespace

TEST(IdlPx4, TypeNamesAreThoseOfPx4sAgent) {
  EXPECT_STREQ(TrajectorySetpoint_PubSubType().getName(), "px4_msgs::msg::dds_::TrajectorySetpoint_");
  EXPECT_STREQ(OffboardControlMode_PubSubType().getName(), "px4_msgs::msg::dds_::OffboardControlMode_");
  EXPECT_STREQ(VehicleCommand_PubSubType().getName(), "px4_msgs::msg::dds_::VehicleCommand_");
  EXPECT_STREQ(VehicleCommandAck_PubSubType().getName(), "px4_msgs::msg::dds_::VehicleCommandAck_");
  EXPECT_STREQ(VehicleOdometry_PubSubType().getName(), "px4_msgs::msg::dds_::VehicleOdometry_");
  EXPECT_STREQ(VehicleLocalPosition_PubSubType().getName(), "px4_msgs::msg::dds_::VehicleLocalPosition_");
  EXPECT_STREQ(VehicleStatus_PubSubType().getName(), "px4_msgs::msg::dds_::VehicleStatus_");
}

TEST(IdlPx4, ConstantsMatchPx4) {
  EXPECT_EQ(VehicleCommand_Constants::VEHICLE_CMD_DO_SET_MODE, 176);
  EXPECT_EQ(VehicleCommand_Constants::VEHICLE_CMD_COMPONENT_ARM_DISARM, 400);
  EXPECT_EQ(VehicleCommandAck_Constants::VEHICLE_CMD_RESULT_ACCEPTED, 0);
  EXPECT_EQ(VehicleCommandAck_Constants::VEHICLE_CMD_RESULT_DENIED, 2);
  EXPECT_EQ(VehicleStatus_Constants::ARMING_STATE_ARMED, 2);
  EXPECT_EQ(VehicleStatus_Constants::NAVIGATION_STATE_OFFBOARD, 14);
  EXPECT_EQ(VehicleOdometry_Constants::POSE_FRAME_NED, 1);
  EXPECT_EQ(VehicleOdometry_Constants::VELOCITY_FRAME_BODY_FRD, 3);
}

TEST(IdlPx4, TrajectorySetpointRoundTrip) {
  TrajectorySetpoint_ s;
  s.timestamp(123456789012345ull);
  s.position({1.5f, -2.25f, 3.0f});
  s.velocity({0.5f, 0.25f, -0.125f});
  s.acceleration({-1.0f, 2.0f, 9.81f});
  s.jerk({0.1f, 0.2f, 0.3f});
  s.yaw(1.25f);
  s.yawspeed(-0.5f);
  const TrajectorySetpoint_ r = round_trip<TrajectorySetpoint_PubSubType>(s);
  EXPECT_TRUE(r == s);
  EXPECT_EQ(r.timestamp(), 123456789012345ull);
  EXPECT_FLOAT_EQ(r.acceleration()[2], 9.81f);
  EXPECT_FLOAT_EQ(r.yawspeed(), -0.5f);
}

TEST(IdlPx4, OffboardControlModeRoundTrip) {
  OffboardControlMode_ s;
  s.timestamp(42);
  s.position(true);
  s.velocity(false);
  s.acceleration(true);
  s.attitude(false);
  s.body_rate(true);
  s.thrust_and_torque(true);
  s.direct_actuator(false);
  const OffboardControlMode_ r = round_trip<OffboardControlMode_PubSubType>(s);
  EXPECT_TRUE(r == s);
  EXPECT_TRUE(r.thrust_and_torque());
  EXPECT_FALSE(r.direct_actuator());
}

TEST(IdlPx4, VehicleCommandRoundTrip) {
  VehicleCommand_ s;
  s.timestamp(99);
  s.param1(1.0f);
  s.param2(6.0f);
  s.param3(3.0f);
  s.param4(4.0f);
  s.param5(47.397742);
  s.param6(8.545594);
  s.param7(488.0f);
  s.command(176);
  s.target_system(1);
  s.target_component(2);
  s.source_system(3);
  s.source_component(1001);
  s.confirmation(4);
  s.from_external(true);
  const VehicleCommand_ r = round_trip<VehicleCommand_PubSubType>(s);
  EXPECT_TRUE(r == s);
  EXPECT_DOUBLE_EQ(r.param5(), 47.397742);
  EXPECT_EQ(r.source_component(), 1001);
}

TEST(IdlPx4, VehicleCommandAckRoundTrip) {
  VehicleCommandAck_ s;
  s.timestamp(7);
  s.command(400);
  s.result(2);
  s.result_param1(55);
  s.result_param2(-12345);
  s.target_system(1);
  s.target_component(1000);
  s.from_external(true);
  const VehicleCommandAck_ r = round_trip<VehicleCommandAck_PubSubType>(s);
  EXPECT_TRUE(r == s);
  EXPECT_EQ(r.result_param2(), -12345);
}

TEST(IdlPx4, VehicleOdometryRoundTrip) {
  VehicleOdometry_ s;
  s.timestamp(1000);
  s.timestamp_sample(990);
  s.pose_frame(1);
  s.position({1.0f, 2.0f, -3.0f});
  s.q({0.7071f, 0.0f, 0.0f, 0.7071f});
  s.velocity_frame(3);
  s.velocity({0.1f, 0.2f, 0.3f});
  s.angular_velocity({0.01f, 0.02f, 0.03f});
  s.position_variance({1e-4f, 2e-4f, 3e-4f});
  s.orientation_variance({1e-5f, 2e-5f, 3e-5f});
  s.velocity_variance({1e-3f, 2e-3f, 3e-3f});
  s.reset_counter(9);
  s.quality(-1);
  const VehicleOdometry_ r = round_trip<VehicleOdometry_PubSubType>(s);
  EXPECT_TRUE(r == s);
  EXPECT_EQ(r.quality(), -1);
}

TEST(IdlPx4, VehicleLocalPositionRoundTrip) {
  VehicleLocalPosition_ s;
  s.timestamp(11);
  s.timestamp_sample(10);
  s.xy_valid(true);
  s.z_valid(true);
  s.v_xy_valid(false);
  s.v_z_valid(true);
  s.x(1.0f);
  s.y(2.0f);
  s.z(-3.0f);
  s.delta_xy({0.5f, -0.5f});
  s.xy_reset_counter(2);
  s.vx(0.1f);
  s.vy(0.2f);
  s.vz(0.3f);
  s.ax(-0.4f);
  s.ay(0.5f);
  s.az(-9.0f);
  s.heading(1.0f);
  s.heading_good_for_control(true);
  s.ref_timestamp(123);
  s.ref_lat(47.397742);
  s.ref_lon(8.545594);
  s.ref_alt(488.0f);
  s.dist_bottom(1.2f);
  s.dist_bottom_valid(true);
  s.dist_bottom_sensor_bitfield(1);
  s.dead_reckoning(true);
  s.hagl_max(30.0f);
  const VehicleLocalPosition_ r = round_trip<VehicleLocalPosition_PubSubType>(s);
  EXPECT_TRUE(r == s);
  EXPECT_DOUBLE_EQ(r.ref_lon(), 8.545594);
  EXPECT_FLOAT_EQ(r.az(), -9.0f);
}

TEST(IdlPx4, VehicleStatusRoundTrip) {
  VehicleStatus_ s;
  s.timestamp(5);
  s.armed_time(4);
  s.takeoff_time(3);
  s.arming_state(2);
  s.nav_state(14);
  s.nav_state_user_intention(14);
  s.executor_in_charge(0);
  s.valid_nav_states_mask(0xdeadbeef);
  s.failure_detector_status(128);
  s.vehicle_type(1);
  s.failsafe(true);
  s.system_id(1);
  s.component_id(1);
  s.pre_flight_checks_pass(true);
  const VehicleStatus_ r = round_trip<VehicleStatus_PubSubType>(s);
  EXPECT_TRUE(r == s);
  EXPECT_EQ(r.valid_nav_states_mask(), 0xdeadbeefu);
  EXPECT_TRUE(r.pre_flight_checks_pass());
}

TEST(IdlPx4, TrajectorySetpointXcdr1Layout) {
  // Hand-computed offsets after the 4-byte header:
  //   timestamp u64 @0 | position f[3] @8 | velocity f[3] @20 | acceleration f[3] @32
  //   jerk f[3] @44 | yaw f @56 | yawspeed f @60 | end @64
  TrajectorySetpoint_ s;
  s.timestamp(0x0102030405060708ull);
  s.position({11.0f, 12.0f, 13.0f});
  s.velocity({21.0f, 22.0f, 23.0f});
  s.acceleration({31.0f, 32.0f, 33.0f});
  s.jerk({41.0f, 42.0f, 43.0f});
  s.yaw(51.0f);
  s.yawspeed(61.0f);
  const SerializedPayload_t p = serialise<TrajectorySetpoint_PubSubType>(s);
  expect_le_encapsulation(p);
  EXPECT_EQ(p.length, kHeader + 64);
  EXPECT_EQ(read_at<std::uint64_t>(p, 0), 0x0102030405060708ull);
  EXPECT_EQ(p.data[kHeader + 0], 0x08);  // little endian
  EXPECT_EQ(read_at<float>(p, 8), 11.0f);
  EXPECT_EQ(read_at<float>(p, 16), 13.0f);
  EXPECT_EQ(read_at<float>(p, 20), 21.0f);
  EXPECT_EQ(read_at<float>(p, 32), 31.0f);
  EXPECT_EQ(read_at<float>(p, 44), 41.0f);
  EXPECT_EQ(read_at<float>(p, 52), 43.0f);
  EXPECT_EQ(read_at<float>(p, 56), 51.0f);
  EXPECT_EQ(read_at<float>(p, 60), 61.0f);
}

TEST(IdlPx4, VehicleOdometryXcdr1Layout) {
  // Hand-computed offsets after the 4-byte header:
  //   timestamp u64 @0 | timestamp_sample u64 @8 | pose_frame u8 @16 | (pad 17-19)
  //   position f[3] @20 | q f[4] @32 | velocity_frame u8 @48 | (pad 49-51)
  //   velocity f[3] @52 | angular_velocity f[3] @64 | position_variance f[3] @76
  //   orientation_variance f[3] @88 | velocity_variance f[3] @100
  //   reset_counter u8 @112 | quality i8 @113 | end @114
  VehicleOdometry_ s;
  s.timestamp(111);
  s.timestamp_sample(222);
  s.pose_frame(1);
  s.position({1.0f, 2.0f, 3.0f});
  s.q({0.5f, 0.25f, 0.125f, 0.0625f});
  s.velocity_frame(3);
  s.velocity({4.0f, 5.0f, 6.0f});
  s.angular_velocity({7.0f, 8.0f, 9.0f});
  s.position_variance({10.0f, 11.0f, 12.0f});
  s.orientation_variance({13.0f, 14.0f, 15.0f});
  s.velocity_variance({16.0f, 17.0f, 18.0f});
  s.reset_counter(0xAB);
  s.quality(-7);
  const SerializedPayload_t p = serialise<VehicleOdometry_PubSubType>(s);
  expect_le_encapsulation(p);
  EXPECT_EQ(p.length, kHeader + 114);
  EXPECT_EQ(read_at<std::uint64_t>(p, 0), 111u);
  EXPECT_EQ(read_at<std::uint64_t>(p, 8), 222u);
  EXPECT_EQ(read_at<std::uint8_t>(p, 16), 1u);
  EXPECT_EQ(read_at<float>(p, 20), 1.0f);
  EXPECT_EQ(read_at<float>(p, 28), 3.0f);
  EXPECT_EQ(read_at<float>(p, 32), 0.5f);
  EXPECT_EQ(read_at<float>(p, 44), 0.0625f);
  EXPECT_EQ(read_at<std::uint8_t>(p, 48), 3u);
  EXPECT_EQ(read_at<float>(p, 52), 4.0f);
  EXPECT_EQ(read_at<float>(p, 64), 7.0f);
  EXPECT_EQ(read_at<float>(p, 76), 10.0f);
  EXPECT_EQ(read_at<float>(p, 88), 13.0f);
  EXPECT_EQ(read_at<float>(p, 100), 16.0f);
  EXPECT_EQ(read_at<float>(p, 108), 18.0f);
  EXPECT_EQ(read_at<std::uint8_t>(p, 112), 0xABu);
  EXPECT_EQ(read_at<std::int8_t>(p, 113), -7);
}

TEST(IdlPx4, VehicleCommandXcdr1Layout) {
  // Hand-computed offsets after the 4-byte header:
  //   timestamp u64 @0 | param1..4 f @8,12,16,20 | param5 f64 @24 | param6 f64 @32
  //   param7 f @40 | command u32 @44 | target_system u8 @48 | target_component u8 @49
  //   source_system u8 @50 | (pad 51) | source_component u16 @52 | confirmation u8 @54
  //   from_external bool @55 | end @56
  VehicleCommand_ s;
  s.timestamp(5);
  s.param1(1.0f);
  s.param2(6.0f);
  s.param4(4.0f);
  s.param5(-5.5);
  s.param6(6.5);
  s.param7(7.0f);
  s.command(176);
  s.target_system(0x11);
  s.target_component(0x22);
  s.source_system(0x33);
  s.source_component(0x4455);
  s.confirmation(0x66);
  s.from_external(true);
  const SerializedPayload_t p = serialise<VehicleCommand_PubSubType>(s);
  expect_le_encapsulation(p);
  EXPECT_EQ(p.length, kHeader + 56);
  EXPECT_EQ(read_at<float>(p, 8), 1.0f);
  EXPECT_EQ(read_at<float>(p, 12), 6.0f);
  EXPECT_EQ(read_at<float>(p, 20), 4.0f);
  EXPECT_EQ(read_at<double>(p, 24), -5.5);
  EXPECT_EQ(read_at<double>(p, 32), 6.5);
  EXPECT_EQ(read_at<float>(p, 40), 7.0f);
  EXPECT_EQ(read_at<std::uint32_t>(p, 44), 176u);
  EXPECT_EQ(read_at<std::uint8_t>(p, 48), 0x11u);
  EXPECT_EQ(read_at<std::uint8_t>(p, 49), 0x22u);
  EXPECT_EQ(read_at<std::uint8_t>(p, 50), 0x33u);
  EXPECT_EQ(read_at<std::uint16_t>(p, 52), 0x4455u);
  EXPECT_EQ(read_at<std::uint8_t>(p, 54), 0x66u);
  EXPECT_EQ(read_at<std::uint8_t>(p, 55), 1u);
}
