// dynavoid-egomotion's DDS side: vehicle states into the core's history, each
// camera cloud through the core (eq. 8 compensation, mount, gate, overlap) and out
// as dynavoid/cloud_world. The core (components/egomotion) stays DDS-free.
#pragma once

#include <string>

#include "PointCloud.h"
#include "PointCloudPubSubTypes.h"
#include "VehicleState.h"
#include "VehicleStatePubSubTypes.h"
#include "WorldCloud.h"
#include "WorldCloudPubSubTypes.h"
#include "dynavoid/common/types.hpp"
#include "dynavoid/egomotion/egomotion.hpp"
#include "dynavoid/egomotion/params.hpp"
#include "dynavoid/runtime/node.hpp"

namespace dynavoid::egomotion_node {

/// The depth camera the clouds come from. PointCloud carries no intrinsics, so the
/// node is told the camera model (dynavoid-run passes the scenario's with --set
/// camera.width=... etc.). Intrinsics follow from the FOV as the sim renders them:
/// fx = (width/2) / tan(hfov/2), fy = (height/2) / tan(vfov/2), cx = width/2,
/// cy = height/2. Defaults: RealSense D435i depth at 424x240.
struct CameraModel {
  int width = 424;         ///< px
  int height = 240;        ///< px
  double hfov_deg = 85.2;  ///< deg
  double vfov_deg = 58.0;  ///< deg
  double max_range = 8.0;  ///< m, the camera node's max_distance (cut before us)
  Intrinsics intrinsics() const;
};

/// Node config (config/egomotion.yaml): the core's EgomotionParams keys (with the
/// nested `mount`) plus the node-only `camera` and `topics` mappings.
struct EgomotionNodeParams {
  egomotion::EgomotionParams core;
  CameraModel camera;
  std::string topic_state = "dynavoid/vehicle_state";
  std::string topic_cloud_camera = "dynavoid/cloud_camera";
  std::string topic_cloud_world = "dynavoid/cloud_world";
};
void read(runtime::ParamReader& r, EgomotionNodeParams& p);
runtime::Validation validate(const EgomotionNodeParams& p);

/// Fills m from the core's output (everything but header.stamp/seq and compute_ms).
void world_cloud_to_msg(const egomotion::WorldCloud& wc, const CameraModel& cam,
                        msg::WorldCloud& m);

class EgomotionNode {
 public:
  EgomotionNode(runtime::NodeContext& ctx, const EgomotionNodeParams& p);

  void on_state(const msg::VehicleState& m);
  void on_cloud(const msg::PointCloud& m);

  const egomotion::Egomotion& core() const { return ego_; }

 private:
  runtime::NodeContext& ctx_;
  EgomotionNodeParams params_;
  egomotion::Egomotion ego_;
  runtime::Writer<msg::WorldCloudPubSubType> writer_;
  Cloud camera_cloud_;         // reused across clouds
  egomotion::WorldCloud wc_;   // reused across clouds
  msg::WorldCloud out_;        // reused across clouds
  std::uint32_t seq_ = 0;
};

}  // namespace dynavoid::egomotion_node
