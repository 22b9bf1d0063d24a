#pragma once
// Choosing what to draw (issue 17 §2): per horse, whether its bounding sphere is in the view
// frustum and which level of detail its model draws. A job over spans: it sees the camera and the
// bounds, never GL and never the registry, so it runs (and is tested) without a renderer.
//
// A level is fine enough when its geometric error (anim::Level::error, in model metres, times
// the horse's scale), projected at the nearest point of the horse's bounding sphere, covers at
// most `error_px` pixels. Hysteresis: a horse goes finer as soon as its level exceeds the
// threshold, but coarser only to a level whose error projects within `coarsen_band` × threshold,
// so a horse standing at a threshold keeps its level instead of flipping every frame.

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

namespace herd::systems {

/// A horse's bounds in world space.
struct BoundingSphere {
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
};

/// What the job needs of the camera.
struct LodCamera {
  glm::mat4 view_projection{1.0f};  ///< world → clip (OpenGL clip space, -w ≤ x, y, z ≤ w)
  glm::vec3 eye{0.0f};              ///< world position of the eye
  float viewport_height_px = 0.0f;  ///< height of the target in pixels
  float fov_y_radians = 0.0f;       ///< vertical field of view
};

/// `previous` value for a horse with no level yet (new, or recycled): no hysteresis applies.
inline constexpr std::uint8_t no_previous_level = 0xFF;

/// One frame of culling and level selection for a set of horses. Owns nothing; allocates nothing.
struct LodJob {
  LodCamera camera;
  /// Error of each level in model metres, finest (level 0, usually 0) first, rising.
  std::span<const float> level_errors;
  float error_px = 1.0f;                    ///< the most pixels a level's error may cover
  float coarsen_band = 0.8f;                ///< go coarser only within this fraction of error_px, in (0, 1]
  bool cull = true;                         ///< false: nothing is culled
  bool select = true;                       ///< false: every horse draws level 0
  std::span<const BoundingSphere> spheres;  ///< per horse, world space
  std::span<const float> scales;            ///< per horse: world metres per model metre, > 0
  std::span<const std::uint8_t> previous;   ///< per horse: last frame's level, or no_previous_level
  std::span<std::uint8_t> levels;           ///< out, per horse: the level to draw
  std::span<std::uint8_t> visible;          ///< out, per horse: 1 in the frustum, 0 culled

  /// True when the per-horse spans have one length, there are 1 to 255 level errors, the camera's
  /// viewport height and field of view are positive and finite, error_px > 0 and coarsen_band
  /// in (0, 1].
  [[nodiscard]] bool validate() const;
  /// Computes; returns false (writing nothing) when validate() fails.
  bool run() const;
};

/// Pixels that a length of `metres` covers on screen at `distance` metres from the eye.
[[nodiscard]] float projected_pixels(float metres, float distance, const LodCamera& camera);

/// A root palette's scale: world metres per model metre (the length of its first column).
[[nodiscard]] float palette_scale(const glm::mat4& root);

/// Where a bound in the root palette's space (anim::RootBound: `centre`, `radius`) lies for a
/// horse whose root palette is `root`: its centre carried by the palette, its radius scaled by the
/// palette's scale (palettes are world space).
[[nodiscard]] BoundingSphere root_sphere(const glm::mat4& root, glm::vec3 centre, float radius);

/// True when the sphere lies at least partly inside the frustum of `view_projection` (or so
/// close to a corner that the plane test cannot tell: the test is conservative).
[[nodiscard]] bool sphere_in_frustum(const glm::mat4& view_projection, const BoundingSphere& sphere);

}  // namespace herd::systems
