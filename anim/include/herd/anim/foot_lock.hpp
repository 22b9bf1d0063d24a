#pragma once
// Foot locking for clips that walk in place. A game clip rarely moves a planted foot back at one
// steady speed (the Fox's Walk, keyed at 24 frames a second, stops and starts a paw within a
// contact), so no speed keeps its feet still on the ground. lock_feet() bends each limb a little
// (two-bone inverse kinematics on the limb's top joint and the joint below it) so that during
// every contact the foot travels back at exactly the body's speed, and eases the correction from
// one contact to the next over the swing between them, so the foot never jumps.

#include <cstddef>
#include <optional>
#include <string>

#include "herd/anim/clip.hpp"
#include "herd/anim/gait.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::anim {

/// How far the feet of `clip`, walked at `gait.speed` (in place) or by its root motion, move over
/// the ground during their contacts: per contact, the largest horizontal distance the foot's
/// point that stays most still (contact_pivot(), within Foot::pivot_reach of the joint: a hoof's
/// toe as its heel lifts) moves from where it touched down, sampled at 240 a second; the worst
/// over every foot and contact (model units). Zero for a gait without contacts.
[[nodiscard]] float contact_sliding(const Skeleton& skeleton, const Clip& clip, const Gait& gait);

/// What lock_feet() did.
struct FootLock {
  RawClip clip;  ///< the locked clip: every track of the original, resampled, plus the limbs' rotations
  float largest_shift = 0;  ///< the largest correction asked of a foot (model units)
  float largest_miss = 0;   ///< the farthest a foot stayed from its target (out of the limb's reach)
};

/// The clip `clip` (in place: gait.root_motion false) with its feet held on the ground during
/// the contacts `gait` found, the body moving at `speed` units/s along gait.forward. The feet keep
/// their heights; only their horizontal paths change. Sampled at 240 poses a second (at least
/// 128 a cycle), keys linear. Error when the clip has root motion, `speed` is not positive and
/// finite, or the gait belongs to another skeleton.
[[nodiscard]] Result<FootLock> lock_feet(const Skeleton& skeleton, const Clip& clip, const Gait& gait,
                                         float speed);

/// What lock_walk() found and did.
struct WalkLock {
  bool locked = false;           ///< the clip walks in place and was replaced by its locked version
  float speed = 0.0f;            ///< the body's speed the feet were locked to (model units/s)
  float sliding_before = 0.0f;   ///< contact_sliding() of the clip as it came (model units)
  float sliding_after = 0.0f;    ///< and of the clip herd walks
  float largest_shift = 0.0f;    ///< FootLock's
  float largest_miss = 0.0f;     ///< FootLock's
  float metres_per_unit = 1.0f;  ///< metres_per_unit(model_bounds(model)), for reports
};

/// What lock_walk() would do, without touching the model: its findings, the locked clip when
/// `lock.locked` (else an empty clip) and the gait it found.
struct WalkLockPlan {
  WalkLock lock;
  RawClip clip;
  Gait gait;  ///< the clip's gait as it came (analyse_gait on the model)
};

/// Locks the feet of `model.clips[clip]` when it walks in place (analyse_gait on the model, with
/// `options`), at `speed` (model units/s) when given, else at the speed its feet give, and puts
/// the locked clip in its place (same name and duration). A clip with root motion, one that
/// stands, or one whose feet slide less than a millimetre stays as it is (locked false), and so
/// does every clip with `measure_only` (its sliding measured all the same). Error as analyse_gait()'s or
/// lock_feet()'s, with the model unchanged.
[[nodiscard]] Result<WalkLock> lock_walk(Model& model, std::size_t clip, const GaitOptions& options = {},
                                         std::optional<float> speed = std::nullopt,
                                         bool measure_only = false);

/// lock_walk()'s work on a model it leaves as it is (for reports: `herd info`).
[[nodiscard]] Result<WalkLockPlan> plan_walk_lock(const Model& model, std::size_t clip,
                                                  const GaitOptions& options = {},
                                                  std::optional<float> speed = std::nullopt,
                                                  bool measure_only = false);

/// One phrase for people: "" when nothing was locked, else how far the feet slid before and after
/// ("its feet held on the ground: 5.6 cm of sliding as authored, 0.6 cm now").
[[nodiscard]] std::string describe_lock(const WalkLock& lock);

}  // namespace herd::anim
