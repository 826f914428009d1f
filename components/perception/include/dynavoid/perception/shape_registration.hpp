// Translation between two views of one obstacle's surface (shape.velocity): a
// trimmed point-to-point ICP that solves for a translation only. Plain data in,
// data out; its scratch buffers are reused from call to call.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dynavoid/perception/params.hpp"

namespace dynavoid::perception {

/// Finds d so that `from` moved by d lies on `to`, starting at `guess`: each round
/// pairs every point of `to` with its nearest point of `from` + d within the round's
/// pairing distance and moves d by the mean of those pairs' offsets. A walker's
/// swinging limbs and the parts seen in one view only are left out by the shrinking
/// distance, so the surface common to both views carries the estimate. With voxel
/// filtered clouds the pairs' mean offset snaps towards the voxel lattice (every
/// voxel centroid's nearest partner is a whole number of voxels away), so the result
/// is the difference of the centroids of that common surface: the points of `to`
/// with a partner within common_radius, against the points of `from` that are such
/// partners. As the view turns, the visible front slides round a rounded body, as
/// the track point does; the tracker adds the track point's view correction to
/// the result with shape.view_correction.
class ShapeRegistration {
 public:
  explicit ShapeRegistration(const ShapeParams& p = {}) : p_(p) {}
  std::optional<Eigen::Vector3d> translation(const std::vector<Eigen::Vector3f>& from,
                                             const std::vector<Eigen::Vector3f>& to,
                                             const Eigen::Vector3d& guess);
  /// Share of `to` paired in the last round of the last call.
  double inlier_share() const { return inlier_share_; }

 private:
  ShapeParams p_;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<std::uint32_t> start_;  ///< per cell, first index into order_ (counting sort)
  std::vector<std::uint32_t> order_;  ///< `from` indices sorted by cell
  std::vector<std::uint32_t> cursor_;
  std::vector<std::uint8_t> used_;
  double inlier_share_ = 0;
};

}  // namespace dynavoid::perception
