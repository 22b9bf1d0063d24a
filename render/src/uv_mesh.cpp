#include "herd/render/uv_mesh.hpp"

#include <algorithm>
#include <cstddef>
#include <string>

#include <epoxy/gl.h>

#include "herd/anim/model_queries.hpp"

namespace herd::render {
namespace {

struct Vertex {
  glm::vec2 uv;
  glm::vec3 position;
};

}  // namespace

Result<UvMeshData> collect_uv_mesh(const anim::Model& model) {
  UvMeshData data;
  for (const anim::Mesh& mesh : model.meshes) {
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const anim::Primitive& primitive = mesh.primitives[p];
      // Another texture's UVs lie in another image: drawn here they would paint its masks over
      // the coat's texels.
      if (!anim::on_base_coat(model, primitive)) continue;
      const std::string where = "mesh '" + mesh.name + "' primitive " + std::to_string(p);
      if (primitive.uvs.empty()) {
        return Error{where + ": uvs: no TEXCOORD_0 (herd paints coats and their masks in UV space)"};
      }
      if (primitive.uvs.size() != primitive.positions.size()) {
        return Error{where + ": uvs: " + std::to_string(primitive.uvs.size()) + " texture coordinates for " +
                     std::to_string(primitive.positions.size()) + " vertices"};
      }
      if (primitive.indices.size() % 3 != 0)
        return Error{where + ": indices: not a whole number of triangles"};
      const auto base = static_cast<std::uint32_t>(data.positions.size());
      for (std::uint32_t index : primitive.indices) {
        if (index >= primitive.positions.size()) {
          return Error{where + ": indices: index " + std::to_string(index) + " past the last vertex"};
        }
        data.indices.push_back(base + index);
      }
      data.uvs.insert(data.uvs.end(), primitive.uvs.begin(), primitive.uvs.end());
      data.positions.insert(data.positions.end(), primitive.positions.begin(), primitive.positions.end());
    }
  }
  if (data.indices.empty()) return Error{"model: meshes: no triangles on the coat to texture"};
  return data;
}

Result<UvMesh> UvMesh::create(UvMeshData data) {
  if (data.indices.empty() || data.indices.size() % 3 != 0)
    return Error{"uv mesh: indices: no whole triangles"};
  if (data.uvs.size() != data.positions.size()) return Error{"uv mesh: uvs: not one per vertex"};
  for (std::uint32_t index : data.indices) {
    if (index >= data.positions.size()) return Error{"uv mesh: indices: index past the last vertex"};
  }
  UvMesh mesh;
  std::vector<Vertex> vertices(data.positions.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) vertices[i] = {data.uvs[i], data.positions[i]};
  mesh.bounds_min_ = data.positions.front();
  mesh.bounds_max_ = data.positions.front();
  for (const glm::vec3& p : data.positions) {
    mesh.bounds_min_ = glm::min(mesh.bounds_min_, p);
    mesh.bounds_max_ = glm::max(mesh.bounds_max_, p);
  }
  mesh.vertices_ = gl::create_buffer();
  glNamedBufferStorage(mesh.vertices_.id(), static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                       vertices.data(), 0);
  mesh.indices_ = gl::create_buffer();
  glNamedBufferStorage(mesh.indices_.id(),
                       static_cast<GLsizeiptr>(data.indices.size() * sizeof(std::uint32_t)),
                       data.indices.data(), 0);
  mesh.vertex_array_ = gl::create_vertex_array();
  const GLuint vao = mesh.vertex_array_.id();
  glVertexArrayVertexBuffer(vao, 0, mesh.vertices_.id(), 0, sizeof(Vertex));
  glEnableVertexArrayAttrib(vao, 0);
  glVertexArrayAttribFormat(vao, 0, 2, GL_FLOAT, GL_FALSE, offsetof(Vertex, uv));
  glVertexArrayAttribBinding(vao, 0, 0);
  glEnableVertexArrayAttrib(vao, 1);
  glVertexArrayAttribFormat(vao, 1, 3, GL_FLOAT, GL_FALSE, offsetof(Vertex, position));
  glVertexArrayAttribBinding(vao, 1, 0);
  glVertexArrayElementBuffer(vao, mesh.indices_.id());
  mesh.cpu_indices_ = std::move(data.indices);
  return mesh;
}

void UvMesh::draw() const {
  glBindVertexArray(vertex_array_.id());
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(cpu_indices_.size()), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace herd::render
