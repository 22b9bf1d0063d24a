#include "herd/anim/horse_coat.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "herd/anim/horse.hpp"
#include "herd/anim/uv_raster.hpp"
#include "synthetic_coat_mesh.hpp"

namespace herd::anim {
namespace {

using testing::make_synthetic_horse;
using testing::SyntheticHorse;

constexpr int size = 256;

// Painted once: the painter is deterministic, and the suite also runs under sanitizers.
const SyntheticHorse& horse() {
  static const SyntheticHorse h = make_synthetic_horse();
  return h;
}
const HorseCoat& coat() {
  static const HorseCoat c = paint_coat(horse().view(), CoatParams{size, 1});
  return c;
}

glm::ivec2 texel_of(glm::vec2 uv) { return glm::ivec2(glm::floor(uv * static_cast<float>(size))); }

float luminance(const Image& img, int x, int y) {
  const std::uint8_t* p = &img.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                                       static_cast<std::size_t>(x)) *
                                      3];
  return (0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]) / 255.0f;
}

float mask(const Image& img, glm::ivec2 t) {
  return img.pixels[static_cast<std::size_t>(t.y) * static_cast<std::size_t>(img.width) +
                    static_cast<std::size_t>(t.x)] /
         255.0f;
}

// Mean luminance over the texels of a chart's local rectangle [s0,s1]×[t0,t1].
float mean_luminance(int chart, float s0, float s1, float t0, float t1) {
  const glm::ivec2 a = texel_of(horse().uv(chart, s0, t0));
  const glm::ivec2 b = texel_of(horse().uv(chart, s1, t1));
  double sum = 0.0;
  int n = 0;
  for (int y = a.y; y <= b.y; ++y)
    for (int x = a.x; x <= b.x; ++x) {
      sum += luminance(coat().base, x, y);
      ++n;
    }
  return static_cast<float>(sum / n);
}

TEST(HorseCoat, ImagesHaveTheirNamesSizesAndChannels) {
  const HorseCoat& c = coat();
  EXPECT_EQ(c.base.name, "base_coat");
  EXPECT_EQ(c.coat_mask.name, "coat");
  EXPECT_EQ(c.mane_tail_mask.name, "mane_tail");
  EXPECT_EQ(c.forehead_mask.name, "forehead");
  EXPECT_EQ(c.base.channels, 3);
  for (const Image* img : {&c.base, &c.coat_mask, &c.mane_tail_mask, &c.forehead_mask}) {
    EXPECT_EQ(img->width, size);
    EXPECT_EQ(img->height, size);
    EXPECT_EQ(img->pixels.size(), static_cast<std::size_t>(size * size * img->channels));
  }
  for (const Image* img : {&c.coat_mask, &c.mane_tail_mask, &c.forehead_mask}) EXPECT_EQ(img->channels, 1);
}

TEST(HorseCoat, MasksAreOneAndZeroInTheRightParts) {
  const HorseCoat& c = coat();
  using testing::SyntheticChartId;
  struct Probe {
    int chart;
    float s, t;
    float coat, mane_tail, forehead;
  };
  // Body below the mane band, mane band (y >= 1.44 of 1.5..0.9: t < 0.1), leg, tail, hoof,
  // forehead centre, muzzle, cheek hair, eyeball centre.
  const float eye_s = (1.2f - 1.05f) / 0.3f;
  const float eye_t = (1.8f - 1.65f) / 0.4f;
  const Probe probes[] = {
      {testing::body_back, 0.5f, 0.6f, 1, 0, 0},  {testing::body_front, 0.3f, 0.8f, 1, 0, 0},
      {testing::body_back, 0.5f, 0.03f, 0, 1, 0}, {testing::leg, 0.5f, 0.5f, 1, 0, 0},
      {testing::tail, 0.5f, 0.5f, 0, 1, 0},       {testing::hoof, 0.5f, 0.5f, 0, 0, 0},
      {testing::face, 0.5f, 0.24f, 1, 0, 1},      {testing::face, 0.5f, 0.95f, 0, 0, 0},
      {testing::cheek, 0.9f, 0.9f, 1, 0, 0},      {testing::cheek, eye_s, eye_t, 0, 0, 0},
  };
  for (const Probe& p : probes) {
    const glm::ivec2 t = texel_of(horse().uv(p.chart, p.s, p.t));
    SCOPED_TRACE(::testing::Message() << "chart " << p.chart << " at " << p.s << "," << p.t);
    EXPECT_EQ(mask(c.coat_mask, t), p.coat);
    EXPECT_EQ(mask(c.mane_tail_mask, t), p.mane_tail);
    EXPECT_EQ(mask(c.forehead_mask, t), p.forehead);
  }
}

TEST(HorseCoat, MaskEdgesAreSoftButNarrow) {
  // Down a column of the body chart the coat mask goes from mane (0) to body (1) through a few
  // intermediate texels, not a wide ramp and not a hard jump in every column.
  const HorseCoat& c = coat();
  int soft_columns = 0;
  for (float s = 0.1f; s < 0.9f; s += 0.02f) {
    const glm::ivec2 top = texel_of(horse().uv(testing::body_back, s, 0.0f));
    const glm::ivec2 bottom = texel_of(horse().uv(testing::body_back, s, 0.3f));
    int between = 0;
    for (int y = top.y + 1; y < bottom.y; ++y) {
      const std::uint8_t m = c.coat_mask.pixels[static_cast<std::size_t>(y * size + top.x)];
      if (m > 0 && m < 255) ++between;
    }
    EXPECT_LE(between, 8) << "column " << top.x;
    if (between > 0) ++soft_columns;
  }
  EXPECT_GT(soft_columns, 20);
}

TEST(HorseCoat, ImagesExtendBeyondTheCharts) {
  const HorseCoat& c = coat();
  // Just outside the body chart's bottom edge and in the gap between the two body charts, the
  // masks carry the chart's values instead of falling to zero.
  const glm::ivec2 below = texel_of(horse().uv(testing::body_back, 0.5f, 1.0f)) + glm::ivec2(0, 3);
  EXPECT_EQ(mask(c.coat_mask, below), 1.0f);
  const glm::ivec2 gap = texel_of(glm::vec2(0.5f, 0.25f));
  EXPECT_EQ(mask(c.coat_mask, gap), 1.0f);
  const glm::ivec2 beside_tail = texel_of(horse().uv(testing::tail, 0.0f, 0.5f)) - glm::ivec2(2, 0);
  EXPECT_EQ(mask(c.mane_tail_mask, beside_tail), 1.0f);
  // No texel is left black: everything outside the charts is filled.
  for (std::size_t i = 0; i < c.base.pixels.size(); i += 3) {
    ASSERT_GT(c.base.pixels[i] + c.base.pixels[i + 1] + c.base.pixels[i + 2], 0) << "texel " << i / 3;
  }
}

TEST(HorseCoat, BaseCoatIsAMidTone) {
  // The colour filters push lightness both ways: the body must sit in the middle of the range.
  const float body = mean_luminance(testing::body_back, 0.2f, 0.8f, 0.3f, 0.9f);
  EXPECT_GT(body, 0.3f);
  EXPECT_LT(body, 0.65f);
}

TEST(HorseCoat, ManeTailHoovesAndMuzzleAreDarkerThanTheCoat) {
  const float body = mean_luminance(testing::body_back, 0.2f, 0.8f, 0.3f, 0.9f);
  const float mane = mean_luminance(testing::body_back, 0.2f, 0.8f, 0.0f, 0.06f);
  const float tail = mean_luminance(testing::tail, 0.1f, 0.9f, 0.1f, 0.9f);
  const float hoof = mean_luminance(testing::hoof, 0.2f, 0.8f, 0.2f, 0.8f);
  const float muzzle = mean_luminance(testing::face, 0.1f, 0.9f, 0.9f, 1.0f);
  EXPECT_LT(mane, 0.6f * body);
  EXPECT_LT(tail, 0.6f * body);
  EXPECT_LT(hoof, 0.75f * body);
  EXPECT_LT(muzzle, 0.85f * body);
}

TEST(HorseCoat, EyeIsDarkWithAHighlight) {
  const float eye_s = (1.2f - 1.05f) / 0.3f;
  const float eye_t = (1.8f - 1.65f) / 0.4f;
  const glm::ivec2 centre = texel_of(horse().uv(testing::cheek, eye_s, eye_t));
  float darkest = 1.0f;
  float brightest = 0.0f;
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx) {
      const float l = luminance(coat().base, centre.x + dx, centre.y + dy);
      darkest = std::min(darkest, l);
      brightest = std::max(brightest, l);
    }
  EXPECT_LT(darkest, 0.08f);
  EXPECT_GT(brightest, 0.5f);
}

// Mean absolute luminance step between neighbouring texels along x and along y, and the mean
// local standard deviation over 6×6 windows, in a rectangle of texels.
struct Detail {
  float step_x = 0.0f;
  float step_y = 0.0f;
  float local_sd = 0.0f;
};

Detail detail(const Image& img, glm::ivec2 a, glm::ivec2 b) {
  Detail d;
  double sx = 0.0;
  double sy = 0.0;
  int n = 0;
  for (int y = a.y; y < b.y; ++y)
    for (int x = a.x; x < b.x; ++x) {
      sx += std::abs(luminance(img, x + 1, y) - luminance(img, x, y));
      sy += std::abs(luminance(img, x, y + 1) - luminance(img, x, y));
      ++n;
    }
  d.step_x = static_cast<float>(sx / n);
  d.step_y = static_cast<float>(sy / n);
  double sd_sum = 0.0;
  int windows = 0;
  for (int y = a.y; y + 6 <= b.y; y += 6)
    for (int x = a.x; x + 6 <= b.x; x += 6) {
      double s = 0.0;
      double s2 = 0.0;
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i) {
          const double l = luminance(img, x + i, y + j);
          s += l;
          s2 += l * l;
        }
      sd_sum += std::sqrt(std::max(0.0, s2 / 36.0 - (s / 36.0) * (s / 36.0)));
      ++windows;
    }
  d.local_sd = static_cast<float>(sd_sum / windows);
  return d;
}

TEST(HorseCoat, CoatHasHairStreaksAlongTheHair) {
  // Body hair runs along u (toward the tail): steps across it (along y) are larger.
  const Detail body = detail(coat().base, texel_of(horse().uv(testing::body_back, 0.1f, 0.3f)),
                             texel_of(horse().uv(testing::body_back, 0.9f, 0.9f)));
  EXPECT_GT(body.local_sd, 0.012f);
  EXPECT_LT(body.step_x, 0.75f * body.step_y);
  // Leg hair runs down the image (along v): now the steps along x are the larger ones.
  const Detail leg = detail(coat().base, texel_of(horse().uv(testing::leg, 0.1f, 0.1f)),
                            texel_of(horse().uv(testing::leg, 0.9f, 0.9f)));
  EXPECT_GT(leg.local_sd, 0.012f);
  EXPECT_LT(leg.step_y, 0.75f * leg.step_x);
  // The tail's strands are stronger still.
  const Detail tail = detail(coat().base, texel_of(horse().uv(testing::tail, 0.1f, 0.1f)),
                             texel_of(horse().uv(testing::tail, 0.9f, 0.9f)));
  EXPECT_LT(tail.step_y, 0.75f * tail.step_x);
}

TEST(HorseCoat, SeamBetweenChartsDoesNotShow) {
  // The two body charts share the edge at z = 0: texels on either side of it, at the same model
  // height, match far better than texels a chart's width apart.
  const HorseCoat& c = coat();
  double across_seam = 0.0;
  double unrelated = 0.0;
  int n = 0;
  for (float t = 0.3f; t < 0.95f; t += 0.01f) {
    const glm::ivec2 a = texel_of(horse().uv(testing::body_front, 1.0f, t)) - glm::ivec2(1, 0);
    const glm::ivec2 b = texel_of(horse().uv(testing::body_back, 0.0f, t)) + glm::ivec2(1, 0);
    const glm::ivec2 far = texel_of(horse().uv(testing::body_back, 0.5f, t));
    across_seam += std::abs(luminance(c.base, a.x, a.y) - luminance(c.base, b.x, b.y));
    unrelated += std::abs(luminance(c.base, a.x, a.y) - luminance(c.base, far.x, far.y));
    ++n;
  }
  EXPECT_LT(across_seam, 0.6 * unrelated) << across_seam / n << " vs " << unrelated / n;
}

TEST(HorseCoat, SameSeedSameBytesOtherSeedOtherCoat) {
  const HorseCoat again = paint_coat(horse().view(), CoatParams{size, 1});
  EXPECT_EQ(again.base.pixels, coat().base.pixels);
  EXPECT_EQ(again.coat_mask.pixels, coat().coat_mask.pixels);
  EXPECT_EQ(again.mane_tail_mask.pixels, coat().mane_tail_mask.pixels);
  EXPECT_EQ(again.forehead_mask.pixels, coat().forehead_mask.pixels);
  const HorseCoat other = paint_coat(horse().view(), CoatParams{size, 2});
  EXPECT_NE(other.base.pixels, coat().base.pixels);
}

TEST(HorseCoat, WithoutHairDirectionsThePartsDecide) {
  SyntheticHorse h = make_synthetic_horse();
  h.hair.clear();
  const HorseCoat c = paint_coat(h.view(), CoatParams{128, 1});
  EXPECT_EQ(c.base.width, 128);
  // Leg hair defaults to straight down, which this chart maps to v.
  const glm::ivec2 a = glm::ivec2(glm::floor(h.uv(testing::leg, 0.1f, 0.1f) * 128.0f));
  const glm::ivec2 b = glm::ivec2(glm::floor(h.uv(testing::leg, 0.9f, 0.9f) * 128.0f));
  const Detail leg = detail(c.base, a, b);
  EXPECT_LT(leg.step_y, 0.75f * leg.step_x);
}

// The built-in horse: per part, over texels whose triangle lies wholly in that part.
struct PartStats {
  double coat = 0.0;
  double mane_tail = 0.0;
  double forehead = 0.0;
  double luminance = 0.0;
  int texels = 0;
};

TEST(HorseCoat, BuiltInHorseMasksAndColoursFollowItsParts) {
  const HorseBody body = build_horse_body();
  constexpr int s = 512;
  const HorseCoat c = paint_horse_coat(body, s);
  ASSERT_EQ(c.base.width, s);
  const UvRaster raster = rasterize_uv(body.mesh.uvs, body.mesh.indices, s, s);
  std::vector<PartStats> stats(horse_part_count);
  for (std::size_t i = 0; i < raster.triangle.size(); ++i) {
    if (raster.triangle[i] < 0) continue;
    const std::uint32_t* idx = &body.mesh.indices[3 * static_cast<std::size_t>(raster.triangle[i])];
    const HorsePart part = body.vertex_part[idx[0]];
    if (body.vertex_part[idx[1]] != part || body.vertex_part[idx[2]] != part) continue;
    PartStats& st = stats[static_cast<std::size_t>(part)];
    st.coat += c.coat_mask.pixels[i] / 255.0;
    st.mane_tail += c.mane_tail_mask.pixels[i] / 255.0;
    st.forehead += c.forehead_mask.pixels[i] / 255.0;
    st.luminance += luminance(c.base, static_cast<int>(i % s), static_cast<int>(i / s));
    ++st.texels;
  }
  for (PartStats& st : stats) {
    ASSERT_GT(st.texels, 0);
    st.coat /= st.texels;
    st.mane_tail /= st.texels;
    st.forehead /= st.texels;
    st.luminance /= st.texels;
  }
  auto at = [&](HorsePart p) -> const PartStats& { return stats[static_cast<std::size_t>(p)]; };
  for (HorsePart p : {HorsePart::body, HorsePart::belly, HorsePart::neck, HorsePart::leg_upper,
                      HorsePart::leg_lower, HorsePart::ear}) {
    SCOPED_TRACE(horse_part_name(p));
    EXPECT_GT(at(p).coat, 0.98);
    EXPECT_LT(at(p).mane_tail, 0.02);
    EXPECT_LT(at(p).forehead, 0.01);
  }
  for (HorsePart p : {HorsePart::mane, HorsePart::tail}) {
    SCOPED_TRACE(horse_part_name(p));
    EXPECT_LT(at(p).coat, 0.02);
    EXPECT_GT(at(p).mane_tail, 0.98);
    EXPECT_LT(at(p).luminance, 0.6 * at(HorsePart::body).luminance);
  }
  EXPECT_LT(at(HorsePart::hoof).coat, 0.02);
  EXPECT_LT(at(HorsePart::hoof).luminance, 0.7 * at(HorsePart::body).luminance);
  EXPECT_LT(at(HorsePart::muzzle).coat, 0.05);
  EXPECT_LT(at(HorsePart::muzzle).luminance, 0.85 * at(HorsePart::body).luminance);
  EXPECT_GT(at(HorsePart::head).coat, 0.9);
  EXPECT_GT(at(HorsePart::head).forehead, 0.05);  // the face front is a part of the head

  // At the landmarks: the forehead mask is on, the eyes are dark.
  auto texel_near = [&](glm::vec3 point) {
    std::size_t best = 0;
    for (std::size_t v = 1; v < body.mesh.positions.size(); ++v)
      if (glm::distance(body.mesh.positions[v], point) < glm::distance(body.mesh.positions[best], point))
        best = v;
    return glm::ivec2(glm::floor(body.mesh.uvs[best] * static_cast<float>(s)));
  };
  const glm::ivec2 forehead = texel_near(body.landmarks.forehead);
  EXPECT_GT(c.forehead_mask.pixels[static_cast<std::size_t>(forehead.y * s + forehead.x)], 250);
  for (const glm::vec3 eye : {body.landmarks.eye_left, body.landmarks.eye_right}) {
    const glm::ivec2 t = texel_near(eye);
    EXPECT_LT(luminance(c.base, t.x, t.y), 0.1f);
    EXPECT_EQ(c.coat_mask.pixels[static_cast<std::size_t>(t.y * s + t.x)], 0);
  }
}

}  // namespace
}  // namespace herd::anim
