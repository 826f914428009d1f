// ShapeRegistration (shape.velocity): the translation between two views of one
// obstacle's surface, against hand-built surfaces with known motion.
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "dynavoid/perception/shape_registration.hpp"

using dynavoid::perception::ShapeParams;
using dynavoid::perception::ShapeRegistration;
using Points = std::vector<Eigen::Vector3f>;

namespace {

// The half of a sphere (centre c, radius r) that a camera at the origin sees,
// ray-cast at `px` rad a pixel and voxel filtered as dynavoid-camera does (the
// centroid of the returns in each `voxel` cube of a fixed grid).
Points seen_sphere(const Eigen::Vector3d& c, double r, double voxel, double px = 0.0035) {
  std::map<std::tuple<int, int, int>, std::pair<Eigen::Vector3d, int>> cells;
  for (double a = -0.7; a <= 0.7; a += px)
    for (double b = -0.4; b <= 0.4; b += px) {
      const Eigen::Vector3d d = Eigen::Vector3d(1, a, b).normalized();
      const double bb = d.dot(c), disc = bb * bb - c.squaredNorm() + r * r;
      if (disc < 0) continue;
      const Eigen::Vector3d p = (bb - std::sqrt(disc)) * d;
      const auto key = std::make_tuple(static_cast<int>(std::floor(p.x() / voxel)),
                                       static_cast<int>(std::floor(p.y() / voxel)),
                                       static_cast<int>(std::floor(p.z() / voxel)));
      auto it = cells.find(key);
      if (it == cells.end()) it = cells.emplace(key, std::make_pair(Eigen::Vector3d::Zero().eval(), 0)).first;
      it->second.first += p;
      ++it->second.second;
    }
  Points out;
  for (const auto& [key, e] : cells) out.push_back((e.first / e.second).cast<float>());
  return out;
}

// A person-like body at `base` (x: towards the camera's depth, y: across): a torso
// and head column 0.4 m wide from 0.9 to 1.8 m, rounded in depth, and one leg below
// it whose foot is `swing` m ahead of the hip along +y; 5 cm spacing.
Points body(const Eigen::Vector3d& base, double swing) {
  Points out;
  for (double z = 0.9; z <= 1.8 + 1e-9; z += 0.05)
    for (double y = -0.2; y <= 0.2 + 1e-9; y += 0.05)
      out.emplace_back(static_cast<float>(base.x() + 0.8 * y * y), static_cast<float>(base.y() + y),
                       static_cast<float>(base.z() + z));
  for (double z = 0.0; z < 0.9 - 1e-9; z += 0.05) {
    const double along = swing * (0.9 - z) / 0.9;  // the foot swings most
    for (double y = -0.05; y <= 0.05 + 1e-9; y += 0.05)
      out.emplace_back(static_cast<float>(base.x() + 0.05), static_cast<float>(base.y() + along + y),
                       static_cast<float>(base.z() + z));
  }
  return out;
}

Eigen::Vector3d centroid(const Points& p) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const auto& q : p) s += q.cast<double>();
  return s / static_cast<double>(p.size());
}

}  // namespace

TEST(ShapeRegistration, RecoversATranslationFromAGuessTenCentimetresOff) {
  // GIVEN the front of a sphere (r 0.25 m) 5 m ahead, then moved by d; the guess is
  // d off by (0.08, -0.06, 0.02)
  const Eigen::Vector3d c0(5.0, -0.4, 0.1), d(0.12, 0.21, -0.03);
  const Points from = seen_sphere(c0, 0.25, 0.02), to = seen_sphere(c0 + d, 0.25, 0.02);
  ShapeRegistration reg;
  const auto t = reg.translation(from, to, d + Eigen::Vector3d(0.08, -0.06, 0.02));
  // THEN the translation is d within 1 cm (4 % of the way), with most points on the
  // common surface
  ASSERT_TRUE(t.has_value());
  EXPECT_LT((*t - d).norm(), 0.01) << t->transpose();
  EXPECT_GT(reg.inlier_share(), 0.8);
}

TEST(ShapeRegistration, VoxelLatticeDoesNotPullTheResult) {
  // GIVEN a ball (r 0.25 m) 5 m ahead moving 0.3 m diagonally, 1.8 x 2.4 voxels of the
  // camera's 0.1 m grid (perception-hover's ball: 1.5 m/s over d_t), seen at 20 places
  // along its way: the pairs' mean offset snaps towards the lattice vector (2, 2)
  const Eigen::Vector3d d(0.18, 0.24, 0.0);
  ShapeRegistration reg;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d c0(5.0 + 0.037 * k, -0.5 + 0.021 * k, 0.013 * k);
    const auto t = reg.translation(seen_sphere(c0, 0.25, 0.1), seen_sphere(c0 + d, 0.25, 0.1),
                                   d + Eigen::Vector3d(0.05, -0.04, 0.0));
    ASSERT_TRUE(t.has_value()) << k;
    sum += *t - d;
    worst = std::max(worst, (*t - d).norm());
  }
  // THEN the common surface's centroids give d within 1 cm on the mean (3 % of the
  // way; the pairs' mean offset alone is 2.3 cm off across it) and 3 cm at worst
  EXPECT_LT((sum / 20).norm(), 0.01) << (sum / 20).transpose();
  EXPECT_LT(worst, 0.03);
}

TEST(ShapeRegistration, ASwingingLegDoesNotMoveTheBody) {
  // GIVEN a body 4 m ahead moving 0.24 m across the view (+y) while its leg swings
  // from 0.2 m behind the hip to 0.2 m ahead of it
  const Eigen::Vector3d base(4.0, 0.3, 0.0), d(0.0, 0.24, 0.0);
  const Points from = body(base, -0.2), to = body(base + d, 0.2);
  ShapeRegistration reg;
  const Eigen::Vector3d centroids = centroid(to) - centroid(from);
  const auto t = reg.translation(from, to, centroids);
  // THEN the registration follows the torso: under a third of the centroids' error
  // (the guess, several centimetres ahead with the leg)
  ASSERT_TRUE(t.has_value());
  const double off = (centroids - d).norm();
  std::printf("centroids %.4f m off, registration %.4f m\n", off, (*t - d).norm());
  EXPECT_GT(off, 0.04) << centroids.transpose();
  EXPECT_LT((*t - d).norm(), off / 3) << t->transpose();
}

TEST(ShapeRegistration, NoResultWithoutACommonSurface) {
  const Points a = seen_sphere({5, 0, 0}, 0.25, 0.1);
  ShapeRegistration reg;
  // empty views
  EXPECT_FALSE(reg.translation({}, a, Eigen::Vector3d::Zero()).has_value());
  EXPECT_FALSE(reg.translation(a, {}, Eigen::Vector3d::Zero()).has_value());
  // a guess that is not a number
  EXPECT_FALSE(reg.translation(a, a, Eigen::Vector3d::Constant(NAN)).has_value());
  // the second view a metre away from where the guess puts it: nothing pairs
  const Points b = seen_sphere({5, 1.0, 0}, 0.25, 0.1);
  EXPECT_FALSE(reg.translation(a, b, Eigen::Vector3d::Zero()).has_value());
  EXPECT_LT(reg.inlier_share(), 0.5);
  // the same view, no motion: zero
  const auto z = reg.translation(a, a, Eigen::Vector3d(0.03, 0.0, 0.0));
  ASSERT_TRUE(z.has_value());
  EXPECT_LT(z->norm(), 1e-3);
  // non-finite points in either view are skipped; a view of nothing else gives nothing
  Points an = a;
  an.emplace_back(NAN, 0.0f, 0.0f);
  an.emplace_back(0.0f, INFINITY, 0.0f);
  const auto zn = reg.translation(an, an, Eigen::Vector3d(0.03, 0.0, 0.0));
  ASSERT_TRUE(zn.has_value());
  EXPECT_LT(zn->norm(), 1e-3);
  EXPECT_FALSE(reg.translation(Points{Eigen::Vector3f(NAN, 0, 0)}, a, Eigen::Vector3d::Zero()).has_value());
}

TEST(ShapeRegistration, AWideClusterGetsCoarserCellsNotAHugeGrid) {
  // GIVEN a row of points 40 m long that climbs 10 m (a box of 4.7 million cells of
  // 0.15 m), moved 4 cm across itself
  const Eigen::Vector3d u = Eigen::Vector3d(1, 1, 0.25).normalized(), d(0.03, -0.03, 0.0);
  Points from, to;
  for (int i = 0; i < 800; ++i) {
    const Eigen::Vector3d p = 0.072 * i * u;
    from.push_back(p.cast<float>());
    to.push_back((p + d).cast<float>());
  }
  ShapeRegistration reg;
  const auto t = reg.translation(from, to, Eigen::Vector3d::Zero());
  // THEN it still pairs them and finds the offset across the row (along it, a row
  // of points has no shape to register)
  ASSERT_TRUE(t.has_value());
  const Eigen::Vector3d across = (*t - d) - u * u.dot(*t - d);
  EXPECT_LT(across.norm(), 0.005) << t->transpose();
}
