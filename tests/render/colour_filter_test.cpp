#include "herd/render/colour_filter.hpp"

#include <algorithm>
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

// Random colours filtered through a union restricted by a third mask, a lone mask and no mask,
// dilated through the map of charts_coverage(size) into a target cleared to stale junk first.
// What `apply` (a Status of a const RenderTarget&) draws into a fresh mipmapped RGBA8 target of
// `size`², read back; the target goes back to the pool.
template <typename Apply>
anim::Image drawn(ResourceManager& resources, int size, Apply&& apply) {
  auto target = resources.acquire({size, size, TextureFormat::rgba8, true});
  EXPECT_TRUE(target.has_value());
  EXPECT_TRUE(apply(*resources.get(*target)).has_value());
  auto out = read_texture(resources.get(*target)->texture, 4);
  EXPECT_TRUE(out.has_value());
  resources.release(*target);
  return std::move(out).value();
}

anim::Image fused_dilated(const ColourFilterPass& pass, ResourceManager& resources, const DilationMap& map,
                          std::uint32_t source, std::span<const FusedFilterLayer> layers, int size) {
  auto target = resources.acquire({size, size, TextureFormat::rgba8, true});
  EXPECT_TRUE(target.has_value());
  const anim::Image junk = random_image(size, size, 4, 77);
  glTextureSubImage2D(resources.get(*target)->texture, 0, 0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, junk.pixels.data());
  EXPECT_TRUE(pass.apply_fused(0, &map, source, layers, *resources.get(*target)).has_value());
  auto out = read_texture(resources.get(*target)->texture, 4);
  EXPECT_TRUE(out.has_value());
  resources.release(*target);
  return std::move(out).value();
}

TEST_F(ColourFilterGpu, TilesDrawnWithoutTheMapGiveTheSameTexelsAsThroughIt) {
  constexpr int size = 128;
  const anim::Image coverage = charts_coverage(size);
  auto map = DilationMap::create(coverage, default_dilation_iterations);
  ASSERT_TRUE(map.has_value());
  using Kind = DilationMap::TileKind;
  ASSERT_GT(map->live_tiles(Kind::interior), 0u);
  ASSERT_GT(map->live_tiles(Kind::edge), 0u);
  ASSERT_GT(map->live_tiles(Kind::margin), 0u);
  const anim::Image source = random_image(size, size, 4, 71);
  auto source_texture = upload_texture(source);
  auto a = upload_texture(random_image(size, size, 1, 72));
  auto b = upload_texture(random_image(size, size, 1, 73));
  auto c = upload_texture(random_image(size / 2, size / 2, 1, 74));  // sampled, not fetched
  ASSERT_TRUE(source_texture && a && b && c);
  glTextureParameteri(c->id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  const FusedFilterLayer layers[] = {
      {0.7f, -0.4f, {{b->id(), MaskRole::restrict}, {a->id(), MaskRole::unite}, {c->id(), MaskRole::unite}}},
      {-0.5f, 0.6f, {{b->id(), MaskRole::restrict}}},
      {0.2f, 0.3f, {}}};
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  ASSERT_TRUE(pass.has_value());
  // Every live tile through the map (the reference), interior tiles without it, and margin-only
  // tiles gathered from the filtered texels.
  pass->set_split_tiles(false);
  const anim::Image through_map = fused_dilated(*pass, resources(), *map, source_texture->id(), layers, size);
  pass->set_split_tiles(true);
  pass->set_gather_margin(false);
  const anim::Image interior = fused_dilated(*pass, resources(), *map, source_texture->id(), layers, size);
  pass->set_gather_margin(true);
  const anim::Image gathered = fused_dilated(*pass, resources(), *map, source_texture->id(), layers, size);
  EXPECT_EQ(interior.pixels, through_map.pixels);
  EXPECT_EQ(gathered.pixels, through_map.pixels);
  // The same draw in slices, one call each (a VariationJob spreads them over frames).
  ASSERT_TRUE(pass->can_slice(&*map));
  for (int slices : {2, 3, 5}) {
    auto target = resources().acquire({size, size, TextureFormat::rgba8, true});
    ASSERT_TRUE(target.has_value());
    for (int slice = 0; slice < slices; ++slice) {
      ASSERT_TRUE(pass->apply_fused(0, &*map, source_texture->id(), layers, *resources().get(*target), slice, slices));
    }
    auto sliced = read_texture(resources().get(*target)->texture, 4);
    ASSERT_TRUE(sliced.has_value());
    EXPECT_EQ(sliced->pixels, through_map.pixels) << slices << " slices";
    resources().release(*target);
  }
  // Charts opaque, the margin filled, past it the cleared 0 (the junk is gone everywhere).
  std::size_t filled = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size + x;
      const long from = map->source(x, y);
      if (from < 0) {
        for (int k = 0; k < 4; ++k) ASSERT_EQ(through_map.pixels[4 * i + k], 0) << x << ", " << y;
        continue;
      }
      ASSERT_EQ(through_map.pixels[4 * i + 3], 255) << x << ", " << y;
      if (static_cast<std::size_t>(from) == i) continue;
      ++filled;
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(through_map.pixels[4 * i + k], through_map.pixels[4 * static_cast<std::size_t>(from) + k]) << x << ", " << y;
      }
    }
  }
  EXPECT_EQ(filled, map->filled());
}

TEST_F(ColourFilterGpu, AMaskInTheSourcesAlphaEqualsTheSameMaskAsATexture) {
  constexpr int size = 64;
  const anim::Image coverage = charts_coverage(size);
  auto map = DilationMap::create(coverage, default_dilation_iterations);
  ASSERT_TRUE(map.has_value());
  const anim::Image source = random_image(size, size, 4, 81);
  anim::Image alpha{"alpha", size, size, 1, std::vector<std::uint8_t>(static_cast<std::size_t>(size) * size)};
  for (std::size_t i = 0; i < alpha.pixels.size(); ++i) alpha.pixels[i] = source.pixels[4 * i + 3];
  auto source_texture = upload_texture(source);
  auto alpha_texture = upload_texture(alpha);
  auto other = upload_texture(random_image(size, size, 1, 82));
  ASSERT_TRUE(source_texture && alpha_texture && other);
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  ASSERT_TRUE(pass.has_value());
  const std::uint32_t s = source_texture->id();
  const FusedFilterLayer packed[] = {{0.5f, -0.3f, {{s, MaskRole::restrict, 3}}},
                                     {-0.6f, 0.4f, {{other->id(), MaskRole::unite}, {s, MaskRole::restrict, 3}}}};
  const FusedFilterLayer separate[] = {{0.5f, -0.3f, {{alpha_texture->id(), MaskRole::restrict}}},
                                       {-0.6f, 0.4f, {{other->id(), MaskRole::unite}, {alpha_texture->id(), MaskRole::restrict}}}};
  const anim::Image a = fused_dilated(*pass, resources(), *map, s, packed, size);
  const anim::Image b = fused_dilated(*pass, resources(), *map, s, separate, size);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, fused_dilated(*pass, resources(), *map, s, std::span<const FusedFilterLayer>(packed, 1), size).pixels);
}

// A chain whose masks were made ahead (apply_packed: channels of two RGBA textures, two image
// masks) filters as the same chain with each layer's masks blended in the pass; and every
// assignment of masks to layers shares one program per variant, where apply_fused() compiles
// one per combination.
TEST_F(ColourFilterGpu, PackedMasksEqualFusedMasksAndShareTheirPrograms) {
  constexpr int size = 64;
  const anim::Image coverage = charts_coverage(size);
  auto map = DilationMap::create(coverage, default_dilation_iterations);
  ASSERT_TRUE(map.has_value());
  auto source = upload_texture(random_image(size, size, 4, 90));
  auto packed0 = upload_texture(random_image(size, size, 4, 91));
  auto packed1 = upload_texture(random_image(size, size, 4, 92));
  auto image_a = upload_texture(random_image(size, size, 1, 93));
  auto image_b = upload_texture(random_image(size, size, 1, 94));
  ASSERT_TRUE(source && packed0 && packed1 && image_a && image_b);
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  ASSERT_TRUE(pass.has_value());
  const std::uint32_t s = source->id(), p0 = packed0->id(), p1 = packed1->id(), a = image_a->id(), b = image_b->id();
  const PackedFilterLayer packed[] = {{0.4f, -0.2f, a, 0}, {-0.6f, 0.5f, p0, 1}, {0.3f, 0.3f, 0, 0},
                                      {0.7f, -0.5f, b, 0}, {-0.2f, 0.4f, p1, 0}, {0.5f, -0.7f, p1, 3}};
  const FusedFilterLayer fused[] = {{0.4f, -0.2f, {{a, MaskRole::restrict}}},
                                    {-0.6f, 0.5f, {{p0, MaskRole::unite, 1}}},
                                    {0.3f, 0.3f, {}},
                                    {0.7f, -0.5f, {{b, MaskRole::restrict}}},
                                    {-0.2f, 0.4f, {{p1, MaskRole::unite, 0}}},
                                    {0.5f, -0.7f, {{p1, MaskRole::unite, 3}}}};
  const auto filtered = [&](auto&& apply) { return drawn(resources(), size, apply); };
  const anim::Image by_packed = filtered([&](const RenderTarget& t) { return pass->apply_packed(0, &*map, s, packed, t); });
  const std::size_t programs = pass->programs_built();
  const anim::Image by_fused =
      filtered([&](const RenderTarget& t) { return pass->apply_fused(0, &*map, s, fused, t); });
  // The two programs may round a mix() by 1.0 differently in the last bit; a texel so near grey
  // that its hue turns on that bit is the only way for them to differ.
  int differing = 0;
  for (std::size_t i = 0; i < by_packed.pixels.size(); i += 4) {
    differing += std::equal(&by_packed.pixels[i], &by_packed.pixels[i] + 4, &by_fused.pixels[i]) ? 0 : 1;
  }
  EXPECT_LE(differing, 2);
  // Another assignment (the images swapped between layers and channels moved, other
  // parameters) filters differently through the same programs.
  const PackedFilterLayer other[] = {{-0.4f, 0.2f, b, 0}, {0.6f, -0.5f, a, 0}, {0.3f, 0.3f, 0, 0},
                                     {0.7f, -0.5f, p0, 3}, {-0.2f, 0.4f, p1, 2}, {0.5f, -0.7f, p0, 0}};
  const anim::Image by_other = filtered([&](const RenderTarget& t) { return pass->apply_packed(0, &*map, s, other, t); });
  EXPECT_NE(by_other.pixels, by_packed.pixels);
  const std::size_t after_fused = pass->programs_built();
  EXPECT_GT(after_fused, programs);
  const std::size_t before_other = pass->programs_built();
  (void)filtered([&](const RenderTarget& t) { return pass->apply_packed(0, &*map, s, other, t); });
  EXPECT_EQ(pass->programs_built(), before_other);
  const FusedFilterLayer swapped[] = {fused[1], fused[0], fused[2], fused[3], fused[4], fused[5]};
  (void)filtered([&](const RenderTarget& t) { return pass->apply_fused(0, &*map, s, swapped, t); });
  EXPECT_GT(pass->programs_built(), before_other) << "apply_fused() compiles per combination of masks";
}

// Masks made ahead at half size (sampled) multiplied by image masks as the filter reads them
// (PackedFilterLayer::restrict_by: one at the target's size, fetched, one at another, sampled),
// and two image masks alone, filter as the same masks blended in the pass: the same products in
// the same order, rounded alike.
TEST_F(ColourFilterGpu, PackedMasksTimesImageMasksEqualFusedRestrictedMasks) {
  constexpr int size = 64;
  const anim::Image coverage = charts_coverage(size);
  auto map = DilationMap::create(coverage, default_dilation_iterations);
  ASSERT_TRUE(map.has_value());
  auto source = upload_texture(random_image(size, size, 4, 95));
  auto half = upload_texture(random_image(size / 2, size / 2, 4, 96));
  auto image_a = upload_texture(random_image(size, size, 1, 97));
  auto image_b = upload_texture(random_image(2 * size, 2 * size, 1, 98));
  ASSERT_TRUE(source && half && image_a && image_b);
  auto pass = ColourFilterPass::create(info().max_texture_image_units);
  ASSERT_TRUE(pass.has_value());
  const std::uint32_t s = source->id(), h = half->id(), a = image_a->id(), b = image_b->id();
  std::vector<PackedFilterLayer> packed(4);
  packed[0] = {0.4f, -0.2f, h, 2};
  packed[0].restrict_by = {a};
  packed[1] = {-0.6f, 0.5f, h, 0};
  packed[1].restrict_by = {a, b};
  packed[2] = {0.3f, 0.3f, a, 0};
  packed[2].restrict_by = {b};
  packed[3] = {0.5f, -0.7f, h, 1};
  const FusedFilterLayer fused[] = {
      {0.4f, -0.2f, {{h, MaskRole::unite, 2}, {a, MaskRole::restrict}}},
      {-0.6f, 0.5f, {{h, MaskRole::unite, 0}, {a, MaskRole::restrict}, {b, MaskRole::restrict}}},
      {0.3f, 0.3f, {{a, MaskRole::restrict}, {b, MaskRole::restrict}}},
      {0.5f, -0.7f, {{h, MaskRole::unite, 1}}}};
  EXPECT_EQ(packed_units(packed), 8u);
  const auto filtered = [&](auto&& apply) { return drawn(resources(), size, apply); };
  const auto by_packed = filtered([&](const RenderTarget& t) { return pass->apply_packed(0, &*map, s, packed, t); });
  const auto by_fused = filtered([&](const RenderTarget& t) { return pass->apply_fused(0, &*map, s, fused, t); });
  EXPECT_EQ(by_packed.pixels, by_fused.pixels);
  // Without the image masks the texels change: they are read.
  for (PackedFilterLayer& layer : packed) layer.restrict_by.clear();
  EXPECT_NE(filtered([&](const RenderTarget& t) { return pass->apply_packed(0, &*map, s, packed, t); }).pixels,
            by_packed.pixels);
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
TEST_F(ColourFilterGpu, PackedLayersByTileEqualEveryLayerEverywhere) {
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
  const PackedFilterLayer everywhere[] = {{0.5f, -0.3f, im, 0}, {-0.6f, 0.5f, p, 1}, {0.3f, 0.3f, 0, 0},
                                          {0.7f, -0.5f, p, 3}, {-0.4f, 0.6f, im, 0}};
  const PackedFilterLayer by_tile[] = {{0.5f, -0.3f, im, 0, &image_tiles, &image_full},
                                       {-0.6f, 0.5f, p, 1, &packed_tiles[1]},
                                       {0.3f, 0.3f, 0, 0},
                                       {0.7f, -0.5f, p, 3, &packed_tiles[3]},
                                       {-0.4f, 0.6f, im, 0, &image_tiles, &image_full}};
  const auto filtered = [&](std::span<const PackedFilterLayer> layers, int slices) {
    return drawn(resources(), size, [&](const RenderTarget& target) {
      for (int slice = 0; slice < slices; ++slice) {
        EXPECT_TRUE(pass->apply_packed(0, &*map, s, layers, target, slice, slices).has_value());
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
  const PackedFilterLayer missing[] = {by_tile[0], by_tile[1], by_tile[2], by_tile[3],
                                       {-0.4f, 0.6f, im, 0, &half, &image_full}};
  EXPECT_NE(filtered(missing, 1).pixels, all.pixels);
}

TEST_F(ColourFilterGpu, TooFewUnitsIsAnError) {
  auto pass = ColourFilterPass::create(1);
  ASSERT_FALSE(pass.has_value());
  EXPECT_NE(pass.error().message.find("texture units"), std::string::npos);
}

}  // namespace
}  // namespace herd::render
