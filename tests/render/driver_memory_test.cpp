#include "herd/render/driver_memory.hpp"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <string>

#include "gl_test_context.hpp"

namespace herd::render {
namespace {

using DriverMemoryTest = testing::GlTest;

TEST_F(DriverMemoryTest, ExtensionsAreLookedUpByExactName) {
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  ASSERT_GT(count, 0);
  const std::string first = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, 0));
  const std::string last =
      reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(count - 1)));
  EXPECT_TRUE(has_gl_extension(first));
  EXPECT_TRUE(has_gl_extension(last));
  // A prefix or an invented name is not an extension.
  EXPECT_FALSE(has_gl_extension(first.substr(0, first.size() - 1)));
  EXPECT_FALSE(has_gl_extension("GL_HERD_no_such_extension"));
  EXPECT_FALSE(has_gl_extension(""));
}

TEST_F(DriverMemoryTest, FigureComesFromTheListedExtensionOnly) {
  const bool nvx = has_gl_extension("GL_NVX_gpu_memory_info");
  const bool ati = has_gl_extension("GL_ATI_meminfo");
  const std::optional<DriverMemory> memory = query_driver_memory();
  EXPECT_EQ(memory.has_value(), nvx || ati);
  if (memory) {
    EXPECT_EQ(memory->source,
              nvx ? DriverMemorySource::nvx_gpu_memory_info : DriverMemorySource::ati_meminfo);
    EXPECT_GT(memory->free_bytes, 0u);
    EXPECT_EQ(memory->total_bytes.has_value(), nvx);
    if (memory->total_bytes) {
      EXPECT_LE(memory->free_bytes, *memory->total_bytes);
    }
  }
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));  // no query of an absent extension
  EXPECT_EQ(warnings(), 0u);
}

}  // namespace
}  // namespace herd::render
