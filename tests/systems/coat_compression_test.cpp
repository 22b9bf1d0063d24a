// Compressed coats of the parade (issue 18 §1): the GPU encoder's layers, decoded by GL, against
// the uncompressed coats over their charts.
#include <gtest/gtest.h>

#include "gpu_test_support.hpp"
#include "herd/anim/horse.hpp"
#include "herd/render/coat_encoder.hpp"
#include "herd/render/image_io.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/random.hpp"
#include "herd/systems/recipe.hpp"

namespace herd::systems {
namespace {

using gpu_test::GpuSystemsTest;

// Twenty parade coats, each encoded in both formats into a layer of its own: the quality
// bounds, BC1 ≥ 34 dB and BC7 ≥ 42 dB over the chart texels; BC7 better than BC1; and each
// layer is its own coat (one encoded into another's layer would be far off).
TEST_F(GpuSystemsTest, TwentyParadeCoatsCompressWithinTheQualityBounds) {
  auto recipe = builtin_recipe();
  ASSERT_TRUE(recipe.has_value());
  auto encoder = render::CoatEncoder::create();
  ASSERT_TRUE(encoder.has_value()) << encoder.error().message;
  constexpr int size = gpu_test::kTextureSize;
  constexpr int coats = 20;
  const render::gl::Texture bc1 = render::create_coat_layers(size, render::CoatFormat::bc1, coats);
  const render::gl::Texture bc7 = render::create_coat_layers(size, render::CoatFormat::bc7, coats);
  std::vector<anim::Image> originals, from_bc1, from_bc7;
  for (int i = 0; i < coats; ++i) {
    const HorseRoll roll = roll_horse(*recipe, horse_seed(31, static_cast<std::uint64_t>(i)));
    auto coat = variator_->generate(*prepared_, roll.texture, size, 1);
    ASSERT_TRUE(coat.has_value()) << coat.error().message;
    const std::uint32_t texture = resources->get(*coat)->texture;
    ASSERT_TRUE(encoder->encode(texture, size, render::CoatFormat::bc1, bc1.id(), i));
    ASSERT_TRUE(encoder->encode(texture, size, render::CoatFormat::bc7, bc7.id(), i));
    auto original = render::read_texture(texture, 4, 0);
    ASSERT_TRUE(original.has_value());
    originals.push_back(std::move(original).value());
    resources->release(*coat);
  }
  for (int i = 0; i < coats; ++i) {
    auto a = render::read_coat_layer(bc1.id(), size, 0, i);
    auto b = render::read_coat_layer(bc7.id(), size, 0, i);
    ASSERT_TRUE(a && b);
    from_bc1.push_back(std::move(a).value());
    from_bc7.push_back(std::move(b).value());
  }
  const double psnr_bc1 = render::chart_psnr(originals, from_bc1);
  const double psnr_bc7 = render::chart_psnr(originals, from_bc7);
  EXPECT_GE(psnr_bc1, 34.0);
  EXPECT_GE(psnr_bc7, 42.0);
  EXPECT_GT(psnr_bc7, psnr_bc1);
  const std::vector<anim::Image> shifted(from_bc1.begin() + 1, from_bc1.end());
  EXPECT_LT(render::chart_psnr(std::span(originals).first(coats - 1), shifted), 30.0);
  RecordProperty("psnr_bc1_db", std::to_string(psnr_bc1));
  RecordProperty("psnr_bc7_db", std::to_string(psnr_bc7));
}

}  // namespace
}  // namespace herd::systems

namespace herd::systems {
namespace {

// A horse that changes size class keeps its coat (issue 18 §2): the coat made at half the size
// from the same roll matches the full-size coat's level 1 over the chart texels: those both coats
// cover (a coat's alpha is 255 on its charts and on its seam margin, which is 8 texels whatever
// the size, so twice as wide at half the size, where level 1 of the larger coat is already empty).
TEST_F(GpuSystemsTest, ACoatMadeAtHalfTheSizeMatchesTheFullCoatsMipLevel) {
  auto recipe = builtin_recipe();
  ASSERT_TRUE(recipe.has_value());
  const anim::Model horse = anim::build_horse(1024);
  auto prepared = variator_->prepare(horse);
  ASSERT_TRUE(prepared.has_value()) << prepared.error().message;
  for (int size : {1024, 512, 256}) {
    std::vector<anim::Image> halves, levels;
    for (int i = 0; i < 6; ++i) {
      const HorseRoll roll = roll_horse(*recipe, horse_seed(47, static_cast<std::uint64_t>(i)));
      auto full = variator_->generate(*prepared, roll.texture, size, 1);
      auto half = variator_->generate(*prepared, roll.texture, size / 2, 1);
      ASSERT_TRUE(full && half);
      auto level = render::read_texture(resources->get(*full)->texture, 4, 1);
      auto small = render::read_texture(resources->get(*half)->texture, 4, 0);
      resources->release(*full);
      resources->release(*half);
      ASSERT_TRUE(level && small);
      for (std::size_t t = 3; t < small->pixels.size(); t += 4) {
        if (level->pixels[t] != 255) small->pixels[t] = 0;  // counted where both cover
      }
      levels.push_back(std::move(level).value());
      halves.push_back(std::move(small).value());
    }
    const double psnr = render::chart_psnr(halves, levels);
    RecordProperty("psnr_db_" + std::to_string(size) + "_to_" + std::to_string(size / 2),
                   std::to_string(psnr));
    // Measured on llvmpipe: 39.3, 35.9 and 31.7 dB (the smaller the coat, the more of it lies
    // near a seam or a mask's edge).
    EXPECT_GE(psnr, 30.0) << size << " to " << size / 2;
  }
}

}  // namespace
}  // namespace herd::systems
