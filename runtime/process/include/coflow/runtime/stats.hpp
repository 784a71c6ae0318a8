#pragma once
// Order statistics of recorded samples (latencies in summaries and benchmarks), and the
// gaps of a stream.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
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

// The longest silence of a stream: the largest interval between two receipts (ns, the
// receiver's clock), and how many exceeded a bound (a failsafe's time-out). A summary says
// from it whether a hold had its cause: no hold unless an input was silent that long.
class GapStats {
 public:
  GapStats() = default;
  explicit GapStats(std::int64_t bound_ns) : bound_ns_(bound_ns) {}
  void heard(std::int64_t now_ns) {
    if (last_ns_ >= 0) {
      const std::int64_t gap = now_ns - last_ns_;
      max_gap_ns_ = std::max(max_gap_ns_, gap);
      if (bound_ns_ > 0 && gap > bound_ns_) ++over_bound_;
    }
    last_ns_ = now_ns;
  }
  // The silence since the last receipt, up to `now_ns`, as one more gap (a stream that
  // stopped at the end of a run, say).
  void close(std::int64_t now_ns) {
    if (last_ns_ < 0) return;
    heard(now_ns);
    last_ns_ = -1;
  }
  double max_gap_s() const { return 1e-9 * static_cast<double>(max_gap_ns_); }
  std::uint64_t over_bound() const { return over_bound_; }

 private:
  std::int64_t bound_ns_{0};
  std::int64_t last_ns_{-1};
  std::int64_t max_gap_ns_{0};
  std::uint64_t over_bound_{0};
};

}  // namespace coflow::runtime
