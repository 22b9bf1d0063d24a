#include "herd/anim/baked_clip.hpp"

#include <cmath>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "herd/anim/sampling_job.hpp"

namespace herd::anim {

std::span<const BakedJoint> BakedClip::frame(int f) const {
  assert(f >= 0 && f < num_frames_ && "BakedClip::frame out of range");
  return std::span<const BakedJoint>(joints_).subspan(static_cast<std::size_t>(f) * static_cast<std::size_t>(num_joints_),
                                                      static_cast<std::size_t>(num_joints_));
}

int BakedClip::frame_at(float time) const {
  if (num_frames_ == 0 || !std::isfinite(time)) return 0;
  float t = std::fmod(time, duration_);
  if (t < 0.0f) t += duration_;
  const int f = static_cast<int>(std::lround(t / duration_ * static_cast<float>(num_frames_)));
  return f % num_frames_;
}

Result<BakedClip> bake_clip(const Clip& clip, const Skeleton& skeleton, int num_frames) {
  const std::string where = "clip '" + clip.name() + "': bake";
  if (num_frames < 1) return Error{where + ": frames: " + std::to_string(num_frames) + ", need at least 1"};
  if (clip.num_joints() != skeleton.num_joints()) {
    return Error{where + ": built for " + std::to_string(clip.num_joints()) + " joints, skeleton '" +
                 skeleton.name() + "' has " + std::to_string(skeleton.num_joints())};
  }
  const std::span<const Transform> rest = skeleton.rest_pose();
  for (const Track& track : clip.tracks()) {
    const glm::vec3 s = rest[static_cast<std::size_t>(track.joint)].scale;
    if (track.target == ChannelTarget::scale && (s.x == 0.0f || s.y == 0.0f || s.z == 0.0f)) {
      return Error{where + ": joint '" + skeleton.joint_names()[static_cast<std::size_t>(track.joint)] +
                   "': scale track over a zero rest scale"};
    }
  }
  BakedClip baked;
  baked.num_frames_ = num_frames;
  baked.num_joints_ = skeleton.num_joints();
  baked.duration_ = clip.duration();
  const auto n = static_cast<std::size_t>(skeleton.num_joints());
  baked.joints_.resize(n * static_cast<std::size_t>(num_frames));
  std::vector<Transform> pose(n);
  for (int f = 0; f < num_frames; ++f) {
    SamplingJob job;
    job.clip = &clip;
    job.time = static_cast<float>(f) * clip.duration() / static_cast<float>(num_frames);
    job.rest = rest;
    job.output = pose;
    job.run();
    for (std::size_t j = 0; j < n; ++j) {
      BakedJoint& out = baked.joints_[static_cast<std::size_t>(f) * n + j];
      const glm::mat3 r = glm::mat3_cast(pose[j].rotation);
      for (int c = 0; c < 3; ++c) out.rotation[c] = glm::vec4(r[c], 0.0f);
      out.translation_delta = glm::vec4(pose[j].translation - rest[j].translation, 0.0f);
      out.scale_ratio = glm::vec4(1.0f, 1.0f, 1.0f, 0.0f);
      for (int a = 0; a < 3; ++a) {
        if (rest[j].scale[a] != 0.0f) out.scale_ratio[a] = pose[j].scale[a] / rest[j].scale[a];
      }
    }
  }
  // Flags let the per-horse job skip work that would multiply by identity.
  baked.flags_.assign(n, 0);
  const glm::mat4 identity(1.0f);
  for (std::size_t j = 0; j < n; ++j) {
    bool still = true;
    for (int f = 0; f < num_frames && still; ++f) {
      const BakedJoint& b = baked.joints_[static_cast<std::size_t>(f) * n + j];
      for (int c = 0; c < 3; ++c) still = still && b.rotation[c] == identity[c];
      still = still && b.translation_delta == glm::vec4(0.0f) && b.scale_ratio == glm::vec4(1.0f, 1.0f, 1.0f, 0.0f);
    }
    const glm::mat4& ib = skeleton.inverse_binds()[j];
    const bool translation = ib[0] == identity[0] && ib[1] == identity[1] && ib[2] == identity[2] && ib[3].w == 1.0f;
    baked.flags_[j] = static_cast<std::uint8_t>((still ? baked_still : 0) | (translation ? baked_bind_translation : 0));
    for (int a = 0; a < 3; ++a) baked.bind_splats_.emplace_back(ib[3][a]);
  }
  return baked;
}

}  // namespace herd::anim
