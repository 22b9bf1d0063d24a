#pragma once
// Line segments drawn over a finished frame with no depth test, so they show through the mesh:
// a skeleton's bones over its horse (herd studio's Show skeleton). Colours are written as given
// (sRGB, like the crowd renderer's output). Needs a current GL 4.5 context for its whole life.

#include <span>

#include <glm/glm.hpp>

#include "herd/anim/result.hpp"
#include "herd/render/crowd_renderer.hpp"
#include "herd/render/gl.hpp"

namespace herd::render {

class LineOverlay {
 public:
  /// Builds the program; an Error carries the compiler's message.
  [[nodiscard]] static Result<LineOverlay> create();

  /// Draws the segments (points[2i], points[2i+1], world space) in `colour` over `target`, and a
  /// dot of `point_size` pixels at every point. An Error (nothing drawn) for an odd number of
  /// points or an empty target.
  Status draw(const FrameTarget& target, const Camera& camera, std::span<const glm::vec3> points,
              glm::vec3 colour, float point_size = 5.0f);

 private:
  LineOverlay() = default;
  gl::Program program_;
  gl::Buffer points_;
  gl::VertexArray array_;
};

}  // namespace herd::render
