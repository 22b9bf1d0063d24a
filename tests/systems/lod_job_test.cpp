#include "herd/systems/lod_job.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

namespace herd::systems {
namespace {

constexpr float fov = 0.6f;  // radians
constexpr float height_px = 720.0f;

LodCamera camera_at(glm::vec3 eye, glm::vec3 target) {
  LodCamera camera;
  camera.eye = eye;
  camera.viewport_height_px = height_px;
  camera.fov_y_radians = fov;
  camera.view_projection = glm::perspective(fov, 16.0f / 9.0f, 0.5f, 300.0f) *
                           glm::lookAt(eye, target, glm::vec3(0.0f, 1.0f, 0.0f));
  return camera;
}

// The job's spans over vectors it owns, for n horses.
struct Horses {
  std::vector<BoundingSphere> spheres;
  std::vector<float> scales;
  std::vector<std::uint8_t> previous;
  std::vector<std::uint8_t> levels;
  std::vector<std::uint8_t> visible;

  explicit Horses(std::vector<BoundingSphere> s)
      : spheres(std::move(s)),
        scales(spheres.size(), 1.0f),
        previous(spheres.size(), no_previous_level),
        levels(spheres.size(), 77),
        visible(spheres.size(), 77) {}

  LodJob job(const LodCamera& camera, std::span<const float> errors) {
    LodJob job;
    job.camera = camera;
    job.level_errors = errors;
    job.spheres = spheres;
    job.scales = scales;
    job.previous = previous;
    job.levels = levels;
    job.visible = visible;
    return job;
  }
};

// Brute force: a sphere is seen when one of many points of it (its centre and its surface)
// lands inside the clip volume.
bool some_point_inside(const glm::mat4& view_projection, const BoundingSphere& sphere) {
  const auto in_clip = [&](glm::vec3 p) {
    const glm::vec4 c = view_projection * glm::vec4(p, 1.0f);
    return std::abs(c.x) <= c.w && std::abs(c.y) <= c.w && std::abs(c.z) <= c.w;
  };
  if (in_clip(sphere.centre)) return true;
  constexpr int samples = 400;
  for (int k = 0; k < samples; ++k) {  // a Fibonacci sphere
    const float y = 1.0f - 2.0f * (float(k) + 0.5f) / samples;
    const float r = std::sqrt(1.0f - y * y);
    const float phi = 2.39996323f * float(k);
    if (in_clip(sphere.centre + sphere.radius * glm::vec3(r * std::cos(phi), y, r * std::sin(phi))))
      return true;
  }
  return false;
}

TEST(LodJob, CullingAgreesWithABruteForceTestOfEveryHorse) {
  std::mt19937 random(17);
  std::uniform_real_distribution<float> coordinate(-150.0f, 150.0f);
  std::uniform_real_distribution<float> radius(0.5f, 6.0f);
  std::vector<BoundingSphere> spheres;
  for (int i = 0; i < 3000; ++i)
    spheres.push_back({{coordinate(random), coordinate(random) * 0.2f, coordinate(random)}, radius(random)});
  Horses horses(spheres);
  const LodCamera camera = camera_at({10.0f, 30.0f, 60.0f}, {0.0f, 0.0f, -40.0f});
  const std::vector<float> errors{0.0f};
  ASSERT_TRUE(horses.job(camera, errors).run());
  int seen = 0;
  int culled = 0;
  int conservative = 0;  // kept by the plane test though no sampled point is inside
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const bool brute = some_point_inside(camera.view_projection, spheres[i]);
    ASSERT_LE(horses.visible[i], 1);
    if (brute) {
      EXPECT_EQ(horses.visible[i], 1) << "horse " << i << " is in view but culled";
    }
    if (horses.visible[i] == 1) {
      ++seen;
      conservative += brute ? 0 : 1;
    } else {
      ++culled;
    }
  }
  EXPECT_GT(seen, 200);
  EXPECT_GT(culled, 1000);
  // Only spheres by a frustum corner pass the plane test without being seen.
  EXPECT_LT(conservative, seen / 20) << conservative << " of " << seen;
}

TEST(LodJob, NoCullKeepsEveryHorse) {
  Horses horses({{{0.0f, 0.0f, 500.0f}, 1.0f}, {{0.0f, 0.0f, -20.0f}, 1.0f}});
  const std::vector<float> errors{0.0f};
  LodJob job = horses.job(camera_at({0.0f, 2.0f, 0.0f}, {0.0f, 0.0f, -10.0f}), errors);
  ASSERT_TRUE(job.run());
  EXPECT_EQ(horses.visible, (std::vector<std::uint8_t>{0, 1}));
  job.cull = false;
  ASSERT_TRUE(job.run());
  EXPECT_EQ(horses.visible, (std::vector<std::uint8_t>{1, 1}));
}

// The horse's chain, roughly: millimetres at level 1, a few centimetres at the coarsest.
const std::vector<float> chain{0.0f, 0.002f, 0.006f, 0.015f, 0.04f};

TEST(LodJob, FartherHorsesDrawCoarserLevels) {
  std::vector<BoundingSphere> spheres;
  for (int i = 0; i < 200; ++i) spheres.push_back({{0.0f, 1.0f, -2.0f - 1.5f * float(i)}, 1.5f});
  Horses horses(spheres);
  const LodCamera camera = camera_at({0.0f, 1.5f, 0.0f}, {0.0f, 1.0f, -10.0f});
  ASSERT_TRUE(horses.job(camera, chain).run());
  EXPECT_EQ(horses.levels.front(), 0);
  EXPECT_EQ(horses.levels.back(), chain.size() - 1);
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(horses.levels[i], horses.levels[i - 1]) << "horse " << i;
    }
    // The chosen level is within the threshold and the next coarser one is not.
    const float distance = glm::length(spheres[i].centre - camera.eye) - spheres[i].radius;
    const std::uint8_t level = horses.levels[i];
    EXPECT_LE(projected_pixels(chain[level], distance, camera), 1.0f);
    if (level + 1u < chain.size()) {
      EXPECT_GT(projected_pixels(chain[level + 1], distance, camera), 1.0f);
    }
  }
  // A horse twice as large carries its model's error twice as far on screen.
  Horses big(spheres);
  big.scales.assign(spheres.size(), 2.0f);
  ASSERT_TRUE(big.job(camera, chain).run());
  int finer = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    EXPECT_LE(big.levels[i], horses.levels[i]);
    finer += big.levels[i] < horses.levels[i] ? 1 : 0;
  }
  EXPECT_GT(finer, 0);
}

TEST(LodJob, NoLodDrawsLevelZero) {
  Horses horses({{{0.0f, 1.0f, -250.0f}, 1.5f}});
  LodJob job = horses.job(camera_at({0.0f, 1.5f, 0.0f}, {0.0f, 1.0f, -10.0f}), chain);
  job.select = false;
  ASSERT_TRUE(job.run());
  EXPECT_EQ(horses.levels[0], 0);
}

// A horse walking back and forth across the distance where level 1 meets the threshold.
std::vector<std::uint8_t> walk_across_threshold(float band) {
  const LodCamera camera = camera_at({0.0f, 1.5f, 0.0f}, {0.0f, 1.0f, -10.0f});
  const float radius = 1.0f;
  // Distance at which level 1's error projects to exactly 1 px.
  const float threshold = chain[1] * height_px / (2.0f * std::tan(0.5f * fov));
  Horses horse({{{0.0f, 1.5f, 0.0f}, radius}});
  std::vector<std::uint8_t> levels;
  for (int frame = 0; frame < 40; ++frame) {
    // ±4 %: projected error swings between about 0.96 and 1.04 px, inside a 0.8 band.
    const float distance = threshold * (frame % 2 == 0 ? 1.04f : 0.96f);
    horse.spheres[0].centre = camera.eye + glm::vec3(0.0f, 0.0f, -(distance + radius));
    LodJob job = horse.job(camera, chain);
    job.coarsen_band = band;
    EXPECT_TRUE(job.run());
    levels.push_back(horse.levels[0]);
    horse.previous[0] = horse.levels[0];
  }
  return levels;
}

TEST(LodJob, HysteresisHoldsAHorseOnItsLevelWithinTheBand) {
  const std::vector<std::uint8_t> held = walk_across_threshold(0.8f);
  EXPECT_EQ(held.front(), 1);  // new, 1.04 × the threshold distance: level 1 fits
  for (std::size_t f = 1; f < held.size(); ++f) EXPECT_EQ(held[f], 0) << "frame " << f;
  // Without a band the same walk flips level every frame: the test above can tell.
  const std::vector<std::uint8_t> flipping = walk_across_threshold(1.0f);
  int changes = 0;
  for (std::size_t f = 1; f < flipping.size(); ++f) changes += flipping[f] != flipping[f - 1] ? 1 : 0;
  EXPECT_EQ(changes, int(flipping.size()) - 1);
}

TEST(LodJob, AHeldLevelStaysUntilACoarserOneFitsTheBand) {
  const LodCamera camera = camera_at({0.0f, 1.5f, 0.0f}, {0.0f, 1.0f, -10.0f});
  const float unit = chain[1] * height_px / (2.0f * std::tan(0.5f * fov));  // level 1 at 1 px
  Horses horse({{{0.0f, 1.5f, 0.0f}, 1.0f}});
  for (const float px : {0.9f, 0.85f, 0.79f}) {  // level 1's projected error at this distance
    horse.spheres[0].centre = camera.eye + glm::vec3(0.0f, 0.0f, -(unit / px + 1.0f));
    horse.previous[0] = 0;
    ASSERT_TRUE(horse.job(camera, chain).run());
    EXPECT_EQ(horse.levels[0], px < 0.8f ? 1 : 0) << px << " px";
  }
}

TEST(LodJob, BadInputWritesNothing) {
  Horses horses({{{0.0f, 0.0f, -10.0f}, 1.0f}});
  const LodCamera camera = camera_at({0.0f, 1.5f, 0.0f}, {0.0f, 1.0f, -10.0f});
  LodJob job = horses.job(camera, chain);
  ASSERT_TRUE(job.validate());
  job.error_px = 0.0f;
  EXPECT_FALSE(job.run());
  job = horses.job(camera, chain);
  job.coarsen_band = 1.5f;
  EXPECT_FALSE(job.run());
  job = horses.job(camera, chain);
  job.level_errors = {};
  EXPECT_FALSE(job.run());
  job = horses.job(camera, chain);
  job.scales = {};
  EXPECT_FALSE(job.run());
  job = horses.job(camera, chain);
  job.camera.viewport_height_px = std::nanf("");
  EXPECT_FALSE(job.run());
  EXPECT_EQ(horses.levels[0], 77);
  EXPECT_EQ(horses.visible[0], 77);
}

}  // namespace
}  // namespace herd::systems
