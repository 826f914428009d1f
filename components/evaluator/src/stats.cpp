#include "dynavoid/evaluator/stats.hpp"

#include <algorithm>
#include <cmath>

namespace dynavoid::evaluator {

std::optional<double> percentile_nearest_rank(std::vector<double>& values, double p) {
  if (values.empty()) return std::nullopt;
  if (!(p >= 0)) p = 0;  // also NaN
  if (p > 100) p = 100;
  const auto n = static_cast<long>(values.size());
  // Rank in 1..n; the small epsilon keeps e.g. 0.3 * 10 = 3.0000000000000004 at rank 3.
  long rank = static_cast<long>(std::ceil(p / 100.0 * static_cast<double>(n) - 1e-9));
  rank = std::clamp(rank, 1L, n);
  auto nth = values.begin() + (rank - 1);
  std::nth_element(values.begin(), nth, values.end());
  return *nth;
}

std::optional<double> percentile_nearest_rank_copy(const std::vector<double>& values, double p) {
  std::vector<double> copy(values);
  return percentile_nearest_rank(copy, p);
}

}  // namespace dynavoid::evaluator
