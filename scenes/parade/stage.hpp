#pragma once
// Where the parade happens: the lanes for a crowd of a given size and the side view that shows
// them. Pure layout; the Parade uses it at creation and when a window is resized.

#include <cstdint>

#include "herd/render/crowd_renderer.hpp"
#include "herd/systems/scene_config.hpp"

namespace herd::scenes {

/// The stage for `horses` horses of run seed `seed`: three lanes for the parade's nine, more and
/// longer lanes for bigger crowds so each lane keeps about 4 m between horses; its lengths times
/// `scale` (model units per metre of the built-in horse's stage).
[[nodiscard]] systems::SceneConfig scene_for(int horses, std::uint64_t seed, float scale = 1.0f);

/// The side view of `scene` for a width × height frame, its heights and distances times `scale`.
[[nodiscard]] render::Camera camera_for(const systems::SceneConfig& scene, int width, int height,
                                        float scale = 1.0f);

}  // namespace herd::scenes
