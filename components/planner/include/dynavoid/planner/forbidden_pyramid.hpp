// The forbidden pyramid of one obstacle (paper section 4.1, Fig. "forbidden pyramids",
// eq. 11-15, 19), in relative-velocity space.
//
// Apex: the compensated vehicle position p̂_n. Base: the silhouette rectangle of the
// obstacle AABB inflated by r_safe = r_uav + epsilon (eq. 19), "as seen in the
// projection plane to the camera": the plane through the box centre perpendicular to
// the line of sight p̂_n -> centre. The frame is forward f = line of sight, right
// r = f x z (f x x when f is vertical), up u = r x f. Each of the 8 inflated corners
// is projected centrally from the apex onto that plane (tangents (w.r)/(w.f),
// (w.u)/(w.f), w = corner - apex) and the base is the rectangle of the extremes.
// Central (not orthographic) projection makes the pyramid contain the whole box: an
// orthographic silhouette would miss the near corners of a box seen from close by.
// When a corner lies (almost) behind the apex along f (long box seen from its side),
// f is replaced by the direction to the closest box point, which keeps every corner in
// front of the apex (supporting-plane property of convex sets).
//
// A relative velocity v_rel = v - v_obs (v_obs = 0 for static obstacles) is in
// collision when the ray p̂_n + v_rel t lies strictly inside the 4 side planes AND it
// reaches the nearest depth of the box, d_near = min over corners of (corner - apex).f,
// within the horizon: (v_rel . f) * horizon >= d_near. Farther-in-time encounters are
// ignored (they are re-checked every step).
//
// Velocity uncertainty (extension): when the obstacle's velocity is known only to within
// a horizontal disc of radius delta (m/s) about v_obs, a relative velocity is in collision
// when some velocity in the disc puts it in the pyramid: the pyramid's Minkowski sum with
// the disc. Each side plane moves outward by delta |n_xy| (the disc's support along its
// unit normal n), and the horizon test takes (v_rel . f + delta |f_xy|). delta = 0 is the
// paper's pyramid.
//
// When the apex is already inside the inflated box there is no pyramid: the obstacle
// becomes an "escape" constraint along the exit normal n_e of the nearest face:
// v_rel is violating unless v_rel . n_e >= escape_speed, and the single proposal sets
// that component to escape_speed (cost = the change).
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dynavoid::planner {

/// One proposed relative velocity (eq. 15) with its acceleration cost (eq. 14).
struct PyramidProposal {
  Eigen::Vector3d v_rel = Eigen::Vector3d::Zero();  ///< v_pi, relative, m/s
  double cost = 0;                                  ///< a_ci, m/s
  Eigen::Vector3d exit_normal = Eigen::Vector3d::Zero();  ///< kInside: the face it leaves by
};

class ForbiddenPyramid {
 public:
  enum class Kind : std::uint8_t { kInvalid, kPyramid, kInside };

  /// Builds the pyramid for the INFLATED box [box_min, box_max] seen from apex.
  /// Returns kInside when the apex is inside the box (escape constraint), kInvalid for
  /// a degenerate or non-finite box.
  /// escape_faces (1-4): how many of the nearest faces an escape may leave by (faces no
  /// deeper than twice the least penetration + 0.1 m); 1 = the least-penetration face.
  /// velocity_margin (m/s, >= 0): the radius of the horizontal disc of obstacle
  /// velocities (see the file comment); 0: the paper's pyramid. No effect on kInside.
  Kind build(const Eigen::Vector3d& apex, const Eigen::Vector3d& box_min,
             const Eigen::Vector3d& box_max, double escape_speed = 1.0, int escape_faces = 1,
             double velocity_margin = 0);

  /// True when v_rel lies strictly inside all 4 side planes (kPyramid; each moved out by
  /// the velocity margin's share, see the file comment), or does not
  /// leave the box fast enough (kInside). No time horizon.
  bool contains(const Eigen::Vector3d& v_rel) const;

  /// Collision check with the time horizon (see the file comment).
  bool violated(const Eigen::Vector3d& v_rel, double horizon_s) const;

  /// Eq. 12-15: the projections of v_rel onto the 4 side planes (kPyramid, returns 4; onto
  /// the planes moved out by the velocity margin's share)
  /// or one escape proposal per allowed exit face (kInside, returns 1-4). Proposals lie a hair (1e-6 m/s)
  /// outside their plane so that they test as safe for this pyramid.
  int proposals(const Eigen::Vector3d& v_rel, std::array<PyramidProposal, 4>& out) const;

  Kind kind() const { return kind_; }
  const Eigen::Vector3d& apex() const { return apex_; }
  /// Eq. 11: base vertices vt_1..vt_4 (i = 0..3), E, m.
  const Eigen::Vector3d& vertex(int i) const { return vt_[i]; }
  /// Eq. 12: C^p of side i (triangle apex, vt_i, vt_{i+1}), oriented outward.
  const Eigen::Vector3d& plane_normal(int i) const { return C_[i]; }
  /// Eq. 13: c^p_d = -C^p . p̂_n.
  double plane_offset(int i) const { return cd_[i]; }
  const Eigen::Vector3d& forward() const { return f_; }
  double near_depth() const { return near_depth_; }
  double velocity_margin() const { return margin_; }
  const Eigen::Vector3d& exit_normal() const { return exit_n_; }

 private:
  Kind kind_ = Kind::kInvalid;
  Eigen::Vector3d apex_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_ = Eigen::Vector3d::UnitX();
  std::array<Eigen::Vector3d, 4> vt_{};
  std::array<Eigen::Vector3d, 4> C_{};   // eq. 12, outward
  std::array<Eigen::Vector3d, 4> n_{};   // unit outward normals
  std::array<double, 4> cd_{};           // eq. 13
  std::array<double, 4> shift_{};        // velocity margin x |n_xy|, m/s, per side
  double f_shift_ = 0;                   // velocity margin x |f_xy|, m/s
  double margin_ = 0;
  double near_depth_ = 0;
  Eigen::Vector3d exit_n_ = Eigen::Vector3d::Zero();   // least-penetration face
  std::array<Eigen::Vector3d, 4> exits_{};             // allowed exit faces, nearest first
  int n_exits_ = 0;
  double escape_speed_ = 1.0;
};

}  // namespace dynavoid::planner
