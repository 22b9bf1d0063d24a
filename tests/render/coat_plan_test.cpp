#include "herd/render/coat_plan.hpp"

#include <string>

#include <gtest/gtest.h>

#include "herd/render/colour_filter.hpp"
#include "herd/render/texture_blender.hpp"

// Coat plans are CPU work: none of these tests makes a GL context.
namespace herd::render {
namespace {

constexpr int kSize = 64;

// A position map of the square: x, y across it, z = 0, covered where x < 40 (a chart of 40
// columns; the rest is empty).
FloatImage square_positions(int size) {
  FloatImage map{size, size, 4, std::vector<float>(static_cast<std::size_t>(size) * size * 4, 0.0f)};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      float* texel = &map.pixels[4 * (static_cast<std::size_t>(y) * size + x)];
      texel[0] = (x + 0.5f) / static_cast<float>(size);
      texel[1] = (y + 0.5f) / static_cast<float>(size);
      texel[3] = x < size * 40 / 64 ? 1.0f : 0.0f;
    }
  }
  return map;
}

// An image mask: 255 in rows [y0, y1), 0 elsewhere.
anim::Image band(int size, int y0, int y1) {
  anim::Image mask{"band", size, size, 1,
                   std::vector<std::uint8_t>(static_cast<std::size_t>(size) * size, 0)};
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < size; ++x) mask.pixels[static_cast<std::size_t>(y) * size + x] = 255;
  }
  return mask;
}

// The layout a variator would keep for `size`: tiles for the masks, the dilation map (unless not
// asked), and `masks` image masks (bands of 16 rows from the top, one after the other, wrapping).
SizeLayout layout_of(int size, int masks, bool dilation = true) {
  SizeLayout layout;
  const FloatImage positions = square_positions(size);
  layout.mask_tiles = PositionTiles::create(positions, 8).value();
  if (dilation)
    layout.dilation = DilationMap::compute(coverage_of(positions), default_dilation_iterations).value();
  for (int k = 0; k < masks; ++k) {
    const int y0 = (16 * k) % size;
    layout.image_masks.push_back(image_mask_tiles(band(size, y0, y0 + 16), size));
  }
  return layout;
}

ProceduralTexture spot(float x0, float x1) {
  ProceduralTexture t;
  t.frequency = glm::vec3(3.0f);
  t.threshold = 0.2f;
  t.sharpness = 4.0f;
  t.bounds_min = {x0, -1.0f, -1.0f};
  t.bounds_max = {x1, 2.0f, 1.0f};
  return t;
}

struct Planned {
  std::vector<TextureModifier> layers;
  std::vector<std::vector<int>> masks;
  SizeLayout layout = layout_of(kSize, 6);
  CoatPlanInput input() const {
    CoatPlanInput in;
    in.layers = layers;
    in.image_masks = masks;
    in.model_masks = 6;
    in.size = kSize;
    in.mask_layout = &layout;
    in.layout = &layout;
    in.filter_slices = 3;
    return in;
  }
  void add(std::vector<ProceduralTexture> procedural, std::vector<int> images, float lightness = 0.5f) {
    TextureModifier m;
    m.lightness = lightness;
    m.procedural = std::move(procedural);
    for (int image : images) m.image_masks.push_back("mask " + std::to_string(image));
    layers.push_back(m);
    masks.push_back(std::move(images));
  }
};

TEST(CoatPlan, EachShapeOfModifierGetsItsChannelOrItsImageMask) {
  Planned p;
  p.add({spot(0.0f, 0.5f)}, {0});                   // a union times an image mask: drawn into channel 0
  p.add({}, {1, 2});                                // two image masks alone: their product into channel 1
  p.add({}, {3});                                   // a lone image mask: read where it lies
  p.add({}, {});                                    // no mask
  p.add({spot(0.2f, 0.4f), spot(0.3f, 0.9f)}, {});  // a union alone: channel 2
  auto plan = plan_coat(p.input());
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_EQ(plan->chunks.size(), 1u);
  const CoatChunk& chunk = plan->chunks[0];
  ASSERT_EQ(chunk.layers.size(), 5u);
  EXPECT_EQ(chunk.layers[0].channel, 0);
  EXPECT_EQ(chunk.layers[0].draw_restrict, std::vector<int>{0});
  EXPECT_TRUE(chunk.layers[0].restrict_by.empty());
  EXPECT_EQ(chunk.layers[1].channel, 1);
  EXPECT_EQ(chunk.layers[2].channel, -1);
  EXPECT_EQ(chunk.layers[2].image_mask, 3);
  EXPECT_EQ(chunk.layers[3].channel, -1);
  EXPECT_EQ(chunk.layers[3].image_mask, -1);
  EXPECT_FALSE(chunk.layers[3].tiles.has_value()) << "no mask: every tile";
  EXPECT_EQ(chunk.layers[4].channel, 2);
  EXPECT_EQ(chunk.layers[4].within.size(), 2u);
  ASSERT_EQ(chunk.targets.size(), 1u);
  EXPECT_EQ(chunk.targets[0].product_images, (std::vector<int>{1, 2}));
  EXPECT_EQ(chunk.targets[0].product_uses, (std::vector<std::uint8_t>{0b10, 0b10}));
  EXPECT_TRUE(chunk.folds.empty());
  EXPECT_EQ(chunk.filter_slices, 3);
  // Steps: the two unions' masks, the filter in three slices, the mipmaps.
  ASSERT_EQ(plan->steps.size(), 2u + 3u + 1u);
  EXPECT_EQ(plan->steps[0].kind, CoatStep::Kind::masks);
  EXPECT_EQ(plan->steps[0].layer, 0);
  EXPECT_EQ(plan->steps[1].layer, 4);
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(plan->steps[2 + static_cast<std::size_t>(s)].kind, CoatStep::Kind::filter);
    EXPECT_EQ(plan->steps[2 + static_cast<std::size_t>(s)].slice, s);
  }
  EXPECT_EQ(plan->steps.back().kind, CoatStep::Kind::mipmaps);
  EXPECT_TRUE(plan->starts_chunk(0));
  EXPECT_FALSE(plan->starts_chunk(1));
  EXPECT_FALSE(plan->starts_chunk(plan->steps.size() - 1));
}

TEST(CoatPlan, MoreLayersThanADrawTakesAreSplitIntoChunksThatFit) {
  Planned p;
  for (int i = 0; i < 11; ++i) p.add({spot(0.0f, 0.6f)}, {i % 6}, 0.1f * static_cast<float>(i));
  auto plan = plan_coat(p.input());
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_EQ(plan->chunks.size(), 2u);
  EXPECT_EQ(plan->chunks[0].layers.size(), static_cast<std::size_t>(ColourFilterPass::max_layers));
  EXPECT_EQ(plan->chunks[1].layers.size(), 3u);
  EXPECT_EQ(plan->chunks[0].targets.size(), 2u) << "eight channels, four to a target";
  EXPECT_EQ(plan->chunks[1].layers[0].layer, 8u);
  EXPECT_EQ(plan->chunks[1].layers[0].channel, 0) << "channels start again in a new chunk";
  EXPECT_EQ(plan->chunks[0].filter_slices, 1) << "only the last chunk's draw is sliced";
  EXPECT_EQ(plan->chunks[1].filter_slices, 3);
  EXPECT_EQ(plan->steps.size(), 11u + 1u + 3u + 1u);
  EXPECT_TRUE(plan->starts_chunk(9)) << "the first step of the second chunk: its masks";
  EXPECT_EQ(plan->steps[8].kind, CoatStep::Kind::filter);

  // Fewer mask units: a chunk takes what they hold (each layer here reads one mask).
  CoatPlanInput narrow = p.input();
  narrow.limits.mask_units = 3;
  auto split = plan_coat(narrow);
  ASSERT_TRUE(split.has_value());
  EXPECT_EQ(split->chunks.size(), 4u);
  EXPECT_EQ(split->chunks[3].layers.size(), 2u);
}

TEST(CoatPlan, ProductsPastFourImagesStartANewChunk) {
  Planned p;
  p.add({}, {0, 1});
  p.add({}, {2, 3});
  p.add({}, {4, 5});  // a fifth and sixth image for the same target: it does not fit
  auto plan = plan_coat(p.input());
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_EQ(plan->chunks.size(), 2u);
  EXPECT_EQ(plan->chunks[0].targets[0].product_images, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(plan->chunks[1].targets[0].product_images, (std::vector<int>{4, 5}));
  EXPECT_EQ(plan->steps.size(), 2u + 3u) << "no masks to draw: two filter draws, the mipmaps";
}

TEST(CoatPlan, ImageMasksPastWhatADrawMultipliesAreFoldedFirst) {
  Planned p;
  p.add({spot(0.0f, 0.6f)}, {0, 1, 2, 3, 4});
  p.add({}, {0, 1, 2, 3, 4, 5});
  p.add({}, {2});
  ASSERT_GT(5, ProceduralPass::max_restricts);
  auto plan = plan_coat(p.input());
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_EQ(plan->chunks.size(), 1u);
  const CoatChunk& chunk = plan->chunks[0];
  ASSERT_EQ(chunk.folds.size(), 2u);
  EXPECT_EQ(chunk.folds[0], (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(chunk.folds[1], (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(chunk.layers[0].draw_restrict, std::vector<int>{6})
      << "the first folded mask, after the model's six";
  EXPECT_EQ(chunk.layers[1].image_mask, 7) << "a lone (folded) mask, read where it lies";
  EXPECT_EQ(chunk.layers[2].image_mask, 2);
  // A folded mask is 0 where any of its masks is: these bands do not overlap, so nowhere is it not.
  ASSERT_TRUE(chunk.layers[1].tiles.has_value());
  EXPECT_EQ(chunk.layers[1].tiles->count(), 0u);
  ASSERT_TRUE(chunk.layers[2].tiles.has_value());
  EXPECT_GT(chunk.layers[2].tiles->count(), 0u);
}

TEST(CoatPlan, TilesFollowTheBoundsAndTheImageMasks) {
  Planned p;
  p.add({spot(0.0f, 0.25f)}, {});  // the left quarter of the square
  p.add({spot(0.0f, 2.0f)}, {1});  // everywhere, times the band of rows 16..32
  p.add({}, {1});                  // the band alone: full inside it
  auto plan = plan_coat(p.input());
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  const CoatChunk& chunk = plan->chunks[0];
  const int t = DilationMap::tile_size;
  const TileSet& left = *chunk.layers[0].tiles;
  EXPECT_TRUE(left.contains(0, 0));
  EXPECT_FALSE(left.contains(kSize / t - 1, 0)) << "the right of the square is past the bounds and the chart";
  const TileSet& banded = *chunk.layers[1].tiles;
  EXPECT_TRUE(banded.contains(0, 16 / t));
  EXPECT_FALSE(banded.contains(0, 0));
  EXPECT_FALSE(chunk.layers[1].full.has_value()) << "a union is never known to be 1";
  ASSERT_TRUE(chunk.layers[2].full.has_value());
  EXPECT_TRUE(chunk.layers[2].full->contains(0, 16 / t));
  EXPECT_FALSE(chunk.layers[2].full->contains(0, 0));
  // Without a dilation no tiles are kept: the filter draws every texel.
  CoatPlanInput plain = p.input();
  const SizeLayout no_dilation = layout_of(kSize, 6, false);
  plain.layout = &no_dilation;
  auto undilated = plan_coat(plain);
  ASSERT_TRUE(undilated.has_value());
  EXPECT_FALSE(undilated->chunks[0].layers[0].tiles.has_value());
  EXPECT_EQ(undilated->chunks[0].filter_slices, 1);
}

TEST(CoatPlan, SmallerMasksMeetTheirImageMasksInTheFilter) {
  Planned p;
  p.add({spot(0.0f, 0.5f)}, {0});
  p.add({}, {1, 2});
  CoatPlanInput in = p.input();
  const SizeLayout half = layout_of(kSize / 2, 6);
  in.mask_scale = 2;
  in.mask_layout = &half;
  auto plan = plan_coat(in);
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  EXPECT_EQ(plan->mask_size, kSize / 2);
  const CoatChunk& chunk = plan->chunks[0];
  EXPECT_EQ(chunk.layers[0].channel, 0);
  EXPECT_TRUE(chunk.layers[0].draw_restrict.empty());
  EXPECT_EQ(chunk.layers[0].restrict_by, std::vector<int>{0});
  EXPECT_EQ(chunk.layers[1].channel, -1) << "image masks only are read where they lie at the coat's size";
  EXPECT_EQ(chunk.layers[1].image_mask, 1);
  EXPECT_EQ(chunk.layers[1].restrict_by, std::vector<int>{2});
  EXPECT_TRUE(chunk.targets[0].product_images.empty());
}

TEST(CoatPlan, NoModifiersIsOneFilterDrawOfTheBaseCoat) {
  Planned p;
  auto plan = plan_coat(p.input());
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_EQ(plan->chunks.size(), 1u);
  EXPECT_TRUE(plan->chunks[0].layers.empty());
  EXPECT_EQ(plan->steps.size(), 3u + 1u);
}

TEST(CoatPlan, InputsOutsideTheContractAreErrors) {
  Planned p;
  p.add({spot(0.0f, 0.5f)}, {0});
  CoatPlanInput odd = p.input();
  odd.size = kSize + 1;
  odd.mask_scale = 2;
  auto scale = plan_coat(odd);
  ASSERT_FALSE(scale.has_value());
  EXPECT_EQ(scale.error().message, "coat plan: mask scale: 2 does not divide the size 65");
  CoatPlanInput no_tiles = p.input();
  no_tiles.mask_layout = nullptr;
  EXPECT_FALSE(plan_coat(no_tiles).has_value());
  CoatPlanInput out_of_range = p.input();
  out_of_range.model_masks = 0;
  EXPECT_FALSE(plan_coat(out_of_range).has_value());
  // A layer whose masks alone need more units than a draw has.
  Planned wide;
  wide.add({spot(0.0f, 0.5f)}, {0, 1});
  CoatPlanInput narrow = wide.input();
  narrow.mask_scale = 2;
  const SizeLayout half = layout_of(kSize / 2, 6);
  narrow.mask_layout = &half;
  narrow.limits.mask_units = 2;
  auto units = plan_coat(narrow);
  ASSERT_FALSE(units.has_value());
  EXPECT_NE(units.error().message.find("more texture units"), std::string::npos) << units.error().message;
}

}  // namespace
}  // namespace herd::render
