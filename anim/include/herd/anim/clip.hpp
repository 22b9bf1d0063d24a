#pragma once
// Runtime animation clip: immutable, built once from a RawClip for one skeleton. Key times and
// values are stored in flat arrays shared by all tracks; a track is a view into them.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::anim {

/// One animated joint property: a contiguous range of keys in the clip's arrays.
struct Track {
  int joint = 0;
  ChannelTarget target = ChannelTarget::rotation;
  Interpolation interpolation = Interpolation::linear;
  std::uint32_t first_key = 0;  ///< index of the first key in Clip::times()
  std::uint32_t num_keys = 0;
  std::uint32_t first_value = 0;  ///< index of the first float in Clip::values()
};

/// An immutable clip: tracks of translation, rotation and scale keys for one skeleton.
class Clip {
 public:
  Clip() = default;

  /// The clip's name.
  [[nodiscard]] const std::string& name() const { return name_; }
  /// Seconds; looping sampling wraps time into [0, duration).
  [[nodiscard]] float duration() const { return duration_; }
  /// Number of joints of the skeleton the clip was built for.
  [[nodiscard]] int num_joints() const { return num_joints_; }
  /// The tracks, at most one per (joint, target).
  [[nodiscard]] std::span<const Track> tracks() const { return tracks_; }
  /// Key times of all tracks, each track's range strictly increasing.
  [[nodiscard]] std::span<const float> times() const { return times_; }
  /// Key values of all tracks: 3 floats a key (translation, scale) or 4 (rotation x, y, z, w);
  /// cubic-spline keys hold in-tangent, value, out-tangent.
  [[nodiscard]] std::span<const float> values() const { return values_; }
  /// Index of the track animating (joint, target), or -1.
  [[nodiscard]] int find_track(int joint, ChannelTarget target) const;

 private:
  friend Result<Clip> build_clip(const RawClip& raw, const Skeleton& skeleton);
  std::string name_;
  float duration_ = 0.0f;
  int num_joints_ = 0;
  std::vector<Track> tracks_;
  std::vector<float> times_;
  std::vector<float> values_;
};

/// Validates `raw` against `skeleton` (positive finite duration, joints in range, one channel
/// per joint and target, at least one key, times finite, non-negative, strictly increasing and
/// within the duration, value counts matching the interpolation) and builds the runtime clip.
/// Linear and step rotation keys are normalised.
Result<Clip> build_clip(const RawClip& raw, const Skeleton& skeleton);

}  // namespace herd::anim
