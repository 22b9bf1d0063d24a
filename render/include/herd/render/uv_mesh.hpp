#pragma once
// A model's triangles laid out in UV space for the variation passes: per vertex the texture
// coordinate (where it lands in the target) and the bind-pose model-space position (what the
// procedural noise reads). Knows each triangle's bounding box, so a pass can draw only the
// triangles that can reach a procedural mask's bounds.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"

namespace herd::render {

/// Triangles in UV space, CPU side.
struct UvMeshData {
  std::vector<glm::vec2> uvs;          ///< one per vertex
  std::vector<glm::vec3> positions;    ///< bind pose, model space, one per vertex
  std::vector<std::uint32_t> indices;  ///< triangles
};

/// Every primitive of `model` drawn with its coat (anim::on_base_coat: every mesh on the skin
/// whose material uses the coat's image), concatenated. An Error naming the mesh and primitive
/// when one has no UVs (or not one per vertex) or an index out of range, or when no triangle is
/// on the coat.
[[nodiscard]] Result<UvMeshData> collect_uv_mesh(const anim::Model& model);

/// A UvMeshData uploaded to GL (vertex array: location 0 = uv, 1 = position). Move-only.
class UvMesh {
 public:
  /// Uploads `data` (needs a current GL context); an Error for empty or inconsistent data.
  [[nodiscard]] static Result<UvMesh> create(UvMeshData data);

  /// Draws every triangle (program and target already bound).
  void draw() const;
  /// Number of triangles.
  [[nodiscard]] std::size_t triangle_count() const { return cpu_indices_.size() / 3; }
  /// Bounding box of all positions.
  [[nodiscard]] glm::vec3 bounds_min() const { return bounds_min_; }
  [[nodiscard]] glm::vec3 bounds_max() const { return bounds_max_; }

 private:
  UvMesh() = default;

  gl::VertexArray vertex_array_;
  gl::Buffer vertices_;
  gl::Buffer indices_;
  std::vector<std::uint32_t> cpu_indices_;
  glm::vec3 bounds_min_{0.0f};
  glm::vec3 bounds_max_{0.0f};
};

}  // namespace herd::render
