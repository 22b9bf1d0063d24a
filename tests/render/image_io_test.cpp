#include "herd/render/image_io.hpp"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gl_test_context.hpp"

namespace herd::render {
namespace {

namespace fs = std::filesystem;

anim::Image pattern(int width, int height, int channels) {
  anim::Image image;
  image.name = "pattern";
  image.width = width;
  image.height = height;
  image.channels = channels;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c)
        image.pixels.push_back(std::uint8_t((x * 37 + y * 11 + c * 70) & 0xff));
    }
  }
  return image;
}

// A fresh folder per test, removed afterwards.
class ImageIoTest : public testing::GlTest {
 protected:
  void SetUp() override {
    GlTest::SetUp();
    folder =
        fs::temp_directory_path() /
        ("herd_image_io_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(folder);
    fs::create_directories(folder);
  }
  void TearDown() override {
    fs::remove_all(folder);
    GlTest::TearDown();
  }
  [[nodiscard]] std::size_t files_in_folder() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
  }
  fs::path folder;
};

TEST_F(ImageIoTest, UploadAndReadBackRoundTrip) {
  for (int channels : {1, 3, 4}) {
    const anim::Image image = pattern(13, 7, channels);
    auto texture = upload_texture(image);
    ASSERT_TRUE(texture.has_value()) << texture.error().message;
    auto info = texture_level_info(texture->id());
    ASSERT_TRUE(info.has_value()) << info.error().message;
    EXPECT_EQ(info->width, 13);
    EXPECT_EQ(info->height, 7);
    EXPECT_EQ(info->channels, channels == 1 ? 1 : 4);  // RGB is stored as RGBA8
    EXPECT_FALSE(info->is_float);
    auto back = read_texture(texture->id(), channels);
    ASSERT_TRUE(back.has_value()) << back.error().message;
    EXPECT_EQ(back->channels, channels);
    EXPECT_EQ(back->pixels, image.pixels) << channels << " channels";
  }
  EXPECT_EQ(warnings(), 0u);
}

TEST_F(ImageIoTest, RowZeroIsTheFirstRow) {
  anim::Image image;
  image.width = 1;
  image.height = 2;
  image.channels = 1;
  image.pixels = {10, 200};  // first (top) row 10
  auto texture = upload_texture(image);
  ASSERT_TRUE(texture.has_value());
  // Texel (0, 0), which UV (0, 0) samples, holds the first row.
  std::uint8_t texel = 0;
  glGetTextureSubImage(texture->id(), 0, 0, 0, 0, 1, 1, 1, GL_RED, GL_UNSIGNED_BYTE, 1, &texel);
  EXPECT_EQ(texel, 10);
}

TEST_F(ImageIoTest, MipmappedUploadHasAllLevels) {
  auto texture = upload_texture(pattern(16, 8, 4), true);
  ASSERT_TRUE(texture.has_value());
  auto last = texture_level_info(texture->id(), 4);
  ASSERT_TRUE(last.has_value()) << last.error().message;
  EXPECT_EQ(last->width, 1);
  EXPECT_EQ(last->height, 1);
  EXPECT_FALSE(texture_level_info(texture->id(), 5).has_value());
  auto level1 = read_texture(texture->id(), 4, 1);
  ASSERT_TRUE(level1.has_value());
  EXPECT_EQ(level1->width, 8);
}

TEST_F(ImageIoTest, ExportPngLoadsBackIdentical) {
  const anim::Image image = pattern(20, 10, 4);
  auto texture = upload_texture(image);
  ASSERT_TRUE(texture.has_value());
  const fs::path file = folder / "coat.png";
  Status written = export_texture(texture->id(), file);
  ASSERT_TRUE(written.has_value()) << written.error().message;
  EXPECT_EQ(files_in_folder(), 1u);  // no temporary left behind
  auto loaded = load_image(file);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_EQ(loaded->name, "coat");
  EXPECT_EQ(loaded->width, 20);
  EXPECT_EQ(loaded->height, 10);
  EXPECT_EQ(loaded->channels, 4);
  EXPECT_EQ(loaded->pixels, image.pixels);

  // As a mask: the first channel only.
  auto mask = load_mask(file);
  ASSERT_TRUE(mask.has_value());
  ASSERT_EQ(mask->channels, 1);
  for (std::size_t i = 0; i < mask->pixels.size(); ++i) ASSERT_EQ(mask->pixels[i], image.pixels[4 * i]);
  // Single-channel textures export as grey PNGs.
  auto grey = upload_texture(*mask);
  ASSERT_TRUE(grey.has_value());
  ASSERT_TRUE(export_texture(grey->id(), folder / "mask.png").has_value());
  auto grey_back = load_image(folder / "mask.png");
  ASSERT_TRUE(grey_back.has_value());
  EXPECT_EQ(grey_back->channels, 1);
  EXPECT_EQ(grey_back->pixels, mask->pixels);
}

TEST_F(ImageIoTest, ExportExrKeepsFloats) {
  GLuint texture = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &texture);
  glTextureStorage2D(texture, 1, GL_RGBA16F, 4, 3);
  const float value[4] = {0.5f, 2.0f, -0.25f, 1.0f};  // all exact in half float
  glClearTexImage(texture, 0, GL_RGBA, GL_FLOAT, value);
  const fs::path file = folder / "noise.exr";
  Status written = export_texture(texture, file);
  glDeleteTextures(1, &texture);
  ASSERT_TRUE(written.has_value()) << written.error().message;

  auto input = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(input);
  EXPECT_EQ(input->spec().width, 4);
  EXPECT_EQ(input->spec().height, 3);
  EXPECT_EQ(input->spec().nchannels, 4);
  EXPECT_EQ(input->spec().format, OIIO::TypeDesc::HALF);
  std::vector<float> pixels(4 * 3 * 4);
  ASSERT_TRUE(input->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data()));
  for (std::size_t i = 0; i < pixels.size(); i += 4) {
    EXPECT_EQ(pixels[i + 0], 0.5f);
    EXPECT_EQ(pixels[i + 1], 2.0f);
    EXPECT_EQ(pixels[i + 2], -0.25f);
    EXPECT_EQ(pixels[i + 3], 1.0f);
  }
}

TEST_F(ImageIoTest, WriteErrorsNameTheFileAndLeaveNothing) {
  auto texture = upload_texture(pattern(4, 4, 4));
  ASSERT_TRUE(texture.has_value());
  const fs::path missing_folder = folder / "absent" / "out.png";
  Status failed = export_texture(texture->id(), missing_folder);
  ASSERT_FALSE(failed.has_value());
  EXPECT_NE(failed.error().message.find(missing_folder.string()), std::string::npos)
      << failed.error().message;
  EXPECT_EQ(failed.error().message.find('\n'), std::string::npos);

  Status wrong_format = export_texture(texture->id(), folder / "out.bmp");
  ASSERT_FALSE(wrong_format.has_value());
  EXPECT_NE(wrong_format.error().message.find(".png or .exr"), std::string::npos);

  Status not_texture = export_texture(999999, folder / "out.png");
  ASSERT_FALSE(not_texture.has_value());
  EXPECT_NE(not_texture.error().message.find("not a texture"), std::string::npos)
      << not_texture.error().message;

  anim::Image inconsistent = pattern(4, 4, 4);
  inconsistent.pixels.pop_back();
  EXPECT_FALSE(write_image(inconsistent, folder / "x.png").has_value());
  EXPECT_FALSE(write_image(anim::Image{}, folder / "y.png").has_value());
  EXPECT_EQ(files_in_folder(), 0u);
}

TEST_F(ImageIoTest, MissingAndCorruptFilesAreClearErrors) {
  const fs::path missing = folder / "no_such_mask.png";
  auto absent = load_mask(missing);
  ASSERT_FALSE(absent.has_value());
  EXPECT_EQ(absent.error().message, missing.string() + ": no such file");

  const fs::path corrupt = folder / "corrupt.png";
  std::ofstream(corrupt) << "this is not a PNG file at all";
  auto garbage = load_mask(corrupt);
  ASSERT_FALSE(garbage.has_value());
  EXPECT_TRUE(garbage.error().message.starts_with(corrupt.string() + ": ")) << garbage.error().message;
  EXPECT_EQ(garbage.error().message.find('\n'), std::string::npos);

  // A truncated PNG: a valid header, then nothing.
  ASSERT_TRUE(write_image(pattern(64, 64, 3), folder / "whole.png").has_value());
  std::string bytes;
  {
    std::ifstream in(folder / "whole.png", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const fs::path truncated = folder / "truncated.png";
  std::ofstream(truncated, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 2));
  auto cut = load_image(truncated);
  ASSERT_FALSE(cut.has_value());
  EXPECT_TRUE(cut.error().message.starts_with(truncated.string() + ": ")) << cut.error().message;

  EXPECT_FALSE(load_image(folder).has_value());  // a folder is not an image
  EXPECT_FALSE(load_image(folder / "whole.png", 2).has_value());
}

TEST_F(ImageIoTest, ChannelConversionOnLoad) {
  ASSERT_TRUE(write_image(pattern(3, 2, 1), folder / "grey.png").has_value());
  auto rgba = load_image(folder / "grey.png", 4);
  ASSERT_TRUE(rgba.has_value());
  const anim::Image grey = pattern(3, 2, 1);
  for (std::size_t i = 0; i < grey.pixels.size(); ++i) {
    EXPECT_EQ(rgba->pixels[4 * i + 0], grey.pixels[i]);
    EXPECT_EQ(rgba->pixels[4 * i + 2], grey.pixels[i]);
    EXPECT_EQ(rgba->pixels[4 * i + 3], 255);
  }
  ASSERT_TRUE(write_image(pattern(3, 2, 4), folder / "colour.png").has_value());
  auto rgb = load_image(folder / "colour.png", 3);
  ASSERT_TRUE(rgb.has_value());
  EXPECT_EQ(rgb->channels, 3);
  EXPECT_EQ(rgb->pixels[3], pattern(3, 2, 4).pixels[4]);
}

TEST_F(ImageIoTest, BadUploadsAreErrors) {
  EXPECT_FALSE(upload_texture(anim::Image{}).has_value());
  anim::Image two = pattern(2, 2, 1);
  two.channels = 2;
  EXPECT_FALSE(upload_texture(two).has_value());
  anim::Image short_pixels = pattern(2, 2, 4);
  short_pixels.pixels.resize(3);
  auto failed = upload_texture(short_pixels);
  ASSERT_FALSE(failed.has_value());
  EXPECT_NE(failed.error().message.find("pattern"), std::string::npos);
}

}  // namespace
}  // namespace herd::render
