#pragma once
// A GLFW window with an OpenGL 4.5 core context (see context.hpp). With no display, glfwInit
// fails and create_window returns an Error: the cue to go headless.

#include <memory>
#include <string>

#include <glm/glm.hpp>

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
  int samples = 1;      ///< samples a pixel of the window's framebuffer (above 1: multisampled)
};

/// What the pointer and the keys asked of the view since it was last taken: the window's mouse
/// camera (drag to orbit, wheel to zoom, R or Home to reset).
struct ViewInput {
  glm::vec2 drag{0.0f};  ///< pixels the pointer moved with the left button held (x right, y down)
  float scroll = 0.0f;   ///< wheel steps, positive away from the user
  bool reset = false;    ///< R or Home was pressed
};

/// Collects pointer and key events between frames into one ViewInput. The window feeds it from
/// its event callbacks; it knows nothing of any windowing library.
class ViewInputTracker {
 public:
  /// The left button went down (true) or up (false) with the pointer at (x, y).
  void button(bool down, glm::dvec2 at);
  /// The pointer moved to `at` (screen coordinates).
  void cursor(glm::dvec2 at);
  void scroll(double steps) { pending_.scroll += static_cast<float>(steps); }
  void reset() { pending_.reset = true; }
  /// Everything since the last take(), and starts again from nothing.
  [[nodiscard]] ViewInput take();

 private:
  bool dragging_ = false;
  glm::dvec2 last_{0.0};
  ViewInput pending_;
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
  /// The pointer and keys' requests to the view since the last call (poll_events() gathers them).
  [[nodiscard]] virtual ViewInput take_view_input() = 0;
  /// The windowing library's own handle (a GLFWwindow*), for a UI library's backend to hook into
  /// (herd studio's Dear ImGui); its callbacks chain to the window's, which stay in place.
  [[nodiscard]] virtual void* native_handle() const = 0;
  /// Size of the default framebuffer in pixels.
  [[nodiscard]] virtual int framebuffer_width() const = 0;
  [[nodiscard]] virtual int framebuffer_height() const = 0;
};

/// Opens a window; an Error (one line) when there is no display or no GL 4.5 core.
[[nodiscard]] Result<std::unique_ptr<Window>> create_window(Logger& logger, const WindowConfig& config = {});

}  // namespace herd::render
