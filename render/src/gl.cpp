#include "herd/render/gl.hpp"

#include <epoxy/gl.h>

namespace herd::render::gl {

void delete_object(ObjectKind kind, std::uint32_t name) {
  const GLuint id = name;
  switch (kind) {
    case ObjectKind::texture:
      glDeleteTextures(1, &id);
      break;
    case ObjectKind::framebuffer:
      glDeleteFramebuffers(1, &id);
      break;
    case ObjectKind::renderbuffer:
      glDeleteRenderbuffers(1, &id);
      break;
    case ObjectKind::buffer:
      glDeleteBuffers(1, &id);
      break;
    case ObjectKind::vertex_array:
      glDeleteVertexArrays(1, &id);
      break;
    case ObjectKind::sampler:
      glDeleteSamplers(1, &id);
      break;
    case ObjectKind::query:
      glDeleteQueries(1, &id);
      break;
    case ObjectKind::shader:
      glDeleteShader(id);
      break;
    case ObjectKind::program:
      glDeleteProgram(id);
      break;
  }
}

void finish() { glFinish(); }

void clear_framebuffer(std::uint32_t framebuffer, float r, float g, float b) {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glDisable(GL_SCISSOR_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glClearColor(r, g, b, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void show_red_as_grey(std::uint32_t texture, bool grey) {
  const GLint as_grey[4] = {GL_RED, GL_RED, GL_RED, GL_ONE};
  const GLint as_is[4] = {GL_RED, GL_GREEN, GL_BLUE, GL_ALPHA};
  glTextureParameteriv(texture, GL_TEXTURE_SWIZZLE_RGBA, grey ? as_grey : as_is);
}

Texture create_texture(std::uint32_t target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return Texture(id);
}

Framebuffer create_framebuffer() {
  GLuint id = 0;
  glCreateFramebuffers(1, &id);
  return Framebuffer(id);
}

Renderbuffer create_renderbuffer() {
  GLuint id = 0;
  glCreateRenderbuffers(1, &id);
  return Renderbuffer(id);
}

Buffer create_buffer() {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  return Buffer(id);
}

VertexArray create_vertex_array() {
  GLuint id = 0;
  glCreateVertexArrays(1, &id);
  return VertexArray(id);
}

Sampler create_sampler() {
  GLuint id = 0;
  glCreateSamplers(1, &id);
  return Sampler(id);
}

Query create_query(std::uint32_t target) {
  GLuint id = 0;
  glCreateQueries(target, 1, &id);
  return Query(id);
}

Shader create_shader(std::uint32_t type) { return Shader(glCreateShader(type)); }

Program create_program() { return Program(glCreateProgram()); }

Fence Fence::insert() {
  Fence fence;
  fence.sync_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  return fence;
}

bool Fence::wait(std::uint64_t timeout_ns) const {
  if (sync_ == nullptr) return false;
  const GLenum status = glClientWaitSync(static_cast<GLsync>(sync_), GL_SYNC_FLUSH_COMMANDS_BIT, timeout_ns);
  return status == GL_ALREADY_SIGNALED || status == GL_CONDITION_SATISFIED;
}

void Fence::reset() {
  if (sync_ != nullptr) glDeleteSync(static_cast<GLsync>(sync_));
  sync_ = nullptr;
}

}  // namespace herd::render::gl
