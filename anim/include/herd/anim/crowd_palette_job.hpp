#pragma once
// The herd's per-frame hot path, fused: one horse's baked frame + its own rest shape +
// locomotion → model matrices and skinning palette, in one pass over the joints.

#include <span>

#include <glm/glm.hpp>

#include "herd/anim/baked_clip.hpp"
#include "herd/anim/locomotion.hpp"

namespace herd::anim {

/// Computes one horse's palette at one baked frame. Rotations come from the clip; translations
/// and scales are the horse's own rest pose, retargeted like SamplingJob with a reference (the
/// clip's translation offsets added, scale ratios multiplied); then apply_locomotion's root and
/// leg adjustments, local-to-model and model × inverse bind. Same result as SamplingJob at the
/// frame's time + apply_locomotion + LocalToModelJob + SkinningPaletteJob. Owns nothing;
/// allocates nothing.
struct CrowdPaletteJob {
  const BakedClip* clip = nullptr;
  int frame = 0;                                 ///< 0 <= frame < clip->num_frames()
  std::span<const int> parents;                  ///< Skeleton::parents()
  std::span<const glm::mat4> inverse_binds;      ///< Skeleton::inverse_binds(), affine
  std::span<const glm::vec3> rest_translations;  ///< the horse's own rest pose, one per joint
  std::span<const glm::vec3> rest_scales;        ///< the horse's own rest pose, one per joint
  const Locomotion* locomotion = nullptr;        ///< optional
  std::span<glm::mat4> model;                    ///< out: one per joint (scratch if unused)
  std::span<glm::mat4> palette;                  ///< out: one per joint
  /// Computes only joints [0, first_joints) (parents come first, so they are complete) and leaves
  /// the rest of `model` and `palette` as they were; 0: every joint.
  std::size_t first_joints = 0;

  /// True when clip is set, frame in range and every span has clip->num_joints() entries with
  /// parents before children; the locomotion's joints, if any, must be in range.
  [[nodiscard]] bool validate() const;
  /// Computes; returns false (writing nothing) when validate() fails.
  bool run() const;
};

}  // namespace herd::anim
