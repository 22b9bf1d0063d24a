#pragma once
// Texture variation recipes as plain data (seed ch. 2-4, 8.1.1): an ordered list of texture
// modifiers, each a colour filter applied through the union of its procedural masks,
// restricted by its image masks.

#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace herd::render {

/// A procedural mask: thresholded 3D simplex noise of the bind-pose model-space position.
///   q = frequency * p + displacement, warped by distortion (see noise.hpp),
///   n = snoise(q), zero below the (bounds-raised) threshold, then clamp(sharpness * n, 0, 1).
struct ProceduralTexture {
  glm::vec3 frequency{1.0f};     ///< per-axis scale of the position (1/metres)
  glm::vec3 displacement{0.0f};  ///< offset in noise space; randomising it moves the spots
  float threshold = 0.0f;        ///< noise below it gives 0
  float sharpness = 1.0f;        ///< factor before clamping to [0, 1]
  float distortion = 0.0f;       ///< amplitude of the extra noise that warps the noise input
  /// Bounds (model space, metres): outside the box the mask is 0; within bounds_falloff of a
  /// face the threshold rises smoothly to 1, so spots fade out instead of being cut.
  glm::vec3 bounds_min{-std::numeric_limits<float>::max()};
  glm::vec3 bounds_max{std::numeric_limits<float>::max()};
  float bounds_falloff = 0.1f;   ///< width of the fade band inside the box (metres), >= 0
};

/// Names of the image masks a modifier may use (Model::masks carries them by name).
inline constexpr const char* image_mask_names[] = {"coat", "mane_tail", "forehead"};

/// One texture modifier: a colour filter through a mask built from its masks.
struct TextureModifier {
  bool enabled = true;
  float lightness = 0.0f;   ///< brightness = 0.25 * lightness, contrast = 0.4 * lightness + 1
  float saturation = 0.0f;  ///< added to S in HSV
  std::vector<ProceduralTexture> procedural;  ///< united (max); none = no procedural limit
  std::vector<std::string> image_masks;       ///< restrict (multiply); "coat", "mane_tail", "forehead"
};

/// A horse's texture recipe: modifiers applied in order to the base texture.
struct TextureVariation {
  std::vector<TextureModifier> modifiers;
};

}  // namespace herd::render
