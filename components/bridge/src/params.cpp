#include "dynavoid/bridge/params.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace dynavoid::bridge {

using runtime::first_invalid;
using runtime::Invalid;
using runtime::require_positive;
using runtime::require_range;
using runtime::Validation;

namespace {
Validation check_namespace(const std::string& ns) {
  for (char c : ns) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/';
    if (!ok) return Invalid{"namespace", "may hold only letters, digits, '_' and '/' (got \"" + ns + "\")"};
  }
  if (ns.find("//") != std::string::npos)
    return Invalid{"namespace", "must not contain \"//\" (got \"" + ns + "\")"};
  return std::nullopt;
}
Validation check_id(const char* key, std::uint32_t v) {
  if (v > 255) return Invalid{key, "must be in [0, 255] (got " + std::to_string(v) + ")"};
  return std::nullopt;
}
}  // namespace

Validation BridgeParams::validate() const {
  const double pi = std::numbers::pi;
  return first_invalid({
      check_namespace(ns),
      require_range("setpoint_rate_hz", setpoint_rate_hz, 10.0, 1000.0),
      require_range("offboard_rate_hz", offboard_rate_hz, 10.0, 1000.0),
      require_range("warmup_s", warmup_s, 1.0, 60.0),
      require_range("command_retries", command_retries, 0, 100),
      require_positive("ack_timeout_s", ack_timeout_s),
      require_range("t_ct", t_ct, 0.0, 1.0),
      require_positive("trajectory_timeout_s", trajectory_timeout_s),
      require_positive("odometry_timeout_s", odometry_timeout_s),
      require_positive("a_max", a_max),
      std::isnan(yaw_fixed) ? Validation{} : require_range("yaw_fixed", yaw_fixed, -pi, pi),
      runtime::require_non_negative("yaw_velocity_threshold", yaw_velocity_threshold),
      require_positive("max_yaw_rate", max_yaw_rate),
      require_positive("accel_max_age_s", accel_max_age_s),
      check_id("target_system", target_system),
      check_id("target_component", target_component),
      check_id("source_system", source_system),
      check_id("source_component", source_component),
  });
}

const char* to_string(YawMode m) { return m == YawMode::kFixed ? "fixed" : "velocity"; }
const char* to_string(TimeSync t) { return t == TimeSync::kNone ? "none" : "estimate"; }

void read(runtime::ParamReader& r, BridgeParams& p) {
  r.get("namespace", p.ns);
  r.get("setpoint_rate_hz", p.setpoint_rate_hz);
  r.get("offboard_rate_hz", p.offboard_rate_hz);
  r.get("warmup_s", p.warmup_s);
  r.get("auto_arm", p.auto_arm);
  r.get("command_retries", p.command_retries);
  r.get("ack_timeout_s", p.ack_timeout_s);
  r.get("t_ct", p.t_ct);
  r.get("trajectory_timeout_s", p.trajectory_timeout_s);
  r.get("odometry_timeout_s", p.odometry_timeout_s);
  r.get("a_max", p.a_max);
  std::string yaw_mode = to_string(p.yaw_mode);
  r.get("yaw_mode", yaw_mode);
  if (yaw_mode == "fixed")
    p.yaw_mode = YawMode::kFixed;
  else if (yaw_mode == "velocity")
    p.yaw_mode = YawMode::kVelocity;
  else
    r.fail("yaw_mode", "must be \"fixed\" or \"velocity\" (got \"" + yaw_mode + "\")");
  // yaw_fixed: a number (rad, ENU) or "start" (the yaw at the first odometry, stored as NaN).
  if (r.has("yaw_fixed")) {
    std::string text;
    r.get("yaw_fixed", text);
    if (text == "start") {
      p.yaw_fixed = std::numeric_limits<double>::quiet_NaN();
    } else {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != text.size() || !std::isfinite(v))
        r.fail("yaw_fixed", "must be a number (rad) or \"start\" (got \"" + text + "\")");
      p.yaw_fixed = v;
    }
  } else {
    std::string unused;
    r.get("yaw_fixed", unused);  // mark as known
  }
  r.get("yaw_velocity_threshold", p.yaw_velocity_threshold);
  r.get("max_yaw_rate", p.max_yaw_rate);
  r.get("use_local_position_accel", p.use_local_position_accel);
  r.get("accel_max_age_s", p.accel_max_age_s);
  std::string time_sync = to_string(p.time_sync);
  r.get("time_sync", time_sync);
  if (time_sync == "none")
    p.time_sync = TimeSync::kNone;
  else if (time_sync == "estimate")
    p.time_sync = TimeSync::kEstimate;
  else
    r.fail("time_sync", "must be \"none\" or \"estimate\" (got \"" + time_sync + "\")");
  r.get("target_system", p.target_system);
  r.get("target_component", p.target_component);
  r.get("source_system", p.source_system);
  r.get("source_component", p.source_component);
}

}  // namespace dynavoid::bridge
