#pragma once
// The window's mouse camera: the view a parade starts with, turned about a pivot by dragging,
// brought nearer or farther by the wheel, put back by a key (render::ViewInput). The scene's
// cameras stay what they are; an orbit is applied on top of one, so a parade that no one touches
// draws exactly the frames it draws headless.

#include <glm/glm.hpp>

#include "herd/render/crowd_renderer.hpp"
#include "herd/render/window.hpp"

namespace herd::scenes {

/// How far the view has been turned and zoomed from its start.
struct Orbit {
  float yaw = 0.0f;    ///< radians about the vertical through the pivot
  float pitch = 0.0f;  ///< radians of elevation added
  float zoom = 1.0f;   ///< distance to the pivot, as a multiple of the start's

  [[nodiscard]] bool untouched() const { return yaw == 0.0f && pitch == 0.0f && zoom == 1.0f; }
};

/// Elevations the eye keeps to: above the ground, short of straight down.
inline constexpr float lowest_elevation = 0.05f;
inline constexpr float highest_elevation = 1.5f;
/// Zoom limits: 20 times nearer or farther.
inline constexpr float nearest_zoom = 0.05f;
inline constexpr float farthest_zoom = 20.0f;

/// `orbit` moved by `input` in a window `height` pixels tall: a drag across the whole height turns
/// the view half round (left and right) or a quarter up and down; each wheel step away from the
/// user comes 10 % nearer; reset starts again.
[[nodiscard]] Orbit steer(Orbit orbit, const render::ViewInput& input, int height);

/// The point a camera turns about: on its line of sight, nearest to `centre` (the stage's).
[[nodiscard]] glm::vec3 orbit_pivot(const render::Camera& camera, glm::vec3 centre);

/// `base` turned about `pivot` by `orbit` (its projection kept); `base` itself when untouched.
[[nodiscard]] render::Camera orbit_camera(const render::Camera& base, glm::vec3 pivot, const Orbit& orbit);

}  // namespace herd::scenes
