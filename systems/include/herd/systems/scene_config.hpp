#pragma once
// The parade's stage: parallel lanes along +Z from a start line to an edge, and the run's seed.

#include <cstdint>

namespace herd::systems {

/// Where horses walk. Lanes run along +Z at x = lane_x(lane); horses enter at start_z, and one
/// whose position reaches end_z is recycled.
struct SceneConfig {
  std::uint64_t seed = 1;   ///< run seed: horse n is rolled with horse_seed(seed, n)
  float start_z = -12.0f;   ///< where (re)entering horses are placed, at most
  float end_z = 12.0f;      ///< the edge: z >= end_z is past it (end_z > start_z)
  std::uint32_t lanes = 3;  ///< number of lanes (>= 1)
  float lane_width = 2.5f;  ///< metres between lane centres; lanes are centred on x = 0
  float spacing = 3.0f;     ///< least distance along z between two horses of one lane (> 0)
};

/// The x coordinate of lane `lane`'s centre.
[[nodiscard]] constexpr float lane_x(const SceneConfig& scene, std::uint32_t lane) {
  return (static_cast<float>(lane) - 0.5f * static_cast<float>(scene.lanes - 1)) * scene.lane_width;
}

}  // namespace herd::systems
