// dynavoid-camera's DDS side: the camera/rgbd frame source and the node that runs
// the camera core (FrameProcessor) on each frame and publishes dynavoid/cloud_camera.
// The core stays DDS-free; everything here is wiring.
#pragma once

#include <functional>
#include <string>

#include "PointCloud.h"
#include "PointCloudPubSubTypes.h"
#include "RgbdFrame.h"
#include "RgbdFramePubSubTypes.h"
#include "dynavoid/camera/frame.hpp"
#include "dynavoid/camera/frame_processor.hpp"
#include "dynavoid/camera/params.hpp"
#include "dynavoid/runtime/node.hpp"

namespace dynavoid::camera_node {

/// Node config (config/camera.yaml): the core's CameraParams keys at the top level
/// plus the node-only `topics` mapping.
struct CameraNodeParams {
  camera::CameraParams core;
  std::string topic_rgbd = "camera/rgbd";
  std::string topic_cloud = "dynavoid/cloud_camera";
};
void read(runtime::ParamReader& r, CameraNodeParams& p);
runtime::Validation validate(const CameraNodeParams& p);

/// Borrowed view of an RgbdFrame sample (no pixel copy). Strings are parsed to the
/// core's encodings (unknown strings -> kUnknown, which the core rejects); sizes
/// that do not fit an int are clamped so that the core rejects them as kBadSize.
void view_from_msg(const msg::RgbdFrame& m, camera::DepthFrameView& out);

/// The DDS implementation of the core's FrameSource: a best-effort reader of
/// camera/rgbd. It is also a loop reader: when the loop sees data available it
/// calls dispatch(), which drains next() into on_frame. Another source (RealSense
/// SDK, replay) implements FrameSource and is polled the same way.
class DdsFrameSource final : public camera::FrameSource, public runtime::ReaderBase {
 public:
  using FrameHandler = std::function<void(const camera::DepthFrameView&)>;
  DdsFrameSource(runtime::Participant& p, const std::string& topic, FrameHandler on_frame = {});
  ~DdsFrameSource() override { detach_from_loop(); }

  // FrameSource: the view borrows sample_, valid until the next call.
  bool next(camera::DepthFrameView& out, std::chrono::milliseconds timeout) override;
  bool closed() const override { return false; }

  // ReaderBase
  eprosima::fastdds::dds::DataReader* get() const override { return reader_.get(); }
  std::size_t dispatch() override;

  void set_handler(FrameHandler h) { on_frame_ = std::move(h); }
  const msg::RgbdFrame& last_sample() const { return sample_; }
  int matched() const { return reader_.matched(); }

 private:
  runtime::Reader<msg::RgbdFramePubSubType> reader_;
  msg::RgbdFrame sample_;  // reused: the deserialiser keeps the vectors' capacity
  FrameHandler on_frame_;
};

/// Runs the core on one frame and publishes the cloud; counts and logs rejections.
class CameraNode {
 public:
  CameraNode(runtime::NodeContext& ctx, const CameraNodeParams& p);

  /// Processes one frame (from any FrameSource). The output stamp is exact_stamp
  /// when given (the DDS sample's own stamp, no double round trip), else
  /// frame.stamp. Never throws on data.
  void on_frame(const camera::DepthFrameView& frame, const msg::Time* exact_stamp = nullptr);

  const camera::FrameProcessor& processor() const { return processor_; }

 private:
  runtime::NodeContext& ctx_;
  camera::FrameProcessor processor_;
  runtime::Writer<msg::PointCloudPubSubType> writer_;
  Cloud cloud_;         // reused across frames
  msg::PointCloud out_;  // reused across frames (xyz/rgb keep their capacity)
  std::uint32_t seq_ = 0;
};

}  // namespace dynavoid::camera_node
