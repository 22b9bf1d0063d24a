#include "herd/render/context.hpp"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "gl_test_context.hpp"
#include "herd/render/window.hpp"

namespace herd::render {
namespace {

// Clears a fresh 4x4 framebuffer object to `r` and reads one pixel back: proof the context draws.
std::uint8_t clear_and_read(float r) {
  GLuint texture = 0;
  GLuint framebuffer = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &texture);
  glTextureStorage2D(texture, 1, GL_RGBA8, 4, 4);
  glCreateFramebuffers(1, &framebuffer);
  glNamedFramebufferTexture(framebuffer, GL_COLOR_ATTACHMENT0, texture, 0);
  const float colour[4] = {r, 0.0f, 0.0f, 1.0f};
  glClearNamedFramebufferfv(framebuffer, GL_COLOR, 0, colour);
  std::uint8_t pixels[4 * 4 * 4] = {};
  glGetTextureImage(texture, 0, GL_RGBA, GL_UNSIGNED_BYTE, sizeof pixels, pixels);
  glDeleteFramebuffers(1, &framebuffer);
  glDeleteTextures(1, &texture);
  return pixels[0];
}

TEST(HeadlessContext, GivesGl45CoreThatRenders) {
  MemoryLogger log;
  auto context = create_headless_context(log);
  ASSERT_TRUE(context.has_value()) << context.error().message;
  const ContextInfo& info = (*context)->info();
  EXPECT_TRUE(info.major > 4 || (info.major == 4 && info.minor >= 5)) << info.version;
  EXPECT_FALSE(info.renderer.empty());
  EXPECT_TRUE(info.platform == Platform::egl_device || info.platform == Platform::egl_surfaceless);
  EXPECT_GE(info.max_texture_image_units, 16);
  EXPECT_GE(info.max_texture_size, 2048);
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_NE(profile & GL_CONTEXT_CORE_PROFILE_BIT, 0);
  // No default framebuffer: everything goes into framebuffer objects.
  EXPECT_EQ(clear_and_read(1.0f), 255);
  EXPECT_EQ(clear_and_read(0.0f), 0);
  EXPECT_EQ(log.count(LogLevel::info, "GL context"), 1u);
}

TEST(HeadlessContext, SurfacelessPlatformWhenDeviceNotWanted) {
  MemoryLogger log;
  ContextConfig config;
  config.prefer_device = false;
  auto context = create_headless_context(log, config);
  ASSERT_TRUE(context.has_value()) << context.error().message;
  EXPECT_EQ((*context)->info().platform, Platform::egl_surfaceless);
  EXPECT_EQ(clear_and_read(1.0f), 255);
}

TEST(HeadlessContext, DebugOutputGoesToTheLogger) {
  MemoryLogger log;
  auto context = create_headless_context(log);
  ASSERT_TRUE(context.has_value()) << context.error().message;
  ASSERT_TRUE((*context)->info().debug);
  glDebugMessageInsert(GL_DEBUG_SOURCE_APPLICATION, GL_DEBUG_TYPE_MARKER, 7, GL_DEBUG_SEVERITY_HIGH, -1,
                       "hello from the test");
  EXPECT_EQ(log.count(LogLevel::error, "hello from the test"), 1u);
  // A real GL error: binding a name that was never generated is invalid in a core context.
  glBindTexture(GL_TEXTURE_2D, 123456);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_INVALID_OPERATION));
  EXPECT_GE(log.count(LogLevel::warning, "GL api error"), 1u);
}

TEST(HeadlessContext, WithoutDebugNothingIsRouted) {
  MemoryLogger log;
  ContextConfig config;
  config.debug = false;
  auto context = create_headless_context(log, config);
  ASSERT_TRUE(context.has_value()) << context.error().message;
  EXPECT_FALSE((*context)->info().debug);
  glBindTexture(GL_TEXTURE_2D, 123456);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_INVALID_OPERATION));
  EXPECT_EQ(log.count(LogLevel::warning), 0u);
}

TEST(HeadlessContext, SeveralContextsShareTheDisplay) {
  MemoryLogger log;
  auto first = create_headless_context(log);
  ASSERT_TRUE(first.has_value()) << first.error().message;
  {
    auto second = create_headless_context(log);
    ASSERT_TRUE(second.has_value()) << second.error().message;
    EXPECT_EQ(clear_and_read(1.0f), 255);
  }
  // The second context's end must not end the first (the display stays initialised).
  ASSERT_TRUE((*first)->make_current().has_value());
  EXPECT_EQ(clear_and_read(1.0f), 255);
  {
    auto third = create_headless_context(log);
    ASSERT_TRUE(third.has_value()) << third.error().message;
    // Ending a context that is not current leaves the current one alone.
    first = Error{"gone"};
    EXPECT_EQ(clear_and_read(1.0f), 255);
  }
  auto again = create_headless_context(log);
  ASSERT_TRUE(again.has_value()) << again.error().message;
  EXPECT_EQ(clear_and_read(0.0f), 0);
}

// Mesa can be told to offer less than 4.5. It reads the variable when a display is first
// initialised, so the check runs in a fresh process (a "threadsafe" death test re-executes us).
TEST(HeadlessContextDeathTest, NoGl45IsOneClearError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        ::setenv("MESA_GL_VERSION_OVERRIDE", "4.1", 1);
        MemoryLogger log;
        ContextConfig config;
        config.prefer_device = false;
        auto context = create_headless_context(log, config);
        if (context.has_value()) std::exit(0);
        const std::string& message = context.error().message;
        std::fprintf(stderr, "%s\n", message.c_str());
        std::exit(message.find('\n') == std::string::npos ? 2 : 3);
      },
      ::testing::ExitedWithCode(2), "4\\.5 core");
}

// With a display (e.g. under xvfb-run) a window opens with GL 4.5 core; without one, the
// failure is an Error, never a crash.
TEST(Window, OpensWithADisplayAndFailsCleanlyWithout) {
  MemoryLogger log;
  WindowConfig config;
  config.width = 64;
  config.height = 48;
  config.visible = false;
  auto window = create_window(log, config);
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0')) {
    ASSERT_FALSE(window.has_value());
    EXPECT_NE(window.error().message.find("no display"), std::string::npos) << window.error().message;
    EXPECT_EQ(window.error().message.find('\n'), std::string::npos);
    return;
  }
  ASSERT_TRUE(window.has_value()) << window.error().message;
  const ContextInfo& info = (*window)->info();
  EXPECT_EQ(info.platform, Platform::glfw_window);
  EXPECT_TRUE(info.major > 4 || (info.major == 4 && info.minor >= 5)) << info.version;
  EXPECT_EQ((*window)->framebuffer_width(), 64);
  EXPECT_EQ((*window)->framebuffer_height(), 48);
  EXPECT_FALSE((*window)->should_close());
  EXPECT_EQ(clear_and_read(1.0f), 255);
  // The default framebuffer works too.
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  std::uint8_t pixel[4] = {};
  glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, pixel);
  EXPECT_EQ(pixel[1], 255);
  (*window)->swap_buffers();
  (*window)->poll_events();
}

TEST(Window, RejectsAnEmptySize) {
  MemoryLogger log;
  WindowConfig config;
  config.width = 0;
  auto window = create_window(log, config);
  ASSERT_FALSE(window.has_value());
  EXPECT_NE(window.error().message.find("must be positive"), std::string::npos);
}

}  // namespace
}  // namespace herd::render
