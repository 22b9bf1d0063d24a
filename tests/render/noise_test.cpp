#include "herd/render/noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include <gtest/gtest.h>

#include "herd/render/image_io.hpp"
#include "herd/render/procedural_pass.hpp"
#include "pass_test_support.hpp"

namespace herd::render {
namespace {

using testing::PassTest;

TEST(Noise, StaysWithinMinusOneAndOneAndUsesTheRange) {
  float lo = 1.0f;
  float hi = -1.0f;
  for (int i = 0; i < 20000; ++i) {
    const glm::vec3 p{0.137f * i, -0.071f * i + 3.0f, 0.029f * i - 7.0f};
    const float n = simplex_noise(p);
    ASSERT_GE(n, -1.0f);
    ASSERT_LE(n, 1.0f);
    lo = std::min(lo, n);
    hi = std::max(hi, n);
  }
  EXPECT_LT(lo, -0.7f);
  EXPECT_GT(hi, 0.7f);
}

TEST(Noise, IsZeroAtLatticePointsAndContinuous) {
  // Every corner contribution is t⁴·(g·d) with d = 0 at its own corner, and the radius² 0.5
  // kernel reaches no other lattice vertex (the nearest are √0.75 away). Vertex (3, −2, 5) of
  // the skewed lattice sits at (3, −2, 5) − 6/6 in model space.
  EXPECT_EQ(simplex_noise(glm::vec3(0.0f)), 0.0f);
  EXPECT_EQ(simplex_noise(glm::vec3(2.0f, -3.0f, 4.0f)), 0.0f);
  // Continuity: a tiny step never jumps (also across simplex boundaries, which the walk crosses).
  float previous = simplex_noise(glm::vec3(-2.0f, 0.5f, 1.0f));
  for (int i = 1; i < 100000; ++i) {
    const float n = simplex_noise(glm::vec3(-2.0f + 1e-4f * i, 0.5f + 0.37e-4f * i, 1.0f - 0.61e-4f * i));
    ASSERT_LT(std::abs(n - previous), 0.01f) << "at step " << i;
    previous = n;
  }
}

TEST(Noise, HashSpreadsNeighbouringCorners) {
  std::set<std::uint32_t> gradients;
  for (int x = -2; x <= 2; ++x) {
    for (int y = -2; y <= 2; ++y) {
      for (int z = -2; z <= 2; ++z) gradients.insert(lattice_hash({x, y, z}) & 15u);
    }
  }
  EXPECT_EQ(gradients.size(), 16u);  // all 16 gradient codes among 125 neighbours
  EXPECT_NE(lattice_hash({1, 0, 0}), lattice_hash({0, 1, 0}));
  EXPECT_NE(lattice_hash({1, 0, 0}), lattice_hash({0, 0, 1}));
}

TEST(ProceduralValue, ThresholdSharpnessAndBounds) {
  ProceduralTexture t;
  t.threshold = 0.2f;
  t.sharpness = 3.0f;
  int kept = 0;
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 p{0.05f * i, 0.3f, -0.2f};
    const float n = simplex_noise(procedural_noise_input(t, p));
    const float v = procedural_value(t, p);
    if (n < 0.2f) {
      EXPECT_EQ(v, 0.0f);
    } else {
      EXPECT_FLOAT_EQ(v, std::min(1.0f, 3.0f * n));
      ++kept;
    }
  }
  EXPECT_GT(kept, 100);

  t.bounds_min = glm::vec3(-1.0f);
  t.bounds_max = glm::vec3(1.0f);
  t.bounds_falloff = 0.25f;
  EXPECT_EQ(procedural_value(t, {1.01f, 0.0f, 0.0f}), 0.0f);             // outside
  EXPECT_FLOAT_EQ(effective_threshold(t, {0.0f, 0.0f, 0.0f}), 0.2f);     // deep inside
  EXPECT_FLOAT_EQ(effective_threshold(t, {1.0f, 0.0f, 0.0f}), 1.0f);     // on a face
  const float half = effective_threshold(t, {0.875f, 0.0f, 0.0f});        // halfway in the band
  EXPECT_NEAR(half, 0.2f + 0.8f * 0.5f, 1e-6f);
  // The threshold only rises toward the faces: monotone along the way out.
  float previous = 0.0f;
  for (int i = 0; i <= 100; ++i) {
    const float th = effective_threshold(t, {0.7f + 0.003f * i, 0.0f, 0.0f});
    EXPECT_GE(th, previous);
    previous = th;
  }
}

// The noise hashes each simplex corner from the shared c0 · K plus the offset's keys; the
// textbook way hashes every corner on its own. Both must give the same noise, bit for bit.
TEST(Noise, SharedCornerKeysEqualHashingEachCorner) {
  const auto textbook = [](glm::vec3 p) {
    const float s = (p.x + p.y + p.z) * (1.0f / 3.0f);
    const glm::vec3 cell = glm::floor(glm::vec3(p.x + s, p.y + s, p.z + s));
    const float t = (cell.x + cell.y + cell.z) * (1.0f / 6.0f);
    const glm::vec3 d0{p.x - (cell.x - t), p.y - (cell.y - t), p.z - (cell.z - t)};
    const glm::vec3 g{d0.x >= d0.y ? 1.0f : 0.0f, d0.y >= d0.z ? 1.0f : 0.0f, d0.z > d0.x ? 1.0f : 0.0f};
    const glm::vec3 l = glm::vec3(1.0f) - g;
    const glm::vec3 o[4] = {glm::vec3(0.0f), glm::min(g, glm::vec3(l.z, l.x, l.y)),
                            glm::max(g, glm::vec3(l.z, l.x, l.y)), glm::vec3(1.0f)};
    float n = 0.0f;
    for (int k = 0; k < 4; ++k) {
      const float unskew = static_cast<float>(k) * (1.0f / 6.0f);
      const glm::vec3 d{d0.x - o[k].x + unskew, d0.y - o[k].y + unskew, d0.z - o[k].z + unskew};
      float w = std::max(0.5f - (d.x * d.x + d.y * d.y + d.z * d.z), 0.0f);
      w *= w;
      std::uint32_t h = lattice_hash(glm::ivec3(cell) + glm::ivec3(o[k])) & 15u;
      const float u = h < 8u ? d.x : d.y;
      const float v = h < 4u ? d.y : ((h == 12u || h == 14u) ? d.x : d.z);
      n += w * w * (((h & 1u) != 0u ? -u : u) + ((h & 2u) != 0u ? -v : v));
    }
    return std::clamp(simplex_scale * n, -1.0f, 1.0f);
  };
  int nonzero = 0;
  for (int i = 0; i < 20000; ++i) {
    const glm::vec3 p{0.173f * i - 900.0f, -0.091f * i + 31.0f, 0.057f * i - 7.0f};
    const float n = simplex_noise(p);
    ASSERT_NEAR(n, textbook(p), 1e-6f) << "at step " << i;
    nonzero += n != 0.0f ? 1 : 0;
  }
  EXPECT_GT(nonzero, 19000);
}

TEST(ProceduralValue, ConstantNoiseAndMasksThatAreZeroEverywhere) {
  ProceduralTexture solid;
  solid.frequency = glm::vec3(0.0f);
  solid.displacement = {11.84f, 0.0f, 5.83f};
  solid.threshold = -1.0f;
  solid.distortion = 0.2f;
  solid.bounds_min = glm::vec3(-1.0f);
  solid.bounds_max = glm::vec3(1.0f);
  solid.bounds_falloff = 0.3f;
  ASSERT_TRUE(has_constant_noise(solid));
  const float n = constant_noise(solid);
  solid.sharpness = n > 0.0f ? 2.0f : -2.0f;  // a positive value inside, whatever the noise's sign
  EXPECT_EQ(n, simplex_noise(procedural_noise_input(solid, {0.4f, -0.7f, 0.2f})));
  EXPECT_NE(n, simplex_noise(solid.displacement));  // the distortion is part of it
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 p{-0.99f + 0.01f * i, 0.1f, -0.2f};
    const float expected =
        n >= effective_threshold(solid, p) ? std::clamp(solid.sharpness * n, 0.0f, 1.0f) : 0.0f;
    EXPECT_EQ(procedural_value(solid, p), expected);
  }
  EXPECT_FALSE(is_zero_everywhere(solid));

  ProceduralTexture above = solid;  // the constant noise never reaches the threshold
  above.threshold = n + 0.01f;
  EXPECT_TRUE(is_zero_everywhere(above));
  ProceduralTexture flat = solid;  // sharpness 0: clamp(0 · n) = 0
  flat.sharpness = 0.0f;
  EXPECT_TRUE(is_zero_everywhere(flat));
  ProceduralTexture negative = solid;  // a negative value clamps to 0
  negative.sharpness = -solid.sharpness;
  EXPECT_TRUE(is_zero_everywhere(negative));
  ProceduralTexture high;  // noise: above a threshold of 1 nothing is kept
  high.threshold = 1.01f;
  EXPECT_TRUE(is_zero_everywhere(high));
  ProceduralTexture spots;
  spots.threshold = 0.9f;
  EXPECT_FALSE(has_constant_noise(spots));
  EXPECT_FALSE(is_zero_everywhere(spots));
  for (float threshold : {-1.0f, n - 0.01f}) {  // values of any sign, from the same noise
    ProceduralTexture t = solid;
    t.threshold = threshold;
    EXPECT_FALSE(is_zero_everywhere(t)) << threshold;
    EXPECT_GT(procedural_value(t, glm::vec3(0.0f)), 0.0f) << threshold;
  }
}

TEST(ProceduralValue, DisplacementMovesAndDistortionWarps) {
  ProceduralTexture a;
  ProceduralTexture b = a;
  b.displacement = {10.0f, 0.0f, 0.0f};
  EXPECT_FLOAT_EQ(simplex_noise(procedural_noise_input(b, {0.3f, 0.2f, 0.1f})), simplex_noise({10.3f, 0.2f, 0.1f}));
  ProceduralTexture c = a;
  c.distortion = 0.3f;
  const glm::vec3 p{0.3f, 0.2f, 0.1f};
  const float w = simplex_noise(p * distortion_frequency + distortion_offset);
  EXPECT_EQ(procedural_noise_input(c, p), p + glm::vec3(0.3f * w));
  EXPECT_NE(w, 0.0f);
}

class NoiseGpu : public PassTest {};

TEST_F(NoiseGpu, ShaderMatchesCpuReferenceWithin1e3) {
  auto probe = NoiseProbe::create();
  ASSERT_TRUE(probe.has_value()) << probe.error().message;
  constexpr int w = 256;
  constexpr int h = 64;
  auto target = resources().acquire({w, h, TextureFormat::r32f, false});
  ASSERT_TRUE(target.has_value()) << target.error().message;
  struct Plane {
    glm::vec3 origin, step_x, step_y;
  };
  const Plane planes[] = {
      {{-3.7f, 1.3f, 0.45f}, {0.071f, 0.0f, 0.013f}, {0.0f, 0.083f, -0.021f}},
      {{100.3f, -57.1f, 12.9f}, {0.013f, 0.029f, 0.0f}, {-0.017f, 0.0f, 0.031f}},  // far from the origin
      {{0.0f, 0.0f, 0.0f}, {0.25f, 0.0f, 0.0f}, {0.0f, 0.25f, 0.0f}},             // exact lattice hits
  };
  for (const Plane& plane : planes) {
    probe->render(*resources().get(*target), plane.origin, plane.step_x, plane.step_y);
    auto pixels = read_texture_float(resources().get(*target)->texture, 1);
    ASSERT_TRUE(pixels.has_value()) << pixels.error().message;
    float worst = 0.0f;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const glm::vec3 p = plane.origin + static_cast<float>(x) * plane.step_x + static_cast<float>(y) * plane.step_y;
        const float gpu = pixels->pixels[static_cast<std::size_t>(y) * w + x];
        worst = std::max(worst, std::abs(gpu - simplex_noise(p)));
      }
    }
    EXPECT_LT(worst, 1e-3f) << "plane at " << plane.origin.x;
  }
  resources().release(*target);
}

}  // namespace
}  // namespace herd::render
