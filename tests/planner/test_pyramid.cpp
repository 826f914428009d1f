// Forbidden pyramid geometry and proposals (eq. 11-15, 19), hand-computed.
#include <gtest/gtest.h>

#include <cmath>

#include "dynavoid/planner/forbidden_pyramid.hpp"

using namespace dynavoid::planner;
using Eigen::Vector3d;

namespace {
// Raw box centred at (5,0,0), half extents (0.5, 0.4, 1.1); inflated by r_safe = 0.30
// (eq. 19): [4.2, 5.8] x [-0.7, 0.7] x [-1.4, 1.4]. Seen from the origin along +x, the
// corners' central projection gives tangents |y/x| <= 0.7/4.2 = 1/6 and
// |z/x| <= 1.4/4.2 = 1/3: side planes y = +-x/6 and z = +-x/3.
ForbiddenPyramid straight_ahead_box() {
  ForbiddenPyramid p;
  const Vector3d r(0.30, 0.30, 0.30);
  EXPECT_EQ(p.build(Vector3d::Zero(), Vector3d(4.5, -0.4, -1.1) - r, Vector3d(5.5, 0.4, 1.1) + r),
            ForbiddenPyramid::Kind::kPyramid);
  return p;
}
}  // namespace

TEST(PlannerPyramid, BaseVerticesAreTheSilhouetteRectangleOnTheCentrePlane) {
  // GIVEN a box straight ahead
  const ForbiddenPyramid p = straight_ahead_box();
  // THEN the base (eq. 11) lies on x = 5 with corners at y = +-5/6, z = +-5/3
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(p.vertex(i).x(), 5.0, 1e-12);
    EXPECT_NEAR(std::abs(p.vertex(i).y()), 5.0 / 6.0, 1e-12);
    EXPECT_NEAR(std::abs(p.vertex(i).z()), 5.0 / 3.0, 1e-12);
  }
  EXPECT_NEAR(p.near_depth(), 4.2, 1e-12);
  // AND every inflated corner is inside the closed pyramid (it covers the whole box)
  for (double x : {4.2, 5.8})
    for (double y : {-0.7, 0.7})
      for (double z : {-1.4, 1.4}) {
        const Vector3d c(x, y, z);
        for (int i = 0; i < 4; ++i)
          EXPECT_LE(p.plane_normal(i).dot(c) + p.plane_offset(i), 1e-9);
      }
}

TEST(PlannerPyramid, FourProposalsAndCostsOfEq12To15) {
  // GIVEN v_rel = (3, 0, 0) toward the box (static obstacle: v_rel = v'_des)
  const ForbiddenPyramid p = straight_ahead_box();
  const Vector3d v_rel(3, 0, 0);
  ASSERT_TRUE(p.contains(v_rel));
  std::array<PyramidProposal, 4> props;
  // WHEN the proposals are computed
  ASSERT_EQ(p.proposals(v_rel, props), 4);
  // THEN, by hand: plane y = x/6 has unit normal (-1, 6, 0)/sqrt(37); the distance of
  // (3,0,0) to it is 3/sqrt(37) (eq. 14), the foot point (eq. 15) is
  // (3,0,0) + 3/37 (-1, 6, 0) = (108/37, 18/37, 0). Plane z = x/3: normal (-1,0,3)/sqrt(10),
  // cost 3/sqrt(10), foot (3,0,0) + 3/10 (-1,0,3) = (2.7, 0, 0.9).
  int n_y = 0, n_z = 0;
  for (const auto& pr : props) {
    if (std::abs(pr.v_rel.z()) < 1e-4) {
      ++n_y;
      EXPECT_NEAR(pr.cost, 3.0 / std::sqrt(37.0), 1e-9);
      EXPECT_NEAR(pr.v_rel.x(), 108.0 / 37.0, 1e-5);
      EXPECT_NEAR(std::abs(pr.v_rel.y()), 18.0 / 37.0, 1e-5);
    } else {
      ++n_z;
      EXPECT_NEAR(pr.cost, 3.0 / std::sqrt(10.0), 1e-9);
      EXPECT_NEAR(pr.v_rel.x(), 2.7, 1e-5);
      EXPECT_NEAR(std::abs(pr.v_rel.z()), 0.9, 1e-5);
      EXPECT_NEAR(pr.v_rel.y(), 0.0, 1e-9);
    }
    // AND each proposal is outside (on the boundary of) the pyramid
    EXPECT_FALSE(p.contains(pr.v_rel));
  }
  EXPECT_EQ(n_y, 2);
  EXPECT_EQ(n_z, 2);
}

TEST(PlannerPyramid, TimeHorizonLimitsTheCheck) {
  const ForbiddenPyramid p = straight_ahead_box();
  // (3,0,0) reaches the near depth 4.2 m after 1.4 s.
  EXPECT_TRUE(p.violated(Vector3d(3, 0, 0), 1.5));
  EXPECT_FALSE(p.violated(Vector3d(3, 0, 0), 1.3));
  // Pointing away or beside the box is never violated.
  EXPECT_FALSE(p.violated(Vector3d(-3, 0, 0), 100));
  EXPECT_FALSE(p.violated(Vector3d(3, 0.6, 0), 100));  // slope 0.2 > 1/6
  EXPECT_TRUE(p.violated(Vector3d(3, 0.4, 0), 100));   // slope 0.133 < 1/6
}

TEST(PlannerPyramid, CloseBoxIsCoveredByCentralProjection) {
  // GIVEN a wide box close by and off to the side (an orthographic silhouette would
  // miss its near corners)
  ForbiddenPyramid p;
  const Vector3d lo(1.0, -0.5, -0.5), hi(3.0, 2.5, 0.5);
  ASSERT_EQ(p.build(Vector3d::Zero(), lo, hi), ForbiddenPyramid::Kind::kPyramid);
  // THEN every ray to a box corner is inside (or on) the pyramid
  for (int k = 0; k < 8; ++k) {
    const Vector3d c((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
    for (int i = 0; i < 4; ++i) EXPECT_LE(p.plane_normal(i).normalized().dot(c), 1e-9);
  }
}

TEST(PlannerPyramid, InsideTheInflatedBoxGivesAnEscapeConstraint) {
  // GIVEN the apex 0.1 m inside the -y face of a box
  ForbiddenPyramid p;
  ASSERT_EQ(p.build(Vector3d(0, -0.9, 0), Vector3d(-1, -1, -1), Vector3d(1, 1, 1), 1.0),
            ForbiddenPyramid::Kind::kInside);
  // THEN the exit normal is -y; standing still violates; leaving at 1 m/s does not
  EXPECT_NEAR(p.exit_normal().y(), -1.0, 1e-12);
  EXPECT_TRUE(p.violated(Vector3d(2, 0, 0), 1.0));
  EXPECT_FALSE(p.violated(Vector3d(2, -1.1, 0), 1.0));
  std::array<PyramidProposal, 4> props;
  ASSERT_EQ(p.proposals(Vector3d(2, 0, 0), props), 1);
  EXPECT_NEAR(props[0].v_rel.y(), -1.0, 1e-5);
  EXPECT_NEAR(props[0].v_rel.x(), 2.0, 1e-12);
  EXPECT_NEAR(props[0].cost, 1.0, 1e-9);
}

TEST(PlannerPyramid, DegenerateOrNonFiniteBoxIsInvalid) {
  ForbiddenPyramid p;
  EXPECT_EQ(p.build(Vector3d::Zero(), Vector3d(1, 1, 1), Vector3d(1, 2, 2)),
            ForbiddenPyramid::Kind::kInvalid);
  EXPECT_EQ(p.build(Vector3d::Zero(), Vector3d(1, 1, NAN), Vector3d(2, 2, 2)),
            ForbiddenPyramid::Kind::kInvalid);
  EXPECT_FALSE(p.violated(Vector3d(1, 1, 1), 10));
}

TEST(PlannerPyramid, VelocityMarginWidensThePyramidByTheDiscOfObstacleVelocities) {
  // GIVEN the straight-ahead box, its obstacle velocity known to within 0.5 m/s
  // horizontally (a disc of radius 0.5 about the estimate)
  ForbiddenPyramid p;
  const Vector3d r(0.30, 0.30, 0.30);
  ASSERT_EQ(p.build(Vector3d::Zero(), Vector3d(4.5, -0.4, -1.1) - r, Vector3d(5.5, 0.4, 1.1) + r,
                    1.0, 1, 0.5),
            ForbiddenPyramid::Kind::kPyramid);
  EXPECT_DOUBLE_EQ(p.velocity_margin(), 0.5);
  // THEN the side plane y = x/6 (unit normal (-1, 6, 0)/sqrt(37), horizontal) moves out
  // by 0.5: (-x + 6 y)/sqrt(37) = 0.5 crosses x = 3 at y = (3 + 0.5 sqrt(37)) / 6.
  const double y_edge = (3 + 0.5 * std::sqrt(37.0)) / 6;
  EXPECT_TRUE(p.contains(Vector3d(3, y_edge - 1e-6, 0)));
  EXPECT_FALSE(p.contains(Vector3d(3, y_edge + 1e-6, 0)));
  // AND a velocity of the paper's pyramid's edge (y = 0.5) is now forbidden: an obstacle
  // velocity 0.5 m/s off the estimate puts it on the box
  ForbiddenPyramid exact;
  ASSERT_EQ(exact.build(Vector3d::Zero(), Vector3d(4.5, -0.4, -1.1) - r, Vector3d(5.5, 0.4, 1.1) + r),
            ForbiddenPyramid::Kind::kPyramid);
  EXPECT_FALSE(exact.contains(Vector3d(3, 0.51, 0)));
  EXPECT_TRUE(p.contains(Vector3d(3, 0.51, 0)));
  // AND the plane z = x/3 (unit normal (-1, 0, 3)/sqrt(10), horizontal part 1/sqrt(10))
  // moves out by only 0.5/sqrt(10), the disc being horizontal: (-x + 3 z)/sqrt(10) =
  // 0.5/sqrt(10) crosses x = 3 at z = 3.5/3.
  const double z_edge = 3.5 / 3;
  EXPECT_TRUE(p.contains(Vector3d(3, 0, z_edge - 1e-6)));
  EXPECT_FALSE(p.contains(Vector3d(3, 0, z_edge + 1e-6)));
  // AND the horizon: holding station (v_rel = 0) is inside the widened pyramid, and
  // violated when 0.5 m/s toward the vehicle reaches the near face (4.2 m) in time
  EXPECT_TRUE(p.contains(Vector3d::Zero()));
  EXPECT_FALSE(p.violated(Vector3d::Zero(), 3.0));  // 1.5 m < 4.2 m
  EXPECT_TRUE(p.violated(Vector3d::Zero(), 9.0));   // 4.5 m >= 4.2 m
  EXPECT_FALSE(exact.violated(Vector3d::Zero(), 9.0));
  // AND every proposal lies just outside the widened pyramid at its plane's distance
  std::array<PyramidProposal, 4> props;
  ASSERT_EQ(p.proposals(Vector3d(3, 0, 0), props), 4);
  for (const auto& pr : props) {
    EXPECT_FALSE(p.contains(pr.v_rel));
    EXPECT_NEAR((pr.v_rel - Vector3d(3, 0, 0)).norm(), pr.cost, 1e-5);
  }
  const double cost_y = (3 / std::sqrt(37.0)) + 0.5;  // the exact plane's distance + the margin
  int n_y = 0;
  for (const auto& pr : props)
    if (std::abs(pr.cost - cost_y) < 1e-9) ++n_y;
  EXPECT_EQ(n_y, 2);
}
