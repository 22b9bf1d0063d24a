#include "platform/gl_setup.hpp"

#include <epoxy/gl.h>

#include <string>

namespace herd::render::platform {
namespace {

std::string gl_string(GLenum name) {
  const auto* text = reinterpret_cast<const char*>(glGetString(name));
  return text != nullptr ? std::string(text) : std::string();
}

int gl_integer(GLenum name) {
  GLint value = 0;
  glGetIntegerv(name, &value);
  return value;
}

std::string_view source_name(GLenum source) {
  switch (source) {
    case GL_DEBUG_SOURCE_API:
      return "api";
    case GL_DEBUG_SOURCE_WINDOW_SYSTEM:
      return "window-system";
    case GL_DEBUG_SOURCE_SHADER_COMPILER:
      return "shader-compiler";
    case GL_DEBUG_SOURCE_THIRD_PARTY:
      return "third-party";
    case GL_DEBUG_SOURCE_APPLICATION:
      return "application";
    default:
      return "other";
  }
}

std::string_view type_name(GLenum type) {
  switch (type) {
    case GL_DEBUG_TYPE_ERROR:
      return "error";
    case GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR:
      return "deprecated";
    case GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR:
      return "undefined-behaviour";
    case GL_DEBUG_TYPE_PORTABILITY:
      return "portability";
    case GL_DEBUG_TYPE_PERFORMANCE:
      return "performance";
    case GL_DEBUG_TYPE_MARKER:
      return "marker";
    case GL_DEBUG_TYPE_PUSH_GROUP:
      return "push-group";
    case GL_DEBUG_TYPE_POP_GROUP:
      return "pop-group";
    default:
      return "other";
  }
}

void GLAPIENTRY debug_callback(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length,
                               const GLchar* message, const void* user) {
  auto* logger = static_cast<Logger*>(const_cast<void*>(user));
  LogLevel level = LogLevel::debug;
  switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH:
      level = LogLevel::error;
      break;
    case GL_DEBUG_SEVERITY_MEDIUM:
      level = LogLevel::warning;
      break;
    case GL_DEBUG_SEVERITY_LOW:
      level = LogLevel::info;
      break;
    default:
      level = LogLevel::debug;
      break;
  }
  // GL errors are always worth a warning whatever severity the driver gives them.
  if (type == GL_DEBUG_TYPE_ERROR && level < LogLevel::warning) level = LogLevel::warning;
  std::string text = "GL ";
  text += source_name(source);
  text += ' ';
  text += type_name(type);
  text += " #" + std::to_string(id) + ": ";
  text.append(message,
              length >= 0 ? static_cast<std::size_t>(length) : std::char_traits<char>::length(message));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  logger->log(level, text);
}

}  // namespace

Status finish_context_setup(ContextInfo& info, bool debug, Logger& logger) {
  const int version = epoxy_gl_version();  // major * 10 + minor
  info.vendor = gl_string(GL_VENDOR);
  info.renderer = gl_string(GL_RENDERER);
  info.version = gl_string(GL_VERSION);
  info.major = version / 10;
  info.minor = version % 10;
  if (version < 45 || !epoxy_is_desktop_gl()) {
    return Error{"OpenGL 4.5 core is required, the driver gives " +
                 (info.version.empty() ? std::string("no version") : "\"" + info.version + "\"") +
                 (info.renderer.empty() ? std::string() : " (" + info.renderer + ")")};
  }
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  if ((profile & GL_CONTEXT_CORE_PROFILE_BIT) == 0) {
    return Error{"OpenGL 4.5 core is required, the driver gives a compatibility profile (" + info.version +
                 ")"};
  }
  info.max_texture_image_units = gl_integer(GL_MAX_TEXTURE_IMAGE_UNITS);
  info.max_combined_texture_image_units = gl_integer(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS);
  info.max_texture_size = gl_integer(GL_MAX_TEXTURE_SIZE);
  info.max_color_attachments = gl_integer(GL_MAX_COLOR_ATTACHMENTS);
  info.max_draw_buffers = gl_integer(GL_MAX_DRAW_BUFFERS);

  info.debug = false;
  if (debug) {
    GLint flags = 0;
    glGetIntegerv(GL_CONTEXT_FLAGS, &flags);
    if ((flags & GL_CONTEXT_FLAG_DEBUG_BIT) != 0) {
      glEnable(GL_DEBUG_OUTPUT);
      // Synchronous: messages arrive on the GL thread, inside the call that caused them.
      glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
      glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
      glDebugMessageCallback(debug_callback, &logger);
      info.debug = true;
    } else {
      logger.log(LogLevel::info, "GL debug output unavailable: the driver gave a non-debug context");
    }
  }
  logger.log(LogLevel::info, "GL context (" + std::string(to_string(info.platform)) + "): " + info.renderer +
                                 ", " + info.version);
  return Ok{};
}

void remove_debug_output() {
  glDebugMessageCallback(nullptr, nullptr);
  glDisable(GL_DEBUG_OUTPUT);
}

}  // namespace herd::render::platform

namespace herd::render {

std::string_view to_string(Platform platform) {
  switch (platform) {
    case Platform::egl_device:
      return "egl-device";
    case Platform::egl_surfaceless:
      return "egl-surfaceless";
    case Platform::glfw_window:
      return "glfw-window";
  }
  return "unknown";
}

}  // namespace herd::render
