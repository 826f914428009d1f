#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "dynavoid/evaluator/hungarian.hpp"

using dynavoid::evaluator::HungarianSolver;

namespace {
// Brute force: the minimum over all injective maps of the smaller side into the larger.
double brute_force(const std::vector<double>& c, int rows, int cols) {
  const bool t = rows > cols;
  const int n = t ? cols : rows, m = t ? rows : cols;
  std::vector<int> perm(m);
  std::iota(perm.begin(), perm.end(), 0);
  double best = 1e300;
  do {  // every permutation of columns; the first n are the assignment
    double s = 0;
    for (int i = 0; i < n; ++i) s += t ? c[perm[i] * cols + i] : c[i * cols + perm[i]];
    best = std::min(best, s);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}
}  // namespace

TEST(EvaluatorHungarian, KnownThreeByThree) {
  // GIVEN rows (4 1 3) (2 0 5) (3 2 2): of the 6 permutations the cheapest is
  // r0->c1 (1) + r1->c0 (2) + r2->c2 (2) = 5 (the next best is 6)
  const std::vector<double> c = {4, 1, 3, 2, 0, 5, 3, 2, 2};
  HungarianSolver h;
  std::vector<int> a;
  EXPECT_DOUBLE_EQ(h.solve(c, 3, 3, a), 5.0);
  EXPECT_EQ(a, (std::vector<int>{1, 0, 2}));
}

TEST(EvaluatorHungarian, RectangularLeavesRowsOut) {
  // GIVEN 3 rows, 1 column: only the cheapest row is assigned
  const std::vector<double> c = {5, 1, 3};
  HungarianSolver h;
  std::vector<int> a;
  EXPECT_DOUBLE_EQ(h.solve(c, 3, 1, a), 1.0);
  EXPECT_EQ(a, (std::vector<int>{-1, 0, -1}));
}

TEST(EvaluatorHungarian, EmptyMatrix) {
  HungarianSolver h;
  std::vector<int> a;
  EXPECT_DOUBLE_EQ(h.solve({}, 0, 4, a), 0.0);
  EXPECT_TRUE(a.empty());
  EXPECT_DOUBLE_EQ(h.solve({}, 2, 0, a), 0.0);
  EXPECT_EQ(a, (std::vector<int>{-1, -1}));
}

TEST(EvaluatorHungarian, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::uniform_int_distribution<int> dim(1, 6);
  HungarianSolver h;  // reused across sizes on purpose
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = dim(rng), cols = dim(rng);
    std::vector<double> c(rows * cols);
    for (auto& x : c) x = (trial % 3 == 0) ? std::round(u(rng)) : u(rng);  // ties too
    std::vector<int> a;
    const double got = h.solve(c, rows, cols, a);
    ASSERT_NEAR(got, brute_force(c, rows, cols), 1e-9) << rows << "x" << cols;
    // The returned assignment is consistent with the returned cost and injective.
    double s = 0;
    std::vector<int> used(cols, 0);
    int assigned = 0;
    for (int r = 0; r < rows; ++r) {
      if (a[r] < 0) continue;
      ++assigned;
      s += c[r * cols + a[r]];
      ASSERT_EQ(used[a[r]]++, 0);
    }
    ASSERT_EQ(assigned, std::min(rows, cols));
    ASSERT_NEAR(s, got, 1e-9);
  }
}
