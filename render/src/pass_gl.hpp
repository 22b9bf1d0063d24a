#pragma once
// Shared plumbing of the variation passes (internal): binding a target, uniform lookups.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/shader.hpp"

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

/// The location of a uniform (-1, which GL ignores, if the compiler dropped it).
inline GLint uniform_location(const gl::Program& program, const std::string& name) {
  return glGetUniformLocation(program.id(), name.c_str());
}

}  // namespace herd::render::detail
