// Ray/shape intersections, distances and bounding boxes against hand-computed cases.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "dynavoid/sim/geometry.hpp"

using dynavoid::sim::intersect;
using dynavoid::sim::kNoHit;
using dynavoid::sim::Part;
using Eigen::Vector3d;

namespace {
const Vector3d kO = Vector3d::Zero();
Eigen::Matrix3d yaw(double deg) {
  return Eigen::AngleAxisd(deg * M_PI / 180, Vector3d::UnitZ()).toRotationMatrix();
}
}  // namespace

TEST(SimGeometry, SphereHitMissInsideAndUnnormalisedDirection) {
  // GIVEN a sphere of radius 1 at x = 5
  const Part s = Part::sphere({5, 0, 0}, 1);
  // THEN a ray along +x enters at t = 4, with d = 2 e_x at t = 2 (t is in units of d)
  EXPECT_NEAR(intersect(s, kO, {1, 0, 0}), 4.0, 1e-12);
  EXPECT_NEAR(intersect(s, kO, {2, 0, 0}), 2.0, 1e-12);
  EXPECT_EQ(intersect(s, kO, {0, 1, 0}), kNoHit);
  EXPECT_EQ(intersect(s, kO, {-1, 0, 0}), kNoHit);  // behind
  EXPECT_EQ(intersect(s, {5, 0, 0}, {1, 0, 0}), 0.0);  // inside
  // A ray grazing at height 0.6: enters at x = 5 - sqrt(1 - 0.36) = 4.2.
  EXPECT_NEAR(intersect(s, {0, 0, 0.6}, {1, 0, 0}), 4.2, 1e-12);
}

TEST(SimGeometry, AxisAlignedAndOrientedBox) {
  const Part b = Part::box({5, 0, 0}, {1, 2, 3});
  EXPECT_NEAR(intersect(b, kO, {1, 0, 0}), 4.0, 1e-12);
  EXPECT_NEAR(intersect(b, kO, {1, 0.25, 0}), 4.0, 1e-12);  // face x = 4 at y = 1
  EXPECT_EQ(intersect(b, kO, {1, 0.6, 0}), kNoHit);          // y = 2.4 at x = 4 and beyond
  EXPECT_NEAR(intersect(b, {5, -10, 0}, {0, 1, 0}), 8.0, 1e-12);
  // A unit-half cube turned 45 deg about z shows its edge at 5 - sqrt(2).
  const Part r = Part::box({5, 0, 0}, {1, 1, 1}, yaw(45));
  EXPECT_NEAR(intersect(r, kO, {1, 0, 0}), 5 - std::sqrt(2.0), 1e-12);
}

TEST(SimGeometry, Ellipsoid) {
  const Part e = Part::ellipsoid({0, 0, 5}, {1, 2, 3});
  EXPECT_NEAR(intersect(e, kO, {0, 0, 1}), 2.0, 1e-12);
  EXPECT_NEAR(intersect(e, {0, -10, 5}, {0, 1, 0}), 8.0, 1e-12);
  EXPECT_NEAR(intersect(e, {-10, 0, 5}, {1, 0, 0}), 9.0, 1e-12);
  // Rotated 90 deg about z: the 2 m semi-axis now lies along x.
  const Part r = Part::ellipsoid({0, 0, 5}, {1, 2, 3}, yaw(90));
  EXPECT_NEAR(intersect(r, {-10, 0, 5}, {1, 0, 0}), 8.0, 1e-12);
}

TEST(SimGeometry, VerticalCylinderSideAndCaps) {
  const Part c = Part::cylinder({3, 0, 0}, 0.5, 2.0);  // z in [-1, 1]
  EXPECT_NEAR(intersect(c, kO, {1, 0, 0}), 2.5, 1e-12);
  EXPECT_NEAR(intersect(c, {3, 0, 5}, {0, 0, -1}), 4.0, 1e-12);  // top cap z = 1
  EXPECT_EQ(intersect(c, {0, 0, 1.5}, {1, 0, 0}), kNoHit);
  // Slanted ray through the top cap: from (3, 0, 3) along (0.1, 0, -1) reaches z = 1 at
  // t = 2, x = 3.2 (inside the radius).
  EXPECT_NEAR(intersect(c, {3, 0, 3}, {0.1, 0, -1}), 2.0, 1e-12);
}

TEST(SimGeometry, CapsuleBodyAndEndCaps) {
  const Part k = Part::capsule({0, 0, -1}, {0, 0, 1}, 0.5);
  EXPECT_NEAR(intersect(k, {-5, 0, 0}, {1, 0, 0}), 4.5, 1e-12);
  // At height 1.3 the ray meets the top sphere: x = -sqrt(0.25 - 0.09) = -0.4.
  EXPECT_NEAR(intersect(k, {-5, 0, 1.3}, {1, 0, 0}), 4.6, 1e-12);
  EXPECT_NEAR(intersect(k, {0, 0, 5}, {0, 0, -1}), 3.5, 1e-12);
  EXPECT_EQ(intersect(k, {-5, 0, 1.6}, {1, 0, 0}), kNoHit);
}

TEST(SimGeometry, SignedDistances) {
  const Part b = Part::box({0, 0, 0}, {1, 1, 1});
  EXPECT_NEAR(signed_distance(b, {3, 0, 0}), 2.0, 1e-12);
  EXPECT_NEAR(signed_distance(b, {2, 2, 0}), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(signed_distance(b, {0.5, 0, 0}), -0.5, 1e-12);
  const Part k = Part::capsule({0, 0, -1}, {0, 0, 1}, 0.5);
  EXPECT_NEAR(signed_distance(k, {2, 0, 0}), 1.5, 1e-12);
  EXPECT_NEAR(signed_distance(k, {0, 0, 3}), 1.5, 1e-12);
  const Part c = Part::cylinder({0, 0, 0}, 1.0, 2.0);
  EXPECT_NEAR(signed_distance(c, {3, 0, 3}), std::sqrt(8.0), 1e-12);
  EXPECT_NEAR(signed_distance(c, {0, 0, 3}), 2.0, 1e-12);
  const Part e = Part::ellipsoid({0, 0, 0}, {1, 2, 3});
  EXPECT_NEAR(signed_distance(e, {0, 0, 5}), 2.0, 1e-12);  // exact along an axis
  EXPECT_NEAR(signed_distance(e, {4, 0, 0}), 3.0, 1e-12);
  EXPECT_LT(signed_distance(e, {0, 1, 0}), 0.0);
  // Off the axes the outside distance is exact too: against a dense search over the
  // surface, for the crossers' 0.5 x 0.5 x 1.8 m ellipsoid near its pointed end (where
  // a first-order estimate is furthest off) and for a rotated, offset one.
  const auto brute = [](const Part& p, const Vector3d& q) {
    double best = 1e9;
    const int n = 1500;
    for (int i = 0; i <= n; ++i) {
      const double th = M_PI * i / n;
      for (int j = 0; j < 2 * n; ++j) {
        const double ph = M_PI * j / n;
        const Vector3d s(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        best = std::min(best, (p.c + p.R * s.cwiseProduct(p.half) - q).norm());
      }
    }
    return best;
  };
  const Part h = Part::ellipsoid({0, 0, 0.9}, {0.25, 0.25, 0.9});
  const Part r = Part::ellipsoid({1, -2, 0.5}, {0.3, 0.8, 0.5}, yaw(30));
  for (const auto& [part, q] : std::vector<std::pair<Part, Vector3d>>{
           {h, {0.3, 0.0, 1.65}}, {h, {0.35, 0.2, 1.9}}, {h, {0.4, -0.1, 0.2}},
           {r, {1.8, -1.0, 0.9}}, {r, {0.0, -3.5, 0.0}}}) {
    const double d = signed_distance(part, q);
    EXPECT_NEAR(d, brute(part, q), 2e-5) << q.transpose();
    EXPECT_GT(d, 0.0);
  }
  EXPECT_NEAR(signed_distance(Part::sphere({1, 1, 1}, 0.5), {1, 1, 3}), 1.5, 1e-12);
}

TEST(SimGeometry, BoundingBoxesOfRotatedParts) {
  Vector3d lo, hi;
  part_aabb(Part::ellipsoid({0, 0, 0}, {2, 1, 1}, yaw(90)), lo, hi);
  EXPECT_NEAR(hi.x(), 1.0, 1e-12);
  EXPECT_NEAR(hi.y(), 2.0, 1e-12);
  part_aabb(Part::box({0, 0, 0}, {1, 1, 1}, yaw(45)), lo, hi);
  EXPECT_NEAR(hi.x(), std::sqrt(2.0), 1e-12);
  part_aabb(Part::capsule({0, 0, 0}, {1, 2, 3}, 0.5), lo, hi);
  EXPECT_NEAR(lo.x(), -0.5, 1e-12);
  EXPECT_NEAR(hi.z(), 3.5, 1e-12);
  part_aabb(Part::cylinder({0, 0, 0}, 0.5, 2.0), lo, hi);
  EXPECT_NEAR(hi.x(), 0.5, 1e-12);
  EXPECT_NEAR(hi.z(), 1.0, 1e-12);
}

TEST(SimGeometry, NormalsPointOutward) {
  EXPECT_TRUE(normal_at(Part::box({5, 0, 0}, {1, 2, 3}), {4, 0.5, 0}).isApprox(Vector3d(-1, 0, 0)));
  EXPECT_TRUE(normal_at(Part::sphere({0, 0, 0}, 2), {0, 2, 0}).isApprox(Vector3d(0, 1, 0)));
  EXPECT_TRUE(normal_at(Part::cylinder({0, 0, 0}, 1, 2), {0, 0, 1}).isApprox(Vector3d(0, 0, 1)));
  EXPECT_TRUE(normal_at(Part::capsule({0, 0, -1}, {0, 0, 1}, 0.5), {0.5, 0, 0.2}).isApprox(Vector3d(1, 0, 0)));
}
