#include "herd/render/mipmap_pass.hpp"

#include <bit>
#include <cmath>
#include <cstdlib>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include "herd/render/dilation_pass.hpp"
#include "herd/render/image_io.hpp"
#include "pass_test_support.hpp"

namespace herd::render {
namespace {

using testing::PassTest;
using testing::random_image;

class MipmapPassTest : public PassTest {
 protected:
  // A mipmapped RGBA8 target holding `image` at level 0.
  TargetHandle upload(const anim::Image& image) {
    auto target = resources().acquire({image.width, image.height, TextureFormat::rgba8, true});
    EXPECT_TRUE(target.has_value());
    glTextureSubImage2D(resources().get(*target)->texture, 0, 0, 0, image.width, image.height, GL_RGBA,
                        GL_UNSIGNED_BYTE, image.pixels.data());
    return *target;
  }
};

// The level below `above`: each texel the mean of its 2 × 2 texels, rounded half up.
anim::Image box_reference(const anim::Image& above) {
  const int w = above.width / 2;
  const int h = above.height / 2;
  anim::Image below{"below", w, h, 4, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 4)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 4; ++c) {
        int sum = 0;
        for (int dy = 0; dy < 2; ++dy) {
          for (int dx = 0; dx < 2; ++dx)
            sum += above.pixels[4 * ((2 * y + dy) * static_cast<std::size_t>(above.width) + 2 * x + dx) + c];
        }
        below.pixels[4 * (static_cast<std::size_t>(y) * w + x) + c] =
            static_cast<std::uint8_t>((sum + 2) / 4);
      }
    }
  }
  return below;
}

TEST_F(MipmapPassTest, EveryLevelIsTheRoundedBoxMeanOfTheLevelAbove) {
  auto pass = MipmapPass::create();
  ASSERT_TRUE(pass.has_value()) << pass.error().message;
  // Levels per dispatch: 2² 1, 4² 2, 8² 3, 16² 4 (every shader variant), 32² 3 + 2, 128² 3 + 4,
  // 256² 3 + 3 + 2.
  const int expected_dispatches[] = {1, 1, 1, 1, 2, 2, 3};
  int index = 0;
  for (const int size : {2, 4, 8, 16, 32, 128, 256}) {
    const anim::Image image = random_image(size, size, 4, 50 + static_cast<std::uint32_t>(size));
    const TargetHandle handle = upload(image);
    const RenderTarget& target = *resources().get(handle);
    EXPECT_EQ(MipmapPass::dispatches(target), expected_dispatches[index++]);
    pass->generate(target);
    anim::Image above = image;
    int levels = 1;
    for (int level = 1; (size >> level) >= 1; ++level, ++levels) {
      auto got = read_texture(target.texture, 4, level);
      ASSERT_TRUE(got.has_value()) << got.error().message;
      const anim::Image expected = box_reference(above);
      ASSERT_EQ(got->width, size >> level);
      ASSERT_EQ(got->pixels, expected.pixels) << size << "²: level " << level;
      above = std::move(got).value();
    }
    EXPECT_EQ(levels, std::bit_width(static_cast<unsigned>(size)));  // down to 1 × 1
    resources().release(handle);
  }
  EXPECT_EQ(problems(), 0u);
}

TEST_F(MipmapPassTest, StaysWithinAStepOfGlGenerateMipmapPerLevel) {
  constexpr int size = 64;
  auto pass = MipmapPass::create();
  ASSERT_TRUE(pass.has_value());
  const anim::Image image = random_image(size, size, 4, 61);
  const TargetHandle ours = upload(image);
  const TargetHandle gl = upload(image);
  pass->generate(*resources().get(ours));
  glGenerateTextureMipmap(resources().get(gl)->texture);
  for (int level = 1; (size >> level) >= 1; ++level) {
    // GL's level below its own level above, against our box of that same level: one rounding.
    auto gl_above = read_texture(resources().get(gl)->texture, 4, level - 1);
    auto gl_level = read_texture(resources().get(gl)->texture, 4, level);
    ASSERT_TRUE(gl_above && gl_level);
    const anim::Image box = box_reference(*gl_above);
    for (std::size_t i = 0; i < box.pixels.size(); ++i) {
      ASSERT_LE(std::abs(box.pixels[i] - gl_level->pixels[i]), 1) << "level " << level << ", byte " << i;
    }
  }
  resources().release(ours);
  resources().release(gl);
}

TEST_F(MipmapPassTest, OtherSizesFallBackToGlGenerateMipmap) {
  auto pass = MipmapPass::create();
  ASSERT_TRUE(pass.has_value());
  const anim::Image image = random_image(48, 48, 4, 62);
  const TargetHandle ours = upload(image);
  const TargetHandle gl = upload(image);
  EXPECT_EQ(MipmapPass::dispatches(*resources().get(ours)), 0);
  pass->generate(*resources().get(ours));
  glGenerateTextureMipmap(resources().get(gl)->texture);
  for (int level = 1; level < 6; ++level) {
    auto a = read_texture(resources().get(ours)->texture, 4, level);
    auto b = read_texture(resources().get(gl)->texture, 4, level);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->pixels, b->pixels) << "level " << level;
  }
  resources().release(ours);
  resources().release(gl);
}

TEST_F(MipmapPassTest, DilatedChartsShowNoSeamDownToAnEighth) {
  // Charts (a disc and a bar), dilated by the default margin through the DilationMap: level 3
  // averages aligned 8 × 8 footprints, and wherever one holds a chart texel every texel of it is
  // within the margin, so the texel is opaque.
  constexpr int size = 128;
  anim::Image image = random_image(size, size, 4, 63);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float dx = static_cast<float>(x) - 40.0f, dy = static_cast<float>(y) - 50.0f;
      const bool chart = dx * dx + dy * dy < 600.0f || (x > 90 && x < 97 && y > 10 && y < 117);
      image.pixels[4 * (static_cast<std::size_t>(y) * size + x) + 3] = chart ? 255 : 0;
    }
  }
  auto map = DilationMap::compute(image, default_dilation_iterations);
  auto pass = MipmapPass::create();
  ASSERT_TRUE(map && pass);
  // The map applied on the CPU, as the colour filter applies it on the GPU (its tests hold the two equal).
  anim::Image dilated = map->apply(image);
  for (std::size_t i = 0; i < dilated.pixels.size(); i += 4) {
    if (dilated.pixels[i + 3] != 255) std::fill_n(&dilated.pixels[i], 4, std::uint8_t{0});
  }
  const TargetHandle target = upload(dilated);
  pass->generate(*resources().get(target));
  auto level3 = read_texture(resources().get(target)->texture, 4, 3);
  ASSERT_TRUE(level3.has_value());
  resources().release(target);
  int checked = 0;
  int clear = 0;
  for (int y = 0; y < size / 8; ++y) {
    for (int x = 0; x < size / 8; ++x) {
      bool touches_chart = false;
      for (int fy = 8 * y; fy < 8 * y + 8; ++fy) {
        for (int fx = 8 * x; fx < 8 * x + 8; ++fx) {
          touches_chart =
              touches_chart || image.pixels[4 * (static_cast<std::size_t>(fy) * size + fx) + 3] == 255;
        }
      }
      const std::uint8_t alpha = level3->pixels[4 * (static_cast<std::size_t>(y) * (size / 8) + x) + 3];
      if (touches_chart) {
        ++checked;
        ASSERT_EQ(alpha, 255) << x << ", " << y;
      } else if (alpha == 0) {
        ++clear;
      }
    }
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(clear, 20);  // far from the charts nothing was filled
}

TEST_F(MipmapPassTest, SameInputGivesTheSameChain) {
  auto pass = MipmapPass::create();
  ASSERT_TRUE(pass.has_value());
  const anim::Image image = random_image(64, 64, 4, 64);
  anim::Image chains[2];
  for (anim::Image& chain : chains) {
    const TargetHandle handle = upload(image);
    pass->generate(*resources().get(handle));
    auto level = read_texture(resources().get(handle)->texture, 4, 2);
    ASSERT_TRUE(level.has_value());
    chain = std::move(level).value();
    resources().release(handle);
  }
  EXPECT_EQ(chains[0].pixels, chains[1].pixels);
}

}  // namespace
}  // namespace herd::render
