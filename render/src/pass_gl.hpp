#pragma once
// Shared plumbing of the variation passes (internal): binding a target, uniform lookups.

#include <cstdint>
#include <string>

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

/// The location of a uniform (-1, which GL ignores, if the compiler dropped it).
inline GLint uniform_location(const gl::Program& program, const std::string& name) {
  return glGetUniformLocation(program.id(), name.c_str());
}

}  // namespace herd::render::detail
