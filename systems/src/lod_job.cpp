#include "herd/systems/lod_job.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace herd::systems {
namespace {

// The six planes of a frustum, from its view-projection matrix (Gribb & Hartmann), normalised
// so a plane's value at a point is the signed distance in world units; inside is positive.
std::array<glm::vec4, 6> frustum_planes(const glm::mat4& m) {
  const glm::vec4 row0{m[0][0], m[1][0], m[2][0], m[3][0]};
  const glm::vec4 row1{m[0][1], m[1][1], m[2][1], m[3][1]};
  const glm::vec4 row2{m[0][2], m[1][2], m[2][2], m[3][2]};
  const glm::vec4 row3{m[0][3], m[1][3], m[2][3], m[3][3]};
  std::array<glm::vec4, 6> planes{row3 + row0, row3 - row0, row3 + row1,
                                  row3 - row1, row3 + row2, row3 - row2};
  for (glm::vec4& plane : planes) {
    const float length = glm::length(glm::vec3(plane));
    if (length > 0.0f) plane /= length;
  }
  return planes;
}

bool inside(const std::array<glm::vec4, 6>& planes, const BoundingSphere& sphere) {
  for (const glm::vec4& plane : planes) {
    if (glm::dot(glm::vec3(plane), sphere.centre) + plane.w < -sphere.radius) return false;
  }
  return true;
}

bool positive_finite(float value) { return std::isfinite(value) && value > 0.0f; }

}  // namespace

float projected_pixels(float metres, float distance, const LodCamera& camera) {
  if (!(distance > 0.0f)) return std::numeric_limits<float>::infinity();
  return metres * camera.viewport_height_px / (2.0f * distance * std::tan(0.5f * camera.fov_y_radians));
}

bool sphere_in_frustum(const glm::mat4& view_projection, const BoundingSphere& sphere) {
  return inside(frustum_planes(view_projection), sphere);
}

bool LodJob::validate() const {
  const std::size_t n = spheres.size();
  return scales.size() == n && previous.size() == n && levels.size() == n && visible.size() == n &&
         !level_errors.empty() && level_errors.size() <= 255 && positive_finite(camera.viewport_height_px) &&
         positive_finite(camera.fov_y_radians) && positive_finite(error_px) &&
         positive_finite(coarsen_band) && coarsen_band <= 1.0f;
}

bool LodJob::run() const {
  if (!validate()) return false;
  const std::array<glm::vec4, 6> planes = frustum_planes(camera.view_projection);
  const auto level_count = int(level_errors.size());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const BoundingSphere& sphere = spheres[i];
    visible[i] = !cull || inside(planes, sphere) ? 1 : 0;
    if (!select || level_count == 1) {
      levels[i] = 0;
      continue;
    }
    // The nearest point of the sphere sees the largest error; inside the sphere, every level's
    // error is unbounded on screen and level 0 draws.
    const float distance = glm::length(sphere.centre - camera.eye) - sphere.radius;
    const float px_per_model_metre = projected_pixels(scales[i], distance, camera);
    const auto fits = [&](int level, float limit) {
      return level_errors[level] * px_per_model_metre <= limit;
    };
    const int held = previous[i] < level_count ? int(previous[i]) : -1;
    int chosen = 0;
    if (held >= 0 && fits(held, error_px)) {
      // Within the threshold: stay, unless a coarser level fits well inside it.
      chosen = held;
      for (int level = level_count - 1; level > held; --level) {
        if (fits(level, coarsen_band * error_px)) {
          chosen = level;
          break;
        }
      }
    } else {
      // New, or past the threshold: the coarsest level that fits (finer than the held one).
      const int coarsest = held >= 0 ? held - 1 : level_count - 1;
      for (int level = coarsest; level > 0; --level) {
        if (fits(level, error_px)) {
          chosen = level;
          break;
        }
      }
    }
    levels[i] = std::uint8_t(chosen);
  }
  return true;
}

float palette_scale(const glm::mat4& root) { return std::max(glm::length(glm::vec3(root[0])), 1e-6f); }

BoundingSphere root_sphere(const glm::mat4& root, glm::vec3 centre, float radius) {
  return {glm::vec3(root * glm::vec4(centre, 1.0f)), radius * palette_scale(root)};
}

}  // namespace herd::systems
