#pragma once
// A GLFW window with an OpenGL 4.5 core context (see context.hpp). With no display, glfwInit
// fails and create_window returns an Error: the cue to go headless.

#include <memory>
#include <string>

#include "herd/render/context.hpp"

namespace herd::render {

/// Options for a window.
struct WindowConfig {
  int width = 1280;  ///< client area, screen coordinates
  int height = 720;
  std::string title = "herd";
  bool visible = true;  ///< false: hidden window (tests)
  bool vsync = true;    ///< swap interval 1 (else 0)
  bool debug = true;    ///< debug context, GL debug output to the logger
};

/// A window and its context. Only one Window may exist at a time (GLFW is process-wide); create
/// and use it on the main thread.
class Window : public Context {
 public:
  /// Whether the user asked to close the window (its close button or Esc).
  [[nodiscard]] virtual bool should_close() const = 0;
  /// Presents the default framebuffer.
  virtual void swap_buffers() = 0;
  /// Processes pending window events.
  virtual void poll_events() = 0;
  /// Size of the default framebuffer in pixels.
  [[nodiscard]] virtual int framebuffer_width() const = 0;
  [[nodiscard]] virtual int framebuffer_height() const = 0;
};

/// Opens a window; an Error (one line) when there is no display or no GL 4.5 core.
[[nodiscard]] Result<std::unique_ptr<Window>> create_window(Logger& logger, const WindowConfig& config = {});

}  // namespace herd::render
