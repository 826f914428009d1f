#include <gtest/gtest.h>

#include "dynavoid/evaluator/stats.hpp"

using dynavoid::evaluator::percentile_nearest_rank_copy;

TEST(EvaluatorPercentile, NearestRankDefinition) {
  // GIVEN the textbook nearest-rank example {15, 20, 35, 40, 50} (shuffled)
  const std::vector<double> v = {40, 15, 50, 35, 20};
  // THEN p = ceil(p/100 * 5)-th smallest
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(v, 5), 15);    // rank 1
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(v, 30), 20);   // rank 2
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(v, 40), 20);   // rank 2 exactly
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(v, 50), 35);   // rank 3
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(v, 99), 50);   // rank 5
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(v, 100), 50);
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(v, 0), 15);
}

TEST(EvaluatorPercentile, P99OfHundredSamplesIsThe99th) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // 1..100
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(v, 99), 99);
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(v, 50), 50);
  // 10 samples: p30 is rank 3 despite 0.3 * 10 not being exactly 3 in floating point
  std::vector<double> w = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(w, 30), 3);
  EXPECT_DOUBLE_EQ(*percentile_nearest_rank_copy(w, 99), 10);
}

TEST(EvaluatorPercentile, EmptyIsNull) {
  EXPECT_FALSE(percentile_nearest_rank_copy({}, 50).has_value());
}
