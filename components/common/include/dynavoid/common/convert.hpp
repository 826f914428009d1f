// Conversions between the flat IDL messages (idl/*.idl) and the cores' natural
// C++ types (types.hpp). Only nodes use these. Includes the generated plain type
// headers (never the *TypeObject.h ones: DESIGN.md 4a), so Eigen is safe here.
#pragma once

#include "GroundTruth.h"
#include "MotionPrimitive.h"
#include "ObstacleArray.h"
#include "PointCloud.h"
#include "VehicleState.h"
#include "WorldCloud.h"
#include "dynavoid/common/types.hpp"

namespace dynavoid::convert {

// --- time -------------------------------------------------------------------
void to_msg(TimeS t, msg::Time& m);
TimeS from_msg(const msg::Time& m);

// --- vehicle state ----------------------------------------------------------
void to_msg(const VehicleState& s, msg::VehicleState& m);
VehicleState from_msg(const msg::VehicleState& m);

// --- obstacles --------------------------------------------------------------
void to_msg(const ObstacleSet& s, msg::ObstacleArray& m);
/// False (and out untouched) when the per-obstacle sequences disagree with count.
bool from_msg(const msg::ObstacleArray& m, ObstacleSet& out);

// --- motion primitive ------------------------------------------------------
void to_msg(const MotionPrimitive& p, msg::MotionPrimitive& m);
MotionPrimitive from_msg(const msg::MotionPrimitive& m);

// --- flat 3-vector sequences (obstacle i is elements 3i..3i+2) ---------------
void push3(std::vector<float>& s, const Eigen::Vector3d& v);
Eigen::Vector3d at3(const std::vector<float>& s, std::size_t i);

// --- clouds -----------------------------------------------------------------
inline std::uint32_t pack_rgb(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return (std::uint32_t(r) << 16) | (std::uint32_t(g) << 8) | std::uint32_t(b);
}
/// Fills the flat xyz/rgb sequences from points (reusing their capacity).
void points_to_msg(const std::vector<PointRGB>& pts, std::vector<float>& xyz,
                   std::vector<std::uint32_t>& rgb);
/// False when xyz is not 3 per point or rgb does not match (out is cleared).
bool points_from_msg(const std::vector<float>& xyz, const std::vector<std::uint32_t>& rgb,
                     std::vector<PointRGB>& out);

// --- poses ------------------------------------------------------------------
void pose_to_arrays(const Pose& T, std::array<double, 3>& p, std::array<double, 4>& q_wxyz);
Pose pose_from_arrays(const std::array<double, 3>& p, const std::array<double, 4>& q_wxyz);

}  // namespace dynavoid::convert
