#include "stage.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace herd::scenes {

namespace {

// `horses` over max(3, round(lanes)) lanes 3 m apart, each lane long enough for about 4 m a horse
// (24 m at least), in model units (`scale`).
systems::SceneConfig lane_stage(int horses, std::uint64_t seed, float scale, double lanes) {
  systems::SceneConfig scene;
  scene.seed = seed;
  const double count = std::max(3.0, std::round(lanes));
  scene.lanes = static_cast<std::uint32_t>(count);
  const double per_lane = std::ceil(horses / count);
  const float half = scale * static_cast<float>(std::max(12.0, per_lane * 4.0 * 0.5));
  scene.start_z = -half;
  scene.end_z = half;
  scene.lane_width = scale * 3.0f;
  scene.spacing = scale * 3.0f;
  return scene;
}

}  // namespace

systems::SceneConfig scene_for(int horses, std::uint64_t seed, float scale) {
  return lane_stage(horses, seed, scale, std::sqrt(horses / 3.0));
}

// The side view: the middle lane centred, about two thirds of the lane length across the screen
// (entering and leaving happen off screen), the eye raised so the far lanes show above the near
// ones.
render::Camera camera_for(const systems::SceneConfig& scene, int width, int height, float scale) {
  render::SideCameraConfig config;
  const float length = scene.end_z - scene.start_z;
  const float depth = static_cast<float>(scene.lanes - 1) * scene.lane_width;
  config.scene_width = std::max(scale * 8.0f, 0.62f * length);
  config.lane_centre = {0.0f, 0.0f, 0.0f};
  config.look_height = scale * 0.8f + 0.05f * depth;
  config.eye_height = scale * 2.4f + 0.3f * depth;
  config.aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
  config.far_plane = std::max(scale * 400.0f, 4.0f * length);
  return render::side_camera(config);
}

systems::SceneConfig field_scene_for(int horses, std::uint64_t seed, float scale) {
  return lane_stage(horses, seed, scale, std::sqrt(static_cast<double>(horses)));
}

render::Camera field_camera_for(const systems::SceneConfig& scene, int width, int height, float scale) {
  const float length = scene.end_z - scene.start_z;
  const float breadth = static_cast<float>(scene.lanes) * scene.lane_width;
  const float extent = 0.5f * std::max(length, breadth);
  const glm::vec3 centre(0.0f, 0.0f, 0.5f * (scene.start_z + scene.end_z));
  // From the side the horses walk past and a little ahead of them (+X, +Z), 30° down.
  const glm::vec3 toward_eye = glm::normalize(glm::vec3(0.8f, 0.62f, 0.55f));
  constexpr float fov_y_degrees = 40.0f;
  render::Camera camera;
  camera.position = centre + toward_eye * (std::max(extent, scale * 6.0f) * 1.7f);
  camera.view = glm::lookAt(camera.position, centre, glm::vec3(0.0f, 1.0f, 0.0f));
  const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
  camera.projection = glm::perspective(glm::radians(fov_y_degrees), aspect, scale * 0.5f,
                                       std::max(scale * 400.0f, 6.0f * extent));
  return camera;
}

StageReach stage_reach(const systems::SceneConfig& scene, bool field, float scale) {
  const float plain = std::max(scene.end_z - scene.start_z, static_cast<float>(scene.lanes) * scene.lane_width);
  const float reach = field ? std::max(1.0f, 3.0f * plain / (scale * 120.0f)) : 1.0f;
  return {scale * 400.0f * reach, scale * 120.0f * reach};
}

glm::vec3 stage_centre(const systems::SceneConfig& scene) {
  const float across = 0.5f * (systems::lane_x(scene, 0) + systems::lane_x(scene, scene.lanes - 1));
  return {across, 0.0f, 0.5f * (scene.start_z + scene.end_z)};
}

}  // namespace herd::scenes
