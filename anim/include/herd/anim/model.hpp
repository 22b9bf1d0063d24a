#pragma once
// Offline (editable) model data: what the glTF loader and the horse builder produce and what the
// glTF writer, the runtime builders and the renderer consume. Plain structs, no invariants
// enforced here; builders validate them.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace herd::anim {

/// A local transform: translation, rotation (unit quaternion), scale; T·R·S.
struct Transform {
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // glm order: w, x, y, z
  glm::vec3 scale{1.0f};
};

/// One joint of an editable skeleton.
struct RawJoint {
  std::string name;
  int parent = -1;                      ///< index of the parent joint, -1 for a root; parents come first
  Transform rest;                       ///< rest (bind) pose, local to the parent
  glm::mat4 inverse_bind{1.0f};         ///< model space → joint space at bind time
};

/// An editable skeleton: joints in topological order (every parent before its children).
struct RawSkeleton {
  std::string name;
  std::vector<RawJoint> joints;
};

/// glTF's three interpolations.
enum class Interpolation : std::uint8_t { step, linear, cubic_spline };

/// Which part of a joint's local transform a channel drives.
enum class ChannelTarget : std::uint8_t { translation, rotation, scale };

/// Key frames of one joint property.
struct RawChannel {
  int joint = 0;
  ChannelTarget target = ChannelTarget::rotation;
  Interpolation interpolation = Interpolation::linear;
  std::vector<float> times;   ///< seconds, strictly increasing
  /// Flat key values: 3 floats per key for translation/scale, 4 (x, y, z, w) for rotation.
  /// For cubic_spline each key holds in-tangent, value, out-tangent, as glTF stores them.
  std::vector<float> values;
};

/// An editable animation clip.
struct RawClip {
  std::string name;
  float duration = 0.0f;  ///< seconds; sampling loops over [0, duration)
  std::vector<RawChannel> channels;
};

/// An 8-bit image, rows top to bottom, channels interleaved.
struct Image {
  std::string name;
  int width = 0;
  int height = 0;
  int channels = 0;  ///< 1 (grey), 3 (RGB) or 4 (RGBA)
  std::vector<std::uint8_t> pixels;
};

/// A coarser level of detail of a primitive: its own triangles over the primitive's vertices.
struct Level {
  std::vector<std::uint32_t> indices;  ///< triangles, indices into the primitive's vertex arrays
  float error = 0.0f;                  ///< the simplifier's geometric error, model units (metres)
};

/// One drawable piece of a mesh, skinned, with one material.
struct Primitive {
  std::vector<glm::vec3> positions;  ///< bind pose, model space
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;        ///< base-colour texture coordinates, (0,0) = first texel row
  std::vector<std::array<std::uint16_t, 4>> joints;  ///< up to 4 influences per vertex
  std::vector<glm::vec4> weights;    ///< sum to 1 per vertex
  std::vector<std::uint32_t> indices;  ///< triangles
  int material = -1;                 ///< index into Model::materials, -1 for none
  /// Vertex colours (glTF COLOR_0), linear RGBA, one per vertex; empty when the file has none.
  std::vector<glm::vec4> colors;
  /// Coarser levels after `indices` (level 0), finer first; empty until build_levels() runs.
  std::vector<Level> levels;
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
};

struct Material {
  std::string name;
  glm::vec4 base_color{1.0f};   ///< linear RGBA factor
  int base_color_texture = -1;  ///< index into Model::images, -1 for none
};

/// A skinned, textured model with its clips and its auxiliary masks.
struct Model {
  RawSkeleton skeleton;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Image> images;
  std::vector<RawClip> clips;
  /// Auxiliary variation masks by name ("coat", "mane_tail", "forehead"), single channel,
  /// in the base texture's UV space.
  std::vector<Image> masks;
};

}  // namespace herd::anim
