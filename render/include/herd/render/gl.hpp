#pragma once
// Move-only owners of OpenGL objects, one type per object kind (sokol_gfx style): a Texture can't
// be passed where a Buffer is expected, and each object is deleted exactly once, by its owner.
// GL names are plain integers here so that this header includes no GL header; the functions that
// create objects need a current GL 4.5 context (they use direct state access, glCreate*).

#include <cstdint>
#include <utility>

namespace herd::render::gl {

/// The kinds of GL object we own.
enum class ObjectKind : std::uint8_t {
  texture,
  framebuffer,
  renderbuffer,
  buffer,
  vertex_array,
  sampler,
  query,
  shader,
  program,
};

/// Deletes one GL object of `kind` (glDeleteTextures, glDeleteShader, ...). Used by Object.
void delete_object(ObjectKind kind, std::uint32_t name);

/// Waits until the GPU has carried out every command so far (glFinish): for timing its work
/// apart from what follows.
void finish();

/// Clears the whole of `framebuffer` (0: the window's) to the colour (r, g, b, 1) and its depth
/// to 1, whatever scissor and viewport are set.
void clear_framebuffer(std::uint32_t framebuffer, float r, float g, float b);

/// Makes a one-channel texture sample as grey (its red in red, green and blue, alpha 1), for
/// showing a mask as it is (`grey` true), or puts the channels back as they are (false).
void show_red_as_grey(std::uint32_t texture, bool grey = true);

/// Owns one GL object name of kind K; 0 is "no object". Move-only.
template <ObjectKind K>
class Object {
 public:
  Object() = default;
  /// Takes ownership of `name` (a GL object of kind K, or 0).
  explicit Object(std::uint32_t name) : name_(name) {}
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  Object(Object&& other) noexcept : name_(std::exchange(other.name_, 0)) {}
  Object& operator=(Object&& other) noexcept {
    if (this != &other) reset(std::exchange(other.name_, 0));
    return *this;
  }
  ~Object() { reset(); }

  /// The GL name (0 if empty).
  [[nodiscard]] std::uint32_t id() const { return name_; }
  /// Whether this owns an object.
  explicit operator bool() const { return name_ != 0; }
  /// Deletes the owned object (if any) and takes `name` instead.
  void reset(std::uint32_t name = 0) {
    if (name_ != 0) delete_object(K, name_);
    name_ = name;
  }
  /// Gives up ownership without deleting; returns the name.
  [[nodiscard]] std::uint32_t release() { return std::exchange(name_, 0); }

  /// The object kind, for generic code.
  static constexpr ObjectKind kind = K;

 private:
  std::uint32_t name_ = 0;
};

using Texture = Object<ObjectKind::texture>;            ///< glCreateTextures / glDeleteTextures
using Framebuffer = Object<ObjectKind::framebuffer>;    ///< glCreateFramebuffers
using Renderbuffer = Object<ObjectKind::renderbuffer>;  ///< glCreateRenderbuffers
using Buffer = Object<ObjectKind::buffer>;              ///< glCreateBuffers
using VertexArray = Object<ObjectKind::vertex_array>;   ///< glCreateVertexArrays
using Sampler = Object<ObjectKind::sampler>;            ///< glCreateSamplers
using Query = Object<ObjectKind::query>;                ///< glCreateQueries
using Shader = Object<ObjectKind::shader>;              ///< glCreateShader / glDeleteShader
using Program = Object<ObjectKind::program>;            ///< glCreateProgram / glDeleteProgram

/// A new texture object of `target` (GL_TEXTURE_2D, ...), storage not yet allocated.
[[nodiscard]] Texture create_texture(std::uint32_t target);
/// A new framebuffer object.
[[nodiscard]] Framebuffer create_framebuffer();
/// A new renderbuffer object.
[[nodiscard]] Renderbuffer create_renderbuffer();
/// A new buffer object (no storage yet).
[[nodiscard]] Buffer create_buffer();
/// A new vertex array object.
[[nodiscard]] VertexArray create_vertex_array();
/// A new sampler object.
[[nodiscard]] Sampler create_sampler();
/// A new query object of `target` (GL_TIME_ELAPSED, GL_SAMPLES_PASSED, ...).
[[nodiscard]] Query create_query(std::uint32_t target);
/// A new shader object of `type` (GL_VERTEX_SHADER, ...), no source yet.
[[nodiscard]] Shader create_shader(std::uint32_t type);
/// A new, empty program object.
[[nodiscard]] Program create_program();

/// A GL fence sync (glFenceSync); move-only, deleted exactly once.
class Fence {
 public:
  Fence() = default;
  Fence(const Fence&) = delete;
  Fence& operator=(const Fence&) = delete;
  Fence(Fence&& other) noexcept : sync_(std::exchange(other.sync_, nullptr)) {}
  Fence& operator=(Fence&& other) noexcept {
    if (this != &other) {
      reset();
      sync_ = std::exchange(other.sync_, nullptr);
    }
    return *this;
  }
  ~Fence() { reset(); }

  /// Inserts a fence into the command stream now.
  [[nodiscard]] static Fence insert();
  /// Waits until the GPU has passed the fence (flushing first); false on timeout or error.
  bool wait(std::uint64_t timeout_ns) const;
  /// Whether this holds a fence.
  explicit operator bool() const { return sync_ != nullptr; }
  /// Deletes the fence, if any.
  void reset();

 private:
  void* sync_ = nullptr;  // a GLsync
};

}  // namespace herd::render::gl
