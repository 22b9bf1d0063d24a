#include "herd/render/texture_variator.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "herd/render/image_io.hpp"
#include "herd/render/noise.hpp"
#include "pass_test_support.hpp"

namespace herd::render {
namespace {

using testing::PassTest;
using testing::random_image;

constexpr int kSize = 64;

// Two UV islands, each an affine patch of model space.
struct Island {
  glm::vec2 uv0, uv1;
  glm::vec3 origin, axis_u, axis_v;
};
const Island kIslands[] = {
    {{0.05f, 0.05f}, {0.45f, 0.95f}, {-0.5f, 0.4f, -1.0f}, {1.5f, 0.0f, 0.0f}, {0.0f, 0.3f, 1.9f}},
    {{0.55f, 0.10f}, {0.95f, 0.60f}, {0.2f, 1.2f, 0.3f}, {0.0f, 1.1f, 0.4f}, {-0.9f, 0.0f, 1.2f}},
};

anim::Model test_model() {
  anim::Model model;
  anim::Primitive primitive;
  for (const Island& island : kIslands) {
    UvMeshData data;
    testing::add_grid(data, 6, island.uv0, island.uv1, island.origin, island.axis_u, island.axis_v);
    const auto base = static_cast<std::uint32_t>(primitive.positions.size());
    primitive.positions.insert(primitive.positions.end(), data.positions.begin(), data.positions.end());
    primitive.uvs.insert(primitive.uvs.end(), data.uvs.begin(), data.uvs.end());
    for (std::uint32_t i : data.indices) primitive.indices.push_back(base + i);
  }
  primitive.material = 0;
  model.meshes.push_back({"patches", {primitive}});
  model.materials.push_back({"coat", glm::vec4(1.0f), 0});
  model.images.push_back(random_image(kSize, kSize, 4, 31, "base"));
  anim::Image coat = random_image(kSize, kSize, 1, 32, "coat");
  for (auto& p : coat.pixels) p = static_cast<std::uint8_t>(p > 60 ? 255 : p);
  model.masks.push_back(coat);
  model.masks.push_back(random_image(kSize, kSize, 1, 33, "forehead"));
  return model;
}

TextureVariation test_variation() {
  ProceduralTexture spots;
  spots.frequency = {3.0f, 2.0f, 2.5f};
  spots.displacement = {1.0f, -4.0f, 2.0f};
  spots.threshold = 0.1f;
  spots.sharpness = 3.0f;
  spots.distortion = 0.2f;
  spots.bounds_min = {-0.4f, -5.0f, -5.0f};
  spots.bounds_max = {5.0f, 5.0f, 0.6f};
  spots.bounds_falloff = 0.15f;
  ProceduralTexture smooth;
  smooth.frequency = glm::vec3(1.3f);
  smooth.threshold = -2.0f;
  smooth.sharpness = 0.8f;
  TextureVariation v;
  v.modifiers.push_back({true, 0.6f, -0.5f, {spots, smooth}, {"coat"}});
  v.modifiers.push_back({true, -0.4f, 0.3f, {}, {"forehead"}});
  v.modifiers.push_back({false, 1.0f, -1.0f, {}, {}});
  v.modifiers.push_back({true, 0.2f, 0.1f, {}, {}});
  return v;
}

class TextureVariatorTest : public PassTest {
 protected:
  void SetUp() override {
    PassTest::SetUp();
    make(VariatorConfig{});
  }
  void TearDown() override {
    prepared_.reset();
    variator_.reset();
    PassTest::TearDown();
  }
  void make(const VariatorConfig& config) {
    prepared_.reset();
    auto variator = TextureVariator::create(resources(), info(), config);
    ASSERT_TRUE(variator.has_value()) << variator.error().message;
    variator_ = std::make_unique<TextureVariator>(std::move(variator).value());
    auto prepared = variator_->prepare(test_model());
    ASSERT_TRUE(prepared.has_value()) << prepared.error().message;
    prepared_ = std::make_unique<PreparedModel>(std::move(prepared).value());
  }
  anim::Image generate(const TextureVariation& variation, int level = 0, VariationStats* stats = nullptr) {
    auto handle = variator_->generate(*prepared_, variation, kSize, 42, stats);
    EXPECT_TRUE(handle.has_value()) << handle.error().message;
    auto image = read_texture(resources().get(*handle)->texture, 4, level);
    EXPECT_TRUE(image.has_value());
    resources().release(*handle);
    return std::move(image).value();
  }

  std::unique_ptr<TextureVariator> variator_;
  std::unique_ptr<PreparedModel> prepared_;
};

// How far a coat of test_model() is from the CPU reference of the pipeline (the formulas of
// noise.hpp, blend_reference() and colour_filter_masked(), no GL) over the islands' texels,
// leaving out those whose noise sits so near a threshold that the GPU's rounding may cut the
// other way.
struct ReferenceComparison {
  int compared = 0;
  float worst = 0.0f;
  bool covered = true;  // every compared texel has alpha 255
};

ReferenceComparison compare_with_reference(const anim::Model& model, const TextureVariation& variation,
                                           const anim::Image& out, int units) {
  ReferenceComparison result;
  const auto mask_named = [&](const std::string& name) -> const anim::Image& {
    for (const anim::Image& mask : model.masks) {
      if (mask.name == name) return mask;
    }
    ADD_FAILURE() << "no mask " << name;
    return model.masks[0];
  };
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const glm::vec2 uv{(x + 0.5f) / kSize, (y + 0.5f) / kSize};
      const Island* island = nullptr;
      for (const Island& i : kIslands) {
        if (glm::all(glm::greaterThan(uv, i.uv0 + 0.5f / kSize)) &&
            glm::all(glm::lessThan(uv, i.uv1 - 0.5f / kSize))) {
          island = &i;
        }
      }
      if (island == nullptr) continue;
      const glm::vec3 p = island->origin + uv.x * island->axis_u + uv.y * island->axis_v;
      const std::size_t at = static_cast<std::size_t>(y) * kSize + x;
      glm::vec3 c{model.images[0].pixels[4 * at] / 255.0f, model.images[0].pixels[4 * at + 1] / 255.0f,
                  model.images[0].pixels[4 * at + 2] / 255.0f};
      bool ambiguous = false;
      for (const TextureModifier& m : variation.modifiers) {
        if (!m.enabled) continue;
        std::vector<float> values;
        std::vector<MaskRole> roles;
        if (!m.procedural.empty()) {
          float united = 0.0f;
          for (const ProceduralTexture& t : m.procedural) {
            united = std::max(united, procedural_value(t, p));
            if (std::abs(simplex_noise(procedural_noise_input(t, p)) - effective_threshold(t, p)) < 2e-3f) {
              ambiguous = true;
            }
          }
          values.push_back(std::round(united * 255.0f) / 255.0f);  // the 8-bit union target
          roles.push_back(MaskRole::unite);
        }
        for (const std::string& name : m.image_masks) {
          values.push_back(mask_named(name).pixels[at] / 255.0f);
          roles.push_back(MaskRole::restrict);
        }
        const float mask = values.empty() ? 1.0f : blend_reference(values, roles, units);
        c = colour_filter_masked(c, m.lightness, m.saturation, mask);
      }
      if (ambiguous) continue;
      ++result.compared;
      for (int k = 0; k < 3; ++k)
        result.worst = std::max(result.worst, std::abs(out.pixels[4 * at + k] / 255.0f - c[k]));
      result.covered = result.covered && out.pixels[4 * at + 3] == 255;
    }
  }
  return result;
}

TEST_F(TextureVariatorTest, ChartTexelsMatchTheCpuReferenceOfThePipeline) {
  const TextureVariation variation = test_variation();
  const ReferenceComparison r =
      compare_with_reference(test_model(), variation, generate(variation), variator_->config().texture_units);
  EXPECT_TRUE(r.covered);
  EXPECT_GT(r.compared, kSize * kSize / 4);
  EXPECT_LE(r.worst, 2.0f / 255.0f);
}

// A variation with a modifier of every shape: a union restricted by two image masks, two image
// masks alone (the blender's products pass), a lone image mask, no mask, more modifiers than one
// filter draw takes (two chunks), and, on a model with more image masks than one draw multiplies
// by, a modifier with all of them (folded by the TextureBlender first).
TextureVariation every_shape(const TextureVariation& base) {
  TextureVariation variation = base;
  const TextureModifier spotted = variation.modifiers[0];
  variation.modifiers[0].image_masks = {"coat", "forehead"};
  variation.modifiers.push_back({true, 0.5f, 0.2f, {}, {"forehead", "coat"}});
  for (int i = 0; i < 6; ++i) {
    TextureModifier more = i % 2 == 0 ? spotted : variation.modifiers[1];
    more.lightness = -0.3f + 0.1f * static_cast<float>(i);
    variation.modifiers.push_back(more);
  }
  return variation;
}

anim::Model model_with_many_masks() {
  anim::Model model = test_model();
  for (int k = 0; k < 4; ++k) {
    anim::Image mask =
        random_image(kSize, kSize, 1, 40 + static_cast<std::uint32_t>(k), "extra_" + std::to_string(k));
    for (auto& p : mask.pixels) p = static_cast<std::uint8_t>(p > 40 ? 255 : p);  // mostly 1, some soft
    model.masks.push_back(mask);
  }
  return model;
}

TEST_F(TextureVariatorTest, EveryShapeOfModifierMatchesTheCpuReference) {
  const TextureVariation variation = every_shape(test_variation());
  ASSERT_GT(variation.modifiers.size(), 9u);  // two chunks of at most 8 enabled modifiers
  VariationStats stats;
  auto handle = variator_->generate(*prepared_, variation, kSize, 7, &stats);
  ASSERT_TRUE(handle.has_value()) << handle.error().message;
  resources().release(*handle);
  EXPECT_EQ(stats.draws[static_cast<int>(VariationPass::blend)], 1) << "the products of two image masks";
  EXPECT_EQ(stats.draws[static_cast<int>(VariationPass::filter)], 2);
  const int units = variator_->config().texture_units;
  const ReferenceComparison r = compare_with_reference(test_model(), variation, generate(variation), units);
  EXPECT_TRUE(r.covered);
  EXPECT_GT(r.compared, kSize * kSize / 4);
  EXPECT_LE(r.worst, 3.0f / 255.0f);

  // Three texture units: one modifier a filter draw, eleven chunks, each rounding to 8 bits (well
  // conditioned without saturation changes, which amplify the rounding of a near-grey texel).
  TextureVariation unsaturated = variation;
  for (TextureModifier& m : unsaturated.modifiers) m.saturation = 0.0f;
  make(VariatorConfig{.texture_units = 3});
  const ReferenceComparison one_each =
      compare_with_reference(test_model(), unsaturated, generate(unsaturated), units);
  EXPECT_TRUE(one_each.covered);
  EXPECT_LE(one_each.worst, 6.0f / 255.0f);

  // Image masks only, no procedural mask at all.
  TextureVariation images_only;
  images_only.modifiers.push_back({true, 0.5f, -0.3f, {}, {"coat"}});
  images_only.modifiers.push_back({true, -0.4f, 0.4f, {}, {"coat", "forehead"}});
  images_only.modifiers.push_back({true, 0.2f, 0.2f, {}, {}});
  make(VariatorConfig{});
  const ReferenceComparison images =
      compare_with_reference(test_model(), images_only, generate(images_only), units);
  EXPECT_TRUE(images.covered);
  EXPECT_LE(images.worst, 2.0f / 255.0f);
}

TEST_F(TextureVariatorTest, MoreImageMasksThanOneDrawTakesAreFoldedFirst) {
  const anim::Model model = model_with_many_masks();
  auto prepared = variator_->prepare(model);
  ASSERT_TRUE(prepared.has_value()) << prepared.error().message;
  prepared_ = std::make_unique<PreparedModel>(std::move(prepared).value());
  const std::vector<std::string> all = {"coat", "forehead", "extra_0", "extra_1", "extra_2", "extra_3"};
  ASSERT_GT(all.size(), static_cast<std::size_t>(ProceduralPass::max_restricts));
  TextureVariation variation = test_variation();
  variation.modifiers[0].image_masks = all;  // with procedural masks
  variation.modifiers[1].image_masks = all;  // image masks only
  VariationStats stats;
  auto handle = variator_->generate(*prepared_, variation, kSize, 7, &stats);
  ASSERT_TRUE(handle.has_value()) << handle.error().message;
  resources().release(*handle);
  // Six masks fold in one blender pass each (all units at once).
  EXPECT_EQ(stats.draws[static_cast<int>(VariationPass::blend)], 2);
  const ReferenceComparison r =
      compare_with_reference(model, variation, generate(variation), variator_->config().texture_units);
  EXPECT_TRUE(r.covered);
  EXPECT_GT(r.compared, kSize * kSize / 8);
  EXPECT_LE(r.worst, 3.0f / 255.0f);
}

TEST_F(TextureVariatorTest, SameInputsGiveABitIdenticalTexture) {
  const TextureVariation variation = test_variation();
  const anim::Image first = generate(variation);
  const anim::Image first_mip = generate(variation, 3);
  // The second round reuses pooled targets that still hold the first round's pixels.
  const anim::Image second = generate(variation);
  const anim::Image second_mip = generate(variation, 3);
  EXPECT_EQ(first.pixels, second.pixels);
  EXPECT_EQ(first_mip.pixels, second_mip.pixels);
  EXPECT_EQ(first_mip.width, kSize / 8);
  TextureVariation other = variation;
  other.modifiers[0].procedural[0].displacement.x += 3.0f;
  EXPECT_NE(generate(other).pixels, first.pixels);
}

TEST_F(TextureVariatorTest, OutputIsAssignedAndIntermediatesGoBack) {
  VariationStats stats;
  auto handle = variator_->generate(*prepared_, test_variation(), kSize, 7, &stats, true);
  ASSERT_TRUE(handle.has_value()) << handle.error().message;
  EXPECT_EQ(resources().state(*handle), TargetState::assigned);
  EXPECT_EQ(resources().owner(*handle), 7u);
  EXPECT_EQ(resources().get(*handle)->key.format, TextureFormat::rgba8);
  EXPECT_TRUE(resources().get(*handle)->key.mipmapped);
  EXPECT_EQ(resources().stats().intermediate.targets, 0u);
  // Assigned: the output, and the prepared model's position map for this size.
  EXPECT_EQ(resources().stats().assigned.targets, 2u);
  for (TargetHandle held : resources().held()) {
    EXPECT_TRUE(held == *handle || resources().owner(held) == PreparedModel::cache_owner);
  }
  EXPECT_EQ(stats.draws[static_cast<int>(VariationPass::procedural)], 1);  // two masks, one union
  // The union is multiplied by the coat as it is drawn; the forehead is read where it lies.
  EXPECT_EQ(stats.draws[static_cast<int>(VariationPass::blend)], 0);
  EXPECT_EQ(stats.draws[static_cast<int>(VariationPass::filter)],
            1);  // three modifiers in one draw, dilating
  EXPECT_EQ(stats.draws[static_cast<int>(VariationPass::mipmaps)], 1);
  EXPECT_GT(stats.procedural_texels, 0u);
  resources().release(*handle);
  EXPECT_EQ(resources().stats().assigned.targets, 1u);
  prepared_.reset();
  EXPECT_EQ(resources().stats().assigned.targets, 0u);
}

TEST_F(TextureVariatorTest, HalfResolutionMasksStayClose) {
  TextureVariation variation;
  ProceduralTexture smooth;
  smooth.frequency = glm::vec3(0.8f);
  smooth.threshold = -2.0f;
  smooth.sharpness = 1.0f;
  variation.modifiers.push_back({true, 0.8f, -0.5f, {smooth}, {}});
  const anim::Image full = generate(variation);
  make(VariatorConfig{.mask_downscale = 2});
  const anim::Image half = generate(variation);
  long long total = 0;
  int compared = 0;
  for (std::size_t t = 0; t < full.pixels.size() / 4; ++t) {
    if (full.pixels[4 * t + 3] != 255) continue;
    ++compared;
    for (int c = 0; c < 3; ++c) total += std::abs(full.pixels[4 * t + c] - half.pixels[4 * t + c]);
  }
  ASSERT_GT(compared, 0);
  EXPECT_LT(static_cast<double>(total) / (3.0 * compared), 3.0);  // a smooth mask loses little
}

TEST_F(TextureVariatorTest, UnionsShareTheChannelsOfOneMaskTarget) {
  // Three modifiers with procedural masks: their unions go to the channels of one RGBA target.
  TextureVariation variation = test_variation();
  ProceduralTexture blotch;
  blotch.frequency = glm::vec3(2.2f);
  blotch.displacement = {-3.0f, 2.0f, 5.0f};
  blotch.threshold = 0.0f;
  blotch.sharpness = 4.0f;
  variation.modifiers[1].procedural.push_back(blotch);
  blotch.displacement.x += 7.0f;
  blotch.bounds_max.y = 1.0f;
  variation.modifiers[3].procedural.push_back(blotch);
  VariationStats stats;
  auto handle = variator_->generate(*prepared_, variation, kSize, 7, &stats);
  ASSERT_TRUE(handle.has_value()) << handle.error().message;
  resources().release(*handle);
  EXPECT_EQ(stats.draws[static_cast<int>(VariationPass::blend)], 0);
  EXPECT_EQ(stats.draws[static_cast<int>(VariationPass::procedural)], 3);
  const anim::Image shared = generate(variation);
  const ReferenceComparison r =
      compare_with_reference(test_model(), variation, shared, variator_->config().texture_units);
  EXPECT_TRUE(r.covered);
  EXPECT_GT(r.compared, kSize * kSize / 4);
  EXPECT_LE(r.worst, 2.0f / 255.0f);
  EXPECT_NE(shared.pixels, generate(test_variation()).pixels);
}

// With masks made at half size the unions are drawn alone and the filter multiplies each by its
// image masks at full size; every shape of modifier stays near the full-size coat.
TEST_F(TextureVariatorTest, HalfSizeMasksInEveryShapeStayNearFullSize) {
  const TextureVariation variation = every_shape(test_variation());
  const anim::Image full = generate(variation);
  make(VariatorConfig{.mask_downscale = 2});
  const anim::Image half = generate(variation);
  EXPECT_NE(half.pixels, full.pixels);
  long long total = 0;
  int compared = 0;
  for (std::size_t t = 0; t < full.pixels.size() / 4; ++t) {
    if (full.pixels[4 * t + 3] != 255) continue;
    ++compared;
    EXPECT_EQ(half.pixels[4 * t + 3], 255);
    for (int c = 0; c < 3; ++c) total += std::abs(full.pixels[4 * t + c] - half.pixels[4 * t + c]);
  }
  ASSERT_GT(compared, 0);
  EXPECT_LT(static_cast<double>(total) / (3.0 * compared), 6.0);
  auto odd = variator_->generate(*prepared_, variation, kSize + 1, 7);
  ASSERT_FALSE(odd.has_value());
  EXPECT_EQ(odd.error().message, "texture variation: size: 65 is not a multiple of the mask scale 2");
}

TEST_F(TextureVariatorTest, ChunksOfOneModifierEqualOneDrawUpToRounding) {
  // Without saturation changes the filter is well conditioned, so the 8-bit rounding between
  // one draw per modifier (three texture units) moves a channel by at most a step or two (a
  // saturation boost of a near-grey texel would amplify it: that is the reason for one draw).
  TextureVariation variation = test_variation();
  for (TextureModifier& m : variation.modifiers) m.saturation = 0.0f;
  const anim::Image fused = generate(variation);
  make(VariatorConfig{.texture_units = 3});
  const anim::Image plain = generate(variation);
  int worst = 0;
  for (std::size_t i = 0; i < fused.pixels.size(); ++i)
    worst = std::max(worst, std::abs(fused.pixels[i] - plain.pixels[i]));
  EXPECT_LE(worst, 2);
  EXPECT_NE(fused.pixels, test_model().images[0].pixels);
}

TEST_F(TextureVariatorTest, MarginAroundChartsIsFilled) {
  const anim::Image out = generate(test_variation());
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const glm::vec2 uv{(x + 0.5f) / kSize, (y + 0.5f) / kSize};
      for (const Island& i : kIslands) {
        // Texel centres up to 8 texels (less one for the chart's own edge) outside an island.
        const glm::vec2 lo = i.uv0 - 7.0f / kSize;
        const glm::vec2 hi = i.uv1 + 7.0f / kSize;
        if (glm::all(glm::greaterThan(uv, lo)) && glm::all(glm::lessThan(uv, hi))) {
          ASSERT_EQ(out.pixels[4 * (static_cast<std::size_t>(y) * kSize + x) + 3], 255) << x << ", " << y;
        }
      }
    }
  }
}

TEST_F(TextureVariatorTest, MipLevelsDownToAnEighthSeeNoUncoveredTexelAcrossASeam) {
  // Level 3 (an eighth of the size: 128² from 1024²) averages 8 × 8 texels: wherever that
  // footprint holds a chart texel, the dilated margin must fill all of it.
  const anim::Image level0 = generate(test_variation());
  const anim::Image level3 = generate(test_variation(), 3);
  ASSERT_EQ(level3.width, kSize / 8);
  int checked = 0;
  for (int y = 0; y < level3.height; ++y) {
    for (int x = 0; x < level3.width; ++x) {
      bool touches_chart = false;
      for (int fy = 8 * y; fy < 8 * y + 8; ++fy) {
        for (int fx = 8 * x; fx < 8 * x + 8; ++fx) {
          const glm::vec2 uv{(fx + 0.5f) / kSize, (fy + 0.5f) / kSize};
          for (const Island& i : kIslands) {
            if (glm::all(glm::greaterThan(uv, i.uv0 + 0.5f / kSize)) &&
                glm::all(glm::lessThan(uv, i.uv1 - 0.5f / kSize))) {
              touches_chart = true;
            }
          }
        }
      }
      if (!touches_chart) continue;
      ++checked;
      ASSERT_EQ(level3.pixels[4 * (static_cast<std::size_t>(y) * level3.width + x) + 3], 255)
          << x << ", " << y;
    }
  }
  EXPECT_GT(checked, 20);
  // The margin takes chart colours: a filled texel off the islands has the colour of an island
  // texel (or one on its edge, which the rasteriser may cover) within 8 texels.
  const auto on_island = [](int x, int y) {
    const glm::vec2 uv{(x + 0.5f) / kSize, (y + 0.5f) / kSize};
    for (const Island& i : kIslands) {
      if (glm::all(glm::greaterThan(uv, i.uv0 - 1.0f / kSize)) &&
          glm::all(glm::lessThan(uv, i.uv1 + 1.0f / kSize))) {
        return true;
      }
    }
    return false;
  };
  const auto rgb = [&](int x, int y) {
    const std::size_t at = 4 * (static_cast<std::size_t>(y) * kSize + x);
    return glm::ivec3(level0.pixels[at], level0.pixels[at + 1], level0.pixels[at + 2]);
  };
  int margin = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      if (on_island(x, y) || level0.pixels[4 * (static_cast<std::size_t>(y) * kSize + x) + 3] != 255)
        continue;
      bool found = false;
      for (int qy = std::max(0, y - 8); qy <= std::min(kSize - 1, y + 8) && !found; ++qy) {
        for (int qx = std::max(0, x - 8); qx <= std::min(kSize - 1, x + 8) && !found; ++qx) {
          found = on_island(qx, qy) && rgb(qx, qy) == rgb(x, y);
        }
      }
      ++margin;
      ASSERT_TRUE(found) << x << ", " << y;
    }
  }
  EXPECT_GT(margin, 100);
}

TEST_F(TextureVariatorTest, BadInputsAreClearErrors) {
  const TextureVariation variation = test_variation();
  auto zero = variator_->generate(*prepared_, variation, 0, 1);
  ASSERT_FALSE(zero.has_value());
  EXPECT_EQ(zero.error().message, "texture variation: size: 0 (must be positive)");
  auto no_owner = variator_->generate(*prepared_, variation, kSize, 0);
  ASSERT_FALSE(no_owner.has_value());
  EXPECT_NE(no_owner.error().message.find("owner"), std::string::npos);

  TextureVariation missing = variation;
  missing.modifiers[1].image_masks = {"mane_tail"};
  auto unknown = variator_->generate(*prepared_, missing, kSize, 1);
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.error().message,
            "texture variation: modifier 1: image mask 'mane_tail': the model has no such mask (it has: "
            "coat, forehead)");

  TextureVariation inverted = variation;
  inverted.modifiers[0].procedural[0].bounds_min.y = 9.0f;
  auto bounds = variator_->generate(*prepared_, inverted, kSize, 1);
  ASSERT_FALSE(bounds.has_value());
  EXPECT_NE(bounds.error().message.find("procedural 0: bounds"), std::string::npos) << bounds.error().message;
  EXPECT_EQ(resources().held().size(), 0u) << "a failed generate leaves nothing acquired";

  auto units =
      TextureVariator::create(resources(), info(), {.texture_units = info().max_texture_image_units + 1});
  ASSERT_FALSE(units.has_value());
  EXPECT_NE(units.error().message.find("requested but the GPU has"), std::string::npos)
      << units.error().message;

  anim::Model no_uvs = test_model();
  no_uvs.meshes[0].primitives[0].uvs.clear();
  auto prepared = variator_->prepare(no_uvs);
  ASSERT_FALSE(prepared.has_value());
  EXPECT_EQ(prepared.error().message,
            "mesh 'patches' primitive 0: uvs: no TEXCOORD_0 (herd paints coats and their masks in UV space)");

  // No base-colour texture: the flat coat of the material's colour, varied like any other.
  anim::Model no_base = test_model();
  no_base.materials[0].base_color_texture = -1;
  no_base.materials[0].base_color = glm::vec4(0.5f, 0.25f, 0.125f, 1.0f);
  auto base = variator_->prepare(no_base);
  ASSERT_TRUE(base.has_value()) << base.error().message;
  EXPECT_EQ(base->base_width(), default_flat_coat_size);

  anim::Model empty_mask = test_model();
  empty_mask.masks[1].pixels.clear();
  EXPECT_FALSE(variator_->prepare(empty_mask).has_value());
}

// What a frame of the caller's own drawing might leave behind between two steps of a job.
void scribble_between_steps(ResourceManager& resources) {
  auto other = resources.acquire(TargetKey{16, 16, TextureFormat::rgba8, false});
  ASSERT_TRUE(other.has_value());
  glBindFramebuffer(GL_FRAMEBUFFER, resources.get(*other)->framebuffer);
  glViewport(0, 0, 16, 16);
  const float red[4] = {1.0f, 0.0f, 0.0f, 1.0f};
  glClearBufferfv(GL_COLOR, 0, red);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, 3, 3);
  glColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_FALSE);
  resources.release(*other);
}

TEST_F(TextureVariatorTest, AJobSpreadOverStepsGivesTheSameTextureAsGenerate) {
  // Masks in two layers (one shared RGBA mask target); then one filter draw per modifier (three
  // texture units: several chunks, a spare target).
  TextureVariation variation = test_variation();
  ProceduralTexture blotch;
  blotch.frequency = glm::vec3(2.2f);
  blotch.threshold = 0.0f;
  blotch.sharpness = 4.0f;
  variation.modifiers[3].procedural.push_back(blotch);
  const VariatorConfig configs[] = {{}, {.texture_units = 3}};
  // Masks, filter draws (the dilating one in default_filter_slices steps), mipmaps.
  const int expected_steps[] = {2 + 3 + 1, 2 + (2 + 3) + 1};
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c);
    make(configs[c]);
    const anim::Image whole = generate(variation);
    VariationStats whole_stats;
    auto counted = variator_->generate(*prepared_, variation, kSize, 42, &whole_stats);
    ASSERT_TRUE(counted.has_value());
    resources().release(*counted);
    const std::size_t held_before = resources().held().size();
    auto job = variator_->begin(*prepared_, variation, kSize, 42);
    ASSERT_TRUE(job.has_value()) << job.error().message;
    EXPECT_EQ(job->steps_total(), expected_steps[c]);
    EXPECT_FALSE(job->take()) << "nothing to take before the last step";
    int steps = 0;
    while (!job->done()) {
      ASSERT_TRUE(job->step());
      ++steps;
      EXPECT_EQ(job->steps_done(), steps);
      scribble_between_steps(resources());
    }
    EXPECT_FALSE(job->failed());
    EXPECT_EQ(steps, job->steps_total());
    const TargetHandle texture = job->take();
    ASSERT_TRUE(texture);
    EXPECT_FALSE(job->take()) << "a texture is taken once";
    EXPECT_EQ(resources().owner(texture), 42u);
    EXPECT_EQ(job->stats().draws, whole_stats.draws) << "the same passes, each drawn once";
    EXPECT_EQ(job->stats().draws[static_cast<int>(VariationPass::procedural)], 2);
    EXPECT_EQ(resources().held().size(), held_before + 1) << "the job holds only its output once finished";
    auto image = read_texture(resources().get(texture)->texture, 4, 0);
    ASSERT_TRUE(image.has_value());
    EXPECT_EQ(image->pixels, whole.pixels);
    resources().release(texture);
  }
}

// A job from begin() draws the dilating filter in filter_slices steps; generate() draws it in
// one; the texels are the same.
TEST_F(TextureVariatorTest, TheFilterInSlicesGivesTheSameTexture) {
  ASSERT_EQ(variator_->config().filter_slices, default_filter_slices);
  VariationStats stats;
  const anim::Image whole = generate(test_variation(), 0, &stats);
  EXPECT_EQ(stats.steps, 1 + 1 + 1) << "generate(): one mask step, the filter in one, the mipmaps";
  for (int slices : {1, 2, 3, 7}) {
    make(VariatorConfig{.filter_slices = slices});
    auto job = variator_->begin(*prepared_, test_variation(), kSize, 42);
    ASSERT_TRUE(job.has_value());
    EXPECT_EQ(job->steps_total(), 1 + slices + 1) << "one mask step, the filter's slices, the mipmaps";
    while (!job->done()) ASSERT_TRUE(job->step().has_value());
    EXPECT_EQ(job->stats().steps, job->steps_total());
    const TargetHandle texture = job->take();
    auto image = read_texture(resources().get(texture)->texture, 4, 0);
    ASSERT_TRUE(image.has_value());
    EXPECT_EQ(image->pixels, whole.pixels) << slices << " slices";
    resources().release(texture);
  }
  EXPECT_FALSE(TextureVariator::create(resources(), info(), {.filter_slices = -1}).has_value());
}

// Every level of a compressed texture, its blocks as GL stores them, level after level.
std::vector<std::uint8_t> compressed_blocks(std::uint32_t texture) {
  GLint levels = 0;
  glGetTextureParameteriv(texture, GL_TEXTURE_IMMUTABLE_LEVELS, &levels);
  std::vector<std::uint8_t> all;
  for (int level = 0; level < levels; ++level) {
    GLint bytes = 0;
    glGetTextureLevelParameteriv(texture, level, GL_TEXTURE_COMPRESSED_IMAGE_SIZE, &bytes);
    std::vector<std::uint8_t> blocks(static_cast<std::size_t>(bytes));
    glGetCompressedTextureImage(texture, level, bytes, blocks.data());
    all.insert(all.end(), blocks.begin(), blocks.end());
  }
  return all;
}

// With a compressed coat format the encoding is the job's last steps (issue 18): the job hands
// over a BC1 (BC7) target of every level whose blocks are the RGBA8 coat's encoded at once,
// however the encoding is sliced, and the RGBA8 coat goes back to the pool.
TEST_F(TextureVariatorTest, ACompressedCoatFormatEncodesAsTheJobsLastSteps) {
  auto rgba8 = variator_->generate(*prepared_, test_variation(), kSize, 42);
  ASSERT_TRUE(rgba8.has_value()) << rgba8.error().message;
  const int rgba8_steps = variator_->begin(*prepared_, test_variation(), kSize, 42)->steps_total();
  auto encoder = CoatEncoder::create();
  ASSERT_TRUE(encoder.has_value()) << encoder.error().message;
  for (CoatFormat format : {CoatFormat::bc1, CoatFormat::bc7}) {
    SCOPED_TRACE(std::string(to_string(format)));
    const TargetKey key{kSize, kSize, texture_format(format), true};
    auto expected_target = resources().acquire(key);
    ASSERT_TRUE(expected_target.has_value());
    ASSERT_TRUE(encoder->encode(resources().get(*rgba8)->texture, kSize, format,
                                resources().get(*expected_target)->texture, 0));
    const std::vector<std::uint8_t> expected = compressed_blocks(resources().get(*expected_target)->texture);
    resources().release(*expected_target);
    ASSERT_EQ(expected.size(), target_bytes(key));
    for (int slices : {1, 3, 5}) {  // 16 block rows: 5 slices are uneven
      SCOPED_TRACE(slices);
      make(VariatorConfig{.coat_format = format, .encode_slices = slices});
      auto whole = variator_->generate(*prepared_, test_variation(), kSize, 42);  // the size's caches too
      ASSERT_TRUE(whole.has_value());
      EXPECT_EQ(compressed_blocks(resources().get(*whole)->texture), expected) << "generate() encodes too";
      resources().release(*whole);
      const std::size_t held_before = resources().held().size();
      auto job = variator_->begin(*prepared_, test_variation(), kSize, 42);
      ASSERT_TRUE(job.has_value()) << job.error().message;
      EXPECT_EQ(job->steps_total(), rgba8_steps + slices);
      while (!job->done()) {
        ASSERT_TRUE(job->step());
        scribble_between_steps(resources());
      }
      const TargetHandle texture = job->take();
      ASSERT_TRUE(texture);
      EXPECT_EQ(resources().owner(texture), 42u);
      EXPECT_EQ(resources().get(texture)->key, key);
      EXPECT_EQ(resources().held().size(), held_before + 1) << "the RGBA8 coat went back";
      EXPECT_GT(job->stats().draws[static_cast<int>(VariationPass::encode)], 0);
      EXPECT_EQ(compressed_blocks(resources().get(texture)->texture), expected);
      resources().release(texture);
    }
  }
  resources().release(*rgba8);
  EXPECT_FALSE(TextureVariator::create(resources(), info(), {.encode_slices = -1}).has_value());
}

TEST_F(TextureVariatorTest, AJobLeftHalfWayReleasesWhatItHolds) {
  (void)generate(test_variation());  // the size's caches, kept by the prepared model
  const std::size_t held_before = resources().held().size();
  {
    auto job = variator_->begin(*prepared_, test_variation(), kSize, 9);
    ASSERT_TRUE(job.has_value()) << job.error().message;
    ASSERT_TRUE(job->step());  // the masks: a mask target and the output are held now
    EXPECT_GT(resources().held().size(), held_before);
    VariationJob moved = std::move(job).value();
    EXPECT_FALSE(moved.done());
  }
  EXPECT_EQ(resources().held().size(), held_before);
  EXPECT_EQ(resources().stats().intermediate.targets, 0u);

  auto finished = variator_->begin(*prepared_, test_variation(), kSize, 9);
  ASSERT_TRUE(finished.has_value());
  while (!finished->done()) ASSERT_TRUE(finished->step());
  finished = variator_->begin(*prepared_, test_variation(), kSize, 10);  // the untaken output goes back
  ASSERT_TRUE(finished.has_value());
  EXPECT_EQ(resources().held().size(), held_before + 1);
}

TEST_F(TextureVariatorTest, BeginChecksWhatGenerateChecks) {
  auto zero = variator_->begin(*prepared_, test_variation(), 0, 1);
  ASSERT_FALSE(zero.has_value());
  EXPECT_EQ(zero.error().message, "texture variation: size: 0 (must be positive)");
  auto no_owner = variator_->begin(*prepared_, test_variation(), kSize, 0);
  ASSERT_FALSE(no_owner.has_value());
  EXPECT_EQ(resources().held().size(), 0u);
}

// generate_over(): the modifiers applied over a coat the variator made, as a tool layers its own
// over a recipe's. Over a coat of the first modifiers, the rest give what all of them give at
// once, up to the rounding of the coat between the two (8 bits a channel).
TEST_F(TextureVariatorTest, ModifiersOverAMadeCoatGiveWhatTheyGiveAllAtOnce) {
  const TextureVariation all = test_variation();
  TextureVariation first;
  first.modifiers.assign(all.modifiers.begin(), all.modifiers.begin() + 2);
  TextureVariation rest;
  rest.modifiers.assign(all.modifiers.begin() + 2, all.modifiers.end());
  auto under = variator_->generate(*prepared_, first, kSize, 5);
  ASSERT_TRUE(under.has_value()) << under.error().message;
  const std::uint32_t source = resources().get(*under)->texture;
  auto over = variator_->generate_over(*prepared_, source, rest, kSize, 6);
  ASSERT_TRUE(over.has_value()) << over.error().message;
  auto layered = read_texture(resources().get(*over)->texture, 4);
  ASSERT_TRUE(layered.has_value());
  const anim::Image at_once = generate(all);
  int compared = 0;
  int worst = 0;
  for (std::size_t t = 0; t < at_once.pixels.size() / 4; ++t) {
    if (at_once.pixels[4 * t + 3] != 255) continue;
    ++compared;
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(at_once.pixels[4 * t + c] - layered->pixels[4 * t + c]));
  }
  EXPECT_GT(compared, 1000);
  // The coat between is rounded to 8 bits, and the filters after it raise the contrast.
  EXPECT_LE(worst, 3);
  resources().release(*over);

  // No modifiers over it: the coat as it was, on the charts.
  auto same = variator_->generate_over(*prepared_, source, TextureVariation{}, kSize, 6);
  ASSERT_TRUE(same.has_value()) << same.error().message;
  auto copied = read_texture(resources().get(*same)->texture, 4);
  auto original = read_texture(source, 4);
  ASSERT_TRUE(copied.has_value() && original.has_value());
  for (std::size_t t = 0; t < original->pixels.size() / 4; ++t) {
    if (original->pixels[4 * t + 3] != 255) continue;
    for (int c = 0; c < 3; ++c) ASSERT_EQ(copied->pixels[4 * t + c], original->pixels[4 * t + c]) << "texel " << t;
  }
  resources().release(*same);

  // Over a source of another size, it is sampled as a base of another size is: the half-size
  // coat is the full one's average of each 2x2, up to rounding.
  auto half = variator_->generate_over(*prepared_, source, TextureVariation{}, kSize / 2, 6);
  ASSERT_TRUE(half.has_value()) << half.error().message;
  auto small = read_texture(resources().get(*half)->texture, 4);
  ASSERT_TRUE(small.has_value());
  EXPECT_EQ(small->width, kSize / 2);
  int off = 0;
  int compared_half = 0;
  for (int y = 0; y < kSize / 2; ++y) {
    for (int x = 0; x < kSize / 2; ++x) {
      // Inside an island by a texel of the full coat all round (a coat's alpha marks its seam
      // margin too, so it cannot tell the charts).
      const glm::vec2 uv{(x + 0.5f) / (kSize / 2), (y + 0.5f) / (kSize / 2)};
      bool inside = false;
      for (const Island& i : kIslands) {
        inside = inside || (glm::all(glm::greaterThan(uv, i.uv0 + 2.0f / kSize)) &&
                            glm::all(glm::lessThan(uv, i.uv1 - 2.0f / kSize)));
      }
      if (!inside) continue;
      ++compared_half;
      int sum[3] = {};
      for (int dy = 0; dy < 2; ++dy) {
        for (int dx = 0; dx < 2; ++dx) {
          const std::size_t t = static_cast<std::size_t>((2 * y + dy) * kSize + 2 * x + dx);
          for (int c = 0; c < 3; ++c) sum[c] += original->pixels[4 * t + c];
        }
      }
      const std::size_t t = static_cast<std::size_t>(y * (kSize / 2) + x);
      for (int c = 0; c < 3; ++c) off = std::max(off, std::abs(small->pixels[4 * t + c] - (sum[c] + 2) / 4));
    }
  }
  EXPECT_GT(compared_half, 200);
  EXPECT_LE(off, 2);
  resources().release(*half);

  const std::size_t held = resources().held().size();
  auto mask = variator_->mask(*prepared_, test_variation().modifiers[0], kSize, 7);
  ASSERT_TRUE(mask.has_value());
  auto wrong = variator_->generate_over(*prepared_, resources().get(*mask)->texture, rest, kSize, 6);
  ASSERT_FALSE(wrong.has_value());
  EXPECT_EQ(wrong.error().message, "texture variation: source: not an RGBA8 texture (1 channel)");
  resources().release(*mask);
  EXPECT_EQ(resources().held().size(), held) << "a refused source acquires nothing";
  resources().release(*under);
}

// mask(): the union of a modifier's procedural textures times its image masks, as the CPU
// reference computes it, in an R8 target that View texture shows grey.
TEST_F(TextureVariatorTest, TheMaskOfAModifierMatchesTheCpuReference) {
  const TextureModifier modifier = test_variation().modifiers[0];  // two textures, restricted by "coat"
  auto handle = variator_->mask(*prepared_, modifier, kSize, 7);
  ASSERT_TRUE(handle.has_value()) << handle.error().message;
  EXPECT_EQ(resources().get(*handle)->key.format, TextureFormat::r8);
  auto image = read_texture(resources().get(*handle)->texture, 1);
  ASSERT_TRUE(image.has_value()) << image.error().message;
  const anim::Model model = test_model();
  const anim::Image& coat = model.masks[0];
  int compared = 0;
  int lit = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const glm::vec2 uv{(x + 0.5f) / kSize, (y + 0.5f) / kSize};
      const Island* island = nullptr;
      for (const Island& i : kIslands) {
        if (glm::all(glm::greaterThan(uv, i.uv0 + 0.5f / kSize)) && glm::all(glm::lessThan(uv, i.uv1 - 0.5f / kSize)))
          island = &i;
      }
      if (island == nullptr) continue;
      const glm::vec3 p = island->origin + uv.x * island->axis_u + uv.y * island->axis_v;
      float united = 0.0f;
      bool ambiguous = false;
      for (const ProceduralTexture& t : modifier.procedural) {
        united = std::max(united, procedural_value(t, p));
        ambiguous = ambiguous ||
                    std::abs(simplex_noise(procedural_noise_input(t, p)) - effective_threshold(t, p)) < 2e-3f;
      }
      if (ambiguous) continue;
      const std::size_t at = static_cast<std::size_t>(y) * kSize + static_cast<std::size_t>(x);
      const float expected = std::round(united * 255.0f) / 255.0f * (coat.pixels[at] / 255.0f);
      EXPECT_NEAR(image->pixels[at] / 255.0f, expected, 2.5f / 255.0f) << "texel " << x << "," << y;
      ++compared;
      lit += image->pixels[at] > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(compared, 500);
  EXPECT_GT(lit, 50) << "the mask shows spots";
  resources().release(*handle);

  // Shown grey: its red in every channel while swizzled, as it was once put back.
  auto grey = variator_->mask(*prepared_, modifier, kSize, 7);
  ASSERT_TRUE(grey.has_value());
  const std::uint32_t texture = resources().get(*grey)->texture;
  gl::show_red_as_grey(texture);
  GLint swizzle[4] = {};
  glGetTextureParameteriv(texture, GL_TEXTURE_SWIZZLE_RGBA, swizzle);
  EXPECT_EQ(swizzle[1], GL_RED);
  EXPECT_EQ(swizzle[3], GL_ONE);
  gl::show_red_as_grey(texture, false);
  glGetTextureParameteriv(texture, GL_TEXTURE_SWIZZLE_RGBA, swizzle);
  EXPECT_EQ(swizzle[1], GL_GREEN);
  EXPECT_EQ(swizzle[3], GL_ALPHA);
  resources().release(*grey);
}

TEST_F(TextureVariatorTest, AMaskOfNoProceduralTextureOrABadSizeIsAClearError) {
  const TextureModifier plain{true, 0.5f, 0.0f, {}, {"coat"}};
  auto none = variator_->mask(*prepared_, plain, kSize, 7);
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error().message, "texture variation: mask: the modifier has no procedural texture");
  auto zero = variator_->mask(*prepared_, test_variation().modifiers[0], 0, 7);
  ASSERT_FALSE(zero.has_value());
  EXPECT_EQ(zero.error().message, "texture variation: size: 0 (must be positive)");
  TextureModifier unknown = test_variation().modifiers[0];
  unknown.image_masks = {"mane_tail"};
  EXPECT_FALSE(variator_->mask(*prepared_, unknown, kSize, 7).has_value());
  EXPECT_EQ(resources().held().size(), 0u);
}

}  // namespace
}  // namespace herd::render
