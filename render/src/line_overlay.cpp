#include "herd/render/line_overlay.hpp"

#include <epoxy/gl.h>

#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "herd/render/shader.hpp"

namespace herd::render {

Result<LineOverlay> LineOverlay::create() {
  Result<gl::Program> program = build_program({"line_overlay.vert.glsl", "line_overlay.frag.glsl"});
  if (!program) return program.error();
  LineOverlay overlay;
  overlay.program_ = std::move(*program);
  overlay.points_ = gl::create_buffer();
  overlay.array_ = gl::create_vertex_array();
  const GLuint vao = overlay.array_.id();
  glEnableVertexArrayAttrib(vao, 0);
  glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao, 0, 0);
  return overlay;
}

Status LineOverlay::draw(const FrameTarget& target, const Camera& camera, std::span<const glm::vec3> points,
                         glm::vec3 colour, float point_size) {
  if (points.size() % 2 != 0) {
    return Error{"line overlay: " + std::to_string(points.size()) + " points (segments take them in pairs)"};
  }
  if (target.width <= 0 || target.height <= 0) return Error{"line overlay: empty target"};
  if (points.empty()) return Ok{};
  // Re-specified every draw: a skeleton is a few dozen points.
  glNamedBufferData(points_.id(), static_cast<GLsizeiptr>(points.size_bytes()), points.data(),
                    GL_STREAM_DRAW);
  glVertexArrayVertexBuffer(array_.id(), 0, points_.id(), 0, sizeof(glm::vec3));

  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  glViewport(target.x, target.y, target.width, target.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glUseProgram(program_.id());
  const glm::mat4 view_projection = camera.projection * camera.view;
  glUniformMatrix4fv(0, 1, GL_FALSE, glm::value_ptr(view_projection));
  glUniform1f(1, point_size);
  glUniform3fv(2, 1, glm::value_ptr(colour));
  glBindVertexArray(array_.id());
  const auto count = static_cast<GLsizei>(points.size());
  glDrawArrays(GL_LINES, 0, count);
  glDrawArrays(GL_POINTS, 0, count);
  // Leave the defaults the other passes expect (a UI drawn next draws into what is bound).
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_PROGRAM_POINT_SIZE);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return Ok{};
}

}  // namespace herd::render
