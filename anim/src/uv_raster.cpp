#include "herd/anim/uv_raster.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace herd::anim {

namespace {

// Sub-texel precision of the snapped vertex coordinates: integer edge functions are exact, so a
// centre on a shared edge is decided identically (and oppositely) by both triangles.
constexpr std::int64_t subpixel = 256;

struct Point {
  std::int64_t x;
  std::int64_t y;
};

std::int64_t edge(Point a, Point b, Point p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x); }

// Interior on the positive side of every edge (y down). A centre exactly on an edge counts when
// the centre nudged right and a hair down would be inside: the edge is a left or a top edge.
// That is a fixed symbolic perturbation, so shared edges and shared vertices go to one triangle.
bool top_left(Point a, Point b) { return b.y < a.y || (b.y == a.y && b.x > a.x); }

Point snap(glm::vec2 uv, int width, int height) {
  const double x = static_cast<double>(uv.x) * width * subpixel;
  const double y = static_cast<double>(uv.y) * height * subpixel;
  // Clamped far outside the grid so absurd UVs cannot overflow the 64-bit edge products.
  const double limit = 1 << 20;
  return {static_cast<std::int64_t>(std::llround(std::clamp(x, -limit * subpixel, limit * subpixel))),
          static_cast<std::int64_t>(std::llround(std::clamp(y, -limit * subpixel, limit * subpixel)))};
}

}  // namespace

UvRaster rasterize_uv(std::span<const glm::vec2> uvs, std::span<const std::uint32_t> indices, int width,
                      int height) {
  assert(width > 0 && height > 0 && "rasterize_uv: the grid must not be empty");
  assert(indices.size() % 3 == 0 && "rasterize_uv: indices must come in triples");
  UvRaster out;
  out.width = width;
  out.height = height;
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  out.triangle.assign(count, -1);
  out.barycentric.assign(count, glm::vec3(0.0f));

  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    assert(indices[t] < uvs.size() && indices[t + 1] < uvs.size() && indices[t + 2] < uvs.size() &&
           "rasterize_uv: index out of range");
    Point v[3] = {snap(uvs[indices[t]], width, height), snap(uvs[indices[t + 1]], width, height),
                  snap(uvs[indices[t + 2]], width, height)};
    int order[3] = {0, 1, 2};
    std::int64_t area = edge(v[0], v[1], v[2]);
    if (area == 0) continue;
    if (area < 0) {
      std::swap(v[1], v[2]);
      std::swap(order[1], order[2]);
      area = -area;
    }
    // Bias: a centre exactly on an edge counts only for top and left edges.
    const std::int64_t bias[3] = {top_left(v[1], v[2]) ? 0 : -1, top_left(v[2], v[0]) ? 0 : -1,
                                  top_left(v[0], v[1]) ? 0 : -1};

    const std::int64_t min_x = std::min({v[0].x, v[1].x, v[2].x});
    const std::int64_t max_x = std::max({v[0].x, v[1].x, v[2].x});
    const std::int64_t min_y = std::min({v[0].y, v[1].y, v[2].y});
    const std::int64_t max_y = std::max({v[0].y, v[1].y, v[2].y});
    // Texel i has its centre at i·subpixel + subpixel/2.
    auto first = [](std::int64_t lo) {
      return static_cast<std::int64_t>(std::ceil(static_cast<double>(lo - subpixel / 2) / subpixel));
    };
    auto last = [](std::int64_t hi) {
      return static_cast<std::int64_t>(std::floor(static_cast<double>(hi - subpixel / 2) / subpixel));
    };
    const int x0 = static_cast<int>(std::max<std::int64_t>(first(min_x), 0));
    const int x1 = static_cast<int>(std::min<std::int64_t>(last(max_x), width - 1));
    const int y0 = static_cast<int>(std::max<std::int64_t>(first(min_y), 0));
    const int y1 = static_cast<int>(std::min<std::int64_t>(last(max_y), height - 1));
    const double inv_area = 1.0 / static_cast<double>(area);
    const auto tri = static_cast<std::int32_t>(t / 3);

    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Point p{x * subpixel + subpixel / 2, y * subpixel + subpixel / 2};
        const std::int64_t w0 = edge(v[1], v[2], p);
        const std::int64_t w1 = edge(v[2], v[0], p);
        const std::int64_t w2 = edge(v[0], v[1], p);
        if (w0 + bias[0] < 0 || w1 + bias[1] < 0 || w2 + bias[2] < 0) continue;
        const std::size_t i = out.index(x, y);
        out.triangle[i] = tri;
        glm::vec3 b(0.0f);
        b[order[0]] = static_cast<float>(static_cast<double>(w0) * inv_area);
        b[order[1]] = static_cast<float>(static_cast<double>(w1) * inv_area);
        b[order[2]] = static_cast<float>(static_cast<double>(w2) * inv_area);
        out.barycentric[i] = b;
      }
    }
  }
  return out;
}

}  // namespace herd::anim
