#include "herd/render/coat_encoder.hpp"

#include <cmath>
#include <vector>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include "pass_test_support.hpp"

namespace herd::render {
namespace {

using testing::PassTest;

class CoatEncoderTest : public PassTest {
 protected:
  // An RGBA8 texture of `image` with its mip chain (GL's box filter).
  static gl::Texture mipmapped(const anim::Image& image) {
    gl::Texture texture = gl::create_texture(GL_TEXTURE_2D);
    glTextureStorage2D(texture.id(), mip_levels(image.width), GL_RGBA8, image.width, image.height);
    glTextureSubImage2D(texture.id(), 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE,
                        image.pixels.data());
    glGenerateTextureMipmap(texture.id());
    return texture;
  }
  // A 2D array of `layers` coats of size² in `format`, every level.
  static gl::Texture layers_of(int size, CoatFormat format, int layers) {
    gl::Texture texture = gl::create_texture(GL_TEXTURE_2D_ARRAY);
    glTextureStorage3D(texture.id(), mip_levels(size), gl_internal_format(format), size, size, layers);
    return texture;
  }
  // Level `level` of layer `layer`, decoded by GL to RGBA8.
  static std::vector<std::uint8_t> decoded(std::uint32_t texture, int size, int level, int layer) {
    const int side = std::max(1, size >> level);
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(side) * side * 4);
    glGetTextureSubImage(texture, level, 0, 0, layer, side, side, 1, GL_RGBA, GL_UNSIGNED_BYTE,
                         static_cast<GLsizei>(pixels.size()), pixels.data());
    return pixels;
  }
  static std::vector<std::uint8_t> level_of(std::uint32_t texture, int size, int level) {
    const int side = std::max(1, size >> level);
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(side) * side * 4);
    glGetTextureImage(texture, level, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(pixels.size()),
                      pixels.data());
    return pixels;
  }
};

// PSNR of the colour (RGB) of `b` against `a`, RGBA8 of the same size.
double psnr_rgb(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < a.size(); i += 4) {
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(a[i + c]) - static_cast<double>(b[i + c]);
      sum += d * d;
      ++n;
    }
  }
  if (sum == 0.0) return 99.0;
  return 10.0 * std::log10(255.0 * 255.0 / (sum / static_cast<double>(n)));
}

// A smooth coat-like image: broad gradients with fine streaks.
anim::Image streaked(int size) {
  anim::Image image{"streaked", size, size, 4,
                    std::vector<std::uint8_t>(static_cast<std::size_t>(size) * size * 4)};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float u = static_cast<float>(x) / size, v = static_cast<float>(y) / size;
      const float streak = 0.06f * std::sin(40.0f * u + 3.0f * std::sin(9.0f * v));
      const float r = 0.55f + 0.3f * v + streak, g = 0.35f + 0.2f * u + 0.8f * streak,
                  b = 0.2f + 0.1f * u * v;
      std::uint8_t* p = &image.pixels[4 * (static_cast<std::size_t>(y) * size + x)];
      p[0] = static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(r, 0.0f, 1.0f)));
      p[1] = static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(g, 0.0f, 1.0f)));
      p[2] = static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(b, 0.0f, 1.0f)));
      p[3] = (x / 8 + y / 8) % 3 == 0 ? 0 : 255;  // coverage, which the encoders ignore
    }
  }
  return image;
}

TEST_F(CoatEncoderTest, EveryLevelOfBothFormatsDecodesNearTheCoat) {
  constexpr int size = 64;
  auto encoder = CoatEncoder::create();
  ASSERT_TRUE(encoder.has_value()) << encoder.error().message;
  const gl::Texture coat = mipmapped(streaked(size));
  for (CoatFormat format : {CoatFormat::bc1, CoatFormat::bc7}) {
    SCOPED_TRACE(std::string(to_string(format)));
    const gl::Texture layers = layers_of(size, format, 3);
    for (int level = 0; level < mip_levels(size); ++level) {
      ASSERT_TRUE(encoder->encode_level(coat.id(), level, size, format, layers.id(), 2));
      ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR)) << "level " << level;
    }
    for (int level = 0; level < mip_levels(size); ++level) {
      const double psnr = psnr_rgb(level_of(coat.id(), size, level), decoded(layers.id(), size, level, 2));
      // Every level is its own (a level encoded from another would be far off). The small levels
      // of this streaked image hold few texels of very different colours per block, which two
      // endpoints fit less well.
      const bool large = (size >> level) >= 32;
      EXPECT_GT(psnr, large ? (format == CoatFormat::bc1 ? 36.0 : 44.0) : 26.0) << "level " << level;
    }
  }
}

TEST_F(CoatEncoderTest, ASolidColourOfTheFormatsGridDecodesExactly) {
  constexpr int size = 16;
  // 565-exact (r and b multiples of 8 plus their top bits, g of 4) and 7-bit-exact channels.
  anim::Image solid{"solid", size, size, 4, std::vector<std::uint8_t>(size * size * 4)};
  for (std::size_t i = 0; i < solid.pixels.size(); i += 4) {
    solid.pixels[i] = 132;      // 10000 100: 5 bits 16, expanded 132
    solid.pixels[i + 1] = 130;  // 100000 10: 6 bits 32, expanded 130 (and all even: BC7's p-bit 0)
    solid.pixels[i + 2] = 24;   // 00011 000: 5 bits 3, expanded 24
    solid.pixels[i + 3] = 255;
  }
  auto encoder = CoatEncoder::create();
  ASSERT_TRUE(encoder.has_value());
  const gl::Texture coat = mipmapped(solid);
  for (CoatFormat format : {CoatFormat::bc1, CoatFormat::bc7}) {
    const gl::Texture layers = layers_of(size, format, 1);
    ASSERT_TRUE(encoder->encode(coat.id(), size, format, layers.id(), 0));
    const std::vector<std::uint8_t> out = decoded(layers.id(), size, 0, 0);
    for (std::size_t i = 0; i < out.size(); i += 4) {
      ASSERT_EQ(out[i], 132) << to_string(format);
      ASSERT_EQ(out[i + 1], 130);
      ASSERT_EQ(out[i + 2], 24);
    }
  }
}

TEST_F(CoatEncoderTest, FormatsNamesAndSizes) {
  EXPECT_EQ(coat_format_named("bc1"), CoatFormat::bc1);
  EXPECT_EQ(coat_format_named("bc7"), CoatFormat::bc7);
  EXPECT_EQ(coat_format_named("rgba8"), CoatFormat::rgba8);
  EXPECT_FALSE(coat_format_named("dxt1").has_value());
  EXPECT_EQ(mip_levels(1024), 11);
  EXPECT_EQ(level_bytes(1024, 1024, CoatFormat::bc1), 512u * 1024u);
  EXPECT_EQ(level_bytes(2, 2, CoatFormat::bc7), 16u);
  // A 1024² coat with its mips: 5.6 MB as RGBA8, under 0.75 MB as BC1 and 1.5 MB as BC7.
  EXPECT_EQ(coat_bytes(1024, CoatFormat::rgba8), 5592404u);
  EXPECT_LT(coat_bytes(1024, CoatFormat::bc1), 750000u);
  EXPECT_LT(coat_bytes(1024, CoatFormat::bc7), 1500000u);
  auto encoder = CoatEncoder::create();
  ASSERT_TRUE(encoder.has_value());
  auto refused = encoder->encode_level(0, 0, 16, CoatFormat::rgba8, 0, 0);
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().message.find("rgba8"), std::string::npos);
}

}  // namespace
}  // namespace herd::render
