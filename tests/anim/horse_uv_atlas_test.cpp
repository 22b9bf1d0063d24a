// The built-in horse's UV atlas: inside [0,1]², charts that do not fold or overlap, and at least
// 8 texels between any two charts at 1024².
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "herd/anim/horse.hpp"

namespace herd::anim {
namespace {

const HorseBody& horse() {
  static const HorseBody body = build_horse_body();
  return body;
}

/// Chart of every triangle: triangles sharing a vertex index belong to the same chart.
std::vector<int> triangle_charts(const Primitive& m, int& chart_count) {
  std::vector<std::uint32_t> parent(m.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    parent[root(m.indices[t + 1])] = root(m.indices[t]);
    parent[root(m.indices[t + 2])] = root(m.indices[t]);
  }
  std::vector<int> chart_of_root(m.positions.size(), -1);
  std::vector<int> charts;
  chart_count = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    int& c = chart_of_root[root(m.indices[t])];
    if (c < 0) c = chart_count++;
    charts.push_back(c);
  }
  return charts;
}

double uv_area(glm::vec2 a, glm::vec2 b, glm::vec2 c) {
  return 0.5 * ((double(b.x) - a.x) * (double(c.y) - a.y) - (double(b.y) - a.y) * (double(c.x) - a.x));
}

TEST(HorseUvAtlas, CoordinatesLieInTheUnitSquare) {
  for (const glm::vec2 uv : horse().mesh.uvs) {
    ASSERT_GE(uv.x, 0.0f);
    ASSERT_LE(uv.x, 1.0f);
    ASSERT_GE(uv.y, 0.0f);
    ASSERT_LE(uv.y, 1.0f);
  }
}

TEST(HorseUvAtlas, EveryPartHasItsOwnChartsAndNoTriangleFolds) {
  const Primitive& m = horse().mesh;
  int count = 0;
  const std::vector<int> chart = triangle_charts(m, count);
  EXPECT_GE(count, 16) << "body, neck, mane, head, forelock, 2 ears, 4 legs, 4 hooves, tail";
  // Within a chart every triangle keeps the same orientation in UV: no fold-overs.
  std::vector<int> orientation(static_cast<std::size_t>(count), 0);
  double total = 0.0;
  for (std::size_t t = 0; t < chart.size(); ++t) {
    const double area =
        uv_area(m.uvs[m.indices[3 * t]], m.uvs[m.indices[3 * t + 1]], m.uvs[m.indices[3 * t + 2]]);
    ASSERT_NE(area, 0.0) << "triangle " << t << " has no UV area";
    const int sign = area > 0.0 ? 1 : -1;
    int& o = orientation[static_cast<std::size_t>(chart[t])];
    if (o == 0) o = sign;
    ASSERT_EQ(o, sign) << "triangle " << t << " is folded over in its chart";
    total += std::abs(area);
  }
  EXPECT_GT(total, 0.45) << "share of the texture the charts use";
}

// Snapped fixed-point edge function and the top-left rule: each sample centre belongs to at most
// one of two triangles that share an edge, so any doubly covered sample is a real overlap.
TEST(HorseUvAtlas, NoTwoTrianglesOverlap) {
  const Primitive& m = horse().mesh;
  constexpr int size = 2048;
  constexpr std::int64_t sub = 256;
  std::vector<std::uint8_t> hits(static_cast<std::size_t>(size) * size, 0);
  std::size_t overlaps = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    std::array<std::array<std::int64_t, 2>, 3> p{};
    for (int k = 0; k < 3; ++k) {
      const glm::vec2 uv = m.uvs[m.indices[t + k]];
      p[k] = {std::llround(double(uv.x) * size * sub), std::llround(double(uv.y) * size * sub)};
    }
    auto edge = [](const std::array<std::int64_t, 2>& a, const std::array<std::int64_t, 2>& b, std::int64_t x,
                   std::int64_t y) { return (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]); };
    if (edge(p[0], p[1], p[2][0], p[2][1]) < 0) std::swap(p[1], p[2]);
    if (edge(p[0], p[1], p[2][0], p[2][1]) == 0) continue;
    const std::int64_t x0 = std::min({p[0][0], p[1][0], p[2][0]}) / sub;
    const std::int64_t x1 = std::min<std::int64_t>(size - 1, std::max({p[0][0], p[1][0], p[2][0]}) / sub + 1);
    const std::int64_t y0 = std::min({p[0][1], p[1][1], p[2][1]}) / sub;
    const std::int64_t y1 = std::min<std::int64_t>(size - 1, std::max({p[0][1], p[1][1], p[2][1]}) / sub + 1);
    for (std::int64_t y = y0; y <= y1; ++y) {
      for (std::int64_t x = x0; x <= x1; ++x) {
        const std::int64_t sx = x * sub + sub / 2;
        const std::int64_t sy = y * sub + sub / 2;
        bool inside = true;
        for (int e = 0; e < 3 && inside; ++e) {
          const auto& a = p[e];
          const auto& b = p[(e + 1) % 3];
          const std::int64_t w = edge(a, b, sx, sy);
          const std::int64_t dy = b[1] - a[1];
          const std::int64_t dx = b[0] - a[0];
          const bool top_left = dy < 0 || (dy == 0 && dx > 0);
          inside = w > 0 || (w == 0 && top_left);
        }
        if (!inside) continue;
        std::uint8_t& h = hits[static_cast<std::size_t>(y) * size + static_cast<std::size_t>(x)];
        if (h > 0) ++overlaps;
        h = 1;
      }
    }
  }
  EXPECT_EQ(overlaps, 0u) << "sample centres covered by two triangles at 2048²";
}

float segment_distance(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 d = b - a;
  const float len2 = glm::dot(d, d);
  const float t = len2 > 0.0f ? std::clamp(glm::dot(p - a, d) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::length(a + t * d - p);
}

TEST(HorseUvAtlas, ChartsAreAtLeastEightTexelsApartAt1024) {
  const Primitive& m = horse().mesh;
  constexpr int size = 1024;
  constexpr int margin = 8;
  int count = 0;
  const std::vector<int> chart = triangle_charts(m, count);
  // Conservative coverage: every texel a triangle touches (centre within half a diagonal).
  std::vector<std::int16_t> id(static_cast<std::size_t>(size) * size, -1);
  std::size_t shared = 0;
  for (std::size_t t = 0; t < chart.size(); ++t) {
    const glm::vec2 a = m.uvs[m.indices[3 * t]] * float(size);
    const glm::vec2 b = m.uvs[m.indices[3 * t + 1]] * float(size);
    const glm::vec2 c = m.uvs[m.indices[3 * t + 2]] * float(size);
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}))) - 1);
    const int x1 = std::min(size - 1, int(std::ceil(std::max({a.x, b.x, c.x}))) + 1);
    const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}))) - 1);
    const int y1 = std::min(size - 1, int(std::ceil(std::max({a.y, b.y, c.y}))) + 1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const glm::vec2 q(float(x) + 0.5f, float(y) + 0.5f);
        const float w0 = ((b.x - q.x) * (c.y - q.y) - (b.y - q.y) * (c.x - q.x)) / area;
        const float w1 = ((c.x - q.x) * (a.y - q.y) - (c.y - q.y) * (a.x - q.x)) / area;
        const bool inside = w0 >= 0.0f && w1 >= 0.0f && w0 + w1 <= 1.0f;
        if (!inside && std::min({segment_distance(q, a, b), segment_distance(q, b, c),
                                 segment_distance(q, c, a)}) > 0.7072f)
          continue;
        std::int16_t& cell = id[static_cast<std::size_t>(y) * size + x];
        if (cell >= 0 && cell != chart[t]) ++shared;
        cell = static_cast<std::int16_t>(chart[t]);
      }
    }
  }
  EXPECT_EQ(shared, 0u) << "texels touched by two charts";
  // Smallest and largest chart id in every (2·margin+1)² window, separably; a covered texel whose
  // window holds another chart has that chart within the margin.
  constexpr std::int16_t none_low = 32767;
  std::vector<std::int16_t> lo(id.size(), none_low);
  std::vector<std::int16_t> hi(id.size(), -1);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      std::int16_t l = none_low;
      std::int16_t h = -1;
      for (int k = std::max(0, x - margin); k <= std::min(size - 1, x + margin); ++k) {
        const std::int16_t v = id[static_cast<std::size_t>(y) * size + k];
        if (v < 0) continue;
        l = std::min(l, v);
        h = std::max(h, v);
      }
      lo[static_cast<std::size_t>(y) * size + x] = l;
      hi[static_cast<std::size_t>(y) * size + x] = h;
    }
  }
  std::size_t close = 0;
  for (int x = 0; x < size; ++x) {
    for (int y = 0; y < size; ++y) {
      std::int16_t l = none_low;
      std::int16_t h = -1;
      for (int k = std::max(0, y - margin); k <= std::min(size - 1, y + margin); ++k) {
        l = std::min(l, lo[static_cast<std::size_t>(k) * size + x]);
        h = std::max(h, hi[static_cast<std::size_t>(k) * size + x]);
      }
      const std::int16_t own = id[static_cast<std::size_t>(y) * size + x];
      if (own >= 0 && (l != own || h != own)) ++close;
    }
  }
  EXPECT_EQ(close, 0u) << "texels with two charts within " << margin << " texels";
}

}  // namespace
}  // namespace herd::anim
