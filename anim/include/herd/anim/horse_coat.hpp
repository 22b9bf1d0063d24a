#pragma once
// The built-in horse's base coat texture and its three auxiliary masks (seed 8.2, figure 8.6),
// painted on the CPU in the mesh's UV space. The base coat is a mid-tone bay-chestnut with hair
// streaks, baked shading, dark mane, tail and hooves, eyes and muzzle, so that the colour
// filters (brightness, contrast, saturation through masks) keep its detail for every coat colour.

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "herd/anim/horse.hpp"
#include "herd/anim/model.hpp"

namespace herd::anim {

/// A mesh to paint a coat on: views of its per-vertex attributes (all the same length) and its
/// triangles (three indices each). The views must outlive the call.
struct CoatMesh {
  std::span<const glm::vec3> positions;  ///< bind pose, model space, metres (+Y up, facing +Z)
  std::span<const glm::vec3> normals;
  std::span<const glm::vec2> uvs;  ///< (0,0) = first texel row
  std::span<const std::uint32_t> indices;
  std::span<const HorsePart> parts;  ///< which part of the horse each vertex belongs to
  /// Unit direction the hair grows in UV space (u right, v down); empty: derived from the parts.
  std::span<const glm::vec2> hair_direction_uv;
  HorseLandmarks landmarks;  ///< eyes, nostrils and forehead, where they are painted
};

/// How to paint: texture size and the seed of every noise in it.
struct CoatParams {
  int size = 1024;         ///< width and height of the texture and the masks, texels
  std::uint32_t seed = 1;  ///< same seed, same coat, bit for bit
};

/// The base coat texture and the auxiliary masks, all size×size in the mesh's UV space. Every
/// image is extended beyond its UV charts (each texel outside them takes its nearest charts'
/// values) so that filtered, mip-mapped sampling at chart edges does not bleed.
struct HorseCoat {
  Image base;            ///< "base_coat": RGB, sRGB-encoded
  Image coat_mask;       ///< "coat": 1 on body hair (not mane, tail, hooves, eyes, muzzle)
  Image mane_tail_mask;  ///< "mane_tail": 1 on mane and tail
  Image forehead_mask;   ///< "forehead": 1 on the front of the face, where stars and blazes go
};

/// Paints the coat and masks of a mesh. Deterministic: the same mesh and params give the same
/// bytes. Asserts on inconsistent attribute counts or a non-positive size.
HorseCoat paint_coat(const CoatMesh& mesh, const CoatParams& params = {});

/// Paints the built-in horse body's coat and masks (size×size texels).
HorseCoat paint_horse_coat(const HorseBody& body, int size = 1024);

}  // namespace herd::anim
