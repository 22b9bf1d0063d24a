#include "herd/render/noise.hpp"

#include <cmath>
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
