#pragma once
// Internals of the built-in horse builder shared by its source files (not installed).

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace herd::anim {

/// Joints of the horse skeleton contract.
inline constexpr int horse_joint_count = 48;

/// Joint indices of the contract, by name.
namespace horse_joint {
inline constexpr int root = 0, pelvis = 1, spine_1 = 2, spine_2 = 3, spine_3 = 4, chest = 5, belly = 6;
inline constexpr int neck_1 = 7, neck_2 = 8, neck_3 = 9, head = 10, jaw = 11, muzzle = 12;
inline constexpr int ear_l = 13, ear_r = 14, forelock = 15, mane_1 = 16, mane_2 = 17;
inline constexpr int front_left = 18, front_right = 24;  ///< scapula, humerus, forearm, cannon, pastern, hoof
inline constexpr int hind_left = 30, hind_right = 35;    ///< femur, tibia, cannon, pastern, hoof
inline constexpr int tail_1 = 40;                        ///< tail_1 .. tail_8 follow
}  // namespace horse_joint

/// Distance of the front and hind legs from the midline (left = +x).
inline constexpr float horse_front_leg_x = 0.175f;
inline constexpr float horse_hind_leg_x = 0.185f;

/// Model-space bind position of a contract joint.
glm::vec3 horse_joint_position(int joint);

/// A chart's extent before packing, in its own units (metres × texel scale).
struct ChartSize {
  float width = 0.0f;
  float height = 0.0f;
};

/// Where a packed chart went: uv = offset + scale · local (local measured from the chart's corner).
struct ChartPlacement {
  glm::vec2 offset{0.0f};
  float scale = 0.0f;
};

/// Shelf-packs charts into [0,1]² at one common scale, as large as fits with gap_px texels between
/// charts and border_px to the image edge at a size_px² texture. Deterministic.
std::vector<ChartPlacement> pack_charts(std::span<const ChartSize> charts, int size_px, float gap_px,
                                        float border_px);

}  // namespace herd::anim
