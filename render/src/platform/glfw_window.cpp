// A GLFW window with an OpenGL 4.5 core context (GLX or EGL as GLFW chooses); GL functions come
// from libepoxy, which follows whichever context is current.

#include <epoxy/gl.h>
// After epoxy: GLFW must not pull in a GL header of its own.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <string>
#include <string_view>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif

#include "herd/render/window.hpp"
#include "platform/gl_setup.hpp"

namespace herd::render {
namespace {

// Under AddressSanitizer only: marks the loaded Mesa drivers (".../dri/NAME_dri.so") as never
// unloaded. glfwTerminate unloads libGL and with it the driver, whose caches of the window's
// readback buffers then point nowhere LeakSanitizer can see, so at exit it reports them as leaks
// from an "<unknown module>", which no suppression can name. Loaded, they are reachable, as they
// are in a normal build until the process ends.
void keep_gl_drivers_loaded() {
#if defined(__SANITIZE_ADDRESS__)
  std::vector<std::string> drivers;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* found) {
        const std::string_view name = info->dlpi_name != nullptr ? info->dlpi_name : "";
        if (name.find("/dri/") != std::string_view::npos)
          static_cast<std::vector<std::string>*>(found)->emplace_back(name);
        return 0;
      },
      &drivers);
  for (const std::string& driver : drivers) dlopen(driver.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}

std::string glfw_error() {
  const char* description = nullptr;
  const int code = glfwGetError(&description);
  if (code == GLFW_NO_ERROR) return "unknown error";
  return description != nullptr ? std::string(description) : "error " + std::to_string(code);
}

class GlfwWindow final : public Window {
 public:
  explicit GlfwWindow(GLFWwindow* window) : window_(window) {}
  ~GlfwWindow() override {
    if (glfwGetCurrentContext() == window_ && info_.debug) platform::remove_debug_output();
    glfwDestroyWindow(window_);
    keep_gl_drivers_loaded();
    glfwTerminate();
  }

  Status make_current() override {
    glfwMakeContextCurrent(window_);
    if (glfwGetCurrentContext() != window_)
      return Error{"GLFW: glfwMakeContextCurrent failed: " + glfw_error()};
    return Ok{};
  }
  bool should_close() const override { return glfwWindowShouldClose(window_) != 0; }
  void swap_buffers() override { glfwSwapBuffers(window_); }
  void poll_events() override { glfwPollEvents(); }
  ViewInput take_view_input() override { return input_.take(); }
  void* native_handle() const override { return window_; }
  ViewInputTracker& input() { return input_; }
  int framebuffer_width() const override {
    int width = 0;
    int height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    return width;
  }
  int framebuffer_height() const override {
    int width = 0;
    int height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    return height;
  }

  ContextInfo& mutable_info() { return info_; }

 private:
  GLFWwindow* window_;
  ViewInputTracker input_;
};

ViewInputTracker& tracker_of(GLFWwindow* window) {
  return static_cast<GlfwWindow*>(glfwGetWindowUserPointer(window))->input();
}

glm::dvec2 cursor_of(GLFWwindow* window) {
  glm::dvec2 at(0.0);
  glfwGetCursorPos(window, &at.x, &at.y);
  return at;
}

}  // namespace

Result<std::unique_ptr<Window>> create_window(Logger& logger, const WindowConfig& config) {
  if (config.width <= 0 || config.height <= 0) {
    return Error{"window: size " + std::to_string(config.width) + "x" + std::to_string(config.height) +
                 ": must be positive"};
  }
  if (glfwInit() != GLFW_TRUE) return Error{"GLFW: no display (glfwInit failed: " + glfw_error() + ")"};
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, config.debug ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_VISIBLE, config.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, config.samples > 1 ? config.samples : 0);
  GLFWwindow* handle = glfwCreateWindow(config.width, config.height, config.title.c_str(), nullptr, nullptr);
  if (handle == nullptr) {
    std::string reason = glfw_error();
    glfwTerminate();
    return Error{"GLFW: no OpenGL 4.5 core window: " + reason};
  }
  auto window = std::make_unique<GlfwWindow>(handle);
  glfwSetWindowUserPointer(handle, window.get());
  // Esc closes the window like its close button: should_close() reports both. R or Home puts the
  // view back.
  glfwSetKeyCallback(handle, [](GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, GLFW_TRUE);
    if (key == GLFW_KEY_R || key == GLFW_KEY_HOME) tracker_of(w).reset();
  });
  glfwSetMouseButtonCallback(handle, [](GLFWwindow* w, int button, int action, int) {
    if (button == GLFW_MOUSE_BUTTON_LEFT) tracker_of(w).button(action == GLFW_PRESS, cursor_of(w));
  });
  glfwSetCursorPosCallback(handle, [](GLFWwindow* w, double x, double y) { tracker_of(w).cursor({x, y}); });
  glfwSetScrollCallback(handle, [](GLFWwindow* w, double, double y) { tracker_of(w).scroll(y); });
  if (Status current = window->make_current(); !current) return current.error();
  glfwSwapInterval(config.vsync ? 1 : 0);
  window->mutable_info().platform = Platform::glfw_window;
  if (Status setup = platform::finish_context_setup(window->mutable_info(), config.debug, logger); !setup) {
    return Error{"GLFW: " + setup.error().message};
  }
  return std::unique_ptr<Window>(std::move(window));
}

}  // namespace herd::render
