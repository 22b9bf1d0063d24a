#include "herd/anim/crowd_palette_job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace herd::anim {

namespace {

#if defined(__SSE2__)
// SSE2 is part of x86-64. An affine matrix is four 4-wide columns; a product column is three
// multiply-adds of the left matrix's columns by the right column's broadcast coefficients.
using V = __m128;

V load(const glm::vec4& v) { return _mm_loadu_ps(&v.x); }
V load3(const glm::vec3& v) {
  // x, y from one 8-byte load, z from a 4-byte one: never reads past the vector.
  const V xy = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&v.x)));
  return _mm_movelh_ps(xy, _mm_load_ss(&v.z));
}
template <int lane>
V splat(V v) {
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(lane, lane, lane, lane));
}
V mul(V a, V b) { return _mm_mul_ps(a, b); }
V add(V a, V b) { return _mm_add_ps(a, b); }
V apply(const V* m, V c) {  // m · c for a direction (c.w ignored)
  return add(add(mul(m[0], splat<0>(c)), mul(m[1], splat<1>(c))), mul(m[2], splat<2>(c)));
}
void store(const V* m, glm::mat4& out) {
  for (int k = 0; k < 4; ++k) _mm_storeu_ps(&out[k].x, m[k]);
}
// Rotation by a about +X of a column: (x, y cos a - z sin a, y sin a + z cos a, w).
V turn_x(V c, V cos_mask, V sin_signed) {
  const V swapped = _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 1, 2, 0));  // (x, z, y, w)
  return add(mul(c, cos_mask), mul(swapped, sin_signed));
}
#else
// Rotation about +X applied to a matrix column.
glm::vec4 turn_x(glm::vec4 c, float cos_a, float sin_a) {
  return {c.x, c.y * cos_a - c.z * sin_a, c.y * sin_a + c.z * cos_a, c.w};
}
#endif

}  // namespace

bool CrowdPaletteJob::validate() const {
  if (clip == nullptr || frame < 0 || frame >= clip->num_frames()) return false;
  const auto n = static_cast<std::size_t>(clip->num_joints());
  if (parents.size() != n || inverse_binds.size() != n || rest_translations.size() != n ||
      rest_scales.size() != n || model.size() != n || palette.size() != n) {
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (parents[i] < -1 || parents[i] >= static_cast<int>(i)) return false;
  }
  if (locomotion != nullptr) {
    if (locomotion->root_joint < 0 || static_cast<std::size_t>(locomotion->root_joint) >= n) return false;
    for (const int top : locomotion->leg_tops) {
      if (top >= static_cast<int>(n)) return false;
    }
  }
  return true;
}

bool CrowdPaletteJob::run() const {
  if (!validate()) return false;
  const BakedJoint* baked = clip->frame(frame).data();
  const std::uint8_t* flags = clip->joint_flags().data();
  const glm::vec4* bind_splats = clip->bind_translation_splats().data();
  const std::size_t n = first_joints == 0 ? parents.size() : std::min(first_joints, parents.size());
  const int root = locomotion != nullptr ? locomotion->root_joint : -1;
  const bool pitched = locomotion != nullptr && locomotion->pitch != 0.0f;
  const float cos_p = pitched ? std::cos(locomotion->pitch) : 1.0f;
  const float sin_p = pitched ? std::sin(locomotion->pitch) : 0.0f;
  std::uint64_t special = 0;  // joints below 64 that locomotion adjusts
  if (root >= 0 && root < 64) special |= std::uint64_t{1} << root;
  if (pitched) {
    for (const int top : locomotion->leg_tops) {
      if (top >= 0 && top < 64) special |= std::uint64_t{1} << top;
    }
  }
#if defined(__SSE2__)
  const V cos_mask = _mm_set_ps(1.0f, cos_p, cos_p, 1.0f);
#endif
  for (std::size_t j = 0; j < n; ++j) {
    const BakedJoint& b = baked[j];
    const int parent = parents[j];
    const bool adjusted = (j < 64 && ((special >> j) & 1u) != 0) || static_cast<int>(j) == root;
#if defined(__SSE2__)
    V m[4];
    const V scale = mul(load3(rest_scales[j]), load(b.scale_ratio));
    V t = add(load3(rest_translations[j]), load(b.translation_delta));
    if (adjusted) {
      // Root and leg tops (at most five joints a horse): apply_locomotion's adjustments.
      V c[3] = {load(b.rotation[0]), load(b.rotation[1]), load(b.rotation[2])};
      const bool is_root = static_cast<int>(j) == root;
      if (is_root) {
        const V rest = load3(locomotion->root_rest);
        t = add(add(rest, mul(_mm_set1_ps(locomotion->stride_scale), _mm_sub_ps(t, rest))),
                _mm_set_ps(0.0f, 0.0f, locomotion->ground_offset, 0.0f));
      }
      if (pitched) {
        const float sign = is_root ? 1.0f : -1.0f;
        for (V& column : c)
          column = turn_x(column, cos_mask, _mm_set_ps(0.0f, sign * sin_p, -sign * sin_p, 0.0f));
      }
      m[0] = mul(c[0], splat<0>(scale));
      m[1] = mul(c[1], splat<1>(scale));
      m[2] = mul(c[2], splat<2>(scale));
    } else if ((flags[j] & baked_still) != 0) {
      const V zero = _mm_setzero_ps();
      // Identity rotation: the local linear part is diag(scale).
      m[0] = _mm_move_ss(zero, scale);
      m[1] = _mm_and_ps(scale, _mm_castsi128_ps(_mm_set_epi32(0, 0, -1, 0)));
      m[2] = _mm_and_ps(scale, _mm_castsi128_ps(_mm_set_epi32(0, -1, 0, 0)));
    } else {
      m[0] = mul(load(b.rotation[0]), splat<0>(scale));
      m[1] = mul(load(b.rotation[1]), splat<1>(scale));
      m[2] = mul(load(b.rotation[2]), splat<2>(scale));
    }
    const V w1 = _mm_set_ps(1.0f, 0.0f, 0.0f, 0.0f);
    if (parent < 0) {
      m[3] = add(t, w1);
    } else {
      const glm::mat4& pm = model[static_cast<std::size_t>(parent)];
      const V p[4] = {load(pm[0]), load(pm[1]), load(pm[2]), load(pm[3])};
      if ((flags[j] & baked_still) != 0 && !adjusted) {
        // p · diag(s): scale the parent's columns.
        m[0] = mul(p[0], splat<0>(scale));
        m[1] = mul(p[1], splat<1>(scale));
        m[2] = mul(p[2], splat<2>(scale));
      } else {
        m[0] = apply(p, m[0]);
        m[1] = apply(p, m[1]);
        m[2] = apply(p, m[2]);
      }
      m[3] = add(apply(p, t), p[3]);
    }
    store(m, model[j]);
    const glm::mat4& ib = inverse_binds[j];
    V out[4];
    if ((flags[j] & baked_bind_translation) != 0) {
      out[0] = m[0];
      out[1] = m[1];
      out[2] = m[2];
      // The bind translation's coordinates come pre-broadcast from the baked clip.
      const glm::vec4* splat_b = &bind_splats[3 * j];
      out[3] =
          add(add(add(mul(m[0], load(splat_b[0])), mul(m[1], load(splat_b[1]))), mul(m[2], load(splat_b[2]))),
              m[3]);
    } else {
      out[0] = apply(m, load(ib[0]));
      out[1] = apply(m, load(ib[1]));
      out[2] = apply(m, load(ib[2]));
      out[3] = add(apply(m, load(ib[3])), m[3]);
    }
    store(out, palette[j]);
#else
    glm::vec4 c0 = b.rotation[0];
    glm::vec4 c1 = b.rotation[1];
    glm::vec4 c2 = b.rotation[2];
    glm::vec3 t = rest_translations[j] + glm::vec3(b.translation_delta);
    const glm::vec3 s = rest_scales[j] * glm::vec3(b.scale_ratio);
    if (static_cast<int>(j) == root) {
      t = locomotion->root_rest + locomotion->stride_scale * (t - locomotion->root_rest) +
          glm::vec3(0.0f, locomotion->ground_offset, 0.0f);
      if (pitched) {
        c0 = turn_x(c0, cos_p, sin_p);
        c1 = turn_x(c1, cos_p, sin_p);
        c2 = turn_x(c2, cos_p, sin_p);
      }
    } else if (adjusted) {
      c0 = turn_x(c0, cos_p, -sin_p);
      c1 = turn_x(c1, cos_p, -sin_p);
      c2 = turn_x(c2, cos_p, -sin_p);
    }
    glm::mat4 local(c0 * s.x, c1 * s.y, c2 * s.z, glm::vec4(t, 1.0f));
    model[j] = parent < 0 ? local : model[static_cast<std::size_t>(parent)] * local;
    palette[j] = model[j] * inverse_binds[j];
#endif
  }
  return true;
}

}  // namespace herd::anim
