#include "herd/anim/sampling_job.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/quaternion.hpp>

namespace herd::anim {

namespace {

// Where time t falls in a track's keys: key index i and the fraction u towards key i + 1.
// i = n - 1 (u = 0) past the last key and i = 0 (u = 0) before the first.
struct KeyPosition {
  std::uint32_t index = 0;
  float fraction = 0.0f;
  float span = 0.0f;  // seconds between key i and i + 1, for cubic tangents
};

KeyPosition locate(const float* times, std::uint32_t n, float t) {
  if (n == 1 || t <= times[0]) return {0, 0.0f, 0.0f};
  if (t >= times[n - 1]) return {n - 1, 0.0f, 0.0f};
  // First key strictly after t; the interval starts one before it.
  const float* next = std::upper_bound(times, times + n, t);
  const auto i = static_cast<std::uint32_t>(next - times - 1);
  const float span = times[i + 1] - times[i];
  return {i, (t - times[i]) / span, span};
}

template <int N>
struct Vec;
template <>
struct Vec<3> {
  static glm::vec3 load(const float* p) { return {p[0], p[1], p[2]}; }
};
template <>
struct Vec<4> {
  // Stored x, y, z, w as glTF does; glm's constructor takes w first.
  static glm::quat load(const float* p) { return {p[3], p[0], p[1], p[2]}; }
};

glm::quat blend_rotation(glm::quat a, glm::quat b, float u, RotationBlend mode) {
  float d = glm::dot(a, b);
  // Both q and -q are the same rotation; take the short way round.
  if (d < 0.0f) {
    b = -b;
    d = -d;
  }
  if (mode == RotationBlend::nlerp || d > 0.9995f) {
    // Near-parallel keys: slerp's sin(θ) denominator loses precision, nlerp is exact enough.
    return glm::normalize(a * (1.0f - u) + b * u);
  }
  const float theta = std::acos(d);
  const float s = std::sin(theta);
  return a * (std::sin((1.0f - u) * theta) / s) + b * (std::sin(u * theta) / s);
}

// Cubic Hermite spline between keys i and i + 1 as glTF defines it: values v, out-tangent of key
// i, in-tangent of key i + 1, tangents scaled by the interval length.
template <class T>
T hermite(T v0, T out0, T in1, T v1, float u, float span) {
  const float u2 = u * u;
  const float u3 = u2 * u;
  return v0 * (2.0f * u3 - 3.0f * u2 + 1.0f) + out0 * (span * (u3 - 2.0f * u2 + u)) +
         v1 * (-2.0f * u3 + 3.0f * u2) + in1 * (span * (u3 - u2));
}

template <int N, class T>
T sample_track(const Track& track, const float* times, const float* values, float t, RotationBlend mode) {
  const KeyPosition at = locate(times + track.first_key, track.num_keys, t);
  const float* keys = values + track.first_value;
  switch (track.interpolation) {
    case Interpolation::step:
      return Vec<N>::load(keys + at.index * N);
    case Interpolation::linear: {
      const T a = Vec<N>::load(keys + at.index * N);
      if (at.fraction == 0.0f) return a;
      const T b = Vec<N>::load(keys + (at.index + 1) * N);
      if constexpr (N == 4) {
        return blend_rotation(a, b, at.fraction, mode);
      } else {
        return a + (b - a) * at.fraction;
      }
    }
    case Interpolation::cubic_spline: {
      // Each key holds in-tangent, value, out-tangent.
      const float* k0 = keys + at.index * 3 * N;
      T value = Vec<N>::load(k0 + N);
      if (at.fraction != 0.0f) {
        const float* k1 = k0 + 3 * N;
        value = hermite(value, Vec<N>::load(k0 + 2 * N), Vec<N>::load(k1), Vec<N>::load(k1 + N), at.fraction,
                        at.span);
      }
      if constexpr (N == 4) {
        const float length = glm::length(value);
        return length > 0.0f ? value / length : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
      } else {
        return value;
      }
    }
  }
  return Vec<N>::load(keys);
}

}  // namespace

bool SamplingJob::validate() const {
  if (clip == nullptr || !std::isfinite(time)) return false;
  const auto n = static_cast<std::size_t>(clip->num_joints());
  return rest.size() == n && output.size() == n && (reference.empty() || reference.size() == n);
}

bool SamplingJob::run() const {
  if (!validate()) return false;
  const float duration = clip->duration();
  float t = time;
  if (looping) {
    t = std::fmod(t, duration);
    if (t < 0.0f) t += duration;
    if (t >= duration) t = 0.0f;  // fmod of a value just below a multiple can round up
  } else {
    t = std::clamp(t, 0.0f, duration);
  }
  if (output.data() != rest.data()) std::copy(rest.begin(), rest.end(), output.begin());
  const float* times = clip->times().data();
  const float* values = clip->values().data();
  const bool retarget = !reference.empty();
  for (const Track& track : clip->tracks()) {
    Transform& out = output[static_cast<std::size_t>(track.joint)];
    switch (track.target) {
      case ChannelTarget::translation: {
        const glm::vec3 v = sample_track<3, glm::vec3>(track, times, values, t, rotation_blend);
        out.translation = retarget ? out.translation + (v - reference[static_cast<std::size_t>(track.joint)].translation)
                                   : v;
        break;
      }
      case ChannelTarget::rotation:
        out.rotation = sample_track<4, glm::quat>(track, times, values, t, rotation_blend);
        break;
      case ChannelTarget::scale: {
        const glm::vec3 v = sample_track<3, glm::vec3>(track, times, values, t, rotation_blend);
        if (retarget) {
          const glm::vec3 ref = reference[static_cast<std::size_t>(track.joint)].scale;
          for (int a = 0; a < 3; ++a) out.scale[a] = ref[a] != 0.0f ? out.scale[a] * (v[a] / ref[a]) : v[a];
        } else {
          out.scale = v;
        }
        break;
      }
    }
  }
  return true;
}

}  // namespace herd::anim
