// Percentiles of timing samples.
#pragma once

#include <optional>
#include <vector>

namespace dynavoid::evaluator {

/// Nearest-rank percentile: the smallest sample x such that at least p % of the
/// samples are <= x, i.e. sorted[ceil(p/100 * n) - 1] (p = 0 gives the minimum).
/// p is clamped to [0, 100]; NaN samples must be removed by the caller.
/// Reorders `values` (std::nth_element, O(n)). null when values is empty.
std::optional<double> percentile_nearest_rank(std::vector<double>& values, double p);

/// Same on a copy (values unchanged).
std::optional<double> percentile_nearest_rank_copy(const std::vector<double>& values, double p);

}  // namespace dynavoid::evaluator
