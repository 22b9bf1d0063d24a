#include "herd/systems/skin_system.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "herd/anim/horse.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/ecs/registry.hpp"

namespace {

using namespace herd::systems;

herd::anim::Skeleton horse_skeleton() {
  return herd::anim::build_skeleton(herd::anim::build_horse_skeleton()).value();
}

TEST(ShapeJob, AppliesTheModifierAndComputesLocomotion) {
  const herd::anim::Skeleton skeleton = horse_skeleton();
  herd::anim::SkeletonModifier modifier;
  modifier.scale_bone("femur_hl", glm::vec3(1.2f)).scale_bone("belly", {1.3f, 1.3f, 1.0f}, false);
  const auto n = static_cast<std::size_t>(skeleton.num_joints());
  std::vector<herd::anim::Transform> scratch(n);
  std::vector<glm::vec3> translations(n), scales(n);
  herd::anim::Locomotion locomotion;
  const ShapeJob job{&skeleton, &modifier, scratch, translations, scales, &locomotion};
  ASSERT_TRUE(job.run());
  const std::vector<herd::anim::Transform> expected = modifier.apply(skeleton).value();
  for (std::size_t j = 0; j < n; ++j) {
    EXPECT_EQ(translations[j], expected[j].translation) << j;
    EXPECT_EQ(scales[j], expected[j].scale) << j;
  }
  const herd::anim::Locomotion direct = herd::anim::compute_locomotion(skeleton, expected).value();
  EXPECT_EQ(locomotion.hind_ratio, direct.hind_ratio);
  EXPECT_EQ(locomotion.stride_scale, direct.stride_scale);
  EXPECT_EQ(locomotion.ground_offset, direct.ground_offset);
  EXPECT_GT(locomotion.hind_ratio, 1.05f);
}

TEST(ShapeJob, AnUnknownBoneKeepsTheModelledShapeAndSaysWhich) {
  const herd::anim::Skeleton skeleton = horse_skeleton();
  herd::anim::SkeletonModifier modifier;
  modifier.scale_bone("wing_l", glm::vec3(2.0f));
  const auto n = static_cast<std::size_t>(skeleton.num_joints());
  std::vector<herd::anim::Transform> scratch(n);
  std::vector<glm::vec3> translations(n), scales(n);
  herd::anim::Locomotion locomotion;
  locomotion.stride_scale = 7.0f;
  const herd::Status status =
      ShapeJob{&skeleton, &modifier, scratch, translations, scales, &locomotion}.run();
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("wing_l"), std::string::npos) << status.error().message;
  for (std::size_t j = 0; j < n; ++j) EXPECT_EQ(translations[j], skeleton.rest_pose()[j].translation);
  EXPECT_FLOAT_EQ(locomotion.stride_scale, 1.0f);
}

TEST(SkinSystem, UpdatesPendingHorsesOnlyAndSetsTheirSpeed) {
  const herd::anim::Skeleton skeleton = horse_skeleton();
  herd::ecs::Registry registry;
  const auto tall = registry.create();
  const auto done = registry.create();
  SkinComponent skin;
  for (const char* bone : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
    skin.modifier.scale_bone(bone, glm::vec3(1.1f));
  }
  registry.emplace<SkinComponent>(tall, skin);
  skin.state = ComponentState::ready;  // already up to date: must stay untouched
  registry.emplace<SkinComponent>(done, skin);
  registry.emplace<Movement>(tall, Movement{0.0f, 0});
  registry.emplace<Movement>(done, Movement{0.123f, 1});

  SkinSystem system(skeleton, 0.25f);
  ASSERT_TRUE(system.update(registry));
  EXPECT_EQ(system.updated(), 1u);
  const SkinComponent& s = registry.get<SkinComponent>(tall);
  EXPECT_EQ(s.state, ComponentState::ready);
  ASSERT_EQ(s.rest_translations.size(), 48u);
  EXPECT_NEAR(s.locomotion.stride_scale, 1.1f, 0.02f);
  EXPECT_FLOAT_EQ(registry.get<Movement>(tall).speed, 0.25f * s.locomotion.stride_scale);
  EXPECT_TRUE(registry.get<SkinComponent>(done).rest_translations.empty());
  EXPECT_FLOAT_EQ(registry.get<Movement>(done).speed, 0.123f);

  ASSERT_TRUE(system.update(registry));
  EXPECT_EQ(system.updated(), 1u);  // nothing pending any more
}

TEST(SkinSystem, ReportsABadModifierAndStillMakesTheHorseReady) {
  const herd::anim::Skeleton skeleton = horse_skeleton();
  herd::ecs::Registry registry;
  const auto e = registry.create();
  SkinComponent skin;
  skin.modifier.translate_bone("no_such_bone", glm::vec3(1.0f));
  registry.emplace<SkinComponent>(e, std::move(skin));
  registry.emplace<Movement>(e, Movement{});
  SkinSystem system(skeleton, 0.2f);
  const herd::Status status = system.update(registry);
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("no_such_bone"), std::string::npos);
  EXPECT_EQ(registry.get<SkinComponent>(e).state, ComponentState::ready);
  EXPECT_FLOAT_EQ(registry.get<Movement>(e).speed, 0.2f);
}

}  // namespace
