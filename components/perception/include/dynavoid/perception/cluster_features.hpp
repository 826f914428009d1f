// Per-cluster statistics: the feature vector (eq. 1), the AABB, the cluster mean
// (the position observation p^m_2) and the track point \hat{p}^m_2 (paper 3.2).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "dynavoid/common/types.hpp"
#include "dynavoid/perception/params.hpp"

namespace dynavoid::perception {

inline constexpr int kFeatureSize = 11;
/// fte(ob) = [len, V_P (3), V, M_C (3), V_C (3)] (eq. 1), each element in [0, 1]:
///   len / feature.max_points, V_P / feature.max_variance, V / feature.max_volume,
///   M_C / 255, V_C / (255^2 / 4); every element clipped to [0, 1].
using FeatureVector = std::array<double, kFeatureSize>;

/// d_fte = ||fte(a) - fte(b)||_2 (paper 3.1).
double feature_distance(const FeatureVector& a, const FeatureVector& b);
/// ||M_C(a) - M_C(b)||_2: the colour-mean part of fte alone, which occlusion leaves
/// (the visible part's size, spread and volume change with it).
double color_distance(const FeatureVector& a, const FeatureVector& b);

/// What one current cluster ob_2k contributes to the tracker.
struct ClusterObservation {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< mean of all points, E
  /// p^m_2, the observed position (E): the mean (the paper), with
  /// position_vertical_from_aabb its height is the AABB's mid-height, and with
  /// occlusion_completion k > 0 it is moved away from the camera along its viewing
  /// ray by k times half the cluster's horizontal image extent (in metres at its
  /// depth): the hidden back of a body about as deep as it is wide.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_max = Eigen::Vector3d::Zero();
  FeatureVector feature{};
  /// \hat{p}^m_2: centre of the n_c points closest along the camera z inside the
  /// middle part of the cluster (image AABB shrunk by alpha), E. Only points in the
  /// FOV overlap are candidates when use_fov_overlap. With track_point_bearing
  /// middle / cluster, its bearing is that of the middle part's / the cluster's
  /// overlap centroid and only its camera depth is the n_c closest points' mean.
  Eigen::Vector3d track_point = Eigen::Vector3d::Zero();
  bool has_track_point = false;
  /// Mean of the cluster's points inside the FOV overlap (the velocity source when
  /// use_track_point is false); the full mean when use_fov_overlap is false.
  Eigen::Vector3d overlap_mean = Eigen::Vector3d::Zero();
  double overlap_fraction = 1.0;  ///< share of the points inside the FOV overlap
  /// False for a newly appeared obstacle (overlap_fraction < min_overlap_fraction)
  /// or one without a track point: it is tracked and reported, but gives no
  /// displacement sample.
  bool observable = false;
  std::uint32_t point_count = 0;
  bool static_prior = false;  ///< most of its points lie in occupied static-map voxels
  /// Image extent in normalised coordinates (x/z, y/z); lo > hi when empty.
  float u_lo = 1, u_hi = -1, v_lo = 1, v_hi = -1;
  /// Silhouette edges (edge_velocity): the cluster's leftmost [0] and rightmost [1]
  /// image points (smallest / largest x/z), in E, moved along their viewing rays to
  /// the track point's depth. edge_hidden[s]: that edge is not the obstacle's own (the
  /// image border, or a nearer surface just beyond it, hides the obstacle there);
  /// set by Perception from its depth image.
  std::array<Eigen::Vector3d, 2> edge{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<bool, 2> edge_hidden{false, false};
  /// edge_occluded[s]: a surface nearer than the cluster by edge_occluder_margin lies
  /// just beyond that edge (whether or not edge_occluders counts it as hidden).
  std::array<bool, 2> edge_occluded{false, false};
  float near_depth = 0;  ///< m, the track point's camera depth (closest points' mean z)
  /// Unit viewing ray from the optical centre to the track point (E), and how far
  /// behind the track point the cluster's outline lies along the camera z (its
  /// extremal points' mean depth minus the track point's, in [0, half its width]):
  /// track_point_view_correction.
  Eigen::Vector3d ray = Eigen::Vector3d::UnitX();
  double silhouette_offset = 0;
  /// The cluster's points (E), at most shape.max_points of them (shape.velocity);
  /// null when off.
  std::shared_ptr<const std::vector<Eigen::Vector3f>> shape;
};

/// Computes ClusterObservation from a cluster's points; reuses its scratch buffer.
class ClusterFeatureExtractor {
 public:
  explicit ClusterFeatureExtractor(const PerceptionParams& p) : p_(p) {}

  /// points: world points (E); cam: the same points in the current camera frame;
  /// overlap: FOV-overlap mask (1 = inside both views); idx[0..count): the cluster;
  /// camera_centre: the optical centre in E (the track point's viewing ray).
  void compute(const std::vector<PointRGB>& points, const std::vector<Eigen::Vector3f>& cam,
               const std::vector<std::uint8_t>& overlap, const std::uint32_t* idx,
               std::size_t count, const Eigen::Vector3d& camera_centre,
               ClusterObservation& out);

 private:
  const PerceptionParams& p_;
  std::vector<std::pair<float, std::uint32_t>> candidates_;
  std::vector<float> us_, vs_;  ///< image coordinates (track_point_window_quantile)
};

}  // namespace dynavoid::perception
