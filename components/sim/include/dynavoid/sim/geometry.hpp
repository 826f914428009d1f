// Solid primitives and their ray intersections, normals, distances and bounding
// boxes. Every obstacle of the sim world is a union of such parts (a human is
// seven). Rays are o + t d with d not necessarily unit length, so with the camera's
// per-pixel directions d = ((u-cx)/fx, (v-cy)/fy, 1) the returned t is the z-depth.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dynavoid::sim {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

enum class PartKind : std::uint8_t { kSphere, kBox, kEllipsoid, kCylinder, kCapsule };

/// One solid. Fields by kind:
///  - sphere:    c centre, half = (r, r, r)
///  - box:       c centre, R box->parent rotation, half = half extents (oriented box)
///  - ellipsoid: c centre, R, half = semi-axes
///  - cylinder:  c centre, R (axis = R.col(2)), half = (r, r, half height)
///  - capsule:   segment c..b, half.x() = radius
struct Part {
  PartKind kind = PartKind::kSphere;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Ones();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();

  static Part sphere(const Eigen::Vector3d& c, double r);
  static Part box(const Eigen::Vector3d& c, const Eigen::Vector3d& half,
                  const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity());
  static Part ellipsoid(const Eigen::Vector3d& c, const Eigen::Vector3d& semi_axes,
                        const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity());
  /// Vertical (along R.col(2)) cylinder of radius r and full height h.
  static Part cylinder(const Eigen::Vector3d& c, double r, double h,
                       const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity());
  static Part capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r);
};

/// Smallest t >= 0 where the ray o + t d enters the part; 0 when o is inside; kNoHit
/// when the ray misses or the part is behind.
double intersect(const Part& part, const Eigen::Vector3d& o, const Eigen::Vector3d& d);

/// Outward unit normal at a point p on (or near) the surface.
Eigen::Vector3d normal_at(const Part& part, const Eigen::Vector3d& p);

/// Signed distance from p to the surface (negative inside). Exact for sphere, box,
/// cylinder and capsule; for the ellipsoid the first-order approximation
/// k0 (k0 - 1) / k1 (k0 = |p/r|, k1 = |p/r^2| in the ellipsoid frame), which is exact
/// on the surface and for spheres.
double signed_distance(const Part& part, const Eigen::Vector3d& p);

/// Axis-aligned bounding box of the part, exact for every kind.
void part_aabb(const Part& part, Eigen::Vector3d& lo, Eigen::Vector3d& hi);

/// The part moved by T (T * part).
Part transformed(const Part& part, const Eigen::Isometry3d& T);

}  // namespace dynavoid::sim
