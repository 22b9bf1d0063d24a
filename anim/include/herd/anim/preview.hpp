#pragma once
// A small CPU rasteriser for looking at meshes during development and in tests: orthographic,
// z-buffered, Lambert-shaded, optionally textured and posed. Not a renderer; render/ has that.

#include <span>

#include <glm/glm.hpp>

#include "herd/anim/model.hpp"

namespace herd::anim {

/// Where the preview camera looks from and what it draws.
struct PreviewView {
  glm::vec3 direction{-1.0f, 0.0f, 0.0f};  ///< viewing direction (toward the model)
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  int width = 800;
  int height = 600;
  glm::vec3 light{-0.4f, -0.8f, -0.45f};  ///< direction the light travels
  glm::vec3 background{0.82f, 0.86f, 0.92f};
  bool ground_line = true;  ///< draw the y = 0 plane's trace in grey
};

/// Rasterises mesh into an RGB image fitted to the mesh's bounds. With a texture, the base colour
/// comes from it at each pixel's UV; with a palette (one skinning matrix per joint), vertices
/// are skinned first.
Image rasterise_preview(const Primitive& mesh, const PreviewView& view, const Image* texture = nullptr,
                        std::span<const glm::mat4> palette = {});

}  // namespace herd::anim
