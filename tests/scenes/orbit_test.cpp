#include "orbit.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "stage.hpp"

namespace herd::scenes {
namespace {

glm::vec3 eye_of(const render::Camera& camera) { return glm::vec3(glm::inverse(camera.view)[3]); }

// Where `point` lands on screen, in normalised device coordinates.
glm::vec2 on_screen(const render::Camera& camera, glm::vec3 point) {
  const glm::vec4 clip = camera.projection * camera.view * glm::vec4(point, 1.0f);
  return glm::vec2(clip) / clip.w;
}

struct Views {
  systems::SceneConfig scene = field_scene_for(100, 1);
  render::Camera base = field_camera_for(scene, 1280, 720, 1.0f);
  glm::vec3 pivot = orbit_pivot(base, stage_centre(scene));
};

TEST(Orbit, UntouchedIsTheSceneCameraItself) {
  const Views v;
  const render::Camera same = orbit_camera(v.base, v.pivot, Orbit{});
  EXPECT_EQ(same.view, v.base.view);
  EXPECT_EQ(same.projection, v.base.projection);
  // The pivot is on the line of sight: the middle of the screen.
  EXPECT_NEAR(glm::length(on_screen(v.base, v.pivot)), 0.0f, 1e-4f);
}

TEST(Orbit, DraggingTurnsAboutThePivotAndTheWheelZooms) {
  const Views v;
  const float distance = glm::distance(eye_of(v.base), v.pivot);
  Orbit orbit = steer(Orbit{}, {.drag = {360.0f, 0.0f}, .scroll = 0.0f, .reset = false}, 720);
  EXPECT_NEAR(orbit.yaw, -3.14159265f * 0.5f, 1e-5f);  // half the height across: a quarter turn
  const render::Camera turned = orbit_camera(v.base, v.pivot, orbit);
  EXPECT_NEAR(glm::distance(eye_of(turned), v.pivot), distance, 1e-3f * distance);
  EXPECT_NEAR(glm::length(on_screen(turned, v.pivot)), 0.0f, 1e-4f);
  EXPECT_GT(glm::distance(eye_of(turned), eye_of(v.base)), distance);  // a quarter round: √2 · r
  EXPECT_NEAR(eye_of(turned).y, eye_of(v.base).y, 1e-3f * distance);   // at the same height

  orbit = steer(orbit, {.drag = {0.0f, 0.0f}, .scroll = 2.0f, .reset = false}, 720);
  EXPECT_NEAR(orbit.zoom, 0.81f, 1e-6f);
  EXPECT_NEAR(glm::distance(eye_of(orbit_camera(v.base, v.pivot, orbit)), v.pivot), 0.81f * distance,
              1e-3f * distance);
  EXPECT_EQ(steer(orbit, {.drag = {}, .scroll = 0.0f, .reset = true}, 720).zoom, 1.0f);
  EXPECT_TRUE(steer(orbit, {.drag = {}, .scroll = 0.0f, .reset = true}, 720).untouched());
}

TEST(Orbit, TheEyeStaysAboveTheGroundAndZoomWithinItsLimits) {
  const Views v;
  Orbit low = steer(Orbit{}, {.drag = {0.0f, -5000.0f}, .scroll = 0.0f, .reset = false}, 720);
  const render::Camera under = orbit_camera(v.base, v.pivot, low);
  EXPECT_GT(eye_of(under).y, v.pivot.y);
  const glm::vec3 offset = eye_of(under) - v.pivot;
  EXPECT_NEAR(std::asin(offset.y / glm::length(offset)), lowest_elevation, 1e-4f);
  Orbit high = steer(Orbit{}, {.drag = {0.0f, 5000.0f}, .scroll = 0.0f, .reset = false}, 720);
  const glm::vec3 top = eye_of(orbit_camera(v.base, v.pivot, high)) - v.pivot;
  EXPECT_NEAR(std::asin(top.y / glm::length(top)), highest_elevation, 1e-4f);
  EXPECT_EQ(steer(Orbit{}, {.drag = {}, .scroll = 1000.0f, .reset = false}, 720).zoom, nearest_zoom);
  EXPECT_EQ(steer(Orbit{}, {.drag = {}, .scroll = -1000.0f, .reset = false}, 720).zoom, farthest_zoom);
}

TEST(Orbit, TheSideViewsPivotIsOnItsLines) {
  const systems::SceneConfig scene = scene_for(9, 1);
  const render::Camera base = camera_for(scene, 1280, 720, 1.0f);
  const glm::vec3 centre = stage_centre(scene);
  const glm::vec3 pivot = orbit_pivot(base, centre);
  EXPECT_NEAR(glm::length(on_screen(base, pivot)), 0.0f, 1e-4f);
  EXPECT_LT(glm::distance(pivot, centre), 3.0f);  // near the middle lane, not far beyond it
}

}  // namespace
}  // namespace herd::scenes
