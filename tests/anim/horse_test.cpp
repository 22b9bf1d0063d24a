// The assembled built-in horse: one skinned mesh, one textured material, the three masks and the
// walk; the same bytes every call; and a GLB round trip that keeps all of it.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <set>
#include <string>

#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/horse_walk.hpp"

namespace herd::anim {
namespace {

const Model& horse() {
  static const Model model = build_horse();
  return model;
}

TEST(Horse, HasOneSkinnedTexturedMeshMasksAndTheWalk) {
  const Model& m = horse();
  EXPECT_EQ(m.skeleton.joints.size(), 48u);
  ASSERT_EQ(m.meshes.size(), 1u);
  ASSERT_EQ(m.meshes[0].primitives.size(), 1u);
  const Primitive& p = m.meshes[0].primitives[0];
  EXPECT_GE(p.indices.size() / 3, 5000u);
  ASSERT_EQ(m.materials.size(), 1u);
  ASSERT_EQ(p.material, 0);
  const int texture = m.materials[0].base_color_texture;
  ASSERT_GE(texture, 0);
  ASSERT_LT(texture, static_cast<int>(m.images.size()));
  const Image& base = m.images[static_cast<std::size_t>(texture)];
  EXPECT_EQ(base.width, 1024);
  EXPECT_EQ(base.height, 1024);
  EXPECT_GE(base.channels, 3);
  ASSERT_EQ(m.masks.size(), 3u);
  EXPECT_EQ(m.masks[0].name, "coat");
  EXPECT_EQ(m.masks[1].name, "mane_tail");
  EXPECT_EQ(m.masks[2].name, "forehead");
  for (const Image& mask : m.masks) {
    EXPECT_EQ(mask.width, base.width) << mask.name;
    EXPECT_EQ(mask.height, base.height) << mask.name;
    EXPECT_EQ(mask.channels, 1) << mask.name;
  }
  ASSERT_EQ(m.clips.size(), 1u);
  EXPECT_EQ(m.clips[0].name, "walk");
  EXPECT_NEAR(m.clips[0].duration, walk_duration, 1e-4f);
  std::set<int> animated;
  for (const RawChannel& c : m.clips[0].channels) animated.insert(c.joint);
  EXPECT_EQ(animated.size(), 25u);
}

TEST(Horse, IsTheSameEveryCall) {
  const Model again = build_horse();
  const Model& first = horse();
  const Primitive& a = first.meshes[0].primitives[0];
  const Primitive& b = again.meshes[0].primitives[0];
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(glm::vec3)), 0);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(first.images[0].pixels, again.images[0].pixels);
  for (std::size_t i = 0; i < first.masks.size(); ++i)
    EXPECT_EQ(first.masks[i].pixels, again.masks[i].pixels);
  ASSERT_EQ(first.clips.size(), again.clips.size());
  for (std::size_t c = 0; c < first.clips[0].channels.size(); ++c)
    EXPECT_EQ(first.clips[0].channels[c].values, again.clips[0].channels[c].values);
}

TEST(Horse, SurvivesAGlbRoundTrip) {
  const auto dir = std::filesystem::temp_directory_path() / "herd_horse_round_trip";
  std::filesystem::create_directories(dir);
  const auto path = dir / "horse.glb";
  const Status saved = save_glb(horse(), path);
  ASSERT_TRUE(saved.has_value()) << saved.error().message;
  const Result<Model> loaded = load_gltf(path);
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const Model& m = *loaded;
  ASSERT_EQ(m.skeleton.joints.size(), 48u);
  for (std::size_t j = 0; j < 48; ++j) EXPECT_EQ(m.skeleton.joints[j].name, horse().skeleton.joints[j].name);
  ASSERT_EQ(m.meshes.size(), 1u);
  const Primitive& p = m.meshes[0].primitives.at(0);
  const Primitive& original = horse().meshes[0].primitives[0];
  EXPECT_EQ(p.positions.size(), original.positions.size());
  EXPECT_EQ(p.indices.size(), original.indices.size());
  EXPECT_EQ(m.clips.size(), 1u);
  EXPECT_EQ(m.masks.size(), 3u);
  ASSERT_EQ(m.images.size(), 1u);
  EXPECT_EQ(m.images[0].pixels, horse().images[0].pixels);
}

}  // namespace
}  // namespace herd::anim
