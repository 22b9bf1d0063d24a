#pragma once
// Skinning palette: model-space joint matrices × inverse bind matrices → the matrices a skinned
// vertex shader multiplies bind-pose positions by.

#include <span>

#include <glm/glm.hpp>

namespace herd::anim {

/// palette[i] = model[i] · inverse_bind[i]. Owns nothing; allocates nothing.
struct SkinningPaletteJob {
  std::span<const glm::mat4> model;          ///< one per joint (LocalToModelJob's output)
  std::span<const glm::mat4> inverse_binds;  ///< Skeleton::inverse_binds()
  std::span<glm::mat4> output;               ///< one per joint

  /// True when the three spans have the same length.
  [[nodiscard]] bool validate() const;
  /// Computes the palette; returns false (writing nothing) when validate() fails.
  bool run() const;
};

}  // namespace herd::anim
