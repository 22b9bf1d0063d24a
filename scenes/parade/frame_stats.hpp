#pragma once
// Frame times in constant memory: the parade's median and p99 (stats.json, the status line) and
// the benchmarks' come from the same histogram.

#include <array>
#include <cstddef>
#include <cstdint>

namespace herd::scenes {

/// Median and p99 of a series of frame times, in constant memory (log-spaced histogram: values
/// come back within 0.5 % of the exact order statistic); min, max and mean are exact.
class FrameTimeHistogram {
 public:
  void add(double milliseconds);
  [[nodiscard]] std::uint64_t count() const { return count_; }
  /// The q-quantile (0..1), nearest rank; 0 when empty.
  [[nodiscard]] double quantile(double q) const;
  [[nodiscard]] double mean() const { return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_); }
  [[nodiscard]] double min() const { return count_ == 0 ? 0.0 : min_; }
  [[nodiscard]] double max() const { return count_ == 0 ? 0.0 : max_; }

 private:
  static constexpr double lowest = 1e-3;        // ms; smaller values land in bucket 0
  static constexpr double ratio = 1.01;         // bucket width: 1 % (its midpoint is within 0.5 %)
  static constexpr std::size_t buckets = 1700;  // up to 1e-3 · 1.01^1700 ≈ 2e4 ms
  std::array<std::uint64_t, buckets> counts_{};
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

}  // namespace herd::scenes
