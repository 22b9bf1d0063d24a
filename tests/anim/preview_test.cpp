// The CPU preview rasteriser on a mesh small enough to reason about pixel by pixel.
#include <gtest/gtest.h>

#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "herd/anim/preview.hpp"

namespace herd::anim {
namespace {

// A unit square in the z = 0 plane facing +Z, two triangles, one joint.
Primitive square() {
  Primitive p;
  p.positions = {{-0.5f, 0.0f, 0.0f}, {0.5f, 0.0f, 0.0f}, {0.5f, 1.0f, 0.0f}, {-0.5f, 1.0f, 0.0f}};
  p.normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
  p.uvs = {{0.0f, 1.0f}, {1.0f, 1.0f}, {1.0f, 0.0f}, {0.0f, 0.0f}};
  p.joints.assign(4, {0, 0, 0, 0});
  p.weights.assign(4, glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
  p.indices = {0, 1, 2, 0, 2, 3};
  return p;
}

glm::ivec3 pixel(const Image& image, int x, int y) {
  const std::size_t at = (static_cast<std::size_t>(y) * image.width + x) * 3;
  return {image.pixels[at], image.pixels[at + 1], image.pixels[at + 2]};
}

PreviewView facing_square() {
  PreviewView view;
  view.direction = {0.0f, 0.0f, -1.0f};
  view.width = 100;
  view.height = 100;
  view.light = {0.0f, 0.0f, -1.0f};  // straight onto the square
  view.ground_line = false;
  return view;
}

TEST(Preview, FillsTheMeshLitAndLeavesTheBackground) {
  const PreviewView view = facing_square();
  const Image image = rasterise_preview(square(), view);
  ASSERT_EQ(image.width, 100);
  ASSERT_EQ(image.channels, 3);
  // The square fills 92 % of the frame, centred; fully lit it shows the plain base colour.
  EXPECT_EQ(pixel(image, 50, 50), glm::ivec3(204, 189, 168));
  EXPECT_EQ(pixel(image, 1, 1), glm::ivec3(glm::round(view.background * 255.0f)));
}

TEST(Preview, SamplesTheTextureAtEachPixelsUv) {
  Image texture;
  texture.width = 2;
  texture.height = 2;
  texture.channels = 3;
  // Top row red, green; bottom row blue, white (v = 0 is the top row).
  texture.pixels = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
  const Image image = rasterise_preview(square(), facing_square(), &texture);
  EXPECT_EQ(pixel(image, 20, 20), glm::ivec3(255, 0, 0)) << "top left of the square has uv (0, 0)";
  EXPECT_EQ(pixel(image, 80, 20), glm::ivec3(0, 255, 0));
  EXPECT_EQ(pixel(image, 20, 80), glm::ivec3(0, 0, 255));
  EXPECT_EQ(pixel(image, 80, 80), glm::ivec3(255, 255, 255));
}

TEST(Preview, SkinsWithThePalette) {
  // Moving the only joint moves the whole square; the view refits, so compare a lit pixel's
  // shading instead: rotating the square away from the light darkens it.
  const std::vector<glm::mat4> turned = {glm::rotate(glm::mat4(1.0f), glm::radians(60.0f), glm::vec3(0, 1, 0))};
  const Image straight = rasterise_preview(square(), facing_square());
  const Image skinned = rasterise_preview(square(), facing_square(), nullptr, turned);
  EXPECT_LT(pixel(skinned, 50, 50).x, pixel(straight, 50, 50).x);
  EXPECT_GT(pixel(skinned, 50, 50).x, 0);
}

}  // namespace
}  // namespace herd::anim
