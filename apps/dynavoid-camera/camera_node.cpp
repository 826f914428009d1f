#include "camera_node.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include "dynavoid/common/convert.hpp"

namespace dynavoid::camera_node {

using runtime::ParamReader;

void read(ParamReader& r, CameraNodeParams& p) {
  camera::read(r, p.core);
  ParamReader t = r.child("topics");
  t.get("rgbd", p.topic_rgbd);
  t.get("cloud_camera", p.topic_cloud);
  t.finish();
}

runtime::Validation validate(const CameraNodeParams& p) {
  if (auto v = p.core.validate()) return v;
  if (p.topic_rgbd.empty()) return runtime::Invalid{"topics.rgbd", "must not be empty"};
  if (p.topic_cloud.empty()) return runtime::Invalid{"topics.cloud_camera", "must not be empty"};
  return std::nullopt;
}

namespace {
int clamp_px(std::uint32_t v) {
  return static_cast<int>(std::min<std::uint32_t>(v, std::numeric_limits<int>::max()));
}
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

void view_from_msg(const msg::RgbdFrame& m, camera::DepthFrameView& out) {
  out.stamp = convert::from_msg(m.header().stamp());
  out.intrinsics.width = clamp_px(m.width());
  out.intrinsics.height = clamp_px(m.height());
  out.intrinsics.fx = m.fx();
  out.intrinsics.fy = m.fy();
  out.intrinsics.cx = m.cx();
  out.intrinsics.cy = m.cy();
  out.depth_encoding = camera::parse_depth_encoding(m.depth_encoding());
  out.depth_scale = m.depth_scale();
  out.depth = std::span<const std::uint16_t>(m.depth().data(), m.depth().size());
  out.color_encoding = camera::parse_color_encoding(m.color_encoding());
  out.color = std::span<const std::uint8_t>(m.color().data(), m.color().size());
}

// --- DdsFrameSource ----------------------------------------------------------

DdsFrameSource::DdsFrameSource(runtime::Participant& p, const std::string& topic,
                               FrameHandler on_frame)
    : reader_(p, topic, runtime::Qos::kSensor), on_frame_(std::move(on_frame)) {}

bool DdsFrameSource::next(camera::DepthFrameView& out, std::chrono::milliseconds timeout) {
  if (!reader_.take(sample_)) {
    if (timeout.count() <= 0) return false;
    const eprosima::fastrtps::Duration_t d(static_cast<double>(timeout.count()) * 1e-3);
    if (!reader_.get()->wait_for_unread_message(d)) return false;
    if (!reader_.take(sample_)) return false;
  }
  view_from_msg(sample_, out);
  return true;
}

std::size_t DdsFrameSource::dispatch() {
  std::size_t n = 0;
  camera::DepthFrameView view;
  while (next(view, std::chrono::milliseconds(0))) {
    ++n;
    if (on_frame_) on_frame_(view);
  }
  return n;
}

// --- CameraNode --------------------------------------------------------------

CameraNode::CameraNode(runtime::NodeContext& ctx, const CameraNodeParams& p)
    : ctx_(ctx), processor_(p.core), writer_(ctx.participant(), p.topic_cloud, runtime::Qos::kSensor) {
  auto& d = ctx_.diag();
  for (const char* c : {"frames_in", "clouds_out", "frames_rejected", "empty_clouds",
                        "skipped_points", "write_failed"})
    d.declare(c);
  for (std::size_t s = 1; s < static_cast<std::size_t>(camera::FrameStatus::kCount); ++s)
    d.declare(std::string("rejected_") + camera::to_string(static_cast<camera::FrameStatus>(s)));
  out_.header().frame_id("camera");
}

void CameraNode::on_frame(const camera::DepthFrameView& frame, const msg::Time* exact_stamp) {
  const auto t0 = std::chrono::steady_clock::now();
  auto& d = ctx_.diag();
  d.count("frames_in");
  // Age of the frame when it reaches us (exposure -> start of processing).
  d.record_ms("input_age", 1e3 * (ctx_.clock().now_s() - frame.stamp));

  const camera::FrameStatus st = processor_.process(frame, cloud_);
  const double core_ms = ms_since(t0);
  if (st != camera::FrameStatus::kOk) {
    d.count("frames_rejected");
    d.count(std::string("rejected_") + camera::to_string(st));
    DYNAVOID_WARN_THROTTLED(ctx_.throttle(), std::string("reject_") + camera::to_string(st),
                            "camera frame rejected: {} ({}x{}, fx {}, fy {}, depth {} values, "
                            "colour {} bytes)",
                            camera::to_string(st), frame.width(), frame.height(),
                            frame.intrinsics.fx, frame.intrinsics.fy, frame.depth.size(),
                            frame.color.size());
    return;
  }
  d.record_ms("process", core_ms);
  const camera::FrameStats& stats = processor_.last_stats();
  if (stats.skipped > 0) d.count("skipped_points", stats.skipped);
  if (cloud_.points.empty()) d.count("empty_clouds");

  if (exact_stamp) {
    out_.header().stamp(*exact_stamp);
  } else {
    convert::to_msg(frame.stamp, out_.header().stamp());
  }
  out_.header().seq(seq_++);
  convert::points_to_msg(cloud_.points, out_.xyz(), out_.rgb());
  out_.raw_points(static_cast<std::uint32_t>(stats.depth_valid));
  out_.compute_ms(ms_since(t0));
  if (!writer_.write(out_)) {
    d.count("write_failed");
    DYNAVOID_WARN_THROTTLED(ctx_.throttle(), "write", "cannot publish {}", writer_.topic());
  } else {
    d.count("clouds_out");
  }
  d.record_ms("total", ms_since(t0));
}

}  // namespace dynavoid::camera_node
