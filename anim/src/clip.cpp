#include "herd/anim/clip.hpp"

#include <cmath>
#include <string>

#include <glm/gtc/quaternion.hpp>

namespace herd::anim {

namespace {

const char* target_name(ChannelTarget target) {
  switch (target) {
    case ChannelTarget::translation:
      return "translation";
    case ChannelTarget::rotation:
      return "rotation";
    case ChannelTarget::scale:
      return "scale";
  }
  return "unknown";
}

}  // namespace

int Clip::find_track(int joint, ChannelTarget target) const {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (tracks_[i].joint == joint && tracks_[i].target == target) return static_cast<int>(i);
  }
  return -1;
}

Result<Clip> build_clip(const RawClip& raw, const Skeleton& skeleton) {
  const std::string where = "clip '" + raw.name + "'";
  if (!std::isfinite(raw.duration) || !(raw.duration > 0.0f)) {
    return Error{where + ": duration: " + std::to_string(raw.duration) + " is not a positive number"};
  }
  const int num_joints = skeleton.num_joints();
  Clip clip;
  clip.name_ = raw.name;
  clip.duration_ = raw.duration;
  clip.num_joints_ = num_joints;
  // One flag per (joint, target) to reject duplicate channels.
  std::vector<unsigned char> used(static_cast<std::size_t>(num_joints) * 3, 0);
  std::size_t total_keys = 0;
  std::size_t total_values = 0;
  for (const RawChannel& channel : raw.channels) {
    total_keys += channel.times.size();
    total_values += channel.values.size();
  }
  clip.times_.reserve(total_keys);
  clip.values_.reserve(total_values);
  clip.tracks_.reserve(raw.channels.size());
  for (std::size_t c = 0; c < raw.channels.size(); ++c) {
    const RawChannel& channel = raw.channels[c];
    const std::string at = where + ": channel " + std::to_string(c);
    if (channel.joint < 0 || channel.joint >= num_joints) {
      return Error{at + ": joint: " + std::to_string(channel.joint) + " out of range (skeleton '" +
                   skeleton.name() + "' has " + std::to_string(num_joints) + " joints)"};
    }
    const int target = static_cast<int>(channel.target);
    if (target < 0 || target > 2) return Error{at + ": target: unknown"};
    const int interp = static_cast<int>(channel.interpolation);
    if (interp < 0 || interp > 2) return Error{at + ": interpolation: unknown"};
    unsigned char& flag = used[static_cast<std::size_t>(channel.joint) * 3 + static_cast<std::size_t>(target)];
    const std::string joint_target = std::string(skeleton.joint_names()[static_cast<std::size_t>(channel.joint)]) +
                                     " " + target_name(channel.target);
    if (flag != 0) return Error{at + ": " + joint_target + " is animated by an earlier channel"};
    flag = 1;
    const std::size_t keys = channel.times.size();
    if (keys == 0) return Error{at + ": times: no keys"};
    for (std::size_t k = 0; k < keys; ++k) {
      const float t = channel.times[k];
      if (!std::isfinite(t) || t < 0.0f) {
        return Error{at + ": times[" + std::to_string(k) + "]: " + std::to_string(t) + " is not a time >= 0"};
      }
      if (k > 0 && !(t > channel.times[k - 1])) {
        return Error{at + ": times[" + std::to_string(k) + "]: not after the previous key"};
      }
      // A small tolerance: clip durations are often the last key time rounded through text.
      if (t > raw.duration * (1.0f + 1e-5f)) {
        return Error{at + ": times[" + std::to_string(k) + "]: " + std::to_string(t) + " after the duration " +
                     std::to_string(raw.duration)};
      }
    }
    const std::size_t components = channel.target == ChannelTarget::rotation ? 4 : 3;
    const std::size_t per_key = components * (channel.interpolation == Interpolation::cubic_spline ? 3 : 1);
    if (channel.values.size() != keys * per_key) {
      return Error{at + ": values: " + std::to_string(channel.values.size()) + " floats, expected " +
                   std::to_string(keys * per_key) + " for " + std::to_string(keys) + " keys"};
    }
    for (std::size_t v = 0; v < channel.values.size(); ++v) {
      if (!std::isfinite(channel.values[v])) return Error{at + ": values[" + std::to_string(v) + "]: not finite"};
    }
    Track track;
    track.joint = channel.joint;
    track.target = channel.target;
    track.interpolation = channel.interpolation;
    track.first_key = static_cast<std::uint32_t>(clip.times_.size());
    track.num_keys = static_cast<std::uint32_t>(keys);
    track.first_value = static_cast<std::uint32_t>(clip.values_.size());
    clip.times_.insert(clip.times_.end(), channel.times.begin(), channel.times.end());
    const std::size_t first = clip.values_.size();
    clip.values_.insert(clip.values_.end(), channel.values.begin(), channel.values.end());
    if (channel.target == ChannelTarget::rotation && channel.interpolation != Interpolation::cubic_spline) {
      for (std::size_t k = 0; k < keys; ++k) {
        float* q = &clip.values_[first + k * 4];
        const float length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (!(length > 1e-6f)) return Error{at + ": values: key " + std::to_string(k) + " is a zero quaternion"};
        for (int i = 0; i < 4; ++i) q[i] /= length;
      }
    }
    clip.tracks_.push_back(track);
  }
  return clip;
}

}  // namespace herd::anim
