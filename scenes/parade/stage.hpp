#pragma once
// Where the parade happens: the lanes for a crowd of a given size and the view that shows them
// (the side view, or the field view over a wide plain). Pure layout; the Parade uses it at
// creation and when a window is resized.

#include <cstdint>

#include "herd/render/crowd_renderer.hpp"
#include "herd/systems/scene_config.hpp"

namespace herd::scenes {

/// The stage for `horses` horses of run seed `seed`: three lanes for the parade's nine, more and
/// longer lanes for bigger crowds so each lane keeps about 4 m between horses; its lengths times
/// `scale` (model units per metre of the built-in horse's stage).
[[nodiscard]] systems::SceneConfig scene_for(int horses, std::uint64_t seed, float scale = 1.0f);

/// The field's stage for `horses`: about as many lanes as horses in a lane, 3 m apart, each
/// lane keeping about 4 m between horses, so the herd fills a square plain (1,000 horses: 32
/// lanes of 32 over 96 × 128 m); lengths times `scale`.
[[nodiscard]] systems::SceneConfig field_scene_for(int horses, std::uint64_t seed, float scale = 1.0f);

/// The side view of `scene` for a width × height frame, its heights and distances times `scale`.
[[nodiscard]] render::Camera camera_for(const systems::SceneConfig& scene, int width, int height,
                                        float scale = 1.0f);

/// The field view of `scene`: the eye high over the plain's near corner at three-quarter view
/// (about 30° down), looking at its middle, the whole plain from near to far in the frame.
[[nodiscard]] render::Camera field_camera_for(const systems::SceneConfig& scene, int width, int height,
                                              float scale = 1.0f);

/// How far the ground reaches and where the haze hides it (render::CrowdRendererConfig's
/// ground_size and fade_distance), in model units.
struct StageReach {
  float ground_size = 400.0f;
  float fade_distance = 120.0f;
};

/// The reach of the side view (400 m of ground, 120 m to the haze, times `scale`), or of the
/// field view over `scene`'s plain (`field`): farther, as the plain's size asks, so that the side
/// view's haze does not grey the field out.
[[nodiscard]] StageReach stage_reach(const systems::SceneConfig& scene, bool field, float scale = 1.0f);

/// The middle of the stage on the ground: between the outer lanes, halfway along them.
[[nodiscard]] glm::vec3 stage_centre(const systems::SceneConfig& scene);

}  // namespace herd::scenes
