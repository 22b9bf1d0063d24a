#pragma once
// Shared setup of the variation-pass tests: a real headless GL context (llvmpipe here), a
// resource manager on a manual clock, and small helpers to make textures and meshes.

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <epoxy/gl.h>
#include <gtest/gtest.h>
#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "herd/anim/model.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/context.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/log.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/uv_mesh.hpp"

namespace herd::render::testing {

/// A GL context and a resource manager for one test.
class PassTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto context = create_headless_context(logger_, ContextConfig{.debug = true, .prefer_device = true});
    ASSERT_TRUE(context.has_value()) << context.error().message;
    context_ = std::move(context).value();
    resources_ = std::make_unique<ResourceManager>(clock_, logger_);
    first_draw();
  }

  // llvmpipe allocates a little state at the first draw of a process that it never frees (2 × 56
  // bytes, reported from the unloaded driver): make that first draw here with LeakSanitizer
  // looking away, so the leak check still covers everything the passes themselves allocate.
  void first_draw() {
#if defined(__SANITIZE_ADDRESS__)
    __lsan_disable();
#endif
    auto target = resources_->acquire({4, 4, TextureFormat::rgba8, false});
    ASSERT_TRUE(target.has_value());
    GLuint vao = 0;
    glCreateVertexArrays(1, &vao);
    const GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    const char* vs_text = "#version 450 core\nvoid main() { gl_Position = vec4(vec2(gl_VertexID & 1, gl_VertexID >> 1) * 4.0 - 1.0, 0.0, 1.0); }\n";
    glShaderSource(vs, 1, &vs_text, nullptr);
    glCompileShader(vs);
    const GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    const char* fs_text = "#version 450 core\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(1.0); }\n";
    glShaderSource(fs, 1, &fs_text, nullptr);
    glCompileShader(fs);
    const GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glBindFramebuffer(GL_FRAMEBUFFER, resources_->get(*target)->framebuffer);
    glViewport(0, 0, 4, 4);
    glUseProgram(program);
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glFinish();
    glBindVertexArray(0);
    glUseProgram(0);
    glDeleteProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    glDeleteVertexArrays(1, &vao);
    resources_->release(*target);
    resources_->trim();
#if defined(__SANITIZE_ADDRESS__)
    __lsan_enable();
#endif
  }
  void TearDown() override {
    if (resources_) {
      EXPECT_TRUE(resources_->held().empty()) << "the test left render targets held";
    }
    resources_.reset();
    context_.reset();
  }

  [[nodiscard]] const ContextInfo& info() const { return context_->info(); }
  [[nodiscard]] ResourceManager& resources() { return *resources_; }

  /// Errors and warnings the driver or the manager logged.
  [[nodiscard]] std::size_t problems() const { return logger_.count(LogLevel::warning); }

  MemoryLogger logger_;
  ManualClock clock_;
  std::unique_ptr<Context> context_;
  std::unique_ptr<ResourceManager> resources_;
};

/// An image of random bytes (deterministic for a seed).
inline anim::Image random_image(int width, int height, int channels, std::uint32_t seed, std::string name = "random") {
  anim::Image image{std::move(name), width, height, channels, {}};
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  image.pixels.resize(static_cast<std::size_t>(width) * height * channels);
  for (auto& p : image.pixels) p = static_cast<std::uint8_t>(byte(rng));
  return image;
}

/// A grid of cells × cells quads over the UV square [u0, u1] × [v0, v1]; the position of the
/// point with texture coordinates (u, v) is origin + u·axis_u + v·axis_v (affine, so a texel's
/// interpolated position is exact).
inline void add_grid(UvMeshData& data, int cells, glm::vec2 uv0, glm::vec2 uv1, glm::vec3 origin, glm::vec3 axis_u,
                     glm::vec3 axis_v) {
  const auto base = static_cast<std::uint32_t>(data.positions.size());
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      const glm::vec2 uv = uv0 + (uv1 - uv0) * glm::vec2(static_cast<float>(i), static_cast<float>(j)) /
                                     static_cast<float>(cells);
      data.uvs.push_back(uv);
      data.positions.push_back(origin + uv.x * axis_u + uv.y * axis_v);
    }
  }
  const auto row = static_cast<std::uint32_t>(cells + 1);
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const std::uint32_t a = base + static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
      data.indices.insert(data.indices.end(), {a, a + 1, a + row, a + 1, a + row + 1, a + row});
    }
  }
}

/// The model-space position a texel centre of a size × size target sees on a grid from add_grid.
inline glm::vec3 grid_position(int x, int y, int size, glm::vec3 origin, glm::vec3 axis_u, glm::vec3 axis_v) {
  const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(size);
  const float v = (static_cast<float>(y) + 0.5f) / static_cast<float>(size);
  return origin + u * axis_u + v * axis_v;
}

}  // namespace herd::render::testing
