#pragma once
// The built-in horse, made by code: skeleton (the fixed 48-joint contract), skinned mesh with a
// UV atlas and per-vertex part labels (offline builder), and the assembled Model with its coat
// texture, masks and walk clip.

#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/model.hpp"

namespace herd::anim {

/// Body region a vertex was generated for; the coat painter and the masks key on it.
enum class HorsePart : std::uint8_t {
  body,       ///< barrel sides, back, withers, croup, chest
  belly,      ///< underside of the barrel
  neck,       ///< neck sides and throat
  mane,       ///< crest strip along the top of the neck
  head,       ///< skull, cheeks, forehead
  muzzle,     ///< nose and lips
  eye,        ///< small patch around each eye
  ear,        ///< both ears
  leg_upper,  ///< shoulder/forearm and thigh/gaskin, above knee and hock
  leg_lower,  ///< cannon and pastern (where socks and stockings go)
  hoof,       ///< hoof walls and soles
  tail,       ///< tail dock and hair
};

/// Number of HorsePart values.
inline constexpr int horse_part_count = 12;

/// Lower-case name of a part ("body", "leg_lower", ...).
std::string_view horse_part_name(HorsePart part);

/// Model-space points of interest on the bind-pose horse (metres, +Y up, facing +Z, left +X).
struct HorseLandmarks {
  glm::vec3 eye_left{0.0f};  ///< centre of the left eye on the head surface
  glm::vec3 eye_right{0.0f};
  glm::vec3 nostril_left{0.0f};
  glm::vec3 nostril_right{0.0f};
  glm::vec3 forehead{0.0f};     ///< centre of the forehead (star/blaze marking)
  float withers_height = 0.0f;  ///< top of the withers above the ground
};

/// The horse before it has a coat or a clip: skeleton, one skinned primitive, region labels.
struct HorseBody {
  RawSkeleton skeleton;                ///< the 48-joint contract, identity rest rotations
  Primitive mesh;                      ///< positions, normals, uvs, joints, weights, indices
  std::vector<HorsePart> vertex_part;  ///< one label per mesh vertex (seam vertices duplicated)
  /// Per vertex: unit direction the hair grows, in UV space (u right, v down the image).
  std::vector<glm::vec2> hair_direction_uv;
  HorseLandmarks landmarks;
};

/// Builds the horse's skeleton, mesh, atlas, weights and labels. Deterministic.
HorseBody build_horse_body();

/// Builds the horse's skeleton alone (the 48-joint contract, bind pose, inverse binds).
RawSkeleton build_horse_skeleton();

/// The complete built-in horse: body + coat texture and masks (coat_size² texels) + walk clip, one
/// mesh and one material. Deterministic: every call returns the same model. A smaller coat builds
/// much faster (tests use 128).
Model build_horse(int coat_size = 1024);

}  // namespace herd::anim
