#include "herd/render/colour_filter.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "herd/render/dilation_pass.hpp"
#include "herd/render/image_io.hpp"
#include "pass_test_support.hpp"

namespace herd::render {
namespace {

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
      const float expected =
          std::clamp((c - 0.5f) * (0.40f * lightness + 1.0f) + 0.5f + 0.25f * lightness, 0.0f, 1.0f);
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
  anim::Image image{"coverage", size, size, 4,
                    std::vector<std::uint8_t>(static_cast<std::size_t>(size) * size * 4, 0)};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float dx = static_cast<float>(x) - 0.3f * size, dy = static_cast<float>(y) - 0.4f * size;
      const bool chart = dx * dx + dy * dy < 0.05f * size * size || (x > 0.65f * size && x < 0.8f * size);
      image.pixels[4 * (static_cast<std::size_t>(y) * size + x) + 3] = chart ? 255 : 0;
    }
  }
  return image;
}

// One layer of a chain on the CPU: its mask as the filter reads it, from images of the target's
// size (a channel of `mask`, times the red of each of `restrict_by`, the product rounded to 8
// bits as herd_r8 does), or 1 without a mask.
struct CpuLayer {
  float lightness = 0.0f;
  float saturation = 0.0f;
  const anim::Image* mask = nullptr;
  int channel = 0;
  std::vector<const anim::Image*> restrict_by{};
};

glm::vec3 cpu_chain(const anim::Image& source, std::span<const CpuLayer> layers, std::size_t i) {
  glm::vec3 c{source.pixels[4 * i] / 255.0f, source.pixels[4 * i + 1] / 255.0f,
              source.pixels[4 * i + 2] / 255.0f};
  for (const CpuLayer& layer : layers) {
    float mask = 1.0f;
    if (layer.mask != nullptr) {
      mask = layer.mask->pixels[i * static_cast<std::size_t>(layer.mask->channels) + layer.channel] / 255.0f;
      for (const anim::Image* image : layer.restrict_by) mask *= image->pixels[i] / 255.0f;
      if (!layer.restrict_by.empty()) mask = std::round(mask * 255.0f) / 255.0f;
    }
    c = colour_filter_masked(c, layer.lightness, layer.saturation, mask);
  }
  return c;
}

TEST_F(ColourFilterGpu, ChainThroughMasksMatchesCpuReferenceWithinOneStep) {
  constexpr int size = 64;
  const anim::Image source = random_image(size, size, 4, 7);
  const anim::Image mask_a = random_image(size, size, 1, 8);
  const anim::Image mask_b = random_image(size, size, 4, 9);
  const anim::Image coverage = random_image(size, size, 4, 10);
  auto source_texture = upload_texture(source);
  auto a = upload_texture(mask_a);
  auto b = upload_texture(mask_b);
  auto coverage_texture = upload_texture(coverage);
  ASSERT_TRUE(source_texture && a && b && coverage_texture);
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  ASSERT_TRUE(pass.has_value()) << pass.error().message;
  EXPECT_EQ(pass->layers_per_pass(),
            std::min(ColourFilterPass::max_layers, info().max_texture_image_units - 2));

  const FilterLayer layers[] = {{0.8f, -0.6f, a->id(), 0}, {-0.7f, 0.4f, 0, 0}, {0.35f, 0.9f, b->id(), 2}};
  const CpuLayer cpu[] = {{0.8f, -0.6f, &mask_a, 0}, {-0.7f, 0.4f}, {0.35f, 0.9f, &mask_b, 2}};
  auto target = resources().acquire({size, size, TextureFormat::rgba8, false});
  ASSERT_TRUE(target.has_value());
  ASSERT_TRUE(
      pass->apply(coverage_texture->id(), nullptr, source_texture->id(), layers, *resources().get(*target)));
  auto out = read_texture(resources().get(*target)->texture, 4);
  ASSERT_TRUE(out.has_value());
  resources().release(*target);

  // Every texel filtered, alpha from the coverage texture's alpha.
  float worst = 0.0f;
  for (int i = 0; i < size * size; ++i) {
    const glm::vec3 c = cpu_chain(source, cpu, static_cast<std::size_t>(i));
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(out->pixels[4 * i + k] / 255.0f - c[k]));
    ASSERT_EQ(out->pixels[4 * i + 3], coverage.pixels[4 * i + 3]);
  }
  EXPECT_LE(worst, 1.0f / 255.0f + 1e-4f);
}

// What `apply` (a Status of a const RenderTarget&) draws into a fresh mipmapped RGBA8 target of
// `size`², filled with stale junk first, read back; the target goes back to the pool.
template <typename Apply>
anim::Image drawn(ResourceManager& resources, int size, Apply&& apply) {
  auto target = resources.acquire({size, size, TextureFormat::rgba8, true});
  EXPECT_TRUE(target.has_value());
  const anim::Image junk = random_image(size, size, 4, 77);
  glTextureSubImage2D(resources.get(*target)->texture, 0, 0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE,
                      junk.pixels.data());
  EXPECT_TRUE(apply(*resources.get(*target)).has_value());
  auto out = read_texture(resources.get(*target)->texture, 4);
  EXPECT_TRUE(out.has_value());
  resources.release(*target);
  return std::move(out).value();
}

// Through the map of charts_coverage(): interior tiles read no map, edge tiles read through it,
// margin-only tiles copy the texels just filtered. Chart texels are the filter's (as drawn
// without the map), margin texels their source texel's colour, texels past the margin 0; the
// same draw in slices gives the same texels.
TEST_F(ColourFilterGpu, TheDilatingDrawFillsTheMarginAndSlicesAddUp) {
  constexpr int size = 128;
  const anim::Image coverage = charts_coverage(size);
  auto map = DilationMap::create(coverage, default_dilation_iterations);
  ASSERT_TRUE(map.has_value());
  using Kind = DilationMap::TileKind;
  ASSERT_GT(map->live_tiles(Kind::interior), 0u);
  ASSERT_GT(map->live_tiles(Kind::edge), 0u);
  ASSERT_GT(map->live_tiles(Kind::margin), 0u);
  auto coverage_texture = upload_texture(coverage);
  auto source_texture = upload_texture(random_image(size, size, 4, 71));
  auto a = upload_texture(random_image(size, size, 4, 72));
  auto b = upload_texture(random_image(size, size, 1, 73));
  auto c = upload_texture(random_image(size / 2, size / 2, 4, 74));  // sampled, not fetched
  ASSERT_TRUE(coverage_texture && source_texture && a && b && c);
  glTextureParameteri(c->id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  std::vector<FilterLayer> layers = {
      {0.7f, -0.4f, a->id(), 1}, {-0.5f, 0.6f, b->id(), 0}, {0.2f, 0.3f, 0, 0}, {0.4f, 0.1f, c->id(), 3}};
  layers[0].restrict_by = {b->id()};
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  ASSERT_TRUE(pass.has_value());
  const std::uint32_t s = source_texture->id();
  const anim::Image plain = drawn(resources(), size, [&](const RenderTarget& t) {
    return pass->apply(coverage_texture->id(), nullptr, s, layers, t);
  });
  const anim::Image dilated =
      drawn(resources(), size, [&](const RenderTarget& t) { return pass->apply(0, &*map, s, layers, t); });
  ASSERT_TRUE(pass->can_slice(&*map));
  for (int slices : {2, 3, 5}) {
    const anim::Image sliced = drawn(resources(), size, [&](const RenderTarget& t) {
      for (int slice = 0; slice < slices; ++slice) {
        if (Status status = pass->apply(0, &*map, s, layers, t, slice, slices); !status) return status;
      }
      return Status{Ok{}};
    });
    EXPECT_EQ(sliced.pixels, dilated.pixels) << slices << " slices";
  }
  std::size_t filled = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size + x;
      const long from = map->source(x, y);
      if (from < 0) {
        for (int k = 0; k < 4; ++k) ASSERT_EQ(dilated.pixels[4 * i + k], 0) << x << ", " << y;
        continue;
      }
      ASSERT_EQ(dilated.pixels[4 * i + 3], 255) << x << ", " << y;
      const std::size_t q = static_cast<std::size_t>(from);
      if (q != i) ++filled;
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(dilated.pixels[4 * i + k], plain.pixels[4 * q + k]) << x << ", " << y;
    }
  }
  EXPECT_EQ(filled, map->filled());
}

// Masks made ahead in channels of RGBA textures and image masks (a lone one read where it lies,
// and image masks a mask is multiplied by as it is read: the product rounded to 8 bits) filter
// as the CPU reference does; every assignment of masks to layers shares one program per
// variant, so another assignment compiles nothing new.
TEST_F(ColourFilterGpu, LayersMatchTheCpuReferenceAndShareTheirPrograms) {
  constexpr int size = 64;
  const anim::Image coverage = charts_coverage(size);
  auto map = DilationMap::create(coverage, default_dilation_iterations);
  ASSERT_TRUE(map.has_value());
  const anim::Image source_image = random_image(size, size, 4, 90);
  const anim::Image packed0_image = random_image(size, size, 4, 91);
  const anim::Image packed1_image = random_image(size, size, 4, 92);
  const anim::Image a_image = random_image(size, size, 1, 93);
  const anim::Image b_image = random_image(size, size, 1, 94);
  auto source = upload_texture(source_image);
  auto packed0 = upload_texture(packed0_image);
  auto packed1 = upload_texture(packed1_image);
  auto image_a = upload_texture(a_image);
  auto image_b = upload_texture(b_image);
  ASSERT_TRUE(source && packed0 && packed1 && image_a && image_b);
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  ASSERT_TRUE(pass.has_value());
  const std::uint32_t s = source->id(), p0 = packed0->id(), p1 = packed1->id(), a = image_a->id(),
                      b = image_b->id();
  std::vector<FilterLayer> layers = {{0.4f, -0.2f, a, 0}, {-0.6f, 0.5f, p0, 1}, {0.3f, 0.3f, 0, 0},
                                     {0.7f, -0.5f, b, 0}, {-0.2f, 0.4f, p1, 0}, {0.5f, -0.7f, p1, 3}};
  layers[1].restrict_by = {a};
  layers[4].restrict_by = {a, b};
  const CpuLayer cpu[] = {{0.4f, -0.2f, &a_image, 0},
                          {-0.6f, 0.5f, &packed0_image, 1, {&a_image}},
                          {0.3f, 0.3f},
                          {0.7f, -0.5f, &b_image, 0},
                          {-0.2f, 0.4f, &packed1_image, 0, {&a_image, &b_image}},
                          {0.5f, -0.7f, &packed1_image, 3}};
  EXPECT_EQ(mask_units_of(layers), 9u);
  const auto filtered = [&](std::span<const FilterLayer> chain) {
    return drawn(resources(), size,
                 [&](const RenderTarget& t) { return pass->apply(0, &*map, s, chain, t); });
  };
  const anim::Image out = filtered(layers);
  float worst = 0.0f;
  int compared = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size + x;
      if (map->source(x, y) != static_cast<long>(i)) continue;  // chart texels
      ++compared;
      const glm::vec3 c = cpu_chain(source_image, cpu, i);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(out.pixels[4 * i + k] / 255.0f - c[k]));
    }
  }
  EXPECT_GT(compared, size * size / 8);
  EXPECT_LE(worst, 2.0f / 255.0f);
  // Without the image masks the texels change: they are read.
  std::vector<FilterLayer> unrestricted = layers;
  for (FilterLayer& layer : unrestricted) layer.restrict_by.clear();
  EXPECT_NE(filtered(unrestricted).pixels, out.pixels);
  // Another assignment (the images swapped between layers, channels moved, other parameters)
  // filters differently through the same programs.
  const std::size_t programs = pass->programs_built();
  std::vector<FilterLayer> other = {{-0.4f, 0.2f, b, 0}, {0.6f, -0.5f, p1, 2}, {0.3f, 0.3f, 0, 0},
                                    {0.7f, -0.5f, a, 0}, {-0.2f, 0.4f, p0, 3}, {0.5f, -0.7f, p0, 0}};
  other[1].restrict_by = {b};
  other[4].restrict_by = {b, a};
  EXPECT_NE(filtered(other).pixels, out.pixels);
  EXPECT_EQ(pass->programs_built(), programs);
}

// One channel of an RGBA image, or the image itself when it has one.
std::vector<std::uint8_t> channel_of(const anim::Image& image, int channel) {
  std::vector<std::uint8_t> plane(static_cast<std::size_t>(image.width) * image.height);
  for (std::size_t i = 0; i < plane.size(); ++i) {
    plane[i] = image.pixels[i * static_cast<std::size_t>(image.channels) + static_cast<std::size_t>(channel)];
  }
  return plane;
}

// Zero outside [x0, x1) × [y0, y1) (every channel), 255 inside [f0, f1)² when f1 > f0.
void confine(anim::Image& image, int x0, int y0, int x1, int y1, int f0 = 0, int f1 = 0) {
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const bool inside = x >= x0 && x < x1 && y >= y0 && y < y1;
      const bool full = x >= f0 && x < f1 && y >= f0 && y < f1;
      for (int c = 0; c < image.channels; ++c) {
        std::uint8_t& v = image.pixels[(static_cast<std::size_t>(y) * image.width + x) * image.channels + c];
        v = full ? 255 : inside ? v : 0;
      }
    }
  }
}

// Shading each tile with only the layers whose masks reach it (through the map), and reading no
// mask where it is full, gives the texels of every layer everywhere; tiles that leave out where
// a mask is not 0 do change them (the tiles are used), and slices add up to one call.
TEST_F(ColourFilterGpu, LayersByTileEqualEveryLayerEverywhere) {
  constexpr int size = 96;
  constexpr int tile = DilationMap::tile_size;
  const anim::Image coverage = charts_coverage(size);
  auto map = DilationMap::create(coverage, default_dilation_iterations);
  ASSERT_TRUE(map.has_value());
  anim::Image image = random_image(size, size, 1, 101);
  confine(image, 0, 0, 60, size, 16, 48);  // the left part, full in a block
  anim::Image packed = random_image(size, size, 4, 102);
  confine(packed, 20, 30, 70, 50);  // every channel in a band
  auto source = upload_texture(random_image(size, size, 4, 100));
  auto image_texture = upload_texture(image);
  auto packed_texture = upload_texture(packed);
  ASSERT_TRUE(source && image_texture && packed_texture);
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  ASSERT_TRUE(pass.has_value());
  const std::vector<std::uint8_t> image_red = channel_of(image, 0);
  TileSet image_tiles(size, size, tile);
  image_tiles.add_non_zero(image_red.data(), size, size);
  TileSet image_full(size, size, tile, true);
  image_full.keep_full(image_red.data(), size, size);
  TileSet packed_tiles[4] = {{size, size, tile}, {size, size, tile}, {size, size, tile}, {size, size, tile}};
  for (int c = 0; c < 4; ++c) {
    const std::vector<std::uint8_t> plane = channel_of(packed, c);
    packed_tiles[c].add_non_zero(plane.data(), size, size);
  }
  ASSERT_GT(image_full.count(), 0u);
  ASSERT_LT(image_tiles.count(), static_cast<std::size_t>(image_tiles.tiles_x() * image_tiles.tiles_y()));
  ASSERT_LT(packed_tiles[1].count(), image_tiles.count());
  const std::uint32_t s = source->id(), im = image_texture->id(), p = packed_texture->id();
  const FilterLayer everywhere[] = {{0.5f, -0.3f, im, 0},
                                    {-0.6f, 0.5f, p, 1},
                                    {0.3f, 0.3f, 0, 0},
                                    {0.7f, -0.5f, p, 3},
                                    {-0.4f, 0.6f, im, 0}};
  const FilterLayer by_tile[] = {{0.5f, -0.3f, im, 0, &image_tiles, &image_full},
                                 {-0.6f, 0.5f, p, 1, &packed_tiles[1]},
                                 {0.3f, 0.3f, 0, 0},
                                 {0.7f, -0.5f, p, 3, &packed_tiles[3]},
                                 {-0.4f, 0.6f, im, 0, &image_tiles, &image_full}};
  const auto filtered = [&](std::span<const FilterLayer> layers, int slices) {
    return drawn(resources(), size, [&](const RenderTarget& target) {
      for (int slice = 0; slice < slices; ++slice) {
        EXPECT_TRUE(pass->apply(0, &*map, s, layers, target, slice, slices).has_value());
      }
      return Status{Ok{}};
    });
  };
  const anim::Image all = filtered(everywhere, 1);
  const std::size_t programs = pass->programs_built();
  const anim::Image tiled = filtered(by_tile, 1);
  EXPECT_EQ(tiled.pixels, all.pixels);
  EXPECT_GT(pass->programs_built(), programs) << "the tiles are drawn with fewer layers";
  EXPECT_EQ(filtered(by_tile, 3).pixels, all.pixels);
  // Tiles that miss part of the image mask leave that part unfiltered.
  TileSet half = image_tiles;
  TileSet top(size, size, tile);
  top.add_texels(0, 0, size, size / 2);
  half.intersect(top);
  const FilterLayer missing[] = {
      by_tile[0], by_tile[1], by_tile[2], by_tile[3], {-0.4f, 0.6f, im, 0, &half, &image_full}};
  EXPECT_NE(filtered(missing, 1).pixels, all.pixels);
}

TEST_F(ColourFilterGpu, TooFewUnitsIsAnError) {
  auto pass = ColourFilterPass::create(1);
  ASSERT_FALSE(pass.has_value());
  EXPECT_NE(pass.error().message.find("texture units"), std::string::npos);
}

}  // namespace
}  // namespace herd::render
