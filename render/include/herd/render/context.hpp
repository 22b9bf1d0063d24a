#pragma once
// GL contexts: a headless EGL context (the EGL device platform when a GPU device is present,
// Mesa's surfaceless platform otherwise) and, in window.hpp, a GLFW window. Both give the same
// OpenGL 4.5 core API, loaded through libepoxy, and send GL debug output to a Logger.
// The platform code lives in render/src/platform/; this header includes no GL/EGL header.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "herd/anim/result.hpp"
#include "herd/render/log.hpp"

namespace herd::render {

/// Which platform created a context.
enum class Platform : std::uint8_t { egl_device, egl_surfaceless, glfw_window };

/// "egl-device", "egl-surfaceless" or "glfw-window".
[[nodiscard]] std::string_view to_string(Platform platform);

/// What the driver gave us, read once the context is current.
struct ContextInfo {
  Platform platform = Platform::egl_surfaceless;
  std::string vendor;                        ///< GL_VENDOR
  std::string renderer;                      ///< GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;                       ///< GL_VERSION
  int major = 0;                             ///< GL major version
  int minor = 0;                             ///< GL minor version
  bool debug = false;                        ///< debug output is enabled and routed to the logger
  int max_texture_image_units = 0;           ///< GL_MAX_TEXTURE_IMAGE_UNITS (fragment stage)
  int max_combined_texture_image_units = 0;  ///< GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS
  int max_texture_size = 0;                  ///< GL_MAX_TEXTURE_SIZE
  int max_color_attachments = 0;             ///< GL_MAX_COLOR_ATTACHMENTS
  int max_draw_buffers = 0;                  ///< GL_MAX_DRAW_BUFFERS
};

/// Options for a headless context.
struct ContextConfig {
  bool debug = true;          ///< create a debug context and route GL debug output to the logger
  bool prefer_device = true;  ///< try EGL_EXT_platform_device (a real GPU) before surfaceless
};

/// An OpenGL 4.5 core context. Created current on the calling thread; the Logger passed at
/// creation must outlive it. Not copyable or movable (callbacks point at it).
class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  virtual ~Context() = default;

  /// Makes this context current on the calling thread.
  virtual Status make_current() = 0;
  /// The driver's description and limits.
  [[nodiscard]] const ContextInfo& info() const { return info_; }

 protected:
  Context() = default;
  ContextInfo info_;
};

/// A headless context: no window, no default framebuffer; render into framebuffer objects.
/// Fails (never crashes) with one line when EGL or GL 4.5 core is not available.
[[nodiscard]] Result<std::unique_ptr<Context>> create_headless_context(Logger& logger,
                                                                       const ContextConfig& config = {});

}  // namespace herd::render
