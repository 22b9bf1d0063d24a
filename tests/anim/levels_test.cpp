#include "herd/anim/levels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "herd/anim/horse.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skinning_palette_job.hpp"
#if defined(HERD_FOX_MODEL)
#include "herd/anim/gltf.hpp"
#endif

namespace herd::anim {
namespace {

// Every level of every primitive: only the primitive's own vertices, whole triangles, fewer
// triangles and a larger error than the level before.
void expect_a_chain(const Model& model, const std::string& what) {
  std::size_t primitives_with_levels = 0;
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      std::size_t previous_triangles = primitive.indices.size() / 3;
      float previous_error = 0.0f;
      if (!primitive.levels.empty()) ++primitives_with_levels;
      for (std::size_t l = 0; l < primitive.levels.size(); ++l) {
        const Level& level = primitive.levels[l];
        SCOPED_TRACE(what + " level " + std::to_string(l + 1));
        ASSERT_EQ(level.indices.size() % 3, 0u);
        for (const std::uint32_t index : level.indices) ASSERT_LT(index, primitive.positions.size());
        const std::size_t triangles = level.indices.size() / 3;
        EXPECT_GT(triangles, 0u);
        EXPECT_LT(triangles, previous_triangles);
        EXPECT_GT(level.error, previous_error);
        previous_triangles = triangles;
        previous_error = level.error;
      }
    }
  }
  EXPECT_GT(primitives_with_levels, 0u) << what;
}

const Model& horse_with_levels() {
  static const Model model = [] {
    Model horse = build_horse(64);  // the coat's size does not matter to the mesh
    build_levels(horse);
    return horse;
  }();
  return model;
}

// The walk's bound holds between its sampled times too: every vertex of the horse at the
// midpoints between the 16 samples, in the root palette's space, lies inside (2 cm to spare for
// what a hoof moves between two samples).
TEST(Levels, TheWalksBoundHoldsTheHorseAtEveryTime) {
  const Model horse = build_horse(16);
  Result<Skeleton> skeleton = build_skeleton(horse.skeleton);
  ASSERT_TRUE(skeleton.has_value());
  Result<Clip> walk = build_clip(horse.clips.at(0), *skeleton);
  ASSERT_TRUE(walk.has_value());
  const RootBound bound = clip_bound(horse, *skeleton, *walk);
  EXPECT_GT(bound.radius, 1.0f);  // the horse is 2.5 m from nose to tail
  EXPECT_LT(bound.radius, 2.5f);
  const auto joints = static_cast<std::size_t>(skeleton->num_joints());
  std::vector<Transform> locals(joints);
  std::vector<glm::mat4> models(joints), palette(joints);
  float farthest = 0.0f;
  for (int k = 0; k < 16; ++k) {
    SamplingJob sampling;
    sampling.clip = &*walk;
    sampling.time = walk->duration() * (static_cast<float>(k) + 0.5f) / 16.0f;
    sampling.rest = skeleton->rest_pose();
    sampling.output = locals;
    ASSERT_TRUE(sampling.run());
    ASSERT_TRUE((LocalToModelJob{skeleton->parents(), locals, glm::mat4(1.0f), models}.run()));
    ASSERT_TRUE((SkinningPaletteJob{models, skeleton->inverse_binds(), palette}.run()));
    const glm::mat4 to_root = glm::inverse(palette[0]);
    for (const Primitive& p : horse.meshes.at(0).primitives) {
      for (std::size_t v = 0; v < p.positions.size(); ++v) {
        glm::mat4 skin(0.0f);
        for (int j = 0; j < 4; ++j) skin += p.weights[v][j] * palette[p.joints[v][j]];
        const glm::vec3 at(to_root * skin * glm::vec4(p.positions[v], 1.0f));
        farthest = std::max(farthest, glm::length(at - bound.centre));
      }
    }
  }
  EXPECT_LE(farthest, bound.radius + 0.02f);
  EXPECT_EQ(clip_bound(Model{}, *skeleton, *walk).radius, 0.0f) << "no vertices, no bound";
}

TEST(Levels, TheHorseGetsAChainOverItsOwnVertices) {
  const Model& horse = horse_with_levels();
  expect_a_chain(horse, "horse");
  // Vertex order and data are the full mesh's: the same build without levels has them all.
  const Model plain = build_horse(64);
  ASSERT_EQ(plain.meshes.size(), horse.meshes.size());
  for (std::size_t m = 0; m < plain.meshes.size(); ++m) {
    for (std::size_t p = 0; p < plain.meshes[m].primitives.size(); ++p) {
      const Primitive& a = plain.meshes[m].primitives[p];
      const Primitive& b = horse.meshes[m].primitives[p];
      EXPECT_EQ(a.positions, b.positions);
      EXPECT_EQ(a.uvs, b.uvs);
      EXPECT_EQ(a.indices, b.indices);
    }
  }
}

TEST(Levels, TheHorsesCoarsestLevelHasAtMost1500Triangles) {
  std::size_t coarsest = 0;
  for (const Mesh& mesh : horse_with_levels().meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      ASSERT_FALSE(primitive.levels.empty());
      coarsest += primitive.levels.back().indices.size() / 3;
    }
  }
  EXPECT_LE(coarsest, 1500u);
}

// The distance from p to the segment ab.
float segment_distance(glm::vec3 p, glm::vec3 a, glm::vec3 b) {
  const glm::vec3 ab = b - a;
  const float t = glm::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-20f), 0.0f, 1.0f);
  return glm::length(p - (a + t * ab));
}

// The distance from p to triangle abc, another way than the library's: to the plane where p's
// foot falls inside (all three edge tests agree), else to the nearest edge.
float triangle_distance(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 normal = glm::cross(b - a, c - a);
  const float area = glm::length(normal);
  const float edges = std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
  if (area < 1e-12f) return edges;
  const glm::vec3 n = normal / area;
  const glm::vec3 foot = p - glm::dot(p - a, n) * n;
  const bool inside = glm::dot(glm::cross(b - a, foot - a), n) >= 0.0f &&
                      glm::dot(glm::cross(c - b, foot - b), n) >= 0.0f &&
                      glm::dot(glm::cross(a - c, foot - c), n) >= 0.0f;
  return inside ? std::abs(glm::dot(p - a, n)) : edges;
}

// Each level's error is how far the full surface strays from it: the largest distance from a
// vertex of the full mesh to the level's triangles, measured here by brute force (every vertex
// against every triangle) on the horse's coarsest level.
TEST(Levels, AnErrorIsTheFullSurfacesLargestDistanceFromTheLevel) {
  const Primitive& primitive = horse_with_levels().meshes.at(0).primitives.at(0);
  ASSERT_GE(primitive.levels.size(), 2u);
  const Level& coarsest = primitive.levels.back();
  std::vector<bool> used(primitive.positions.size(), false);
  for (const std::uint32_t index : primitive.indices) used[index] = true;
  float largest = 0.0f;
  for (std::size_t v = 0; v < primitive.positions.size(); ++v) {
    if (!used[v]) continue;
    float nearest = std::numeric_limits<float>::max();
    for (std::size_t t = 0; t + 2 < coarsest.indices.size(); t += 3) {
      nearest = std::min(nearest, triangle_distance(primitive.positions[v], primitive.positions[coarsest.indices[t]],
                                                    primitive.positions[coarsest.indices[t + 1]],
                                                    primitive.positions[coarsest.indices[t + 2]]));
    }
    largest = std::max(largest, nearest);
  }
  // A coarser level claims at least its finer one's error.
  const float finer = primitive.levels[primitive.levels.size() - 2].error;
  EXPECT_NEAR(coarsest.error, std::max(largest, finer), 1e-5f);
  EXPECT_GT(largest, 0.005f) << "a coarse horse strays millimetres from the full one";
}

// A crumb far from the rest of a mesh, which the coarse levels drop, is still measured: their
// error is its distance from what they keep (a grid of bumps, 20 × 20 units, with a tiny
// triangle 1,000 units above it).
TEST(Levels, ACrumbTheLevelsDropCountsInTheirError) {
  constexpr int n = 20;
  Primitive mesh;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x)
      mesh.positions.emplace_back(float(x), float(y), 0.3f * std::sin(float(x)) * std::cos(float(y)));
  }
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const auto v = std::uint32_t(y * (n + 1) + x);
      mesh.indices.insert(mesh.indices.end(), {v, v + 1, v + n + 1, v + 1, v + n + 2, v + n + 1});
    }
  }
  const auto crumb = std::uint32_t(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), {{10.0f, 10.0f, 1000.0f}, {10.01f, 10.0f, 1000.0f}, {10.0f, 10.01f, 1000.0f}});
  mesh.indices.insert(mesh.indices.end(), {crumb, crumb + 1, crumb + 2});
  Model model;
  model.meshes.push_back(Mesh{"crumb", {mesh}});
  build_levels(model);
  const Primitive& built = model.meshes[0].primitives[0];
  ASSERT_FALSE(built.levels.empty());
  const Level& coarsest = built.levels.back();
  const bool dropped = std::find(coarsest.indices.begin(), coarsest.indices.end(), crumb) == coarsest.indices.end();
  ASSERT_TRUE(dropped) << "meshoptimizer kept the crumb; the test needs another";
  EXPECT_GT(coarsest.error, 990.0f);
  EXPECT_LT(coarsest.error, 1010.0f);
}

// A hostile model's positions (a crumb at 1e30, infinity or NaN) build levels without
// converting an out-of-range float to a cell of the error's grid (the gltf fuzz target found
// -6e30 so): the levels drop the crumb, and its distance from them is measured from outside the
// grid. The sanitizer build stops on such a conversion (-fsanitize=float-cast-overflow).
TEST(Levels, ACrumbBeyondFloatsBuildsLevels) {
  for (const float wild : {-6e30f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()}) {
    constexpr int n = 12;
    Primitive mesh;
    for (int y = 0; y <= n; ++y) {
      for (int x = 0; x <= n; ++x) mesh.positions.emplace_back(float(x), float(y), 0.2f * float((x * y) % 3));
    }
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const auto v = std::uint32_t(y * (n + 1) + x);
        mesh.indices.insert(mesh.indices.end(), {v, v + 1, v + n + 1, v + 1, v + n + 2, v + n + 1});
      }
    }
    const auto crumb = std::uint32_t(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {{wild, 1.0f, wild}, {wild, 1.01f, wild}, {wild, 1.0f, 1.0f}});
    mesh.indices.insert(mesh.indices.end(), {crumb, crumb + 1, crumb + 2});
    Model model;
    model.meshes.push_back(Mesh{"wild", {mesh}});
    build_levels(model);
    const std::vector<Level>& levels = model.meshes[0].primitives[0].levels;
    ASSERT_FALSE(levels.empty()) << wild;
    for (const Level& level : levels) {
      for (const std::uint32_t index : level.indices) ASSERT_LT(index, mesh.positions.size());
    }
    if (std::isfinite(wild)) {
      const std::vector<std::uint32_t>& coarsest = levels.back().indices;
      EXPECT_EQ(std::find(coarsest.begin(), coarsest.end(), crumb), coarsest.end()) << "the crumb is dropped";
      EXPECT_GT(levels.back().error, 1e29f);
    }
  }
}

// A flat grid has an open rim everywhere; locking the border keeps every rim vertex in every
// level, so the outline does not shrink, while the inside still simplifies. Unlocked (the
// default), the rim simplifies too.
TEST(Levels, LockedBordersKeepTheRim) {
  constexpr int n = 20;
  Model model;
  Primitive grid;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) {
      // A gentle bump so the inside has an error to measure.
      const float fx = float(x) / n - 0.5f;
      const float fy = float(y) / n - 0.5f;
      grid.positions.emplace_back(float(x), float(y), 2.0f * (0.25f - fx * fx - fy * fy));
    }
  }
  std::vector<bool> rim;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) rim.push_back(x == 0 || y == 0 || x == n || y == n);
  }
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const auto v = std::uint32_t(y * (n + 1) + x);
      grid.indices.insert(grid.indices.end(), {v, v + 1, v + n + 1, v + 1, v + n + 2, v + n + 1});
    }
  }
  model.meshes.push_back(Mesh{"grid", {grid}});
  Model unlocked = model;
  build_levels(unlocked);
  LevelOptions locked;
  locked.lock_border = true;
  locked.sloppy_fallback = false;  // clustering ignores the lock; only edge collapse keeps it
  build_levels(model, locked);
  const Primitive& built = model.meshes[0].primitives[0];
  ASSERT_FALSE(built.levels.empty());
  for (const Level& level : built.levels) {
    std::vector<bool> used(built.positions.size(), false);
    for (const std::uint32_t index : level.indices) used[index] = true;
    for (std::size_t v = 0; v < rim.size(); ++v) EXPECT_TRUE(!rim[v] || used[v]) << "rim vertex " << v;
    EXPECT_LT(level.indices.size(), built.indices.size());
  }
  const Primitive& free = unlocked.meshes[0].primitives[0];
  ASSERT_FALSE(free.levels.empty());
  std::vector<bool> used(free.positions.size(), false);
  for (const std::uint32_t index : free.levels.back().indices) used[index] = true;
  std::size_t rim_kept = 0;
  for (std::size_t v = 0; v < rim.size(); ++v) rim_kept += rim[v] && used[v] ? 1 : 0;
  EXPECT_LT(rim_kept, std::size_t(4 * n)) << "the unlocked rim simplifies";
}

TEST(Levels, AShorterChainDrawsItsCoarsestBeyondItsEnd) {
  Model model;
  Primitive a;
  a.indices = {0, 1, 2, 0, 2, 3};
  a.levels = {Level{{0, 1, 2}, 0.5f}};
  Primitive b;
  b.indices = {0, 1, 2, 0, 2, 3, 1, 2, 3};
  b.levels = {Level{{0, 1, 2, 0, 2, 3}, 0.25f}, Level{{0, 1, 2}, 2.0f}};
  model.meshes.push_back(Mesh{"m", {a, b}});
  EXPECT_EQ(level_errors(model), (std::vector<float>{0.0f, 0.5f, 2.0f}));
  const Primitive& first = model.meshes[0].primitives[0];
  EXPECT_EQ(&level_indices(first, 0), &first.indices);
  EXPECT_EQ(&level_indices(first, 2), &first.levels[0].indices);
  EXPECT_EQ(level_errors(Model{}), (std::vector<float>{0.0f}));
}

TEST(Levels, ReferencedVerticesCountsDistinctOnes) {
  EXPECT_EQ(referenced_vertices({0, 1, 2, 2, 1, 0, 5, 5, 5}, 6), 4u);
  EXPECT_EQ(referenced_vertices({}, 6), 0u);
}

#if defined(HERD_FOX_MODEL)
// A model herd did not make gets levels too.
TEST(Levels, TheFoxGetsAChain) {
  Result<Model> fox = load_gltf(HERD_FOX_MODEL);
  ASSERT_TRUE(fox) << fox.error().message;
  build_levels(*fox);
  expect_a_chain(*fox, "fox");
}
#endif

}  // namespace
}  // namespace herd::anim
