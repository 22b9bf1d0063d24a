#pragma once
// Sampling: clip + time → local pose. Joints and properties without a track take their value from
// the rest pose given, so a clip can play on any rest pose of its skeleton.

#include <span>

#include "herd/anim/clip.hpp"
#include "herd/anim/model.hpp"

namespace herd::anim {

/// How rotation tracks interpolate between linear keys.
enum class RotationBlend : std::uint8_t {
  slerp,  ///< constant angular speed (glTF's definition)
  nlerp,  ///< normalised lerp: cheaper, same end points, slightly uneven speed
};

/// Samples `clip` at `time` into `output`. Owns nothing; allocates nothing.
///
/// Shape retargeting: when `reference` is set (the rest pose the clip was authored on) and `rest`
/// is a modified rest pose of the same skeleton, translation tracks add their offset from the
/// reference onto `rest` and scale tracks multiply `rest` by their ratio to the reference, so the
/// horse's own shape stays under the animation. Rotation tracks are absolute. Without
/// `reference`, every track is absolute (glTF semantics).
struct SamplingJob {
  const Clip* clip = nullptr;
  float time = 0.0f;      ///< seconds
  bool looping = true;    ///< wrap time into [0, duration); otherwise clamp to [0, duration]
  RotationBlend rotation_blend = RotationBlend::slerp;
  std::span<const Transform> rest;       ///< one per joint: values of unanimated properties
  std::span<const Transform> reference;  ///< empty, or one per joint (see above)
  std::span<Transform> output;           ///< one per joint

  /// True when clip is set, rest and output have clip->num_joints() entries and reference is
  /// empty or as long, and time is finite.
  [[nodiscard]] bool validate() const;
  /// Samples; returns false (writing nothing) when validate() fails.
  bool run() const;
};

}  // namespace herd::anim
