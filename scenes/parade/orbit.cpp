#include "orbit.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace herd::scenes {

namespace {

constexpr float pi = 3.14159265358979f;
constexpr float zoom_step = 0.9f;

glm::vec3 eye_of(const render::Camera& camera) { return glm::vec3(glm::inverse(camera.view)[3]); }

glm::vec3 forward_of(const render::Camera& camera) { return -glm::vec3(glm::inverse(camera.view)[2]); }

}  // namespace

Orbit steer(Orbit orbit, const render::ViewInput& input, int height) {
  if (input.reset) return Orbit{};
  const float pixels = static_cast<float>(std::max(height, 1));
  orbit.yaw -= input.drag.x * pi / pixels;
  orbit.pitch += input.drag.y * 0.5f * pi / pixels;
  orbit.pitch = std::clamp(orbit.pitch, -pi, pi);
  orbit.zoom = std::clamp(orbit.zoom * std::pow(zoom_step, input.scroll), nearest_zoom, farthest_zoom);
  return orbit;
}

glm::vec3 orbit_pivot(const render::Camera& camera, glm::vec3 centre) {
  const glm::vec3 eye = eye_of(camera);
  const glm::vec3 forward = forward_of(camera);
  return eye + forward * std::max(glm::dot(centre - eye, forward), 1e-3f);
}

render::Camera orbit_camera(const render::Camera& base, glm::vec3 pivot, const Orbit& orbit) {
  if (orbit.untouched()) return base;
  const glm::vec3 offset = eye_of(base) - pivot;
  const float distance = glm::length(offset);
  if (!(distance > 0.0f)) return base;
  const float azimuth = std::atan2(offset.x, offset.z) + orbit.yaw;
  const float elevation = std::clamp(std::asin(std::clamp(offset.y / distance, -1.0f, 1.0f)) + orbit.pitch,
                                     lowest_elevation, highest_elevation);
  const float radius = distance * orbit.zoom;
  render::Camera camera = base;
  camera.position = pivot + radius * glm::vec3(std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                                               std::cos(elevation) * std::cos(azimuth));
  camera.view = glm::lookAt(camera.position, pivot, glm::vec3(0.0f, 1.0f, 0.0f));
  return camera;
}

}  // namespace herd::scenes
