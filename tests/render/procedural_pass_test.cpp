#include "herd/render/procedural_pass.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "herd/render/image_io.hpp"
#include "herd/render/noise.hpp"
#include "herd/render/texture_blender.hpp"
#include "pass_test_support.hpp"

namespace herd::render {
namespace {

using testing::add_grid;
using testing::grid_position;
using testing::PassTest;

constexpr int kSize = 96;
const glm::vec3 kOrigin{-0.6f, 1.1f, -0.9f};
const glm::vec3 kAxisU{1.4f, 0.0f, 0.3f};
const glm::vec3 kAxisV{0.0f, -0.8f, 1.6f};

class ProceduralPassTest : public PassTest {
 protected:
  void SetUp() override {
    PassTest::SetUp();
    UvMeshData data;
    add_grid(data, 12, {0.0f, 0.0f}, {1.0f, 1.0f}, kOrigin, kAxisU, kAxisV);
    auto mesh = UvMesh::create(std::move(data));
    ASSERT_TRUE(mesh.has_value()) << mesh.error().message;
    mesh_ = std::make_unique<UvMesh>(std::move(mesh).value());
    auto pass = ProceduralPass::create();
    ASSERT_TRUE(pass.has_value()) << pass.error().message;
    pass_ = std::make_unique<ProceduralPass>(std::move(pass).value());
  }
  void TearDown() override {
    pass_.reset();
    mesh_.reset();
    PassTest::TearDown();
  }

  // Draws the mesh's bind-pose positions into `map` (rgba32f) and makes its tiles.
  Result<PositionTiles> map_tiles(const RenderTarget& map, int tile) const {
    auto positions_pass = PositionMapPass::create();
    if (!positions_pass) return positions_pass.error();
    positions_pass->render(*mesh_, map);
    auto read = read_texture_float(map.texture, 4);
    if (!read) return read.error();
    return PositionTiles::create(*read, tile);
  }

  // Every tile of a `tile`² grid over the square, once per texture: where an unrestricted mask
  // is drawn.
  static std::vector<TileRects> every_tile(std::size_t textures, int tile) {
    return std::vector<TileRects>(textures, rects_where(kSize, kSize, tile, [](int, int) { return true; }));
  }

  // The union of `textures` drawn from the mesh's position map, over the tiles their bounds reach
  // (or, without `restrict_to_bounds`, over every tile); `shaded` gets the texels shaded.
  anim::Image render(std::span<const ProceduralTexture> textures, bool restrict_to_bounds = true,
                     std::size_t* shaded = nullptr) {
    auto positions = resources().acquire({kSize, kSize, TextureFormat::rgba32f, false});
    auto target = resources().acquire({kSize, kSize, TextureFormat::r8, false});
    EXPECT_TRUE(positions && target);
    auto tiles = map_tiles(*resources().get(*positions), 8);
    EXPECT_TRUE(tiles.has_value());
    const std::vector<TileRects> everywhere =
        restrict_to_bounds ? std::vector<TileRects>{} : every_tile(textures.size(), 8);
    auto n = pass_->render_tiles(resources().get(*positions)->texture, *tiles, textures,
                                 *resources().get(*target), -1, {}, everywhere);
    EXPECT_TRUE(n.has_value());
    if (shaded != nullptr) *shaded = n ? *n : 0;
    auto image = read_texture(resources().get(*target)->texture, 1);
    EXPECT_TRUE(image.has_value());
    resources().release(*positions);
    resources().release(*target);
    return std::move(image).value();
  }

  // Largest difference to the CPU reference over texels whose value is not on the threshold's
  // step (within `margin` of it, 32-bit rounding may put GPU and CPU on different sides).
  static float worst_difference(const anim::Image& image, std::span<const ProceduralTexture> textures,
                                float margin, int* compared) {
    float worst = 0.0f;
    *compared = 0;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const glm::vec3 p = grid_position(x, y, kSize, kOrigin, kAxisU, kAxisV);
        float expected = 0.0f;
        bool ambiguous = false;
        for (const ProceduralTexture& t : textures) {
          expected = std::max(expected, procedural_value(t, p));
          if (bounds_depth(t, p) > 0.0f &&
              std::abs(simplex_noise(procedural_noise_input(t, p)) - effective_threshold(t, p)) < margin) {
            ambiguous = true;
          }
          if (std::abs(bounds_depth(t, p)) < 1e-4f) ambiguous = true;
        }
        if (ambiguous) continue;
        ++*compared;
        const float gpu = image.pixels[static_cast<std::size_t>(y) * kSize + x] / 255.0f;
        worst = std::max(worst, std::abs(gpu - expected));
      }
    }
    return worst;
  }

  std::unique_ptr<UvMesh> mesh_;
  std::unique_ptr<ProceduralPass> pass_;
};

TEST_F(ProceduralPassTest, SmoothMaskMatchesCpuReference) {
  ProceduralTexture t;
  t.frequency = {2.1f, 3.3f, 1.7f};
  t.displacement = {4.2f, -1.5f, 0.7f};
  t.threshold = -2.0f;  // keep everything: clamp(n, 0, 1), continuous
  t.sharpness = 1.0f;
  int compared = 0;
  const anim::Image image = render(std::span(&t, 1));
  EXPECT_LE(worst_difference(image, std::span(&t, 1), 0.0f, &compared), 1.0f / 255.0f + 1e-3f);
  EXPECT_EQ(compared, kSize * kSize);
}

TEST_F(ProceduralPassTest, ThresholdSharpnessDistortionAndBoundsMatchCpuReference) {
  ProceduralTexture t;
  t.frequency = {3.0f, 2.0f, 2.5f};
  t.displacement = {-7.0f, 2.5f, 11.0f};
  t.threshold = 0.15f;
  t.sharpness = 2.5f;
  t.distortion = 0.35f;
  t.bounds_min = {-0.2f, -1.0f, -0.5f};
  t.bounds_max = {0.6f, 2.0f, 0.9f};
  t.bounds_falloff = 0.2f;
  int compared = 0;
  const anim::Image image = render(std::span(&t, 1));
  EXPECT_LE(worst_difference(image, std::span(&t, 1), 2e-3f, &compared), 1.0f / 255.0f + 1e-3f);
  EXPECT_GT(compared, kSize * kSize * 9 / 10);
  int nonzero = 0;
  for (auto v : image.pixels) nonzero += v > 0;
  EXPECT_GT(nonzero, 200);  // the mask is not empty
}

TEST_F(ProceduralPassTest, SeveralMasksUniteAndRestrictionChangesNothingButTheWork) {
  ProceduralTexture a;
  a.frequency = glm::vec3(4.0f);
  a.threshold = 0.3f;
  a.sharpness = 4.0f;
  a.bounds_min = {-1.0f, -1.0f, -1.0f};
  a.bounds_max = {0.0f, 2.0f, 0.2f};
  ProceduralTexture b = a;
  b.displacement = {3.0f, 1.0f, -2.0f};
  b.bounds_min = {0.3f, -1.0f, 0.0f};
  b.bounds_max = {1.0f, 2.0f, 1.0f};
  const ProceduralTexture both[] = {a, b};
  std::size_t restricted = 0;
  std::size_t full = 0;
  const anim::Image united = render(both, true, &restricted);
  const anim::Image unrestricted = render(both, false, &full);
  EXPECT_EQ(united.pixels, unrestricted.pixels);
  EXPECT_LT(restricted, full);
  int compared = 0;
  EXPECT_LE(worst_difference(united, both, 2e-3f, &compared), 1.0f / 255.0f + 1e-3f);
  EXPECT_GT(compared, kSize * kSize * 9 / 10);
}

TEST_F(ProceduralPassTest, TilesInsideTheBoundsEqualEveryTileForLessWork) {
  ProceduralTexture a;
  a.frequency = glm::vec3(4.0f);
  a.threshold = 0.2f;
  a.sharpness = 3.0f;
  a.distortion = 0.2f;
  a.bounds_min = {-1.0f, -1.0f, -1.0f};
  a.bounds_max = {0.1f, 2.0f, 0.3f};
  ProceduralTexture b = a;
  b.distortion = 0.0f;
  b.displacement = {3.0f, 1.0f, -2.0f};
  b.bounds_min = {0.3f, -1.0f, 0.0f};
  b.bounds_max = {1.0f, 2.0f, 1.0f};
  ProceduralTexture never = a;  // above a threshold of 1 the mask is 0 everywhere
  never.threshold = 1.5f;
  never.bounds_min = glm::vec3(-9.0f);
  never.bounds_max = glm::vec3(9.0f);
  const ProceduralTexture all[] = {a, b, never};
  auto positions_pass = PositionMapPass::create();
  ASSERT_TRUE(positions_pass.has_value());
  auto positions = resources().acquire({kSize, kSize, TextureFormat::rgba32f, false});
  auto target = resources().acquire({kSize, kSize, TextureFormat::r8, false});
  ASSERT_TRUE(positions && target);
  const RenderTarget& map = *resources().get(*positions);
  positions_pass->render(*mesh_, map);
  auto read = read_texture_float(map.texture, 4);
  ASSERT_TRUE(read);
  auto tiles = PositionTiles::create(*read, 16);
  ASSERT_TRUE(tiles.has_value()) << tiles.error().message;
  EXPECT_EQ(tiles->covered_tiles(), 36u);  // the grid covers the whole square: 6 × 6 tiles
  ASSERT_TRUE(
      pass_->render_tiles(map.texture, *tiles, all, *resources().get(*target), -1, {}, every_tile(3, 16)));
  auto whole = read_texture(resources().get(*target)->texture, 1);
  ASSERT_TRUE(whole);
  auto shaded = pass_->render_tiles(map.texture, *tiles, all, *resources().get(*target));
  ASSERT_TRUE(shaded.has_value()) << shaded.error().message;
  auto tiled = read_texture(resources().get(*target)->texture, 1);
  ASSERT_TRUE(tiled.has_value());
  EXPECT_EQ(tiled->pixels, whole->pixels);
  EXPECT_GT(*shaded, 0u);
  EXPECT_LT(*shaded, 2u * kSize * kSize);  // a and b each on part of the square, `never` not at all
  std::size_t nonzero = 0;
  for (auto v : tiled->pixels) nonzero += v != 0 ? 1 : 0;
  EXPECT_GT(nonzero, 100u);
  resources().release(*positions);
  resources().release(*target);
  EXPECT_FALSE(PositionTiles::create(FloatImage{}, 16).has_value());
}

// rects_within() keeps exactly the covered tiles whose position box meets the bounds (closed
// boxes), however rows and blocks of a row are culled: on a grid of 54 × 19 tiles (blocks of 16,
// the last one short) of positions that follow the texel with some jitter, part of it
// uncovered, against brute force for boxes of every size.
TEST(PositionTiles, RectsWithinHoldExactlyTheTilesThatMeetTheBounds) {
  constexpr int tile = 4;
  FloatImage positions{54 * tile - 2, 19 * tile - 1, 4, {}};
  std::uint32_t state = 12345u;
  const auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / static_cast<float>(1u << 24);
  };
  for (int y = 0; y < positions.height; ++y) {
    for (int x = 0; x < positions.width; ++x) {
      const bool covered = (x / 23 + y / 11) % 3 != 0;
      positions.pixels.insert(positions.pixels.end(), {static_cast<float>(x) + next(), static_cast<float>(y),
                                                       next() * 4.0f, covered ? 1.0f : 0.0f});
    }
  }
  auto tiles = PositionTiles::create(positions, tile);
  ASSERT_TRUE(tiles.has_value()) << tiles.error().message;
  const int tiles_x = (positions.width + tile - 1) / tile;
  const int tiles_y = (positions.height + tile - 1) / tile;
  for (int trial = 0; trial < 200; ++trial) {
    const glm::vec3 a{next() * 230.0f - 10.0f, next() * 90.0f - 10.0f, next() * 5.0f - 0.5f};
    const glm::vec3 extent{next() * next() * 120.0f, next() * next() * 40.0f, next() * 3.0f};
    const glm::vec3 lo = a, hi = a + extent;
    std::vector<int> expected(static_cast<std::size_t>(tiles_x) * tiles_y, 0);
    // A tile's box from its covered texels, then whether it meets [lo, hi].
    for (int ty = 0; ty < tiles_y; ++ty) {
      for (int tx = 0; tx < tiles_x; ++tx) {
        glm::vec3 box_lo(1e30f), box_hi(-1e30f);
        bool any = false;
        for (int y = ty * tile; y < std::min((ty + 1) * tile, positions.height); ++y) {
          for (int x = tx * tile; x < std::min((tx + 1) * tile, positions.width); ++x) {
            const float* p = &positions.pixels[4 * (static_cast<std::size_t>(y) * positions.width + x)];
            if (p[3] < 0.5f) continue;
            any = true;
            box_lo = glm::min(box_lo, glm::vec3(p[0], p[1], p[2]));
            box_hi = glm::max(box_hi, glm::vec3(p[0], p[1], p[2]));
          }
        }
        const bool meets =
            any && glm::all(glm::lessThanEqual(box_lo, hi)) && glm::all(glm::greaterThanEqual(box_hi, lo));
        expected[static_cast<std::size_t>(ty) * tiles_x + tx] = meets ? 1 : 0;
      }
    }
    std::vector<int> got(expected.size(), 0);
    const TileRects within = tiles->rects_within(lo, hi);
    for (const TexelRect& r : within.rects()) {
      for (int ty = r.y0 / tile; ty < (r.y1 + tile - 1) / tile; ++ty) {
        for (int tx = r.x0 / tile; tx < (r.x1 + tile - 1) / tile; ++tx)
          ++got[static_cast<std::size_t>(ty) * tiles_x + tx];
      }
    }
    ASSERT_EQ(got, expected) << "trial " << trial;
  }
}

// A union drawn with image masks to multiply by equals the TextureBlender's mask of the union
// (its r8 target) restricted by those masks, texel for texel, also into one channel of a shared
// RGBA target.
TEST_F(ProceduralPassTest, TilesRestrictedByImageMasksEqualTheBlendedMask) {
  ProceduralTexture a;
  a.frequency = glm::vec3(3.0f);
  a.threshold = 0.3f;
  a.sharpness = 2.0f;
  ProceduralTexture b = a;
  b.displacement = {2.0f, -1.0f, 4.0f};
  b.distortion = 0.3f;
  const ProceduralTexture both[] = {a, b};
  auto blender = TextureBlender::create(info().max_texture_image_units);
  ASSERT_TRUE(blender.has_value());
  auto positions = resources().acquire({kSize, kSize, TextureFormat::rgba32f, false});
  auto plain = resources().acquire({kSize, kSize, TextureFormat::r8, false});
  auto restricted = resources().acquire({kSize, kSize, TextureFormat::r8, false});
  auto shared = resources().acquire({kSize, kSize, TextureFormat::rgba8, false});
  ASSERT_TRUE(positions && plain && restricted && shared);
  const RenderTarget& map = *resources().get(*positions);
  auto tiles = map_tiles(map, 8);
  ASSERT_TRUE(tiles.has_value()) << tiles.error().message;
  auto first = upload_texture(testing::random_image(kSize, kSize, 1, 401));
  auto second = upload_texture(testing::random_image(kSize, kSize, 1, 402));
  ASSERT_TRUE(first && second);
  const std::uint32_t images[] = {first->id(), second->id()};
  ASSERT_TRUE(pass_->render_tiles(map.texture, *tiles, both, *resources().get(*plain)).has_value());
  ASSERT_TRUE(
      pass_->render_tiles(map.texture, *tiles, both, *resources().get(*restricted), -1, images).has_value());
  const RenderTarget& rgba = *resources().get(*shared);
  glClearTexImage(rgba.texture, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  ASSERT_TRUE(pass_->render_tiles(map.texture, *tiles, both, rgba, 1, images).has_value());
  const BlendInput inputs[] = {{resources().get(*plain)->texture, MaskRole::unite},
                               {images[0], MaskRole::restrict},
                               {images[1], MaskRole::restrict}};
  auto blended = blender->blend(resources(), inputs, kSize, kSize);
  ASSERT_TRUE(blended.has_value());
  auto expected = read_texture(blended->texture, 1);
  auto got = read_texture(resources().get(*restricted)->texture, 1);
  auto channel = read_texture(rgba.texture, 4);
  auto unrestricted = read_texture(resources().get(*plain)->texture, 1);
  ASSERT_TRUE(expected && got && channel && unrestricted);
  EXPECT_EQ(got->pixels, expected->pixels);
  std::size_t nonzero = 0;
  for (int t = 0; t < kSize * kSize; ++t) {
    ASSERT_EQ(channel->pixels[4 * t + 1], expected->pixels[t]) << "texel " << t;
    ASSERT_EQ(channel->pixels[4 * t + 0], 0) << "texel " << t;
    nonzero += expected->pixels[t] != 0 && expected->pixels[t] != unrestricted->pixels[t] ? 1 : 0;
  }
  EXPECT_GT(nonzero, 100u) << "the image masks change the mask";
  resources().release(blended->target);
  for (auto handle : {*positions, *plain, *restricted, *shared}) resources().release(handle);
}

// render_tiles() draws over the rectangles it is given when the caller has them already: the
// same texels as when it finds them itself, and, given fewer, only those.
TEST_F(ProceduralPassTest, TilesDrawOverTheRectanglesGiven) {
  ProceduralTexture a;
  a.frequency = glm::vec3(3.0f);
  a.threshold = -1.0f;  // every noise value passes: the mask is 4·n, clamped
  a.sharpness = 4.0f;
  a.bounds_min = {-0.4f, -1.0f, -1.0f};
  a.bounds_max = {0.4f, 2.0f, 1.0f};
  ProceduralTexture b = a;
  b.bounds_min = {0.1f, -1.0f, -1.0f};
  b.bounds_max = {1.0f, 2.0f, 1.0f};
  const ProceduralTexture both[] = {a, b};
  auto positions = resources().acquire({kSize, kSize, TextureFormat::rgba32f, false});
  auto found = resources().acquire({kSize, kSize, TextureFormat::r8, false});
  auto given = resources().acquire({kSize, kSize, TextureFormat::r8, false});
  ASSERT_TRUE(positions && found && given);
  const RenderTarget& map = *resources().get(*positions);
  auto tiles = map_tiles(map, 8);
  ASSERT_TRUE(tiles.has_value()) << tiles.error().message;
  const TileRects within[] = {tiles->rects_within(a.bounds_min, a.bounds_max),
                              tiles->rects_within(b.bounds_min, b.bounds_max)};
  auto shaded_found = pass_->render_tiles(map.texture, *tiles, both, *resources().get(*found));
  auto shaded_given =
      pass_->render_tiles(map.texture, *tiles, both, *resources().get(*given), -1, {}, within);
  ASSERT_TRUE(shaded_found && shaded_given);
  EXPECT_EQ(*shaded_given, *shaded_found);
  EXPECT_EQ(*shaded_given, within[0].texels() + within[1].texels());
  auto expected = read_texture(resources().get(*found)->texture, 1);
  auto got = read_texture(resources().get(*given)->texture, 1);
  ASSERT_TRUE(expected && got);
  EXPECT_EQ(got->pixels, expected->pixels);

  // Given only the first row of tiles of b's first rectangle, b draws there, as it does alone,
  // and nowhere else.
  ASSERT_TRUE(
      pass_->render_tiles(map.texture, *tiles, std::span(&b, 1), *resources().get(*found)).has_value());
  auto b_alone = read_texture(resources().get(*found)->texture, 1);
  ASSERT_TRUE(b_alone.has_value());
  TileRects first_only(kSize, kSize, 8);
  ASSERT_FALSE(within[1].rects().empty());
  const TexelRect r{within[1].rects().front().x0, within[1].rects().front().y0, within[1].rects().front().x1,
                    within[1].rects().front().y0 + 8};
  first_only.add_run(r.y0 / 8, r.x0 / 8, r.x1 / 8);
  ASSERT_LT(first_only.texels(), within[1].texels());
  const TileRects fewer[] = {TileRects(kSize, kSize, 8), first_only};
  auto shaded_fewer = pass_->render_tiles(map.texture, *tiles, both, *resources().get(*given), -1, {}, fewer);
  ASSERT_TRUE(shaded_fewer.has_value());
  EXPECT_EQ(*shaded_fewer, r.texels());
  auto partial = read_texture(resources().get(*given)->texture, 1);
  ASSERT_TRUE(partial.has_value());
  std::size_t lit = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const std::uint8_t v = partial->pixels[static_cast<std::size_t>(y) * kSize + x];
      const bool inside = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
      const std::uint8_t want = inside ? b_alone->pixels[static_cast<std::size_t>(y) * kSize + x] : 0;
      ASSERT_EQ(v, want) << "texel " << x << ", " << y << (inside ? " (inside)" : " (outside)");
      lit += v != 0 ? 1 : 0;
    }
  }
  EXPECT_GT(lit, 0u);
  for (auto handle : {*positions, *found, *given}) resources().release(handle);
}

// Masks of frequency 0 take their (constant) noise from the CPU instead of evaluating it per
// texel: the same mask as the noise path gives (a frequency too small to move the noise input),
// in every render function; masks that are 0 everywhere draw nothing at all.
TEST_F(ProceduralPassTest, ConstantNoiseMasksEqualTheNoisePathAndZeroMasksAreSkipped) {
  for (float distortion : {0.0f, 0.2f}) {
    ProceduralTexture solid;
    solid.frequency = glm::vec3(0.0f);
    solid.displacement = {11.84f, 0.0f, 5.83f};
    solid.threshold = -1.0f;
    solid.distortion = distortion;
    solid.sharpness = constant_noise(solid) > 0.0f ? 1.0f : -1.0f;  // values inside (0, 1)
    solid.bounds_min = {-0.3f, -1.0f, -0.5f};
    solid.bounds_max = {0.5f, 2.0f, 0.6f};
    solid.bounds_falloff = 0.15f;
    ProceduralTexture noisy = solid;
    noisy.frequency = glm::vec3(1e-30f);  // too small to change the noise
    ASSERT_FALSE(has_constant_noise(noisy));
    for (const glm::vec3 p : {kOrigin, kOrigin + kAxisU, kOrigin + kAxisV}) {
      ASSERT_EQ(simplex_noise(procedural_noise_input(noisy, p)), constant_noise(solid));
    }
    int compared = 0;
    const anim::Image constant = render(std::span(&solid, 1));
    const anim::Image evaluated = render(std::span(&noisy, 1));
    EXPECT_LE(worst_difference(constant, std::span(&solid, 1), 2e-3f, &compared), 1.0f / 255.0f + 1e-3f);
    EXPECT_GT(compared, kSize * kSize * 9 / 10);
    EXPECT_LE(worst_difference(evaluated, std::span(&solid, 1), 2e-3f, &compared), 1.0f / 255.0f + 1e-3f);
    int differ = 0;
    int nonzero = 0;
    for (std::size_t i = 0; i < constant.pixels.size(); ++i) {
      differ += std::abs(constant.pixels[i] - evaluated.pixels[i]) > 1 ? 1 : 0;
      nonzero += constant.pixels[i] != 0 ? 1 : 0;
    }
    EXPECT_LE(differ, kSize);  // only texels where the noise meets the raised threshold
    EXPECT_GT(nonzero, kSize * kSize / 4);

    // Through the position map and its tiles too, including a mask that is 0 everywhere.
    ProceduralTexture never = solid;
    never.threshold = constant_noise(solid) + 0.05f;
    ASSERT_TRUE(is_zero_everywhere(never));
    const ProceduralTexture both[] = {solid, never};
    auto positions = resources().acquire({kSize, kSize, TextureFormat::rgba32f, false});
    auto target = resources().acquire({kSize, kSize, TextureFormat::r8, false});
    ASSERT_TRUE(positions && target);
    const RenderTarget& map = *resources().get(*positions);
    auto tiles = map_tiles(map, 8);
    ASSERT_TRUE(tiles.has_value()) << tiles.error().message;
    auto shaded = pass_->render_tiles(map.texture, *tiles, both, *resources().get(*target));
    ASSERT_TRUE(shaded.has_value()) << shaded.error().message;
    // `never` costs nothing.
    EXPECT_EQ(*shaded, tiles->rects_within(solid.bounds_min, solid.bounds_max).texels());
    auto tiled = read_texture(resources().get(*target)->texture, 1);
    ASSERT_TRUE(tiled.has_value());
    EXPECT_EQ(tiled->pixels, render(both).pixels);
    EXPECT_EQ(
        pass_->render_tiles(map.texture, *tiles, std::span(&never, 1), *resources().get(*target)).value(),
        0u);
    std::size_t triangles = 1;
    for (auto v : render(std::span(&never, 1), true, &triangles).pixels) ASSERT_EQ(v, 0);
    EXPECT_EQ(triangles, 0u);
    resources().release(*positions);
    resources().release(*target);
  }
}

TEST_F(ProceduralPassTest, NoMasksClearsTheTarget) {
  auto target = resources().acquire({kSize, kSize, TextureFormat::r8, false});
  ASSERT_TRUE(target.has_value());
  auto positions = resources().acquire({kSize, kSize, TextureFormat::rgba32f, false});
  ASSERT_TRUE(positions.has_value());
  auto tiles = map_tiles(*resources().get(*positions), 8);
  ASSERT_TRUE(tiles.has_value());
  ProceduralTexture t;
  t.threshold = -2.0f;
  const std::uint32_t map = resources().get(*positions)->texture;
  ASSERT_TRUE(pass_->render_tiles(map, *tiles, std::span(&t, 1), *resources().get(*target)));
  ASSERT_TRUE(pass_->render_tiles(map, *tiles, {}, *resources().get(*target)));
  resources().release(*positions);
  auto image = read_texture(resources().get(*target)->texture, 1);
  ASSERT_TRUE(image.has_value());
  for (auto v : image->pixels) ASSERT_EQ(v, 0);
  resources().release(*target);
}

}  // namespace
}  // namespace herd::render
