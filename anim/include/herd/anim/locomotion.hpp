#pragma once
// Locomotion on a modified skeleton (issue section 3): leg-length ratios of a horse's own rest
// pose to its skeleton's original rest pose, the ground offset that puts its hooves back on the
// ground and the stride scale that keeps them from sliding.
//
// Legs are found by the horse contract's names: front legs humerus_f? → hoof_f?, hind legs
// femur_h? → hoof_h?. A hoof's sole is the ground point straight below the hoof joint in the
// original rest pose, carried along with the hoof joint.

#include <array>
#include <span>

#include <glm/glm.hpp>

#include "herd/anim/clip.hpp"
#include "herd/anim/gait.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::anim {

/// How a horse with its own rest pose must move to keep the shared walk looking right.
struct Locomotion {
  float front_ratio = 1.0f;    ///< front leg length (shoulder joint to sole), modified / original
  float hind_ratio = 1.0f;     ///< hind leg length (hip joint to sole), modified / original
  float ground_offset = 0.0f;  ///< metres to raise the root so the rest-pose soles touch y = 0
  float pitch = 0.0f;          ///< radians about +X: the body turns about the root, legs stay upright
  float stride_scale = 1.0f;   ///< root motion (and so walking speed) multiplier: mean leg ratio
  glm::vec3 root_rest{0.0f};   ///< the root's rest translation (the origin of the scaling)
  int root_joint = 0;          ///< joint carrying the root motion
  std::array<int, 4> leg_tops{-1, -1, -1, -1};  ///< humerus_fl, humerus_fr, femur_hl, femur_hr
};

/// Computes the ratios, offset, pitch and stride scale of `modified_rest` (a rest pose of
/// `skeleton`, e.g. from a SkeletonModifier) against `skeleton.rest_pose()`. Error when the
/// skeleton lacks the contract's leg joints or the pose has the wrong size.
Result<Locomotion> compute_locomotion(const Skeleton& skeleton, std::span<const Transform> modified_rest);

/// True when `skeleton` has the horse contract's root and leg joints (the overload above works).
[[nodiscard]] bool has_horse_legs(const Skeleton& skeleton);

/// Locomotion for any model: the horse contract's (above) when the skeleton has its legs, else
/// from `gait` (analyse_gait on the model's own clip): each foot's limb from its top joint to its
/// sole, the point at the gait's ground height below the foot at rest; the ground offset that
/// puts the soles at y = 0 (the mean of the feet's), the stride scale their mean length ratio
/// (1 when the clip's root motion is carried below the root, which apply_locomotion does not
/// scale), no pitch. With the gait's in-place `clip`, the stride scale is measured instead: the
/// speed at which the shape's feet stand still over the contacts, over the original's. Error
/// when the pose has the wrong size or a limb has zero length.
Result<Locomotion> compute_locomotion(const Skeleton& skeleton, std::span<const Transform> modified_rest,
                                      const Gait& gait, const Clip* clip = nullptr);

/// Adjusts a sampled pose for the horse: root translation ← root_rest + stride_scale ·
/// (translation − root_rest) + (0, ground_offset, 0); root rotation ← Rx(pitch) · rotation and
/// each leg top's rotation ← Rx(−pitch) · rotation, so the body levels itself on uneven legs
/// while the legs keep the clip's world orientation. The vertical bob scales with the legs and
/// the forward motion with the stride, so hooves in stance stay on the ground without sliding
/// (exactly so when front and hind legs share one ratio; with different ratios each pair slides
/// by its difference to the mean).
void apply_locomotion(const Locomotion& locomotion, std::span<Transform> pose);

/// Average velocity of `joint`'s translation over one cycle of `clip` (m/s): the displacement
/// from time 0 to the clip's duration divided by the duration; zero for a joint without a
/// translation track.
glm::vec3 root_velocity(const Clip& clip, int joint);

}  // namespace herd::anim
