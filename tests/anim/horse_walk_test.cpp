#include "herd/anim/horse_walk.hpp"

#include <algorithm>
#include <array>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "contract_skeleton.hpp"
#include "herd/anim/clip.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skeleton_modifier.hpp"

namespace herd::anim {
namespace {

// Hoof order in the helpers: fl, fr, hl, hr. Lateral sequence: hl, fl, hr, fr.
constexpr std::array<std::size_t, 4> lateral_sequence = {2, 0, 3, 1};

struct Walk {
  RawSkeleton raw;
  Skeleton skeleton;
  RawClip raw_clip;
  Clip clip;
  testing::HoofPoints hooves;

  explicit Walk(RawSkeleton r) : raw(std::move(r)) {
    skeleton = build_skeleton(raw).value();
    Result<RawClip> built = build_walk_clip(raw);
    EXPECT_TRUE(built) << built.error().message;
    raw_clip = std::move(built).value();
    Result<Clip> c = build_clip(raw_clip, skeleton);
    EXPECT_TRUE(c) << c.error().message;
    clip = std::move(c).value();
    hooves = testing::hoof_points(raw);
  }

  // Model matrices at a frame, on `rest` (the skeleton's own when empty), with locomotion.
  std::vector<glm::mat4> model_at(int frame, std::span<const Transform> rest = {},
                                  const Locomotion* locomotion = nullptr) const {
    std::vector<Transform> pose(48);
    SamplingJob sample;
    sample.clip = &clip;
    sample.time = static_cast<float>(frame) / walk_fps;
    sample.rest = rest.empty() ? skeleton.rest_pose() : rest;
    if (!rest.empty()) sample.reference = skeleton.rest_pose();
    sample.output = pose;
    EXPECT_TRUE(sample.run());
    if (locomotion != nullptr) apply_locomotion(*locomotion, pose);
    std::vector<glm::mat4> model(48);
    EXPECT_TRUE((LocalToModelJob{skeleton.parents(), pose, glm::mat4(1.0f), model}.run()));
    return model;
  }

  // Sole centre of each hoof per frame, in model space (root motion included).
  std::vector<std::array<glm::vec3, 4>> soles(std::span<const Transform> rest = {},
                                              const Locomotion* locomotion = nullptr,
                                              glm::vec3 offset = glm::vec3(0.0f)) const {
    std::vector<std::array<glm::vec3, 4>> out;
    for (int f = 0; f < walk_frames; ++f) {
      const std::vector<glm::mat4> model = model_at(f, rest, locomotion);
      std::array<glm::vec3, 4> frame{};
      for (std::size_t h = 0; h < 4; ++h) {
        frame[h] = glm::vec3(model[static_cast<std::size_t>(hooves.joint[h])] *
                             (hooves.sole[h] + glm::vec4(offset, 0.0f)));
      }
      out.push_back(frame);
    }
    return out;
  }
};

std::vector<RawSkeleton> horses() { return {testing::contract_horse_skeleton(), build_horse_skeleton()}; }

constexpr float contact = 0.001f;  // a sole this close to y = 0 is on the ground

TEST(HorseWalk, Has130FramesOn25Bones) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    EXPECT_EQ(walk.raw_clip.name, "walk");
    EXPECT_FLOAT_EQ(walk.raw_clip.duration, 1.3f);  // 130 frames at 100 fps
    ASSERT_EQ(walk.raw_clip.channels.size(), 25u);
    std::set<std::string> animated;
    for (const RawChannel& channel : walk.raw_clip.channels) {
      EXPECT_EQ(channel.times.size(), 131u);
      EXPECT_FLOAT_EQ(channel.times.back(), walk.raw_clip.duration);
      const std::string& name = raw.joints[static_cast<std::size_t>(channel.joint)].name;
      animated.insert(name);
      EXPECT_EQ(channel.target, name == "root" ? ChannelTarget::translation : ChannelTarget::rotation) << name;
    }
    EXPECT_EQ(animated, std::set<std::string>(walk_joints.begin(), walk_joints.end()));
  }
}

TEST(HorseWalk, EachHoofTouchesDownOncePerCycleInLateralSequence) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    const auto soles = walk.soles();
    std::array<int, 4> touchdown{};
    for (std::size_t h = 0; h < 4; ++h) {
      int runs = 0;
      float lowest = 1.0f;
      for (int f = 0; f < walk_frames; ++f) {
        const bool down = soles[static_cast<std::size_t>(f)][h].y < contact;
        const bool before = soles[static_cast<std::size_t>((f + walk_frames - 1) % walk_frames)][h].y < contact;
        lowest = std::min(lowest, soles[static_cast<std::size_t>(f)][h].y);
        if (down && !before) {
          ++runs;
          touchdown[h] = f;
        }
      }
      EXPECT_EQ(runs, 1) << raw.name << " hoof " << h;
      EXPECT_NEAR(lowest, 0.0f, contact) << raw.name << " hoof " << h;  // reaches, never sinks
    }
    // Left hind, left fore, right hind, right fore, a quarter cycle (32.5 frames) apart.
    for (std::size_t i = 0; i < 4; ++i) {
      const int from = touchdown[lateral_sequence[i]];
      const int to = touchdown[lateral_sequence[(i + 1) % 4]];
      EXPECT_NEAR((to - from + walk_frames) % walk_frames, walk_frames / 4.0f, 1.01f) << raw.name << " beat " << i;
    }
  }
}

TEST(HorseWalk, StanceHoovesDoNotSlide) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    const auto soles = walk.soles();
    for (std::size_t h = 0; h < 4; ++h) {
      // The stance run starts at touchdown; the root moves on, so positions are compared in
      // model space with the root motion included, within one cycle (no wrap).
      std::vector<glm::vec3> planted;
      for (int f = 0; f < walk_frames; ++f) {
        if (soles[static_cast<std::size_t>(f)][h].y < contact) planted.push_back(soles[static_cast<std::size_t>(f)][h]);
      }
      ASSERT_GT(planted.size(), 60u);
      // Split at the wrap: a stance that straddles frame 0 is one stride apart in z.
      float min_z = 1e9f;
      float max_z = -1e9f;
      const glm::vec3 first = planted.front();
      for (glm::vec3 p : planted) {
        const float z = p.z - (p.z - first.z > 0.5f * root_velocity(walk.clip, 0).z * walk_duration
                                   ? root_velocity(walk.clip, 0).z * walk_duration
                                   : 0.0f);
        min_z = std::min(min_z, z);
        max_z = std::max(max_z, z);
        EXPECT_NEAR(p.x, first.x, 1e-3f);
      }
      EXPECT_LT(max_z - min_z, 0.002f) << raw.name << " hoof " << h;
    }
  }
}

TEST(HorseWalk, HoovesStayAboveTheGroundInSwing) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    // Toe and heel, 7 cm in front of and 5 cm behind the sole centre.
    for (const glm::vec3 offset : {glm::vec3(0, 0, 0.07f), glm::vec3(0, 0, -0.05f)}) {
      for (const auto& frame : walk.soles({}, nullptr, offset)) {
        for (const glm::vec3& p : frame) EXPECT_GT(p.y, -0.003f) << raw.name;
      }
    }
  }
}

TEST(HorseWalk, MovesForwardAndLoops) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    const glm::vec3 v = root_velocity(walk.clip, 0);
    EXPECT_GT(v.z, 0.1f);
    EXPECT_NEAR(v.x, 0.0f, 1e-6f);
    EXPECT_NEAR(v.y, 0.0f, 1e-6f);
    // The last key repeats the first pose (a stride further on for the root).
    for (const RawChannel& channel : walk.raw_clip.channels) {
      const std::size_t width = channel.target == ChannelTarget::rotation ? 4 : 3;
      for (std::size_t c = 0; c < width; ++c) {
        const float first = channel.values[c];
        const float last = channel.values[channel.values.size() - width + c];
        if (channel.target == ChannelTarget::translation && c == 2) {
          EXPECT_NEAR(last - first, v.z * walk_duration, 1e-4f);
        } else {
          EXPECT_NEAR(first, last, 1e-5f);
        }
      }
    }
  }
}

TEST(HorseWalk, NodsTheHeadAndSwaysTheTail) {
  const Walk walk(build_horse_skeleton());
  const auto head = static_cast<std::size_t>(walk.skeleton.find_joint("head"));
  const auto tail = static_cast<std::size_t>(walk.skeleton.find_joint("tail_3"));
  float head_min = 1.0f;
  float head_max = -1.0f;
  float tail_min = 1.0f;
  float tail_max = -1.0f;
  for (int f = 0; f < walk_frames; f += 2) {
    const std::vector<glm::mat4> model = walk.model_at(f);
    // Head pitch: where its forward axis points, up or down. Tail: sideways swing of tail_3's
    // down-the-dock offset.
    const glm::vec3 forward = glm::normalize(glm::vec3(model[head][2]));
    head_min = std::min(head_min, forward.y);
    head_max = std::max(head_max, forward.y);
    const glm::vec3 side = glm::normalize(glm::vec3(model[tail][2]));
    tail_min = std::min(tail_min, side.x);
    tail_max = std::max(tail_max, side.x);
  }
  EXPECT_GT(std::asin(head_max) - std::asin(head_min), glm::radians(6.0f));
  EXPECT_GT(std::asin(tail_max) - std::asin(tail_min), glm::radians(30.0f));
}

void expect_grounded(const Walk& walk, const SkeletonModifier& modifier, const std::string& label) {
  const std::vector<Transform> shape = modifier.apply(walk.skeleton).value();
  const Result<Locomotion> locomotion = compute_locomotion(walk.skeleton, shape);
  ASSERT_TRUE(locomotion) << locomotion.error().message;
  const auto original = walk.soles();
  const auto modified = walk.soles(shape, &*locomotion);
  for (int f = 0; f < walk_frames; ++f) {
    for (std::size_t h = 0; h < 4; ++h) {
      const float y = modified[static_cast<std::size_t>(f)][h].y;
      EXPECT_GT(y, -0.01f) << label << " frame " << f << " hoof " << h;
      if (original[static_cast<std::size_t>(f)][h].y < contact) {
        EXPECT_NEAR(y, 0.0f, 0.01f) << label << " frame " << f << " hoof " << h;
      }
    }
  }
}

TEST(HorseWalk, ModifiedSkeletonsKeepTheirHoovesOnTheGround) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    for (const float height : {0.9f, 1.1f}) {
      SkeletonModifier tall;
      for (const char* bone : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
        tall.scale_bone(bone, glm::vec3(height), true);
      }
      expect_grounded(walk, tall, raw.name + " height " + std::to_string(height));
    }
    // The parade's three modifiers together: taller, heavier (belly, neck, legs), longer tail.
    // Legs thicken sideways only: a scale along x commutes with the walk's rotations about x,
    // so the joints below keep their shape through the whole cycle, not only at rest.
    SkeletonModifier height;
    SkeletonModifier weight;
    SkeletonModifier tail;
    for (const char* bone : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
      height.scale_bone(bone, glm::vec3(1.08f), true);
      weight.scale_bone(bone, {1.15f, 1.0f, 1.0f}, false);
    }
    weight.scale_bone("belly", glm::vec3(1.2f), true).scale_bone("neck_1", {1.15f, 1.0f, 1.0f}, false);
    tail.scale_bone("tail_1", {1.0f, 1.0f, 1.2f}, false).scale_bone("tail_2", {1.0f, 1.0f, 1.2f}, false);
    SkeletonModifier all;
    for (const SkeletonModifier* m : {&height, &weight, &tail}) {
      for (const BoneOperation& op : m->operations()) {
        if (op.op == BoneOp::scale) all.scale_bone(op.bone, op.value, op.scale_children);
      }
    }
    expect_grounded(walk, all, raw.name + " parade");
    // Uneven legs: the body pitches and the hooves still land.
    SkeletonModifier uneven;
    for (const char* bone : {"humerus_fl", "humerus_fr"}) uneven.scale_bone(bone, glm::vec3(1.06f), true);
    for (const char* bone : {"femur_hl", "femur_hr"}) uneven.scale_bone(bone, glm::vec3(0.96f), true);
    expect_grounded(walk, uneven, raw.name + " uneven");
  }
}

TEST(HorseWalk, RejectsSkeletonsOffTheContract) {
  RawSkeleton raw = testing::contract_horse_skeleton();
  raw.joints[4].name = "lumbar";  // fine: spine_3 is not animated
  EXPECT_TRUE(build_walk_clip(raw));
  raw.joints[10].name = "skull";
  const Result<RawClip> missing = build_walk_clip(raw);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no joint 'head'"), std::string::npos) << missing.error().message;
  EXPECT_NE(missing.error().message.find("skeleton 'contract_horse'"), std::string::npos);
  raw = testing::contract_horse_skeleton();
  raw.joints[20].rest.rotation = glm::angleAxis(0.3f, glm::vec3(1, 0, 0));
  EXPECT_FALSE(build_walk_clip(raw));
  raw = testing::contract_horse_skeleton();
  raw.joints[22].parent = 19;  // pastern hung from the humerus
  EXPECT_FALSE(build_walk_clip(raw));
}

}  // namespace
}  // namespace herd::anim
