// Skyline packing of UV charts: tallest charts first, each where its top ends lowest (then
// leftmost) on the skyline the earlier ones left, at one common scale found by bisection so
// every chart gets the same texel density (times its own chart scale).
#include <algorithm>
#include <cassert>
#include <numeric>

#include "horse_internal.hpp"

namespace herd::anim {

namespace {

struct Segment {
  float x;      // left end
  float right;  // right end
  float y;      // height of the skyline over [x, right)
};

// Places every chart at scale s; returns false when one does not fit in the unit square.
bool try_pack(std::span<const ChartSize> charts, std::span<const std::size_t> order, float s, float gap,
              float border, std::vector<ChartPlacement>& out) {
  const float limit = 1.0f - border;
  std::vector<Segment> skyline = {{border, limit, border}};
  for (const std::size_t i : order) {
    const float w = charts[i].width * s;
    const float h = charts[i].height * s;
    float best_top = 2.0f;
    float best_x = 0.0f;
    float best_y = 0.0f;
    for (const Segment& start : skyline) {
      const float x = start.x;
      if (x + w > limit) break;
      float y = 0.0f;
      for (const Segment& under : skyline)
        if (under.right > x && under.x < x + w) y = std::max(y, under.y);
      if (y + h > limit) continue;
      if (y + h < best_top) {
        best_top = y + h;
        best_x = x;
        best_y = y;
      }
    }
    if (best_top > 1.5f) return false;
    out[i] = ChartPlacement{{best_x, best_y}, s};
    // The chart and the gap after it raise the skyline over [x, x + w + gap).
    const float left = best_x;
    const float right = std::min(limit, best_x + w + gap);
    std::vector<Segment> next;
    for (const Segment& seg : skyline) {
      if (seg.right <= left || seg.x >= right) {
        next.push_back(seg);
        continue;
      }
      if (seg.x < left) next.push_back({seg.x, left, seg.y});
      if (seg.right > right) next.push_back({right, seg.right, seg.y});
    }
    next.push_back({left, right, best_top + gap});
    std::sort(next.begin(), next.end(), [](const Segment& a, const Segment& b) { return a.x < b.x; });
    skyline = std::move(next);
  }
  return true;
}

}  // namespace

std::vector<ChartPlacement> pack_charts(std::span<const ChartSize> charts, int size_px, float gap_px,
                                        float border_px) {
  assert(size_px > 0 && "pack_charts: texture size must be positive");
  std::vector<std::size_t> order(charts.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return charts[a].height > charts[b].height; });
  const float gap = gap_px / static_cast<float>(size_px);
  const float border = border_px / static_cast<float>(size_px);
  std::vector<ChartPlacement> placements(charts.size());
  float lo = 0.0f;
  float hi = 1.0f;
  // Grow the upper bound until it no longer fits, then bisect.
  while (try_pack(charts, order, hi, gap, border, placements) && hi < 1e6f) hi *= 2.0f;
  for (int iteration = 0; iteration < 40; ++iteration) {
    const float mid = 0.5f * (lo + hi);
    if (try_pack(charts, order, mid, gap, border, placements)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const bool fits = try_pack(charts, order, lo, gap, border, placements);
  assert(fits && "pack_charts: the bisection's lower bound always fits");
  (void)fits;
  return placements;
}

}  // namespace herd::anim
