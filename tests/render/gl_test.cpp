#include "herd/render/gl.hpp"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <type_traits>
#include <utility>

#include "gl_test_context.hpp"

namespace herd::render::gl {
namespace {

using herd::render::testing::GlTest;

// One type per kind: a texture is no buffer, and nothing is copyable.
static_assert(!std::is_convertible_v<Texture, Buffer>);
static_assert(!std::is_constructible_v<Buffer, Texture&&>);
static_assert(!std::is_assignable_v<Framebuffer&, Texture&&>);
static_assert(!std::is_copy_constructible_v<Texture>);
static_assert(!std::is_copy_assignable_v<Program>);
static_assert(std::is_nothrow_move_constructible_v<Shader>);
static_assert(std::is_nothrow_move_assignable_v<VertexArray>);
static_assert(!std::is_copy_constructible_v<Fence>);

// Whether `name` is a live object of the kind (glIs* on created objects).
template <ObjectKind K>
bool alive(std::uint32_t name) {
  switch (K) {
    case ObjectKind::texture:
      return glIsTexture(name) == GL_TRUE;
    case ObjectKind::framebuffer:
      return glIsFramebuffer(name) == GL_TRUE;
    case ObjectKind::renderbuffer:
      return glIsRenderbuffer(name) == GL_TRUE;
    case ObjectKind::buffer:
      return glIsBuffer(name) == GL_TRUE;
    case ObjectKind::vertex_array:
      return glIsVertexArray(name) == GL_TRUE;
    case ObjectKind::sampler:
      return glIsSampler(name) == GL_TRUE;
    case ObjectKind::query:
      return glIsQuery(name) == GL_TRUE;
    case ObjectKind::shader:
      return glIsShader(name) == GL_TRUE;
    case ObjectKind::program:
      return glIsProgram(name) == GL_TRUE;
  }
  return false;
}

template <ObjectKind K>
void expect_owned_exactly_once(Object<K> a, Object<K> b) {
  ASSERT_TRUE(a);
  ASSERT_TRUE(b);
  const std::uint32_t a_name = a.id();
  const std::uint32_t b_name = b.id();
  EXPECT_NE(a_name, b_name);
  EXPECT_TRUE(alive<K>(a_name));
  {
    Object<K> moved(std::move(a));
    EXPECT_FALSE(a);  // NOLINT(bugprone-use-after-move): the moved-from state is the point
    EXPECT_EQ(a.id(), 0u);
    EXPECT_EQ(moved.id(), a_name);
    // Move-assigning over an owner deletes what it owned, once, and takes the other.
    moved = std::move(b);
    EXPECT_FALSE(alive<K>(a_name));
    EXPECT_TRUE(alive<K>(b_name));
    EXPECT_EQ(moved.id(), b_name);
  }
  // The moved-from `b` deletes nothing when it goes; `moved` deleted b_name when it went.
  EXPECT_FALSE(alive<K>(b_name));
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_F(GlTest, EveryKindIsOwnedAndDeletedExactlyOnce) {
  expect_owned_exactly_once(create_texture(GL_TEXTURE_2D), create_texture(GL_TEXTURE_2D));
  expect_owned_exactly_once(create_framebuffer(), create_framebuffer());
  expect_owned_exactly_once(create_renderbuffer(), create_renderbuffer());
  expect_owned_exactly_once(create_buffer(), create_buffer());
  expect_owned_exactly_once(create_vertex_array(), create_vertex_array());
  expect_owned_exactly_once(create_sampler(), create_sampler());
  expect_owned_exactly_once(create_query(GL_SAMPLES_PASSED), create_query(GL_SAMPLES_PASSED));
  expect_owned_exactly_once(create_shader(GL_FRAGMENT_SHADER), create_shader(GL_FRAGMENT_SHADER));
  expect_owned_exactly_once(create_program(), create_program());
  EXPECT_EQ(warnings(), 0u);
}

TEST_F(GlTest, ReleaseAndResetTransferOwnership) {
  Buffer buffer = create_buffer();
  const std::uint32_t name = buffer.release();
  EXPECT_FALSE(buffer);
  EXPECT_TRUE(glIsBuffer(name));  // released, not deleted
  buffer.reset(name);             // adopted again
  EXPECT_EQ(buffer.id(), name);
  buffer.reset();
  EXPECT_FALSE(glIsBuffer(name));
  Texture empty;
  empty.reset();  // resetting nothing is harmless
  EXPECT_FALSE(empty);
}

TEST_F(GlTest, FenceSignalsAfterWork) {
  Texture texture = create_texture(GL_TEXTURE_2D);
  glTextureStorage2D(texture.id(), 1, GL_RGBA8, 16, 16);
  const float zero[4] = {0, 0, 0, 0};
  glClearTexImage(texture.id(), 0, GL_RGBA, GL_FLOAT, zero);
  Fence fence = Fence::insert();
  ASSERT_TRUE(fence);
  EXPECT_TRUE(fence.wait(5'000'000'000ull));
  Fence moved = std::move(fence);
  EXPECT_FALSE(fence);  // NOLINT(bugprone-use-after-move)
  EXPECT_TRUE(moved);
  EXPECT_FALSE(fence.wait(0));
}

}  // namespace
}  // namespace herd::render::gl
