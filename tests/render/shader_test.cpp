#include "herd/render/shader.hpp"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "gl_test_context.hpp"
#include "herd/render/image_io.hpp"

namespace herd::render {
namespace {

using herd::render::testing::GlTest;

TEST(EmbeddedShaders, AreLookedUpByFileName) {
  const std::optional<std::string_view> source = embedded_shader("fullscreen.vert.glsl");
  ASSERT_TRUE(source.has_value());
  EXPECT_TRUE(source->starts_with("#version 450 core"));
  EXPECT_NE(source->find("gl_VertexID"), std::string_view::npos);
  EXPECT_FALSE(embedded_shader("no_such_shader.frag.glsl").has_value());
  EXPECT_FALSE(embedded_shader("fullscreen.vert").has_value());

  const std::vector<std::string_view> names = embedded_shader_names();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_NE(std::find(names.begin(), names.end(), "blit.frag.glsl"), names.end());
  for (std::string_view name : names) EXPECT_TRUE(embedded_shader(name).has_value()) << name;
}

TEST(EmbeddedShaders, StageComesFromTheName) {
  EXPECT_EQ(shader_stage_of("a.vert.glsl").value(), ShaderStage::vertex);
  EXPECT_EQ(shader_stage_of("a.frag.glsl").value(), ShaderStage::fragment);
  EXPECT_EQ(shader_stage_of("a.geom.glsl").value(), ShaderStage::geometry);
  EXPECT_EQ(shader_stage_of("a.comp.glsl").value(), ShaderStage::compute);
  auto library = shader_stage_of("noise.glsl");
  ASSERT_FALSE(library.has_value());
  EXPECT_NE(library.error().message.find("noise.glsl"), std::string::npos);
}

TEST(EmbeddedShaders, DefinesFollowTheVersionLine) {
  auto text = preprocess_shader("blit.frag.glsl", "#define ANSWER 42");
  ASSERT_TRUE(text.has_value()) << text.error().message;
  EXPECT_TRUE(text->starts_with("#version 450 core\n#define ANSWER 42\n#line 2 0\n")) << *text;
  EXPECT_FALSE(preprocess_shader("no_such.frag.glsl").has_value());
}

TEST(EmbeddedShaders, IncludesAreExpandedOnce) {
  // Any embedded shader that includes a library comes out with no #include left.
  for (std::string_view name : embedded_shader_names()) {
    const std::string_view source = *embedded_shader(name);
    if (source.find("#include \"") == std::string_view::npos) continue;
    auto text = preprocess_shader(name);
    ASSERT_TRUE(text.has_value()) << text.error().message;
    EXPECT_EQ(text->find("#include"), std::string::npos) << name;
    EXPECT_NE(text->find("#line 1 1\n"), std::string::npos) << name;
    EXPECT_EQ(text->find("#version"), text->rfind("#version")) << name << ": one #version only";
  }
}

TEST_F(GlTest, EveryEmbeddedStageShaderCompiles) {
  for (std::string_view name : embedded_shader_names()) {
    if (!shader_stage_of(name).has_value()) continue;  // a library, compiled where included
    auto shader = compile_shader(name);
    EXPECT_TRUE(shader.has_value()) << shader.error().message;
  }
}

TEST_F(GlTest, CompileErrorNamesTheFileAndCarriesTheLog) {
  auto shader =
      compile_shader_source("broken.frag.glsl", ShaderStage::fragment,
                            "#version 450 core\nout vec4 c;\nvoid main() { c = undefined_thing; }\n");
  ASSERT_FALSE(shader.has_value());
  const std::string& message = shader.error().message;
  EXPECT_TRUE(message.starts_with("broken.frag.glsl: compile error: ")) << message;
  EXPECT_NE(message.find("undefined_thing"), std::string::npos) << message;  // the driver's log
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST_F(GlTest, LinkErrorNamesTheProgram) {
  auto vertex = compile_shader("fullscreen.vert.glsl");
  ASSERT_TRUE(vertex.has_value()) << vertex.error().message;
  // Declared but never defined: compiles, fails at link time.
  auto fragment = compile_shader_source("half.frag.glsl", ShaderStage::fragment,
                                        "#version 450 core\nout vec4 c;\nvec4 missing_function();\n"
                                        "void main() { c = missing_function(); }\n");
  ASSERT_TRUE(fragment.has_value()) << fragment.error().message;
  std::vector<gl::Shader> shaders;
  shaders.push_back(std::move(vertex).value());
  shaders.push_back(std::move(fragment).value());
  auto program = link_program("fullscreen + half", shaders);
  ASSERT_FALSE(program.has_value());
  const std::string& message = program.error().message;
  EXPECT_TRUE(message.starts_with("fullscreen + half: link error: ")) << message;
  EXPECT_NE(message.find("missing_function"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST_F(GlTest, UnknownFilesAreErrors) {
  auto program = build_program({"fullscreen.vert.glsl", "nothing.frag.glsl"});
  ASSERT_FALSE(program.has_value());
  EXPECT_NE(program.error().message.find("nothing.frag.glsl"), std::string::npos) << program.error().message;
  auto empty = build_program(std::span<const std::string_view>{});
  EXPECT_FALSE(empty.has_value());
}

TEST_F(GlTest, BlitProgramCopiesTexelForTexel) {
  auto program = build_program({"fullscreen.vert.glsl", "blit.frag.glsl"});
  ASSERT_TRUE(program.has_value()) << program.error().message;

  anim::Image image;
  image.name = "ramp";
  image.width = 7;
  image.height = 5;
  image.channels = 4;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      image.pixels.insert(image.pixels.end(),
                          {std::uint8_t(x * 30), std::uint8_t(y * 50), std::uint8_t(x + y), 255});
    }
  }
  auto source = upload_texture(image);
  ASSERT_TRUE(source.has_value()) << source.error().message;
  gl::Texture target = gl::create_texture(GL_TEXTURE_2D);
  glTextureStorage2D(target.id(), 1, GL_RGBA8, image.width, image.height);
  gl::Framebuffer framebuffer = gl::create_framebuffer();
  glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, target.id(), 0);
  gl::VertexArray vao = gl::create_vertex_array();

  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer.id());
  glViewport(0, 0, image.width, image.height);
  glUseProgram(program->id());
  glProgramUniform1i(program->id(), 0, 0);  // level
  glBindTextureUnit(0, source->id());
  glBindVertexArray(vao.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  auto copy = read_texture(target.id());
  ASSERT_TRUE(copy.has_value()) << copy.error().message;
  EXPECT_EQ(copy->pixels, image.pixels);
  EXPECT_EQ(warnings(), 0u);
}

}  // namespace
}  // namespace herd::render
