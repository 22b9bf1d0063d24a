#include "herd/render/colour_filter.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "herd/render/dilation_pass.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/texture_blender.hpp"
#include "pass_test_support.hpp"

namespace herd::render {
namespace {

using testing::add_grid;
using testing::PassTest;
using testing::random_image;

TEST(ColourFilter, NeutralParametersChangeNothing) {
  for (const glm::vec3 c : {glm::vec3(0.2f, 0.5f, 0.9f), glm::vec3(1.0f, 0.0f, 0.3f), glm::vec3(0.4f)}) {
    const glm::vec3 out = colour_filter(c, 0.0f, 0.0f);
    EXPECT_NEAR(out.r, c.r, 1e-6f);
    EXPECT_NEAR(out.g, c.g, 1e-6f);
    EXPECT_NEAR(out.b, c.b, 1e-6f);
  }
}

TEST(ColourFilter, LightnessIsBrightnessAndContrast) {
  // Grey stays grey through HSV, so the brightness/contrast formula shows directly.
  for (float lightness : {-1.0f, -0.5f, 0.3f, 1.0f}) {
    for (float c : {0.1f, 0.45f, 0.6f}) {
      const float expected = std::clamp((c - 0.5f) * (0.40f * lightness + 1.0f) + 0.5f + 0.25f * lightness, 0.0f, 1.0f);
      EXPECT_NEAR(colour_filter(glm::vec3(c), lightness, 0.0f).g, expected, 1e-6f);
    }
  }
}

TEST(ColourFilter, SaturationIsAddedInHsv) {
  const glm::vec3 c{0.8f, 0.4f, 0.2f};
  const glm::vec3 hsv = rgb_to_hsv(c);
  EXPECT_NEAR(hsv.z, 0.8f, 1e-6f);
  EXPECT_NEAR(hsv.y, 0.75f, 1e-6f);
  const glm::vec3 back = hsv_to_rgb(hsv);
  EXPECT_NEAR(back.r, c.r, 1e-5f);
  EXPECT_NEAR(back.g, c.g, 1e-5f);
  EXPECT_NEAR(back.b, c.b, 1e-5f);
  const glm::vec3 grey = colour_filter(c, 0.0f, -1.0f);  // saturation −1: no colour left
  EXPECT_NEAR(grey.r, grey.g, 1e-6f);
  EXPECT_NEAR(grey.g, grey.b, 1e-6f);
  const glm::vec3 stronger = rgb_to_hsv(colour_filter(c, 0.0f, 0.2f));
  EXPECT_NEAR(stronger.y, 0.95f, 1e-5f);
  EXPECT_NEAR(stronger.x, hsv.x, 1e-5f);  // hue kept
  // The mask blends the filtered colour in.
  const glm::vec3 half = colour_filter_masked(c, 0.0f, -1.0f, 0.5f);
  EXPECT_NEAR(half.r, 0.5f * (c.r + grey.r), 1e-6f);
}

class ColourFilterGpu : public PassTest {};

// RGBA, alpha 255 on a disc and a band (the charts), 0 elsewhere.
anim::Image charts_coverage(int size) {
  anim::Image image{"coverage", size, size, 4, std::vector<std::uint8_t>(static_cast<std::size_t>(size) * size * 4, 0)};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float dx = static_cast<float>(x) - 0.3f * size, dy = static_cast<float>(y) - 0.4f * size;
      const bool chart = dx * dx + dy * dy < 0.05f * size * size || (x > 0.65f * size && x < 0.8f * size);
      image.pixels[4 * (static_cast<std::size_t>(y) * size + x) + 3] = chart ? 255 : 0;
    }
  }
  return image;
}

TEST_F(ColourFilterGpu, ChainThroughMasksMatchesCpuReferenceWithinOneStep) {
  constexpr int size = 64;
  const anim::Image source = random_image(size, size, 4, 7);
  const anim::Image mask_a = random_image(size, size, 1, 8);
  const anim::Image mask_b = random_image(size, size, 1, 9);
  auto source_texture = upload_texture(source);
  auto a = upload_texture(mask_a);
  auto b = upload_texture(mask_b);
  ASSERT_TRUE(source_texture && a && b);
  UvMeshData data;
  add_grid(data, 4, {0.0f, 0.0f}, {1.0f, 1.0f}, glm::vec3(0.0f), {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f});
  auto mesh = UvMesh::create(std::move(data));
  ASSERT_TRUE(mesh.has_value());
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  ASSERT_TRUE(pass.has_value()) << pass.error().message;
  EXPECT_EQ(pass->layers_per_pass(), std::min(ColourFilterPass::max_layers, info().max_texture_image_units - 2));

  const FilterLayer layers[] = {{0.8f, -0.6f, a->id()}, {-0.7f, 0.4f, 0}, {0.35f, 0.9f, b->id()}};
  auto target = resources().acquire({size, size, TextureFormat::rgba8, false});
  ASSERT_TRUE(target.has_value());
  ASSERT_TRUE(pass->apply(*mesh, source_texture->id(), layers, *resources().get(*target)).has_value());
  auto out = read_texture(resources().get(*target)->texture, 4);
  ASSERT_TRUE(out.has_value());
  resources().release(*target);

  float worst = 0.0f;
  for (int i = 0; i < size * size; ++i) {
    glm::vec3 c{source.pixels[4 * i] / 255.0f, source.pixels[4 * i + 1] / 255.0f, source.pixels[4 * i + 2] / 255.0f};
    c = colour_filter_masked(c, 0.8f, -0.6f, mask_a.pixels[i] / 255.0f);
    c = colour_filter_masked(c, -0.7f, 0.4f, 1.0f);
    c = colour_filter_masked(c, 0.35f, 0.9f, mask_b.pixels[i] / 255.0f);
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(out->pixels[4 * i + k] / 255.0f - c[k]));
    ASSERT_EQ(out->pixels[4 * i + 3], 255);  // coverage: the mesh covers the whole square
  }
  EXPECT_LE(worst, 1.0f / 255.0f + 1e-4f);

  // Full-screen: the same colours, alpha from the coverage texture's alpha.
  const anim::Image coverage = random_image(size, size, 4, 10);
  auto coverage_texture = upload_texture(coverage);
  ASSERT_TRUE(coverage_texture.has_value());
  auto second = resources().acquire({size, size, TextureFormat::rgba8, false});
  ASSERT_TRUE(second.has_value());
  ASSERT_TRUE(pass->apply_full_screen(coverage_texture->id(), source_texture->id(), layers, *resources().get(*second))
                  .has_value());
  auto screen = read_texture(resources().get(*second)->texture, 4);
  ASSERT_TRUE(screen.has_value());
  resources().release(*second);
  for (int i = 0; i < size * size; ++i) {
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(screen->pixels[4 * i + k], out->pixels[4 * i + k], 1) << i;
    ASSERT_EQ(screen->pixels[4 * i + 3], coverage.pixels[4 * i + 3]);
  }
}

TEST_F(ColourFilterGpu, MasksBlendedInTheFilterEqualTheBlenderThenTheFilter) {
  constexpr int size = 64;
  const anim::Image source = random_image(size, size, 4, 17);
  const anim::Image masks[] = {random_image(size, size, 1, 18), random_image(size, size, 1, 19),
                               random_image(size, size, 1, 20), random_image(size / 2, size / 2, 1, 21)};
  auto source_texture = upload_texture(source);
  ASSERT_TRUE(source_texture.has_value());
  std::vector<gl::Texture> textures;
  for (const anim::Image& m : masks) {
    auto t = upload_texture(m);
    ASSERT_TRUE(t.has_value());
    glTextureParameteri(t->id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    textures.push_back(std::move(t).value());
  }
  const std::uint32_t a = textures[0].id(), b = textures[1].id(), c = textures[2].id(), small = textures[3].id();
  // Union of two (one at half size, sampled) restricted by a third; a lone restrict; no mask.
  const std::vector<BlendInput> first = {{c, MaskRole::restrict}, {a, MaskRole::unite}, {small, MaskRole::unite}};
  const std::vector<BlendInput> second = {{b, MaskRole::restrict}};
  const FusedFilterLayer fused[] = {{0.7f, -0.4f, first}, {-0.5f, 0.6f, second}, {0.2f, 0.3f, {}}};
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  auto blender = TextureBlender::create(info().max_texture_image_units);
  ASSERT_TRUE(pass && blender);
  EXPECT_EQ(pass->mask_units(), info().max_texture_image_units - 2);
  auto blended = blender->blend(resources(), first, size, size);
  ASSERT_TRUE(blended.has_value()) << blended.error().message;
  EXPECT_EQ(blended->passes, 1);
  const FilterLayer plain[] = {{0.7f, -0.4f, blended->texture}, {-0.5f, 0.6f, b}, {0.2f, 0.3f, 0}};
  const anim::Image coverage = charts_coverage(size);
  auto coverage_texture = upload_texture(coverage);
  ASSERT_TRUE(coverage_texture.has_value());
  auto one = resources().acquire({size, size, TextureFormat::rgba8, false});
  auto two = resources().acquire({size, size, TextureFormat::rgba8, false});
  ASSERT_TRUE(one && two);
  ASSERT_TRUE(pass->apply_full_screen(coverage_texture->id(), source_texture->id(), plain, *resources().get(*one)));
  ASSERT_TRUE(pass->apply_fused(coverage_texture->id(), nullptr, source_texture->id(), fused, *resources().get(*two)));
  auto expected = read_texture(resources().get(*one)->texture, 4);
  auto got = read_texture(resources().get(*two)->texture, 4);
  ASSERT_TRUE(expected && got);
  int worst = 0;
  for (std::size_t i = 0; i < got->pixels.size(); ++i) worst = std::max(worst, std::abs(got->pixels[i] - expected->pixels[i]));
  EXPECT_EQ(worst, 0);

  // Dilated in the same draw: the filtered charts, then the gather through the map.
  auto map = DilationMap::create(coverage, default_dilation_iterations);
  ASSERT_TRUE(map.has_value());
  ASSERT_TRUE(pass->apply_fused(0, &*map, source_texture->id(), fused, *resources().get(*two)));
  auto dilated = read_texture(resources().get(*two)->texture, 4);
  ASSERT_TRUE(dilated.has_value());
  anim::Image charts = *expected;
  for (std::size_t i = 0; i < charts.pixels.size() / 4; ++i) charts.pixels[4 * i + 3] = coverage.pixels[4 * i + 3];
  // Past the margin only alpha (0) is defined.
  const anim::Image gathered = map->apply(charts);
  worst = 0;
  std::size_t filled = 0;
  for (std::size_t i = 0; i < gathered.pixels.size() / 4; ++i) {
    ASSERT_EQ(dilated->pixels[4 * i + 3], gathered.pixels[4 * i + 3]) << "texel " << i;
    if (gathered.pixels[4 * i + 3] == 0) continue;
    ++filled;
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(gathered.pixels[4 * i + k] - dilated->pixels[4 * i + k]));
  }
  EXPECT_EQ(worst, 0);
  EXPECT_GT(filled, map->filled());
  resources().release(*one);
  resources().release(*two);
  resources().release(blended->target);
}

TEST_F(ColourFilterGpu, TooFewUnitsIsAnError) {
  auto pass = ColourFilterPass::create(1);
  ASSERT_FALSE(pass.has_value());
  EXPECT_NE(pass.error().message.find("texture units"), std::string::npos);
}

}  // namespace
}  // namespace herd::render
