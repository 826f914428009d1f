// The offboard state machine of dynavoid-bridge: pure and time-driven. The node feeds it
// what arrived since the last call and the current time; it answers with what to publish
// (heartbeat, setpoint, at most one command) and the events of this step. No DDS, no
// clock reads, no threads: tests drive it with any time sequence.
//
//   WaitOdometry --first odometry--> Warmup (stream heartbeat + hold setpoints)
//   Warmup --warmup_s of heartbeat--> RequestOffboard (auto_arm)  | WaitArmedOffboard (operator)
//   RequestOffboard --ack accepted--> RequestArm --ack accepted--> WaitArmedOffboard
//        (rejected / no ack in ack_timeout_s: retry up to command_retries, then GaveUp)
//   WaitArmedOffboard / GaveUp / Warmup / Request* --status armed + offboard--> Active
//   Active --status not armed or not offboard--> WaitArmedOffboard (hold where it is)
//   any streaming state --no odometry for odometry_timeout_s--> OdometryLost (publish
//        nothing: PX4's own offboard-loss failsafe, COM_OF_LOSS_T, takes over)
//   OdometryLost --odometry again--> Warmup
//
// Setpoints: before Active, and in Active until a trajectory arrives, hold the position
// of the first odometry (or where the vehicle was when offboard was left / odometry came
// back). In Active a fresh trajectory is tracked (SetpointGenerator::track); one older
// than trajectory_timeout_s (since it arrived) brakes to a hover (velocity ramp to 0 at
// a_max, then position hold at the position reached); a new trajectory resumes tracking.
//
// Every state transition emits one event (type + one-line text) and increments the
// per-type counter (for dynavoid/diagnostics); command rejections/timeouts/retries and
// setpoint-source changes are events too.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dynavoid/bridge/params.hpp"
#include "dynavoid/bridge/px4_types.hpp"
#include "dynavoid/bridge/setpoint.hpp"
#include "dynavoid/common/types.hpp"

namespace dynavoid::bridge {

enum class OffboardState : std::uint8_t {
  kWaitOdometry,
  kWarmup,
  kRequestOffboard,
  kRequestArm,
  kWaitArmedOffboard,
  kActive,
  kOdometryLost,
  kGaveUp,
};
const char* to_string(OffboardState s);

enum class SetpointSource : std::uint8_t { kNone, kHold, kTrajectory, kBraking };
const char* to_string(SetpointSource s);

enum class BridgeEventType : std::uint8_t {
  kOdometryReceived,   ///< WaitOdometry -> Warmup
  kWarmupDone,         ///< Warmup -> RequestOffboard / WaitArmedOffboard
  kOffboardRequested,  ///< -> RequestOffboard (VehicleCommand 176 sent)
  kArmRequested,       ///< -> RequestArm (VehicleCommand 400 sent)
  kCommandAccepted,    ///< a matching ack with result ACCEPTED
  kCommandRejected,    ///< a matching ack with another result (text names it)
  kCommandTimeout,     ///< no matching ack within ack_timeout_s
  kCommandRetry,       ///< command sent again
  kCommandGaveUp,      ///< -> GaveUp after command_retries retries
  kWaitingForOperator, ///< -> WaitArmedOffboard
  kOffboardActive,     ///< -> Active (status shows armed + offboard)
  kOffboardLeft,       ///< Active -> WaitArmedOffboard (disarmed or mode changed)
  kTrajectoryTracking, ///< setpoint source -> trajectory (first or resumed)
  kTrajectoryStale,    ///< setpoint source trajectory -> braking
  kHoverReached,       ///< braking -> position hold
  kOdometryLost,       ///< -> OdometryLost (streaming stopped)
  kOdometryRestored,   ///< OdometryLost -> Warmup
  kCount
};
const char* to_string(BridgeEventType t);
inline constexpr std::size_t kBridgeEventTypeCount = static_cast<std::size_t>(BridgeEventType::kCount);

struct BridgeEvent {
  BridgeEventType type{};
  TimeS time = 0;
  OffboardState state{};  ///< state after the event
  std::string text;       ///< one line, for the log
};

/// What arrived since the previous update (null / empty = nothing new).
struct OffboardInputs {
  const VehicleState* odometry = nullptr;       ///< converted odometry (odometry.hpp), frame E
  const MotionPrimitive* trajectory = nullptr;  ///< newest dynavoid/trajectory sample
  const Px4Status* status = nullptr;            ///< newest vehicle_status
  std::span<const Px4CommandAck> acks;          ///< every vehicle_command_ack received
  double px4_offset_s = 0;  ///< dynavoid time - PX4 time, for outgoing stamps (px4_time.hpp)
};

/// What to publish now. Flags say which members are valid this step.
struct OffboardOutputs {
  bool publish_heartbeat = false;
  Px4OffboardControlMode heartbeat;
  bool publish_setpoint = false;
  Px4TrajectorySetpoint setpoint;
  SetpointSource source = SetpointSource::kNone;
  bool publish_command = false;
  Px4VehicleCommand command;
  std::vector<BridgeEvent> events;  ///< events of this step (capacity kept between steps)
};

class OffboardStateMachine {
 public:
  explicit OffboardStateMachine(const BridgeParams& params);

  /// One step at time now (seconds, dynavoid clock). Never throws on bad data.
  const OffboardOutputs& update(TimeS now, const OffboardInputs& in);

  OffboardState state() const { return state_; }
  SetpointSource source() const { return source_; }
  /// Number of events of each type since construction.
  const std::array<std::uint64_t, kBridgeEventTypeCount>& event_counts() const { return counts_; }
  std::uint64_t count(BridgeEventType t) const { return counts_[static_cast<std::size_t>(t)]; }
  /// Acks that matched no pending command (ignored).
  std::uint64_t ignored_acks() const { return ignored_acks_; }
  /// Position held while not tracking (ENU).
  const Eigen::Vector3d& hold_position() const { return hold_p_; }
  bool streaming() const;

 private:
  void emit(BridgeEventType t, TimeS now, std::string text);
  void transition(OffboardState s, BridgeEventType t, TimeS now, std::string text);
  void enter_streaming(TimeS now, BridgeEventType t, std::string text);
  void send_command(std::uint32_t command, float p1, float p2, TimeS now, double offset_s);
  void handle_ack(const Px4CommandAck& ack, TimeS now, double offset_s);
  void command_failed(TimeS now, double offset_s, bool timeout, std::string why);
  void command_succeeded(TimeS now, double offset_s);
  void update_setpoint(TimeS now, double offset_s);
  bool trajectory_fresh(TimeS now) const;

  const BridgeParams params_;
  SetpointGenerator generator_;
  OffboardOutputs out_;
  OffboardState state_ = OffboardState::kWaitOdometry;
  SetpointSource source_ = SetpointSource::kNone;
  std::array<std::uint64_t, kBridgeEventTypeCount> counts_{};
  std::uint64_t ignored_acks_ = 0;

  VehicleState odom_;
  TimeS odom_rx_ = 0;
  bool have_odom_ = false;
  MotionPrimitive traj_;
  TimeS traj_rx_ = 0;
  bool have_traj_ = false;
  Px4Status status_;
  bool have_status_ = false;

  Eigen::Vector3d hold_p_ = Eigen::Vector3d::Zero();
  TimeS stream_start_ = 0;
  TimeS next_heartbeat_ = 0;
  TimeS next_setpoint_ = 0;

  // Pending command.
  bool pending_ = false;           // waiting for an ack
  bool retry_scheduled_ = false;   // rejected: resend at retry_at_
  std::uint32_t pending_cmd_ = 0;
  float pending_p1_ = 0, pending_p2_ = 0;
  TimeS pending_since_ = 0;
  TimeS retry_at_ = 0;
  int retries_used_ = 0;
};

}  // namespace dynavoid::bridge
