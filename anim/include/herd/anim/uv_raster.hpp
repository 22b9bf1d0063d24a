#pragma once
// Rasterisation of a mesh's triangles in its UV space: which triangle covers each texel centre
// and where, so texture painters can interpolate vertex attributes per texel.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace herd::anim {

/// Per-texel coverage of a UV-space rasterisation, rows top to bottom (v = 0 is the first row).
struct UvRaster {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> triangle;  ///< covering triangle index per texel, -1 where none
  std::vector<glm::vec3> barycentric;  ///< weights of the triangle's three vertices per texel

  /// Whether texel (x, y) is covered by a triangle.
  [[nodiscard]] bool covered(int x, int y) const { return triangle[index(x, y)] >= 0; }
  /// Row-major index of texel (x, y).
  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
};

/// Rasterises triangles (three indices each) at their UV positions into a width×height grid.
/// A texel belongs to a triangle when its centre is inside it; centres exactly on an edge follow
/// the top-left rule on snapped (1/256 texel) coordinates, so triangles sharing an edge cover
/// every centre along it exactly once. Winding does not matter; zero-area triangles cover nothing.
/// Where triangles overlap, the later one wins.
UvRaster rasterize_uv(std::span<const glm::vec2> uvs, std::span<const std::uint32_t> indices, int width,
                      int height);

}  // namespace herd::anim
