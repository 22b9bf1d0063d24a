#pragma once
// Shared plumbing of the variation passes (internal): binding a target, tile quads, uniform
// lookups.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#include <glm/glm.hpp>

#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/shader.hpp"
#include "herd/render/tile_set.hpp"

namespace herd::render::detail {

/// Binds `target`'s framebuffer and sets the viewport to its size; passes leave blending,
/// depth, scissor and culling off unless they turn them on for themselves.
inline void bind_target(const RenderTarget& target) {
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  glViewport(0, 0, target.key.width, target.key.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

/// Clears the bound target to zero.
inline void clear_bound_target() {
  const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferfv(GL_COLOR, 0, zero);
}

/// Whether level 0 of `texture` is `width` × `height`: a pass then reads it texel for texel
/// (texelFetch) instead of sampling it.
inline bool has_size(std::uint32_t texture, int width, int height) {
  GLint w = 0;
  GLint h = 0;
  glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_WIDTH, &w);
  glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_HEIGHT, &h);
  return w == width && h == height;
}

/// has_size() of `target`'s size.
inline bool same_size(std::uint32_t texture, const RenderTarget& target) {
  return has_size(texture, target.key.width, target.key.height);
}

/// The index of `texture` in `list`, appended if new; −1 when it is new and the list already
/// holds `most` (a pass's texture units, say).
inline int index_or_add(std::vector<std::uint32_t>& list, std::uint32_t texture,
                        int most = std::numeric_limits<int>::max()) {
  const auto it = std::find(list.begin(), list.end(), texture);
  if (it != list.end()) return static_cast<int>(it - list.begin());
  if (list.size() >= static_cast<std::size_t>(most)) return -1;
  list.push_back(texture);
  return static_cast<int>(list.size()) - 1;
}

/// Appends the quads (two triangles each, normalised device coordinates of a `width` × `height`
/// target) of `rects`: how the tiled passes draw their tiles (tile_quad*.vert).
inline void append_quads(std::vector<glm::vec2>& quads, std::span<const TexelRect> rects, int width, int height) {
  const auto ndc = [](int texel, int size) { return 2.0f * static_cast<float>(texel) / static_cast<float>(size) - 1.0f; };
  for (const TexelRect& r : rects) {
    const float u0 = ndc(r.x0, width), u1 = ndc(r.x1, width), v0 = ndc(r.y0, height), v1 = ndc(r.y1, height);
    quads.insert(quads.end(), {{u0, v0}, {u1, v0}, {u0, v1}, {u1, v0}, {u1, v1}, {u0, v1}});
  }
}

/// A vertex array reading `buffer` as such quads (attribute 0, vec2).
inline gl::VertexArray quad_vertex_array(const gl::Buffer& buffer) {
  gl::VertexArray array = gl::create_vertex_array();
  const GLuint vao = array.id();
  glVertexArrayVertexBuffer(vao, 0, buffer.id(), 0, sizeof(glm::vec2));
  glEnableVertexArrayAttrib(vao, 0);
  glVertexArrayAttribFormat(vao, 0, 2, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao, 0, 0);
  return array;
}

/// Re-specifies `buffer` with `quads` (orphaning it, so no wait on the draws that read the
/// last ones).
inline void stream_quads(const gl::Buffer& buffer, const std::vector<glm::vec2>& quads) {
  if (quads.empty()) return;
  glNamedBufferData(buffer.id(), static_cast<GLsizeiptr>(quads.size() * sizeof(glm::vec2)), quads.data(),
                    GL_STREAM_DRAW);
}

/// The location of a uniform (-1, which GL ignores, if the compiler dropped it).
inline GLint uniform_location(const gl::Program& program, const std::string& name) {
  return glGetUniformLocation(program.id(), name.c_str());
}

}  // namespace herd::render::detail
