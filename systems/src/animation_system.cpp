#include "herd/systems/animation_system.hpp"

#include <algorithm>
#include <cmath>

#include "herd/anim/crowd_palette_job.hpp"
#include "herd/systems/lod_job.hpp"

namespace herd::systems {

bool PhaseJob::validate() const {
  return rates.size() == phases.size() && duration > 0.0f && std::isfinite(duration) && std::isfinite(dt);
}

bool PhaseJob::run() const {
  if (!validate()) return false;
  const float step = dt / duration;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const float p = phases[i] + step * rates[i];
    float wrapped = p - std::floor(p);
    // fract can round up to exactly 1 for a tiny negative p.
    if (wrapped >= 1.0f) wrapped = 0.0f;
    phases[i] = wrapped;
  }
  return true;
}

int frame_of_phase(float phase, int num_frames) {
  const int f = static_cast<int>(std::floor(phase * static_cast<float>(num_frames) + 0.5f));
  return ((f % num_frames) + num_frames) % num_frames;
}

glm::mat4 palette_world(const Transform& transform, glm::vec3 root_velocity, float stride_scale,
                        float frame_time, float model_yaw) {
  const glm::vec3 drift = root_velocity * (stride_scale * frame_time);
  const float angle = model_yaw == 0.0f ? transform.heading : transform.heading + model_yaw;
  const float c = std::cos(angle);
  const float s = std::sin(angle);
  // translate(position) · rotateY(heading) · translate(−drift), written out.
  glm::mat4 w(1.0f);
  w[0] = glm::vec4(c, 0.0f, -s, 0.0f);
  w[2] = glm::vec4(s, 0.0f, c, 0.0f);
  const glm::vec3 turned(c * -drift.x + s * -drift.z, -drift.y, -s * -drift.x + c * -drift.z);
  w[3] = glm::vec4(transform.position + turned, 1.0f);
  return w;
}

bool HerdPaletteJob::validate() const {
  if (clip == nullptr) return false;
  const auto n = static_cast<std::size_t>(clip->num_joints());
  if (parents.size() != n || inverse_binds.size() != n || model.size() != n) return false;
  const std::size_t slots = n == 0 ? 0 : palettes.size() / n;
  for (const PaletteInstance& h : instances) {
    if (h.frame < 0 || h.frame >= clip->num_frames() || h.locomotion == nullptr) return false;
    if (h.rest_translations.size() != n || h.rest_scales.size() != n || h.slot >= slots) return false;
  }
  return true;
}

bool HerdPaletteJob::run() const {
  if (!validate()) return false;
  const auto n = static_cast<std::size_t>(clip->num_joints());
  const float frame_seconds = clip->duration() / static_cast<float>(clip->num_frames());
  for (const PaletteInstance& h : instances) {
    const std::span<glm::mat4> out = palettes.subspan(static_cast<std::size_t>(h.slot) * n, n);
    const anim::CrowdPaletteJob crowd{.clip = clip,
                                      .frame = h.frame,
                                      .parents = parents,
                                      .inverse_binds = inverse_binds,
                                      .rest_translations = h.rest_translations,
                                      .rest_scales = h.rest_scales,
                                      .locomotion = h.locomotion,
                                      .model = model,
                                      .palette = out,
                                      .first_joints = first_joints};
    crowd.run();
    const glm::mat4 w = palette_world(h.transform, root_velocity, h.locomotion->stride_scale,
                                      static_cast<float>(h.frame) * frame_seconds, model_yaw);
    const std::span<glm::mat4> computed = first_joints == 0 ? out : out.first(std::min(first_joints, n));
    if (h.transform.heading == 0.0f && model_yaw == 0.0f) {
      // W is a translation: only the palette's translation column moves (the common case).
      const glm::vec3 t(w[3]);
      for (glm::mat4& m : computed) m[3] += glm::vec4(t * m[3].w, 0.0f);
    } else {
      for (glm::mat4& m : computed) m = w * m;
    }
  }
  return true;
}

bool AnimationSystem::in_view(const glm::mat4& root) const {
  // Placed as RenderSystem places it, so both see a horse alike.
  return sphere_in_frustum(culling_->view_projection,
                           root_sphere(root, culling_->bound.centre, culling_->bound.radius));
}

}  // namespace herd::systems
