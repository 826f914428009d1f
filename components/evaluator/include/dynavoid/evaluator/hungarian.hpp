// Optimal assignment (Hungarian / Kuhn-Munkres algorithm, O(n^2 m) with potentials)
// for the CLEAR MOT correspondence step. Small n; buffers are reused between calls.
#pragma once

#include <vector>

namespace dynavoid::evaluator {

class HungarianSolver {
 public:
  /// Minimises the sum of cost[r * cols + c] over an assignment of rows to columns
  /// in which every row (when rows <= cols) or every column (when rows > cols) is
  /// assigned exactly once. cost is row-major, rows x cols, all entries finite (a
  /// forbidden pair is a large finite cost chosen by the caller).
  /// row_to_col[r] = assigned column, or -1 for rows left out (rows > cols).
  /// Returns the total cost of the assignment (0 for an empty matrix).
  double solve(const std::vector<double>& cost, int rows, int cols, std::vector<int>& row_to_col);

 private:
  std::vector<double> u_, v_, minv_;
  std::vector<int> p_, way_;
  std::vector<char> used_;
};

}  // namespace dynavoid::evaluator
