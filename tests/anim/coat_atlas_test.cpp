#include "herd/anim/coat_atlas.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "herd/anim/model_queries.hpp"
#include "walker_model.hpp"

namespace herd::anim {
namespace {

// The texel of `image` nearest to `uv` (channel c).
int texel_at(const Image& image, glm::vec2 uv, int c) {
  const int x =
      std::clamp(static_cast<int>(std::floor(uv.x * static_cast<float>(image.width))), 0, image.width - 1);
  const int y =
      std::clamp(static_cast<int>(std::floor(uv.y * static_cast<float>(image.height))), 0, image.height - 1);
  return image.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                       static_cast<std::size_t>(x)) *
                          static_cast<std::size_t>(image.channels) +
                      static_cast<std::size_t>(c)];
}

Model two_textured() { return testing::walker_model({.two_meshes = true, .two_textures = true}); }

TEST(ResizeImage, KeepsTheMeanAndTheSize) {
  Image image{"coat", 8, 8, 3, {}};
  for (int i = 0; i < 8 * 8 * 3; ++i) image.pixels.push_back(static_cast<std::uint8_t>((i * 37) % 256));
  const auto mean = [](const Image& im) {
    double sum = 0;
    for (std::uint8_t p : im.pixels) sum += p;
    return sum / static_cast<double>(im.pixels.size());
  };
  const Image half = resize_image(image, 4, 4);
  EXPECT_EQ(half.width, 4);
  EXPECT_EQ(half.height, 4);
  EXPECT_EQ(half.channels, 3);
  EXPECT_EQ(half.pixels.size(), 4u * 4u * 3u);
  EXPECT_NEAR(mean(half), mean(image), 1.0);
  const Image twice = resize_image(image, 16, 16);
  EXPECT_EQ(twice.pixels.size(), 16u * 16u * 3u);
  EXPECT_NEAR(mean(twice), mean(image), 6.0);
  const Image wide = resize_image(image, 16, 4);
  EXPECT_EQ(wide.pixels.size(), 16u * 4u * 3u);
}

TEST(CoatAtlas, OneTextureIsLeftAsItIs) {
  Model model = testing::walker_model({.two_meshes = true});  // two meshes, one texture
  const Model before = model;
  const Result<CoatAtlas> atlas = pack_coat_atlas(model);
  ASSERT_TRUE(atlas) << atlas.error().message;
  EXPECT_EQ(atlas->textures, 0);
  EXPECT_EQ(model.images.size(), before.images.size());
  EXPECT_EQ(model.meshes[1].primitives[0].uvs, before.meshes[1].primitives[0].uvs);
}

TEST(CoatAtlas, TwoTexturesShareOneCoatEachInItsCell) {
  Model model = two_textured();
  const Model before = model;
  ASSERT_FALSE(on_base_coat(model, model.meshes[1].primitives[0]));  // the legs: not varied so far
  const Result<CoatAtlas> atlas = pack_coat_atlas(model);
  ASSERT_TRUE(atlas) << atlas.error().message;
  EXPECT_EQ(atlas->textures, 2);
  EXPECT_EQ(atlas->cells, 2);
  EXPECT_EQ(atlas->size, 128);  // two cells a side, each holding the larger texture (64²) whole
  ASSERT_EQ(model.images.size(), 1u);
  const Image& coat = model.images[0];
  EXPECT_EQ(coat.width, 128);
  EXPECT_EQ(coat.height, 128);
  EXPECT_EQ(coat.channels, 4);
  EXPECT_EQ(base_coat_index(model).value(), 0u);
  for (const Material& material : model.materials) EXPECT_EQ(material.base_color_texture, 0);
  // Both meshes are on the coat now, and each one's texels are where its UVs point.
  for (std::size_t m = 0; m < 2; ++m) {
    const Primitive& now = model.meshes[m].primitives[0];
    const Primitive& was = before.meshes[m].primitives[0];
    EXPECT_TRUE(on_base_coat(model, now));
    const Image& source = before.images[m];
    const glm::vec2 cell_min(m == 0 ? 0.0f : 0.5f, 0.0f);
    for (std::size_t v = 0; v < now.uvs.size(); v += 7) {
      EXPECT_GE(now.uvs[v].x, cell_min.x);
      EXPECT_LE(now.uvs[v].x, cell_min.x + 0.5f);
      EXPECT_GE(now.uvs[v].y, 0.0f);
      EXPECT_LE(now.uvs[v].y, 0.5f);
      // A texel's centre a little inside the chart, so the nearest texel is the same one.
      const glm::vec2 inward = (glm::vec2(0.5f) - was.uvs[v]) * 0.05f;
      const glm::vec2 old_uv = was.uvs[v] + inward;
      const glm::vec2 new_uv = cell_min + old_uv * 0.5f;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(texel_at(coat, new_uv, c), texel_at(source, old_uv, c), 12) << m << " " << v;
    }
  }
  // The cells nobody uses stay black.
  EXPECT_EQ(texel_at(coat, {0.75f, 0.75f}, 0), 0);
  EXPECT_EQ(texel_at(coat, {0.75f, 0.75f}, 3), 0);
}

TEST(CoatAtlas, MasksMoveIntoTheCoatsCell) {
  Model model = two_textured();
  model.masks.push_back({"belly", 64, 64, 1, std::vector<std::uint8_t>(64 * 64, 200)});
  ASSERT_TRUE(pack_coat_atlas(model));
  ASSERT_EQ(model.masks.size(), 1u);
  const Image& mask = model.masks[0];
  EXPECT_EQ(mask.name, "belly");
  EXPECT_EQ(mask.width, 128);
  EXPECT_EQ(mask.height, 128);
  EXPECT_EQ(texel_at(mask, {0.25f, 0.25f}, 0), 200);
  EXPECT_EQ(texel_at(mask, {0.75f, 0.25f}, 0), 0);
  EXPECT_EQ(texel_at(mask, {0.25f, 0.75f}, 0), 0);
}

TEST(CoatAtlas, ATilingTextureStaysAsItIsWithAWarning) {
  Model model = two_textured();
  for (glm::vec2& uv : model.meshes[1].primitives[0].uvs) uv *= 3.0f;  // the stockings repeat
  const Model before = model;
  std::vector<std::string> warnings;
  const Result<CoatAtlas> atlas = pack_coat_atlas(model, max_atlas_size, &warnings);
  ASSERT_TRUE(atlas) << atlas.error().message;
  EXPECT_EQ(atlas->textures, 0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(
      warnings[0],
      "images[1] \"walker_stockings\": its UVs leave 0..1 (a tiling texture), so it cannot share the coat; "
      "drawn as it is, not varied");
  EXPECT_EQ(model.images.size(), 2u);
  EXPECT_EQ(model.meshes[1].primitives[0].uvs, before.meshes[1].primitives[0].uvs);
}

TEST(CoatAtlas, ManyTexturesShrinkToTheSizeAllowed) {
  Model model = two_textured();
  // A third mesh with a third texture, 256².
  model.meshes.push_back(model.meshes[1]);
  model.meshes.back().name = "walker_tail";
  model.images.push_back({"walker_tail", 256, 256, 1, std::vector<std::uint8_t>(256 * 256, 90)});
  model.materials.push_back({"walker_tail", glm::vec4(1.0f), 2});
  model.meshes.back().primitives[0].material = 2;
  Model small = model;
  const Result<CoatAtlas> full = pack_coat_atlas(model);
  ASSERT_TRUE(full) << full.error().message;
  EXPECT_EQ(full->textures, 3);
  EXPECT_EQ(full->cells, 2);
  EXPECT_EQ(full->size, 512);
  const Result<CoatAtlas> capped = pack_coat_atlas(small, 256);
  ASSERT_TRUE(capped) << capped.error().message;
  EXPECT_EQ(capped->size, 256);
  ASSERT_EQ(small.images.size(), 1u);
  // The grey tail, widened to RGB, in the bottom-left cell.
  EXPECT_EQ(texel_at(small.images[0], {0.25f, 0.75f}, 0), 90);
  EXPECT_EQ(texel_at(small.images[0], {0.25f, 0.75f}, 2), 90);
  EXPECT_EQ(texel_at(small.images[0], {0.25f, 0.75f}, 3), 255);
  for (const char* bad : {"0", "8192"}) {
    Model copy = two_textured();
    const Result<CoatAtlas> refused = pack_coat_atlas(copy, std::stoi(bad));
    ASSERT_FALSE(refused) << bad;
    EXPECT_EQ(refused.error().message, std::string("coat atlas: size ") + bad + " is not in 1..4096");
  }
}

}  // namespace
}  // namespace herd::anim
