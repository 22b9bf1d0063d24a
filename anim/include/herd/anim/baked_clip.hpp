#pragma once
// A clip pre-sampled once at fixed frames, for a herd that plays one clip on many skeleton shapes:
// each frame holds, per joint, the clip's rotation as a matrix and its translation and scale
// relative to the skeleton's rest pose, ready to combine with any horse's own rest pose.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/clip.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::anim {

/// One joint at one baked frame (four-wide columns, 16-byte aligned for SIMD loads).
struct alignas(16) BakedJoint {
  glm::vec4 rotation[3];        ///< columns of the local rotation matrix (w = 0)
  glm::vec4 translation_delta;  ///< sampled translation − the skeleton's rest translation (w = 0)
  glm::vec4 scale_ratio;        ///< sampled scale / the skeleton's rest scale (w = 0)
};

/// What stays the same for a joint across all baked frames (bit flags).
enum BakedJointFlags : std::uint8_t {
  baked_still = 1,            ///< identity rotation, no translation offset, scale ratio 1 in every frame
  baked_bind_translation = 2  ///< the skeleton's inverse bind matrix is a pure translation
};

/// An immutable table of baked frames: num_frames() × num_joints() BakedJoints.
class BakedClip {
 public:
  BakedClip() = default;

  /// Frames baked over one cycle; frame f is the clip at time f · duration / num_frames.
  [[nodiscard]] int num_frames() const { return num_frames_; }
  /// Joints per frame.
  [[nodiscard]] int num_joints() const { return num_joints_; }
  /// Seconds of the cycle.
  [[nodiscard]] float duration() const { return duration_; }
  /// The joints of frame `f` (0 <= f < num_frames()).
  [[nodiscard]] std::span<const BakedJoint> frame(int f) const;
  /// BakedJointFlags per joint.
  [[nodiscard]] std::span<const std::uint8_t> joint_flags() const { return flags_; }
  /// Per joint, the skeleton's inverse bind translation with each coordinate broadcast to a
  /// four-wide vector (x x x x, y y y y, z z z z): three entries a joint, for SIMD products.
  [[nodiscard]] std::span<const glm::vec4> bind_translation_splats() const { return bind_splats_; }
  /// The frame nearest to `time`, looping.
  [[nodiscard]] int frame_at(float time) const;

 private:
  friend Result<BakedClip> bake_clip(const Clip& clip, const Skeleton& skeleton, int num_frames);
  int num_frames_ = 0;
  int num_joints_ = 0;
  float duration_ = 0.0f;
  std::vector<BakedJoint> joints_;
  std::vector<std::uint8_t> flags_;
  std::vector<glm::vec4> bind_splats_;
};

/// Samples `clip` (built for `skeleton`) at `num_frames` evenly spaced times over its duration.
/// Error when num_frames < 1 or the clip belongs to another skeleton size.
Result<BakedClip> bake_clip(const Clip& clip, const Skeleton& skeleton, int num_frames);

}  // namespace herd::anim
