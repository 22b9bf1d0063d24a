#include "frame_stats.hpp"

#include <algorithm>
#include <cmath>

namespace herd::scenes {

void FrameTimeHistogram::add(double milliseconds) {
  if (!std::isfinite(milliseconds) || milliseconds < 0.0) milliseconds = 0.0;
  std::size_t bucket = 0;
  if (milliseconds > lowest) {
    const double index = std::floor(std::log(milliseconds / lowest) / std::log(ratio)) + 1.0;
    bucket = static_cast<std::size_t>(std::min(index, static_cast<double>(buckets - 1)));
  }
  ++counts_[bucket];
  min_ = count_ == 0 ? milliseconds : std::min(min_, milliseconds);
  max_ = count_ == 0 ? milliseconds : std::max(max_, milliseconds);
  ++count_;
  sum_ += milliseconds;
}

double FrameTimeHistogram::quantile(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  if (q >= 1.0) return max_;
  // Nearest rank: the smallest value with at least q·count values at or below it.
  const auto rank =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < buckets; ++b) {
    seen += counts_[b];
    if (seen >= rank) {
      if (b == 0) return min_;
      // Bucket b holds (lowest·ratio^(b-1), lowest·ratio^b]; its geometric midpoint, kept
      // within the exact extremes.
      const double mid = lowest * std::pow(ratio, static_cast<double>(b) - 0.5);
      return std::clamp(mid, min_, max_);
    }
  }
  return max_;
}

}  // namespace herd::scenes
