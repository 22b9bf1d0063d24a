#pragma once
// The built-in horse's walk cycle, built from the skeleton's rest pose so the hooves really reach
// the ground: a four-beat walk in lateral sequence (left hind, left fore, right hind, right fore,
// a quarter cycle apart), 130 frames at 100 fps (a 1.3 s cycle, the cadence of a calm walk), with
// head nod and tail sway.
//
// Root motion: the root joint moves forward (+Z) at the walk speed, one stride per cycle (0.75 ×
// the shoulder height: about 0.87 m, 0.67 m/s for the built-in horse; root_velocity() measures
// it), and bobs vertically with the body, which walks a little crouched so the stance legs
// reach over the whole stride (the bend shows at elbow and stifle); the clip's last key
// (frame 130) is the first pose one stride further on, so a looping player sees a seamless cycle
// once it keeps the root's forward motion itself. In stance a hoof's sole stays at y = 0 and
// moves backwards relative to the body at exactly the root's speed: no sliding.

#include <array>
#include <string_view>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::anim {

/// Frames in one walk cycle.
inline constexpr int walk_frames = 130;
/// Frames per second the walk is authored at: 130 frames make a 1.3 s cycle, about a real horse's
/// walking cadence (a 4.3 s cycle at 30 fps looked like slow motion).
inline constexpr float walk_fps = 100.0f;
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

/// Builds the walk for a skeleton following the horse contract (names; rest rotations
/// identity), named "walk": rotation tracks for the 24 animated bones below the root and a
/// translation track for the root, 131 linear keys (frames 0..130). Error when a contract joint
/// is missing or the legs cannot reach the ground.
Result<RawClip> build_walk_clip(const RawSkeleton& horse);

}  // namespace herd::anim
