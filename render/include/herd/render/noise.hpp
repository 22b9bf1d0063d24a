#pragma once
// CPU reference of the procedural noise, the exact twin of render/shaders/noise.glsl: 3D simplex
// noise after Gustavson's "Simplex noise demystified" (skew 1/3, unskew 1/6), with an integer
// hash of the lattice corner instead of a permutation table (the same 32-bit arithmetic on CPU
// and GPU), Perlin's 12 cube-edge gradients picked from 4 hash bits, and kernel radius² 0.5
// (not 0.6) so the noise is continuous across simplex boundaries.

#include <cstdint>

#include <glm/glm.hpp>

#include "herd/render/variation.hpp"

namespace herd::render {

/// Amplitude normalisation: the sum of corner contributions times this lies within [-1, 1].
inline constexpr float simplex_scale = 76.0f;

/// Hash of an integer lattice corner (what noise.glsl's herd_hash computes).
std::uint32_t lattice_hash(glm::ivec3 corner);

/// 3D simplex noise in [-1, 1].
float simplex_noise(glm::vec3 p);

/// Scale and offset of the distortion noise: warp = distortion * snoise(q * scale + offset).
inline constexpr float distortion_frequency = 4.0f;
inline constexpr glm::vec3 distortion_offset{19.1f, 47.3f, 73.7f};

/// The noise input of a procedural texture at model-space point p, distortion applied:
///   q = frequency * p + displacement;  q += distortion * snoise(4 q + offset) * (1, 1, 1).
glm::vec3 procedural_noise_input(const ProceduralTexture& texture, glm::vec3 p);

/// Whether the noise input is the same at every point (frequency 0): the noise is then the
/// constant constant_noise(texture) and only the bounds shape the mask.
bool has_constant_noise(const ProceduralTexture& texture);

/// The noise of a texture with constant noise (what the GPU gets instead of evaluating it).
float constant_noise(const ProceduralTexture& texture);

/// True when the mask is 0 at every point, for certain: a threshold above 1 (the noise is at
/// most 1; the bounds only raise it), or a constant noise below the threshold or giving no
/// positive value.
bool is_zero_everywhere(const ProceduralTexture& texture);

/// Signed distance from p to the nearest face of the bounds box (positive inside).
float bounds_depth(const ProceduralTexture& texture, glm::vec3 p);

/// The threshold in effect at p: threshold inside the box, rising to 1 over bounds_falloff
/// towards its faces: t + (max(t, 1) - t) * (1 - smoothstep(0, falloff, depth)).
float effective_threshold(const ProceduralTexture& texture, glm::vec3 p);

/// The procedural mask value at p in [0, 1] (what procedural_map.frag writes).
float procedural_value(const ProceduralTexture& texture, glm::vec3 p);

}  // namespace herd::render
