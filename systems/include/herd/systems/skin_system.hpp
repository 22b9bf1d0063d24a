#pragma once
// Shapes (issue 5 §4; seed ch. 5): a horse whose SkinComponent is pending (a new roll) gets its
// skeleton modifier applied to the skeleton's rest pose, the locomotion of that pose (leg-length
// ratios, ground offset, stride scale) and the walking speed that goes with it.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/gait.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"
#include "herd/anim/skeleton_modifier.hpp"
#include "herd/ecs/concept.hpp"
#include "herd/systems/components.hpp"

namespace herd::systems {

/// One horse's shape: modifier → rest pose (structure-of-arrays) and locomotion. Owns nothing
/// beyond what the output vectors hold; `scratch` is the caller's.
struct ShapeJob {
  const anim::Skeleton* skeleton = nullptr;
  const anim::SkeletonModifier* modifier = nullptr;
  std::span<anim::Transform> scratch;      ///< one per joint
  std::span<glm::vec3> rest_translations;  ///< out: one per joint
  std::span<glm::vec3> rest_scales;        ///< out: one per joint
  anim::Locomotion* locomotion = nullptr;  ///< out
  /// The clip's gait, for a skeleton without the horse contract's legs (anim::compute_locomotion
  /// with a gait); null: the horse contract's locomotion.
  const anim::Gait* gait = nullptr;
  /// The clip of `gait`, for a measured stride scale (anim::compute_locomotion); may be null.
  const anim::Clip* clip = nullptr;

  /// True when skeleton, modifier and locomotion are set and the spans have one entry a joint.
  [[nodiscard]] bool validate() const;
  /// Computes. On an error (an unknown bone, a skeleton without the legs of the horse contract)
  /// the outputs hold the unmodified rest pose and default locomotion, and the error comes back.
  [[nodiscard]] Status run() const;
};

/// Brings pending SkinComponents up to date and sets each such horse's Movement::speed.
class SkinSystem {
 public:
  /// A system for horses on `skeleton` (which must outlive it) walking a clip at `walk_speed` m/s
  /// (its root's forward speed, or the ground speed of an in-place clip), with `gait` (may be
  /// null, must outlive it) for the locomotion of a skeleton other than the horse contract's.
  SkinSystem(const anim::Skeleton& skeleton, float walk_speed, const anim::Gait* gait = nullptr,
             const anim::Clip* clip = nullptr)
      : skeleton_(&skeleton), walk_speed_(walk_speed), gait_(gait), clip_(clip) {}

  /// Updates every pending horse; returns the first error (the horses concerned keep the
  /// unmodified shape), Ok otherwise.
  template <class R>
  requires ecs::RegistryFor<R, SkinComponent, Movement> Status update(R& registry) {
    const auto joints = static_cast<std::size_t>(skeleton_->num_joints());
    scratch_.resize(joints);
    Status result = Ok{};
    registry.template view<SkinComponent, Movement>().each(
        [&](auto, SkinComponent& skin, Movement& movement) {
          if (skin.state != ComponentState::pending) return;
          skin.rest_translations.resize(joints);
          skin.rest_scales.resize(joints);
          const ShapeJob job{skeleton_,        &skin.modifier,   scratch_, skin.rest_translations,
                             skin.rest_scales, &skin.locomotion, gait_,    clip_};
          Status status = job.run();
          if (!status && result) result = std::move(status);
          skin.state = ComponentState::ready;
          movement.speed = walk_speed_ * skin.locomotion.stride_scale;
          ++updated_;
        });
    return result;
  }

  /// Shapes computed so far.
  [[nodiscard]] std::size_t updated() const { return updated_; }

 private:
  const anim::Skeleton* skeleton_;
  float walk_speed_;
  const anim::Gait* gait_;
  const anim::Clip* clip_;
  std::size_t updated_ = 0;
  std::vector<anim::Transform> scratch_;
};

}  // namespace herd::systems
