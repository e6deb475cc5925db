#pragma once
// The nearest-rank percentile, as the sweep's summaries and the MPC run's solve times report it.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace quadlab {

// The ⌈q·n⌉-th smallest of `sorted` (0 < q ≤ 1); 0 when there are none.
inline double nearest_rank(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto n = static_cast<double>(sorted.size());
  auto rank = static_cast<std::size_t>(std::ceil(q * n));
  rank = std::clamp<std::size_t>(rank, 1, sorted.size());
  return sorted[rank - 1];
}

}  // namespace quadlab
