#include "dynavoid/evaluator/hungarian.hpp"

#include <cstddef>
#include <limits>

namespace dynavoid::evaluator {

double HungarianSolver::solve(const std::vector<double>& cost, int rows, int cols,
                              std::vector<int>& row_to_col) {
  row_to_col.assign(static_cast<std::size_t>(rows > 0 ? rows : 0), -1);
  if (rows <= 0 || cols <= 0) return 0.0;
  // The algorithm needs n <= m: work on the transpose when there are more rows.
  const bool transposed = rows > cols;
  const int n = transposed ? cols : rows;
  const int m = transposed ? rows : cols;
  auto a = [&](int i, int j) {  // 1-based i in [1,n], j in [1,m]
    return transposed ? cost[static_cast<std::size_t>(j - 1) * cols + (i - 1)]
                      : cost[static_cast<std::size_t>(i - 1) * cols + (j - 1)];
  };
  const double inf = std::numeric_limits<double>::infinity();
  u_.assign(n + 1, 0.0);
  v_.assign(m + 1, 0.0);
  p_.assign(m + 1, 0);
  way_.assign(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p_[0] = i;
    int j0 = 0;
    minv_.assign(m + 1, inf);
    used_.assign(m + 1, 0);
    do {
      used_[j0] = 1;
      const int i0 = p_[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used_[j]) continue;
        const double cur = a(i0, j) - u_[i0] - v_[j];
        if (cur < minv_[j]) {
          minv_[j] = cur;
          way_[j] = j0;
        }
        if (minv_[j] < delta) {
          delta = minv_[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used_[j]) {
          u_[p_[j]] += delta;
          v_[j] -= delta;
        } else {
          minv_[j] -= delta;
        }
      }
      j0 = j1;
    } while (p_[j0] != 0);
    do {
      const int j1 = way_[j0];
      p_[j0] = p_[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  double total = 0.0;
  for (int j = 1; j <= m; ++j) {
    if (p_[j] == 0) continue;
    const int i = p_[j];
    total += a(i, j);
    if (transposed)
      row_to_col[j - 1] = i - 1;
    else
      row_to_col[i - 1] = j - 1;
  }
  return total;
}

}  // namespace dynavoid::evaluator
