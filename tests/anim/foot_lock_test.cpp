#include "herd/anim/foot_lock.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/anim/sampling_job.hpp"
#include "walker_model.hpp"

namespace herd::anim {
namespace {

struct Walk {
  Skeleton skeleton;
  Clip clip;
  Gait gait;
};

Walk prepare(const Model& model, std::size_t clip) {
  Walk w;
  w.skeleton = build_skeleton(model.skeleton).value();
  w.clip = build_clip(model.clips[clip], w.skeleton).value();
  w.gait = analyse_gait(model, w.skeleton, w.clip).value();
  return w;
}

// Model-space joint positions of `clip` at `time`.
std::vector<glm::vec3> positions(const Skeleton& skeleton, const Clip& clip, float time) {
  std::vector<Transform> pose(static_cast<std::size_t>(skeleton.num_joints()));
  SamplingJob job;
  job.clip = &clip;
  job.time = time;
  job.rest = skeleton.rest_pose();
  job.output = pose;
  job.run();
  std::vector<glm::mat4> model(pose.size());
  LocalToModelJob{skeleton.parents(), pose, glm::mat4(1.0f), model}.run();
  std::vector<glm::vec3> out;
  for (const glm::mat4& m : model) out.emplace_back(m[3]);
  return out;
}

#ifdef HERD_FOX_MODEL
// Whether `joint` is in one of the gait's limbs (from a limb's top joint down to its foot).
bool in_a_limb(const Skeleton& skeleton, const Gait& gait, int joint) {
  for (const Foot& foot : gait.feet) {
    for (int j = foot.joint; j >= 0; j = skeleton.parents()[static_cast<std::size_t>(j)]) {
      if (j == joint) return true;
      if (j == foot.limb_top) break;
    }
  }
  return false;
}
#endif

TEST(FootLock, AWalkThatDoesNotSlideIsLeftAsItIs) {
  const Walk w = prepare(testing::walker_model(), 0);
  const Result<FootLock> locked = lock_feet(w.skeleton, w.clip, w.gait, w.gait.speed);
  ASSERT_TRUE(locked) << locked.error().message;
  // The walker's feet stand exactly still; the contacts found are a sample short at each end.
  EXPECT_LT(locked->largest_shift, 0.005f);
  EXPECT_LT(locked->largest_miss, 1e-4f);
  const Clip clip = build_clip(locked->clip, w.skeleton).value();
  EXPECT_EQ(clip.name(), w.clip.name());
  EXPECT_EQ(clip.duration(), w.clip.duration());
  for (const float t : {0.0f, 0.13f, 0.5f, 0.77f}) {
    const std::vector<glm::vec3> before = positions(w.skeleton, w.clip, t);
    const std::vector<glm::vec3> after = positions(w.skeleton, clip, t);
    for (std::size_t j = 0; j < before.size(); ++j) EXPECT_LT(glm::length(after[j] - before[j]), 0.006f) << j;
  }
}

TEST(FootLock, AFasterBodyDragsTheFeetBackAtItsSpeed) {
  // Told the body goes 20 % faster than its feet, the locked clip's feet keep up with it.
  const Walk w = prepare(testing::walker_model(), 0);
  Gait faster = w.gait;
  faster.speed *= 1.2f;
  EXPECT_GT(contact_sliding(w.skeleton, w.clip, faster), 0.02f);
  const Result<FootLock> locked = lock_feet(w.skeleton, w.clip, w.gait, faster.speed);
  ASSERT_TRUE(locked) << locked.error().message;
  const Clip clip = build_clip(locked->clip, w.skeleton).value();
  EXPECT_LT(contact_sliding(w.skeleton, clip, faster), 0.005f);
}

TEST(FootLock, RefusesRootMotionAndABadSpeed) {
  const Model horse = build_horse(16);
  const Walk h = prepare(horse, 0);
  const Result<FootLock> root = lock_feet(h.skeleton, h.clip, h.gait, 1.0f);
  ASSERT_FALSE(root);
  EXPECT_EQ(root.error().message,
            "clip 'walk': foot locking: the clip moves its root; locking is for a clip in place");
  const Walk w = prepare(testing::walker_model(), 0);
  for (const float speed : {0.0f, -1.0f, std::nanf("")})
    EXPECT_FALSE(lock_feet(w.skeleton, w.clip, w.gait, speed));
  EXPECT_FALSE(lock_feet(h.skeleton, w.clip, w.gait, 1.0f));
}

#ifdef HERD_FOX_MODEL
TEST(FootLockFox, TheFoxsPawsStayWithinTwoCentimetres) {
  const Model fox = load_gltf(HERD_FOX_MODEL).value();  // in centimetres
  const Walk w = prepare(fox, 1);
  ASSERT_EQ(w.clip.name(), "Walk");
  const float before = contact_sliding(w.skeleton, w.clip, w.gait);
  EXPECT_GT(before, 4.0f);  // its own clip: 5.6 cm
  const Result<FootLock> locked = lock_feet(w.skeleton, w.clip, w.gait, w.gait.speed);
  ASSERT_TRUE(locked) << locked.error().message;
  // The fore limbs are straight while they carry weight, so near the end of a contact a paw can
  // stay about a centimetre short of where the ground would have it.
  EXPECT_LT(locked->largest_shift, 6.0f);
  EXPECT_LT(locked->largest_miss, 1.5f);
  const Clip clip = build_clip(locked->clip, w.skeleton).value();
  EXPECT_LT(contact_sliding(w.skeleton, clip, w.gait), 1.0f);

  // Analysed again, the locked walk is the same walk: feet, contacts and speed.
  const Gait again = analyse_gait(fox, w.skeleton, clip).value();
  ASSERT_EQ(again.feet.size(), w.gait.feet.size());
  EXPECT_NEAR(again.speed, w.gait.speed, 0.03f * w.gait.speed);
  for (std::size_t f = 0; f < again.feet.size(); ++f) {
    EXPECT_EQ(again.feet[f].joint, w.gait.feet[f].joint);
    EXPECT_NEAR(again.feet[f].duty_factor, w.gait.feet[f].duty_factor, 0.08f) << f;
  }
  EXPECT_NEAR(again.ground, w.gait.ground, 1.0f);

  // Only the limbs move, by a few centimetres (a knee more than its foot), and the paws keep
  // their heights but where a limb falls short.
  for (int i = 0; i < 24; ++i) {
    const float t = w.clip.duration() * static_cast<float>(i) / 24.0f;
    const std::vector<glm::vec3> old_pose = positions(w.skeleton, w.clip, t);
    const std::vector<glm::vec3> new_pose = positions(w.skeleton, clip, t);
    for (std::size_t j = 0; j < old_pose.size(); ++j) {
      const float moved = glm::length(new_pose[j] - old_pose[j]);
      if (in_a_limb(w.skeleton, w.gait, static_cast<int>(j))) {
        EXPECT_LT(moved, 2.0f * locked->largest_shift) << j << " at " << t;
      } else {
        EXPECT_LT(moved, 0.05f) << j << " at " << t;
      }
    }
    for (const Foot& foot : w.gait.feet) {
      const auto j = static_cast<std::size_t>(foot.joint);
      EXPECT_NEAR(new_pose[j].y, old_pose[j].y, locked->largest_miss + 0.05f) << j << " at " << t;
    }
  }
}

TEST(FootLockFox, LockWalkReplacesAnInPlaceClipAndLeavesTheOthers) {
  Model fox = load_gltf(HERD_FOX_MODEL).value();
  const Model original = fox;
  const Result<WalkLock> survey = lock_walk(fox, 0);
  ASSERT_TRUE(survey) << survey.error().message;
  EXPECT_FALSE(survey->locked);  // it stands
  const Result<WalkLock> walk = lock_walk(fox, 1);
  ASSERT_TRUE(walk) << walk.error().message;
  EXPECT_TRUE(walk->locked);
  EXPECT_GT(walk->sliding_before, 4.0f);
  EXPECT_LT(walk->sliding_after, 1.0f);
  EXPECT_GT(walk->speed, 100.0f);
  EXPECT_EQ(fox.clips[1].name, "Walk");
  EXPECT_EQ(fox.clips[1].duration, original.clips[1].duration);
  EXPECT_NE(fox.clips[1].channels.size(), 0u);
  EXPECT_EQ(fox.clips[0].channels.size(), original.clips[0].channels.size());
  EXPECT_EQ(fox.clips[2].channels[0].values, original.clips[2].channels[0].values);
  // A given speed is the one the feet are held to.
  Model faster = original;
  const Result<WalkLock> given = lock_walk(faster, 1, {}, 130.0f);
  ASSERT_TRUE(given) << given.error().message;
  EXPECT_EQ(given->speed, 130.0f);
  EXPECT_LT(given->sliding_after, 2.0f);
  EXPECT_FALSE(lock_walk(faster, 3));
}

TEST(FootLockFox, AShapesStrideScaleIsMeasuredFromItsFeet) {
  const Model fox = load_gltf(HERD_FOX_MODEL).value();
  const Walk w = prepare(fox, 1);
  // Legs scaled whole by 1.1 from the shoulders and hips stride 1.1 times as far.
  std::vector<Transform> rest(w.skeleton.rest_pose().begin(), w.skeleton.rest_pose().end());
  for (const Foot& foot : w.gait.feet) rest[static_cast<std::size_t>(foot.limb_top)].scale *= 1.1f;
  const Locomotion measured = compute_locomotion(w.skeleton, rest, w.gait, &w.clip).value();
  EXPECT_NEAR(measured.stride_scale, 1.1f, 0.01f);
  // Lengthened along their bones alone (the Fox's bones run along X), they swing their paws
  // through other arcs: the measured scale is not the legs' length ratio.
  std::vector<Transform> along(w.skeleton.rest_pose().begin(), w.skeleton.rest_pose().end());
  for (const Foot& foot : w.gait.feet) along[static_cast<std::size_t>(foot.limb_top)].scale.x *= 1.1f;
  const Locomotion by_length = compute_locomotion(w.skeleton, along, w.gait).value();
  const Locomotion by_feet = compute_locomotion(w.skeleton, along, w.gait, &w.clip).value();
  EXPECT_GT(std::abs(by_feet.stride_scale - by_length.stride_scale), 0.01f);
  // Unchanged, it is 1.
  EXPECT_NEAR(compute_locomotion(w.skeleton, w.skeleton.rest_pose(), w.gait, &w.clip).value().stride_scale,
              1.0f, 1e-5f);
}
#endif

TEST(FootLock, LockWalkLeavesAWalkThatDoesNotSlideAlone) {
  Model walker = testing::walker_model({.unit = 100.0f});
  const std::vector<float> keys = walker.clips[0].channels[0].values;
  const Result<WalkLock> lock = lock_walk(walker, 0);
  ASSERT_TRUE(lock) << lock.error().message;
  EXPECT_FALSE(lock->locked);
  EXPECT_LT(lock->sliding_before, 0.1f);  // centimetres
  EXPECT_EQ(lock->metres_per_unit, 0.01f);
  EXPECT_EQ(walker.clips[0].channels[0].values, keys);
  EXPECT_EQ(describe_lock(*lock), "");
}

TEST(FootLock, LockWalkLeavesRootMotionAlone) {
  Model horse = build_horse(16);
  const std::vector<float> keys = horse.clips[0].channels[0].values;
  const Result<WalkLock> lock = lock_walk(horse, 0);
  ASSERT_TRUE(lock) << lock.error().message;
  EXPECT_FALSE(lock->locked);
  EXPECT_LT(lock->sliding_before, 0.02f);
  EXPECT_EQ(horse.clips[0].channels[0].values, keys);
}

}  // namespace
}  // namespace herd::anim
