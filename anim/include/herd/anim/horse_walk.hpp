#pragma once
// The built-in horse's walk cycle, built from the skeleton's rest pose so the hooves really reach
// the ground: a four-beat walk in lateral sequence (left hind, left fore, right hind, right fore,
// a quarter cycle apart), 130 frames at 120 fps (a 1.08 s cycle, 55 strides a minute, a real
// horse's cadence at the walk), each hoof on the ground 62 % of the cycle, with head nod and a
// tail that follows the croup.
//
// Root motion: the root joint moves forward (+Z) at the walk speed, one stride per cycle (1.38 ×
// the shoulder joint's height: 1.6 m and 1.48 m/s for the built-in horse; root_velocity()
// measures it). The body rises and falls, and pitches, as far as the stance legs need to reach
// over the stride and no further: each girdle stands at most at its rest height. The fore
// limb's carpus stays straight in stance, the hind limb's hock gives a little, and over the last
// part of stance the heel lifts and the hoof turns about its toe (breakover). The clip's last key
// (frame 130) is the first pose one stride further on, so a looping player sees a seamless cycle
// once it keeps the root's forward motion itself. In stance a hoof's toe stays at y = 0 and moves
// backwards relative to the body at exactly the root's speed: no sliding.

#include <array>
#include <string_view>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::anim {

/// Frames in one walk cycle.
inline constexpr int walk_frames = 130;
/// Frames per second the walk is authored at: 130 frames make a 1.08 s cycle, a real horse's
/// cadence at the walk (50-60 strides a minute).
inline constexpr float walk_fps = 120.0f;
/// Duration of one walk cycle in seconds.
inline constexpr float walk_duration = static_cast<float>(walk_frames) / walk_fps;

/// The 25 joints the walk animates.
inline constexpr std::array<std::string_view, 25> walk_joints = {
    "root",       "pelvis",     "chest",      "neck_1",     "neck_2",     "head",       "tail_1",
    "tail_2",     "tail_3",     "humerus_fl", "forearm_fl", "cannon_fl",  "pastern_fl", "humerus_fr",
    "forearm_fr", "cannon_fr",  "pastern_fr", "femur_hl",   "tibia_hl",   "cannon_hl",  "pastern_hl",
    "femur_hr",   "tibia_hr",   "cannon_hr",  "pastern_hr"};

/// Fraction of the cycle at which each hoof touches down, in lateral sequence.
struct WalkPhases {
  float hind_left = 0.0f;
  float fore_left = 0.25f;
  float hind_right = 0.5f;
  float fore_right = 0.75f;
};

/// How far a hoof's toe, the point it turns about at breakover, sits ahead of the hoof joint
/// (the coronet), per the joint's rest height above the ground.
inline constexpr float walk_toe_per_coronet = 0.92f;

/// Builds the walk for a skeleton following the horse contract (names; rest rotations
/// identity), named "walk": rotation tracks for the 24 animated bones below the root and a
/// translation track for the root, 131 linear keys (frames 0..130). Error when a contract joint
/// is missing or the legs cannot reach the ground.
Result<RawClip> build_walk_clip(const RawSkeleton& horse);

}  // namespace herd::anim
