#include <gtest/gtest.h>

#include "gltf_test_support.hpp"
#include "herd/anim/image_io.hpp"

namespace herd::anim {
namespace {

TEST(ImageIo, PngRoundTripKeepsEveryChannelCount) {
  for (int channels : {1, 3, 4}) {
    const Image image = test::make_image("tile", 7, 5, channels, channels);
    auto png = encode_png(image);
    ASSERT_TRUE(png.has_value()) << png.error().message;
    ASSERT_GE(png->size(), 8u);
    EXPECT_EQ((*png)[1], 'P');
    auto back = decode_image(*png, "tile.png");
    ASSERT_TRUE(back.has_value()) << back.error().message;
    EXPECT_EQ(back->width, 7);
    EXPECT_EQ(back->height, 5);
    EXPECT_EQ(back->channels, channels);
    EXPECT_TRUE(back->pixels == image.pixels);
  }
}

TEST(ImageIo, RowsStayTopToBottom) {
  Image image = test::make_image("rows", 2, 2, 1, 0);
  image.pixels = {10, 10, 200, 200};  // first row dark, second bright
  auto back = decode_image(*encode_png(image), "rows");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->pixels[0], 10);
  EXPECT_EQ(back->pixels[2], 200);
}

TEST(ImageIo, BadBytesAreErrorsNamingTheImage) {
  const std::vector<std::uint8_t> noise = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  auto result = decode_image(noise, "images[3]");
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().message, "images[3]: not a PNG or JPEG image");

  auto png = *encode_png(test::make_image("tile", 8, 8, 3, 0));
  png.resize(png.size() / 2);
  result = decode_image(png, "half.png");
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().message, "half.png: truncated PNG (a chunk runs past the end, or no IEND)");

  // Structurally whole but with damaged pixel data: libpng's own check reports it.
  png = *encode_png(test::make_image("tile", 8, 8, 3, 0));
  const std::string text(png.begin(), png.end());
  const std::size_t idat = text.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  for (std::size_t i = idat + 4; i < idat + 10; ++i) png[i] ^= 0x5a;
  result = decode_image(png, "damaged.png");
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().message.rfind("damaged.png: cannot decode png", 0), 0u) << result.error().message;

  EXPECT_FALSE(decode_image({}, "empty").has_value());
}

TEST(ImageIo, LibpngPrintsNothingOfItsOwn) {
  // Damaged pixel data used to print "libpng error: ..." on stderr before herd's message.
  auto png = *encode_png(test::make_image("tile", 8, 8, 3, 0));
  const std::string text(png.begin(), png.end());
  const std::size_t idat = text.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  for (std::size_t i = idat + 4; i < idat + 10; ++i) png[i] ^= 0x5a;
  ::testing::internal::CaptureStderr();
  auto damaged = decode_image(png, "damaged.png");
  auto forged = decode_image(test::png_claiming(*encode_png(test::make_image("tile", 8, 8, 3, 0)), 64, 64),
                             "forged.png");
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "");
  ASSERT_FALSE(damaged.has_value());
  ASSERT_FALSE(forged.has_value());
  EXPECT_EQ(forged.error().message, "forged.png: cannot decode png (Not enough image data)");
}

TEST(ImageIo, HeaderTellsTheCostAndTheSideLimitHolds) {
  const auto png = *encode_png(test::make_image("grey", 6, 3, 1, 0));
  auto header = read_image_header(png, "grey.png");
  ASSERT_TRUE(header.has_value()) << header.error().message;
  EXPECT_EQ(header->width, 6);
  EXPECT_EQ(header->height, 3);
  EXPECT_EQ(header->channels, 1);
  const auto wide = test::png_claiming(png, std::uint32_t(limits::max_image_side) + 1, 3);
  header = read_image_header(wide, "wide.png");
  ASSERT_TRUE(header.has_value()) << header.error().message;
  EXPECT_EQ(header->width, limits::max_image_side + 1);
  auto decoded = decode_image(wide, "wide.png");
  ASSERT_FALSE(decoded.has_value());
  EXPECT_EQ(decoded.error().message, "wide.png: 8193x3 pixels exceeds the limit of 8192 a side");
}

TEST(ImageIo, EncodeRefusesInconsistentImages) {
  Image image = test::make_image("odd", 4, 4, 2, 0);
  auto result = encode_png(image);
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().message, "image \"odd\": 2 channels (1, 3 or 4 expected)");
  image = test::make_image("short", 4, 4, 3, 0);
  image.pixels.pop_back();
  result = encode_png(image);
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().message, "image \"short\": 47 pixel bytes, 48 expected");
  image.width = 0;
  EXPECT_FALSE(encode_png(image).has_value());
}

}  // namespace
}  // namespace herd::anim
