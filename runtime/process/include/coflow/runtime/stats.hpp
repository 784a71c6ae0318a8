#pragma once
// Order statistics of recorded samples (latencies in summaries and benchmarks).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace coflow::runtime {

// The q-quantile (0 <= q <= 1, nearest rank) of `v`; -1 when `v` is empty. Takes a copy.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return -1.0;
  const auto i = static_cast<std::size_t>(std::min<double>(
      static_cast<double>(v.size() - 1), std::floor(q * static_cast<double>(v.size()))));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

}  // namespace coflow::runtime
