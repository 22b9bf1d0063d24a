// Looks at the built-in horse: rasterises it from the side and the front (PNGs left in the test's
// working directory for people to look at) and checks the silhouettes read as a horse.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "herd/anim/horse.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/anim/preview.hpp"

namespace herd::anim {
namespace {

const HorseBody& horse() {
  static const HorseBody body = build_horse_body();
  return body;
}

void write_png(const Image& image, const std::string& path) {
  const auto png = encode_png(image);
  ASSERT_TRUE(png.has_value()) << png.error().message;
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png->data()), static_cast<std::streamsize>(png->size()));
  ASSERT_TRUE(out.good()) << path;
}

/// A rendered silhouette: which pixels show the horse, and the metres-per-row scale.
struct Silhouette {
  int width = 0;
  int height = 0;
  std::vector<bool> inside;
  int top = 0;     // first row with the horse
  int ground = 0;  // first row of the ground band

  explicit Silhouette(const Image& image, const PreviewView& view)
      : width(image.width), height(image.height) {
    auto pixel = [&](int x, int y) {
      const std::size_t at = (static_cast<std::size_t>(y) * width + x) * 3;
      return glm::ivec3(image.pixels[at], image.pixels[at + 1], image.pixels[at + 2]);
    };
    const glm::ivec3 sky(glm::round(view.background * 255.0f));
    const glm::ivec3 floor(std::lround(0.62f * 255.0f));
    inside.resize(static_cast<std::size_t>(width) * height);
    top = height;
    ground = height;
    for (int y = 0; y < height; ++y) {
      if (ground == height && pixel(0, y) == floor) ground = y;
      for (int x = 0; x < width; ++x) {
        const glm::ivec3 c = pixel(x, y);
        const bool horse = c != sky && c != floor;
        inside[static_cast<std::size_t>(y) * width + x] = horse;
        if (horse) top = std::min(top, y);
      }
    }
  }

  /// Row at a height above the ground, given the horse's top height in metres.
  [[nodiscard]] int row_at(float metres, float top_metres) const {
    return ground - static_cast<int>(std::lround(metres / top_metres * static_cast<float>(ground - top)));
  }

  /// Runs of horse pixels along a row, as [begin, end) pairs.
  [[nodiscard]] std::vector<std::pair<int, int>> runs(int y) const {
    std::vector<std::pair<int, int>> out;
    for (int x = 0; x < width; ++x) {
      if (!inside[static_cast<std::size_t>(y) * width + x]) continue;
      const int begin = x;
      while (x < width && inside[static_cast<std::size_t>(y) * width + x]) ++x;
      out.emplace_back(begin, x);
    }
    return out;
  }
};

float top_height() {
  float top = 0.0f;
  for (const glm::vec3 p : horse().mesh.positions) top = std::max(top, p.y);
  return top;
}

TEST(HorsePreview, SideViewShowsLegsBodyAndTail) {
  PreviewView view;
  view.direction = {-1.0f, 0.0f, 0.0f};  // looking at the left side
  view.width = 1000;
  view.height = 800;
  const Image image = rasterise_preview(horse().mesh, view);
  write_png(image, "horse_side.png");
  const Silhouette s(image, view);
  ASSERT_LT(s.top, s.ground);
  const float top = top_height();
  // Just above the ground: the front hooves and the hind hooves (near and far legs overlap).
  EXPECT_EQ(s.runs(s.row_at(0.03f, top)).size(), 2u);
  // At knee height the two leg pairs; lower than the tail's end.
  EXPECT_EQ(s.runs(s.row_at(0.45f, top)).size(), 2u);
  // Just under the belly: front legs, hind legs and the hanging tail.
  EXPECT_EQ(s.runs(s.row_at(0.75f, top)).size(), 3u);
  // Through the barrel: one run, most of the horse's length.
  const auto barrel = s.runs(s.row_at(1.25f, top));
  ASSERT_GE(barrel.size(), 1u);
  int longest = 0;
  for (const auto& [b, e] : barrel) longest = std::max(longest, e - b);
  EXPECT_GT(longest, s.width / 2);
}

TEST(HorsePreview, FrontViewIsSymmetricWithTwoLegsAndTwoEars) {
  PreviewView view;
  view.direction = {0.0f, 0.0f, -1.0f};  // looking at the chest and face
  view.width = 600;
  view.height = 800;
  const Image image = rasterise_preview(horse().mesh, view);
  write_png(image, "horse_front.png");
  const Silhouette s(image, view);
  const float top = top_height();
  const auto legs = s.runs(s.row_at(0.3f, top));
  ASSERT_EQ(legs.size(), 2u);
  EXPECT_NEAR(legs[0].first + legs[1].second, s.width, 3) << "legs mirror each other";
  EXPECT_EQ(s.runs(s.row_at(1.3f, top)).size(), 1u) << "chest";
  EXPECT_EQ(s.runs(s.row_at(top - 0.04f, top)).size(), 2u) << "ears";
}

TEST(HorsePreview, SkinningWithIdentityPaletteChangesNothing) {
  PreviewView view;
  view.width = 200;
  view.height = 160;
  const std::vector<glm::mat4> identity(48, glm::mat4(1.0f));
  const Image bind = rasterise_preview(horse().mesh, view);
  const Image skinned = rasterise_preview(horse().mesh, view, nullptr, identity);
  // Skinning by identities sums each vertex's weights, which round within a float's last bits:
  // where two overlapping parts meet at the same depth (a muscle over a leg's top) that may turn
  // a depth tie. Nothing else may change.
  ASSERT_EQ(bind.pixels.size(), skinned.pixels.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < bind.pixels.size(); i += 3) {
    differ += bind.pixels[i] != skinned.pixels[i] || bind.pixels[i + 1] != skinned.pixels[i + 1] ||
                      bind.pixels[i + 2] != skinned.pixels[i + 2]
                  ? 1
                  : 0;
  }
  EXPECT_LE(differ, 4u) << "pixels of " << bind.pixels.size() / 3;
}

}  // namespace
}  // namespace herd::anim
