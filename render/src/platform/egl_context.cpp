// Headless OpenGL 4.5 core through EGL: the device platform when EGL offers a hardware device,
// Mesa's surfaceless platform otherwise; a no-config context made current without a surface.

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <string>
#include <string_view>
#include <vector>

#include "herd/render/context.hpp"
#include "platform/gl_setup.hpp"

namespace herd::render {
namespace {

bool has_extension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  std::string_view rest(list);
  while (!rest.empty()) {
    const auto space = rest.find(' ');
    const std::string_view word = rest.substr(0, space);
    if (word == name) return true;
    if (space == std::string_view::npos) break;
    rest.remove_prefix(space + 1);
  }
  return false;
}

std::string egl_error_text(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    default:
      return "EGL error " + std::to_string(code);
  }
}

class EglContext final : public Context {
 public:
  EglContext(EGLDisplay display, EGLContext context) : display_(display), context_(context) {}
  ~EglContext() override {
    if (eglGetCurrentContext() == context_) {
      if (info_.debug) platform::remove_debug_output();
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    // The display stays initialised: EGL displays are process-wide (another context may use
    // it), and eglTerminate would unload Mesa's driver with its JIT allocations still live, which
    // LeakSanitizer then reports as leaks it cannot even name. Mesa tears displays down at exit.
    eglDestroyContext(display_, context_);
  }

  Status make_current() override {
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
      return Error{"EGL: eglMakeCurrent failed: " + egl_error_text(eglGetError())};
    }
    return Ok{};
  }

  ContextInfo& mutable_info() { return info_; }

 private:
  EGLDisplay display_;
  EGLContext context_;
};

struct Candidate {
  EGLDisplay display = EGL_NO_DISPLAY;
  Platform platform = Platform::egl_surfaceless;
};

// A hardware EGL device: one that is not Mesa's software device (llvmpipe there is reached
// through the surfaceless platform, which Mesa supports best).
EGLDisplay device_display(Logger& logger) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_platform_device") ||
      !has_extension(client, "EGL_EXT_device_enumeration")) {
    return EGL_NO_DISPLAY;
  }
  EGLint count = 0;
  if (eglQueryDevicesEXT(0, nullptr, &count) != EGL_TRUE || count <= 0) return EGL_NO_DISPLAY;
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  if (eglQueryDevicesEXT(count, devices.data(), &count) != EGL_TRUE) return EGL_NO_DISPLAY;
  for (EGLint i = 0; i < count; ++i) {
    const char* extensions = eglQueryDeviceStringEXT(devices[static_cast<std::size_t>(i)], EGL_EXTENSIONS);
    if (has_extension(extensions, "EGL_MESA_device_software")) continue;
    EGLDisplay display =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[static_cast<std::size_t>(i)], nullptr);
    if (display != EGL_NO_DISPLAY) {
      logger.log(LogLevel::debug, "EGL: using device " + std::to_string(i) + " of " + std::to_string(count));
      return display;
    }
  }
  return EGL_NO_DISPLAY;
}

EGLDisplay surfaceless_display() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_MESA_platform_surfaceless")) return EGL_NO_DISPLAY;
  return eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
}

// Creates a 4.5 core context on an initialised display; EGL_NO_CONTEXT and a reason on failure.
EGLContext create_core_context(EGLDisplay display, bool debug, std::string& reason) {
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    reason = "eglBindAPI(EGL_OPENGL_API) failed: " + egl_error_text(eglGetError());
    return EGL_NO_CONTEXT;
  }
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
    reason = "the display lacks EGL_KHR_surfaceless_context";
    return EGL_NO_CONTEXT;
  }
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
    // Without no-config contexts any OpenGL-renderable config does: we never draw to a surface.
    const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint found = 0;
    if (eglChooseConfig(display, wanted, &config, 1, &found) != EGL_TRUE || found == 0) {
      reason = "no OpenGL-renderable EGL config";
      return EGL_NO_CONTEXT;
    }
  }
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               4,
                               EGL_CONTEXT_MINOR_VERSION,
                               5,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_CONTEXT_OPENGL_DEBUG,
                               debug ? EGL_TRUE : EGL_FALSE,
                               EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
  if (context == EGL_NO_CONTEXT) {
    reason = "no OpenGL 4.5 core context: " + egl_error_text(eglGetError());
  }
  return context;
}

}  // namespace

Result<std::unique_ptr<Context>> create_headless_context(Logger& logger, const ContextConfig& config) {
  if (!epoxy_has_egl()) return Error{"EGL: libEGL is not available"};

  std::vector<Candidate> candidates;
  if (config.prefer_device) {
    if (EGLDisplay display = device_display(logger); display != EGL_NO_DISPLAY) {
      candidates.push_back({display, Platform::egl_device});
    }
  }
  if (EGLDisplay display = surfaceless_display(); display != EGL_NO_DISPLAY) {
    candidates.push_back({display, Platform::egl_surfaceless});
  }
  if (candidates.empty()) {
    return Error{
        "EGL: neither a GPU device (EGL_EXT_platform_device) nor Mesa's surfaceless platform is available"};
  }

  std::string failures;
  for (const Candidate& candidate : candidates) {
    const std::string where = "EGL " + std::string(to_string(candidate.platform));
    EGLint major = 0;
    EGLint minor = 0;
    if (eglInitialize(candidate.display, &major, &minor) != EGL_TRUE) {
      failures +=
          (failures.empty() ? "" : "; ") + where + ": eglInitialize failed: " + egl_error_text(eglGetError());
      continue;
    }
    if (major < 1 || (major == 1 && minor < 5)) {
      // EGL_CONTEXT_MAJOR_VERSION and friends are EGL 1.5 (or EGL_KHR_create_context) names.
      if (!has_extension(eglQueryString(candidate.display, EGL_EXTENSIONS), "EGL_KHR_create_context")) {
        failures += (failures.empty() ? "" : "; ") + where + ": EGL " + std::to_string(major) + "." +
                    std::to_string(minor) + " lacks EGL_KHR_create_context";
        continue;
      }
    }
    std::string reason;
    EGLContext egl_context = create_core_context(candidate.display, config.debug, reason);
    if (egl_context == EGL_NO_CONTEXT) {
      failures += (failures.empty() ? "" : "; ") + where + ": " + reason;
      continue;
    }
    auto context = std::make_unique<EglContext>(candidate.display, egl_context);
    if (Status current = context->make_current(); !current) {
      failures += (failures.empty() ? "" : "; ") + where + ": " + current.error().message;
      continue;  // the EglContext destructor cleans up
    }
    context->mutable_info().platform = candidate.platform;
    if (Status setup = platform::finish_context_setup(context->mutable_info(), config.debug, logger);
        !setup) {
      failures += (failures.empty() ? "" : "; ") + where + ": " + setup.error().message;
      continue;
    }
    return std::unique_ptr<Context>(std::move(context));
  }
  return Error{failures};
}

}  // namespace herd::render
