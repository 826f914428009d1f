#include "egomotion_node.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include "dynavoid/common/convert.hpp"

namespace dynavoid::egomotion_node {

using runtime::ParamReader;

Intrinsics CameraModel::intrinsics() const {
  constexpr double kHalfDeg = std::numbers::pi / 360.0;
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = (width / 2.0) / std::tan(hfov_deg * kHalfDeg);
  k.fy = (height / 2.0) / std::tan(vfov_deg * kHalfDeg);
  k.cx = width / 2.0;
  k.cy = height / 2.0;
  return k;
}

void read(ParamReader& r, EgomotionNodeParams& p) {
  egomotion::read(r, p.core);
  ParamReader c = r.child("camera");
  c.get("width", p.camera.width);
  c.get("height", p.camera.height);
  c.get("hfov_deg", p.camera.hfov_deg);
  c.get("vfov_deg", p.camera.vfov_deg);
  c.get("max_range", p.camera.max_range);
  c.finish();
  ParamReader t = r.child("topics");
  t.get("vehicle_state", p.topic_state);
  t.get("cloud_camera", p.topic_cloud_camera);
  t.get("cloud_world", p.topic_cloud_world);
  t.finish();
}

runtime::Validation validate(const EgomotionNodeParams& p) {
  using namespace runtime;
  if (auto v = p.core.validate()) return v;
  if (auto v = first_invalid({require_range("camera.width", p.camera.width, 1, 8192),
                              require_range("camera.height", p.camera.height, 1, 8192),
                              require_range("camera.hfov_deg", p.camera.hfov_deg, 1, 170),
                              require_range("camera.vfov_deg", p.camera.vfov_deg, 1, 170),
                              require_positive("camera.max_range", p.camera.max_range)}))
    return v;
  if (p.topic_state.empty()) return Invalid{"topics.vehicle_state", "must not be empty"};
  if (p.topic_cloud_camera.empty()) return Invalid{"topics.cloud_camera", "must not be empty"};
  if (p.topic_cloud_world.empty()) return Invalid{"topics.cloud_world", "must not be empty"};
  return std::nullopt;
}

void world_cloud_to_msg(const egomotion::WorldCloud& wc, const CameraModel& cam,
                        msg::WorldCloud& m) {
  m.header().frame_id("E");
  convert::to_msg(wc.state_stamp, m.state_stamp());
  m.t_gap(wc.t_gap);
  convert::pose_to_arrays(wc.camera_pose, m.camera_position(), m.camera_orientation());
  if (wc.has_previous) {
    convert::pose_to_arrays(wc.previous_pose, m.prev_camera_position(), m.prev_camera_orientation());
  } else {
    m.prev_camera_position() = {0, 0, 0};
    m.prev_camera_orientation() = {0, 0, 0, 0};
  }
  m.has_prev(wc.has_previous);
  const Intrinsics k = cam.intrinsics();
  m.width(static_cast<std::uint32_t>(k.width));
  m.height(static_cast<std::uint32_t>(k.height));
  m.fx(k.fx);
  m.fy(k.fy);
  m.cx(k.cx);
  m.cy(k.cy);
  m.max_range(cam.max_range);
  m.frames(wc.overlapped ? 2u : 1u);
  convert::points_to_msg(wc.cloud.points, m.xyz(), m.rgb());
}

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

EgomotionNode::EgomotionNode(runtime::NodeContext& ctx, const EgomotionNodeParams& p)
    : ctx_(ctx),
      params_(p),
      ego_(p.core),
      writer_(ctx.participant(), p.topic_cloud_world, runtime::Qos::kSensor) {
  auto& d = ctx_.diag();
  for (const char* c : {"states_in", "states_rejected", "clouds_in", "clouds_out",
                        "clouds_rejected", "bad_cloud", "overlapped", "write_failed"})
    d.declare(c);
  for (std::size_t s = 1; s < static_cast<std::size_t>(egomotion::EgoStatus::kCount); ++s)
    d.declare(std::string("rejected_") + egomotion::to_string(static_cast<egomotion::EgoStatus>(s)));
}

void EgomotionNode::on_state(const msg::VehicleState& m) {
  ctx_.diag().count("states_in");
  if (!ego_.add_state(convert::from_msg(m))) {
    ctx_.diag().count("states_rejected");
    DYNAVOID_WARN_THROTTLED(ctx_.throttle(), "state_rejected",
                            "vehicle state at {:.6f} s rejected (non-finite, or not newer than "
                            "the newest)",
                            convert::from_msg(m.header().stamp()));
  }
}

void EgomotionNode::on_cloud(const msg::PointCloud& m) {
  const auto t0 = std::chrono::steady_clock::now();
  auto& d = ctx_.diag();
  d.count("clouds_in");
  camera_cloud_.stamp = convert::from_msg(m.header().stamp());
  if (!convert::points_from_msg(m.xyz(), m.rgb(), camera_cloud_.points)) {
    d.count("bad_cloud");
    DYNAVOID_WARN_THROTTLED(ctx_.throttle(), "bad_cloud",
                            "cloud at {:.6f} s dropped: {} xyz floats, {} rgb values",
                            camera_cloud_.stamp, m.xyz().size(), m.rgb().size());
    return;
  }
  const egomotion::EgoStatus st = ego_.process(camera_cloud_, wc_);
  if (st != egomotion::EgoStatus::kOk) {
    d.count("clouds_rejected");
    d.count(std::string("rejected_") + egomotion::to_string(st));
    DYNAVOID_WARN_THROTTLED(ctx_.throttle(), std::string("reject_") + egomotion::to_string(st),
                            "cloud at {:.6f} s rejected: {} (states in history: {})",
                            camera_cloud_.stamp, egomotion::to_string(st), ego_.history_size());
    return;
  }
  d.record_ms("process", ms_since(t0));
  d.record_ms("t_gap", 1e3 * wc_.t_gap);  // ms, eq. 8 gap (for the spy / report)
  if (wc_.overlapped) d.count("overlapped");

  out_.header().stamp(m.header().stamp());  // exact: the camera frame's stamp
  out_.header().seq(seq_++);
  world_cloud_to_msg(wc_, params_.camera, out_);
  out_.compute_ms(ms_since(t0));
  if (writer_.write(out_)) {
    d.count("clouds_out");
  } else {
    d.count("write_failed");
    DYNAVOID_WARN_THROTTLED(ctx_.throttle(), "write", "cannot publish {}", writer_.topic());
  }
  d.record_ms("total", ms_since(t0));
}

}  // namespace dynavoid::egomotion_node
