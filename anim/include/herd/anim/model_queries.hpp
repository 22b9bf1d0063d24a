#pragma once
// One answer per question about a model (STYLE.md 13): which image herd varies as the coat and
// which clip the horses walk. Every scene, the renderer and the variator ask these functions
// instead of writing the rule again, so on any model they all read the same image and play the
// same clip.

#include <cstddef>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::anim {

/// The image herd varies as the coat (a copy): the base-colour texture of the first primitive,
/// meshes in order and primitives in order, whose material has one. `flat_size` is the edge of
/// the flat image of the base colour factor to be made for a model with no such texture; today
/// that model is the Error "model: materials: no base-colour texture to vary".
[[nodiscard]] Result<Image> base_coat_image(const Model& model, int flat_size);

/// Index in model.images of the image base_coat_image() returns, for callers that replace it
/// (a resized or varied coat); the same Error as base_coat_image() when the model has none.
[[nodiscard]] Result<std::size_t> base_coat_index(const Model& model);

/// Index in model.clips of the clip herd walks: the one named "walk", else the first; the Error
/// "model: animations: no clip to walk" when the model has none.
[[nodiscard]] Result<std::size_t> walk_clip(const Model& model);

}  // namespace herd::anim
