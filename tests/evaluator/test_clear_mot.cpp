#include <gtest/gtest.h>

#include <cmath>

#include "dynavoid/evaluator/clear_mot.hpp"

using namespace dynavoid;
using namespace dynavoid::evaluator;

namespace {

GtObstacle mover(std::uint32_t id, Eigen::Vector3d c, Eigen::Vector3d v = {1, 0, 0},
                 bool visible = true) {
  GtObstacle o;
  o.id = id;
  o.is_dynamic = true;
  o.in_fov_visible = visible;
  o.centroid = c;
  o.velocity = v;
  o.aabb_min = c - Eigen::Vector3d(0.25, 0.25, 0.9);
  o.aabb_max = c + Eigen::Vector3d(0.25, 0.25, 0.9);
  return o;
}

GtObstacle box(std::uint32_t id, Eigen::Vector3d lo, Eigen::Vector3d hi) {
  GtObstacle o;
  o.id = id;
  o.is_dynamic = false;
  o.in_fov_visible = true;
  o.centroid = 0.5 * (lo + hi);
  o.velocity.setZero();
  o.aabb_min = lo;
  o.aabb_max = hi;
  return o;
}

Obstacle report(std::uint32_t id, Eigen::Vector3d p, Eigen::Vector3d v = {1, 0, 0},
                ObstacleClass cls = ObstacleClass::kDynamic) {
  Obstacle o;
  o.id = id;
  o.cls = cls;
  o.position = p;
  o.velocity = v;
  o.aabb_min = p - Eigen::Vector3d(0.3, 0.3, 0.9);
  o.aabb_max = p + Eigen::Vector3d(0.3, 0.3, 0.9);
  return o;
}

// Fixture helper: one frame = ground truth obstacles + reported obstacles at time t.
struct Seq {
  ClearMot mot;
  explicit Seq(EvaluatorParams p = {}) : mot(p) {}
  const MotFrameResult& frame(double t, std::vector<GtObstacle> truth, std::vector<Obstacle> rep) {
    GroundTruthFrame gt;
    gt.stamp = t;
    gt.obstacles = std::move(truth);
    PerceptionFrame pf;
    pf.stamp = t;
    pf.obstacles = std::move(rep);
    return mot.add_frame(gt, pf);
  }
};

}  // namespace

TEST(EvaluatorClearMot, KnownIdSwitchIsExactlyOneMismatch) {
  // GIVEN one walking target tracked as id 7 for two frames, then as id 9
  Seq s;
  s.frame(0.0, {mover(1, {5, 0, 1})}, {report(7, {5.1, 0, 1})});
  s.frame(0.1, {mover(1, {5, 0.1, 1})}, {report(7, {5.1, 0.1, 1})});
  const int f3_mismatches =  // copy: the frame result is reused by the next call
      s.frame(0.2, {mover(1, {5, 0.2, 1})}, {report(9, {5.1, 0.2, 1})}).mismatches;
  // ... and it stays 9
  s.frame(0.3, {mover(1, {5, 0.3, 1})}, {report(9, {5.1, 0.3, 1})});
  // THEN exactly one mismatch, in the third frame, and nothing else wrong
  EXPECT_EQ(f3_mismatches, 1);
  const auto& t = s.mot.totals();
  EXPECT_EQ(t.targets, 4);
  EXPECT_EQ(t.matches, 4);
  EXPECT_EQ(t.mismatches, 1);
  EXPECT_EQ(t.fn, 0);
  EXPECT_EQ(t.fp, 0);
  EXPECT_DOUBLE_EQ(*t.mota(), 1.0 - 1.0 / 4.0);
  EXPECT_DOUBLE_EQ(*t.mismatch_rate(), 0.25);
}

TEST(EvaluatorClearMot, PreviousCorrespondenceIsKeptWhileWithinThreshold) {
  // GIVEN a target matched to id 7; next frame id 7 is 0.4 m off and a new id 9 is 0.05 m off
  Seq s;
  s.frame(0.0, {mover(1, {5, 0, 1})}, {report(7, {5, 0, 1})});
  const auto& f = s.frame(0.1, {mover(1, {5, 0, 1})}, {report(9, {5.05, 0, 1}), report(7, {5.4, 0, 1})});
  // THEN the old correspondence is kept (no mismatch) and id 9 is the false positive
  EXPECT_EQ(f.matches, 1);
  EXPECT_EQ(f.mismatches, 0);
  EXPECT_EQ(f.fp, 1);
  ASSERT_EQ(f.pairs.size(), 1u);
  EXPECT_EQ(f.pairs[0].hypothesis_id, 7u);
  EXPECT_NEAR(f.pairs[0].distance_m, 0.4, 1e-12);
}

TEST(EvaluatorClearMot, MissedFrameIsOneFalseNegative) {
  // GIVEN a target seen, missed once, seen again under the same id
  Seq s;
  s.frame(0.0, {mover(1, {5, 0, 1})}, {report(7, {5, 0, 1})});
  const auto& f2 = s.frame(0.1, {mover(1, {5, 0.1, 1})}, {});
  EXPECT_EQ(f2.fn, 1);
  s.frame(0.2, {mover(1, {5, 0.2, 1})}, {report(7, {5, 0.2, 1})});
  // THEN one FN, no mismatch (same id after the gap), MOTA = 1 - 1/3
  const auto& t = s.mot.totals();
  EXPECT_EQ(t.fn, 1);
  EXPECT_EQ(t.mismatches, 0);
  EXPECT_EQ(t.fp, 0);
  EXPECT_DOUBLE_EQ(*t.fn_rate(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*t.mota(), 2.0 / 3.0);
}

TEST(EvaluatorClearMot, StaticObstacleReportedDynamicIsOneFalsePositive) {
  // GIVEN a walking target tracked correctly and a static box (wall) reported as dynamic
  Seq s;
  const auto& f = s.frame(0.0, {mover(1, {5, 0, 1}), box(2, {8, -1, 0}, {9, 1, 2})},
                          {report(7, {5, 0, 1}), report(8, {8.5, 0.2, 1}, {0.5, 0, 0})});
  // THEN one FP, recognised as a static obstacle misclassified; fp_rate = 1 / 1 target
  EXPECT_EQ(f.matches, 1);
  EXPECT_EQ(f.fp, 1);
  EXPECT_EQ(f.fp_static, 1);
  EXPECT_EQ(f.fn, 0);
  EXPECT_DOUBLE_EQ(*s.mot.totals().fp_rate(), 1.0);
  EXPECT_DOUBLE_EQ(*s.mot.totals().mota(), 0.0);
}

TEST(EvaluatorClearMot, StaticObstacleReportedStaticIsNothing) {
  Seq s;
  const auto& f = s.frame(0.0, {box(2, {8, -1, 0}, {9, 1, 2})},
                          {report(0, {8.5, 0, 1}, {0, 0, 0}, ObstacleClass::kStatic)});
  EXPECT_EQ(f.targets, 0);
  EXPECT_EQ(f.fp, 0);
  EXPECT_FALSE(s.mot.totals().mota().has_value());  // no targets: null, not 1 or NaN
  EXPECT_FALSE(s.mot.totals().motp_m().has_value());
}

TEST(EvaluatorClearMot, MotpIsTheMeanMatchedDistanceAndVelErrTheMeanVelocityError) {
  // GIVEN frame 1: errors 0.1 m and 0.3 m; frame 2: 0.2 m (hand-computed, mean 0.2 m)
  //       velocity errors |(0,0.3,0.4)| = 0.5, 0, and |(0.1,0,0)| = 0.1 -> mean 0.2 m/s
  Seq s;
  s.frame(0.0, {mover(1, {5, 0, 1}), mover(2, {6, 3, 1}, {0, -1, 0})},
          {report(7, {5.1, 0, 1}, {1, 0.3, 0.4}), report(8, {6, 3, 1.3}, {0, -1, 0})});
  s.frame(0.1, {mover(1, {5, 0.1, 1})}, {report(7, {5, 0.3, 1}, {1.1, 0, 0})});
  const auto& t = s.mot.totals();
  EXPECT_EQ(t.matches, 3);
  EXPECT_NEAR(*t.motp_m(), (0.1 + 0.3 + 0.2) / 3.0, 1e-12);
  EXPECT_NEAR(*t.vel_err_mps(), (0.5 + 0.0 + 0.1) / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(*t.mota(), 1.0);
}

TEST(EvaluatorClearMot, BeyondThresholdIsOneMissAndOneFalsePositive) {
  Seq s;
  const auto& f = s.frame(0.0, {mover(1, {5, 0, 1})}, {report(7, {5.6, 0, 1})});
  EXPECT_EQ(f.matches, 0);
  EXPECT_EQ(f.fn, 1);
  EXPECT_EQ(f.fp, 1);
  EXPECT_DOUBLE_EQ(*s.mot.totals().mota(), -1.0);  // MOTA may be negative
}

TEST(EvaluatorClearMot, OptimalAssignmentMaximisesMatches) {
  // GIVEN T1 at x=0, T2 at x=0.7, H1 at x=0.3, H2 at x=-0.4: greedy nearest would pair
  // T1-H1 (0.3) and leave T2 without a hypothesis within 0.5 m (H2 is 1.1 away)
  Seq s;
  const auto& f = s.frame(0.0, {mover(1, {0, 0, 1}), mover(2, {0.7, 0, 1})},
                          {report(11, {0.3, 0, 1}), report(12, {-0.4, 0, 1})});
  // THEN both are matched: T1-H2 (0.4) and T2-H1 (0.4)
  EXPECT_EQ(f.matches, 2);
  EXPECT_EQ(f.fn, 0);
  EXPECT_EQ(f.fp, 0);
  EXPECT_NEAR(*s.mot.totals().motp_m(), 0.4, 1e-12);
}

TEST(EvaluatorClearMot, TargetReportedStaticIsAMisclassifiedFalseNegative) {
  Seq s;
  const auto& f = s.frame(0.0, {mover(1, {5, 0, 1})},
                          {report(0, {5.1, 0, 1}, {0, 0, 0}, ObstacleClass::kStatic)});
  EXPECT_EQ(f.fn, 1);
  EXPECT_EQ(f.fn_misclassified, 1);
  EXPECT_EQ(f.fp, 0);  // a static report is not a hypothesis
}

TEST(EvaluatorClearMot, MoverOutsideTheFovIsNotATarget) {
  // GIVEN a mover out of the FOV, still reported by the tracker
  EvaluatorParams p;
  Seq s(p);
  const auto& f = s.frame(0.0, {mover(1, {5, 0, 1}, {1, 0, 0}, false)}, {report(7, {5, 0, 1})});
  // THEN it is neither a target nor (dont_care_hidden_movers) a false positive
  EXPECT_EQ(f.targets, 0);
  EXPECT_EQ(f.fn, 0);
  EXPECT_EQ(f.fp, 0);
  EXPECT_EQ(f.dont_care, 1);
  // AND with dont_care_hidden_movers off it is a false positive
  p.dont_care_hidden_movers = false;
  Seq strict(p);
  EXPECT_EQ(strict.frame(0.0, {mover(1, {5, 0, 1}, {1, 0, 0}, false)}, {report(7, {5, 0, 1})}).fp, 1);
}

TEST(EvaluatorClearMot, NanObstaclesAreSkippedAndCounted) {
  Seq s;
  const double nan = std::nan("");
  const auto& f = s.frame(0.0, {mover(1, {5, 0, 1}), mover(2, {nan, 0, 1})},
                          {report(7, {5, 0, 1}), report(8, {nan, 0, 0})});
  EXPECT_EQ(f.targets, 1);
  EXPECT_EQ(f.matches, 1);
  EXPECT_EQ(f.fp, 0);
  EXPECT_EQ(s.mot.totals().skipped_obstacles, 2);
}
