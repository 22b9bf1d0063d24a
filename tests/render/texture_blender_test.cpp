#include "herd/render/texture_blender.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "herd/render/image_io.hpp"
#include "pass_test_support.hpp"

namespace herd::render {
namespace {

using testing::PassTest;
using testing::random_image;

TEST(BlendPassCount, FollowsTheSeedsFormula) {
  // m = 16: the seed's worked examples (4.2.2) and the boundaries around one full pass.
  EXPECT_EQ(blend_pass_count(1, 16), 0);
  EXPECT_EQ(blend_pass_count(2, 16), 1);
  EXPECT_EQ(blend_pass_count(16, 16), 1);
  EXPECT_EQ(blend_pass_count(17, 16), 2);
  EXPECT_EQ(blend_pass_count(32, 16), 3);
  // m = 4: ceil((n − 1)/3).
  EXPECT_EQ(blend_pass_count(1, 4), 0);
  EXPECT_EQ(blend_pass_count(2, 4), 1);
  EXPECT_EQ(blend_pass_count(4, 4), 1);
  EXPECT_EQ(blend_pass_count(5, 4), 2);
  EXPECT_EQ(blend_pass_count(16, 4), 5);
  EXPECT_EQ(blend_pass_count(17, 4), 6);
  EXPECT_EQ(blend_pass_count(32, 4), 11);
  EXPECT_EQ(blend_pass_count(0, 4), 0);
}

TEST(BlendReference, UnitesWithMaxAndRestrictsByProduct) {
  const float v[] = {0.2f, 0.8f, 0.5f};
  const MaskRole unite3[] = {MaskRole::unite, MaskRole::unite, MaskRole::unite};
  EXPECT_NEAR(blend_reference(v, unite3, 16), 0.8f, 0.5f / 255.0f);
  const MaskRole mixed[] = {MaskRole::restrict, MaskRole::unite, MaskRole::unite};  // (max 0.8, 0.5) · 0.2
  EXPECT_NEAR(blend_reference(v, mixed, 16), 0.16f, 0.5f / 255.0f);
  const MaskRole restrict3[] = {MaskRole::restrict, MaskRole::restrict, MaskRole::restrict};
  EXPECT_NEAR(blend_reference(v, restrict3, 16), 0.08f, 0.5f / 255.0f);
  // Order within a role does not matter, nor does the split into passes (up to rounding).
  const float w[] = {0.5f, 0.2f, 0.8f};
  const MaskRole mixed_w[] = {MaskRole::unite, MaskRole::restrict, MaskRole::unite};
  EXPECT_NEAR(blend_reference(w, mixed_w, 2), 0.16f, 1.0f / 255.0f);
}

class TextureBlenderGpu : public PassTest {
 protected:
  // Blends n random masks (every third restricts) of size² with `units`, checks the pass count
  // and every texel against the CPU reference.
  void check(int n, int units) {
    constexpr int size = 24;
    auto blender = TextureBlender::create(info().max_texture_image_units, units);
    ASSERT_TRUE(blender.has_value()) << blender.error().message;
    std::vector<anim::Image> images;
    std::vector<gl::Texture> textures;
    std::vector<BlendInput> inputs;
    std::vector<MaskRole> roles;
    for (int i = 0; i < n; ++i) {
      images.push_back(random_image(size, size, 1, 100 + static_cast<std::uint32_t>(i)));
      // Restrict masks mostly bright, so products stay away from zero and the test means something.
      if (i % 3 == 2) {
        for (auto& p : images.back().pixels) p = static_cast<std::uint8_t>(200 + p % 56);
      }
      auto texture = upload_texture(images.back());
      ASSERT_TRUE(texture.has_value());
      roles.push_back(i % 3 == 2 ? MaskRole::restrict : MaskRole::unite);
      inputs.push_back({texture->id(), roles.back()});
      textures.push_back(std::move(texture).value());
    }
    const std::uint64_t held_before = resources().stats().intermediate.targets;
    auto result = blender->blend(resources(), inputs, size, size);
    ASSERT_TRUE(result.has_value()) << result.error().message;
    EXPECT_EQ(result->passes, blend_pass_count(n, units)) << "n = " << n << ", m = " << units;
    EXPECT_EQ(resources().stats().intermediate.targets, held_before + (result->passes > 0 ? 1 : 0))
        << "the second ping-pong target went back";
    auto out = read_texture(result->texture, 1);
    ASSERT_TRUE(out.has_value());
    float worst = 0.0f;
    for (int t = 0; t < size * size; ++t) {
      std::vector<float> values;
      for (int i = 0; i < n; ++i) values.push_back(images[static_cast<std::size_t>(i)].pixels[t] / 255.0f);
      worst = std::max(worst, std::abs(out->pixels[t] / 255.0f - blend_reference(values, roles, units)));
    }
    EXPECT_LE(worst, 1.0f / 255.0f + 1e-5f) << "n = " << n << ", m = " << units;
    if (result->target) resources().release(result->target);
  }
};

TEST_F(TextureBlenderGpu, SixteenUnits) {
  for (int n : {1, 2, 16, 17, 32}) check(n, 16);
}

TEST_F(TextureBlenderGpu, FourUnits) {
  for (int n : {1, 2, 4, 5, 16, 17, 32}) check(n, 4);
}

TEST_F(TextureBlenderGpu, AllTheGpusUnitsByDefault) {
  auto blender = TextureBlender::create(info().max_texture_image_units);
  ASSERT_TRUE(blender.has_value());
  EXPECT_EQ(blender->units(), info().max_texture_image_units);
  check(info().max_texture_image_units + 1, info().max_texture_image_units);
}

TEST_F(TextureBlenderGpu, BadUnitsAndInputsAreErrors) {
  auto too_many = TextureBlender::create(info().max_texture_image_units, info().max_texture_image_units + 1);
  ASSERT_FALSE(too_many.has_value());
  EXPECT_NE(too_many.error().message.find("the GPU has"), std::string::npos) << too_many.error().message;
  EXPECT_FALSE(TextureBlender::create(info().max_texture_image_units, 1).has_value());
  auto blender = TextureBlender::create(info().max_texture_image_units, 4);
  ASSERT_TRUE(blender.has_value());
  EXPECT_FALSE(blender->blend(resources(), {}, 8, 8).has_value());
  const BlendInput zero[] = {{0, MaskRole::unite}, {0, MaskRole::restrict}};
  EXPECT_FALSE(blender->blend(resources(), zero, 8, 8).has_value());
}

// Products of image masks written into chosen channels equal blend() of the same masks as
// restrict inputs, and leave the other channels as they were.
TEST_F(TextureBlenderGpu, ImageMaskProductsGoIntoTheirChannelsAndEqualTheBlend) {
  constexpr int size = 32;
  auto blender = TextureBlender::create(info().max_texture_image_units);
  ASSERT_TRUE(blender.has_value());
  std::vector<gl::Texture> textures;
  std::vector<std::uint32_t> ids;
  for (std::uint32_t seed : {301u, 302u, 303u}) {
    auto texture = upload_texture(random_image(size, size, 1, seed));
    ASSERT_TRUE(texture.has_value());
    ids.push_back(texture->id());
    textures.push_back(std::move(texture).value());
  }
  // Red: mask 0 alone; blue: masks 1 and 2; green and alpha untouched.
  const std::uint8_t uses[] = {0b0001, 0b0100, 0b0100};
  auto target = resources().acquire({size, size, TextureFormat::rgba8, false});
  ASSERT_TRUE(target.has_value());
  const RenderTarget& rt = *resources().get(*target);
  const anim::Image before = random_image(size, size, 4, 304);
  glTextureSubImage2D(rt.texture, 0, 0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, before.pixels.data());
  ASSERT_TRUE(blender->multiply_into_channels(ids, uses, rt));
  auto out = read_texture(rt.texture, 4);
  auto alone = read_texture(ids[0], 1);
  const BlendInput pair[] = {{ids[1], MaskRole::restrict}, {ids[2], MaskRole::restrict}};
  auto blended = blender->blend(resources(), pair, size, size);
  ASSERT_TRUE(out && alone && blended);
  auto product = read_texture(blended->texture, 1);
  ASSERT_TRUE(product.has_value());
  for (int t = 0; t < size * size; ++t) {
    ASSERT_EQ(out->pixels[4 * t + 0], alone->pixels[t]) << "texel " << t;
    ASSERT_EQ(out->pixels[4 * t + 1], before.pixels[4 * t + 1]) << "texel " << t;
    ASSERT_EQ(out->pixels[4 * t + 2], product->pixels[t]) << "texel " << t;
    ASSERT_EQ(out->pixels[4 * t + 3], before.pixels[4 * t + 3]) << "texel " << t;
  }
  resources().release(blended->target);
  // Bad input: a zero texture, more masks than a pass takes; the target keeps its texels.
  const std::uint32_t zero[] = {ids[0], 0};
  const std::uint8_t two_uses[] = {1, 1};
  auto missing = blender->multiply_into_channels(zero, two_uses, rt);
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("no texture"), std::string::npos) << missing.error().message;
  const std::vector<std::uint32_t> five(5, ids[0]);
  const std::vector<std::uint8_t> five_uses(5, 1);
  auto too_many = blender->multiply_into_channels(five, five_uses, rt);
  ASSERT_FALSE(too_many.has_value());
  EXPECT_NE(too_many.error().message.find("at most 4"), std::string::npos) << too_many.error().message;
  auto after = read_texture(rt.texture, 4);
  ASSERT_TRUE(after.has_value());
  EXPECT_EQ(after->pixels, out->pixels);
  resources().release(*target);
}

}  // namespace
}  // namespace herd::render
