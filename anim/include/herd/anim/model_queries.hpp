#pragma once
// One answer per question about a model (STYLE.md 13): which image herd varies as the coat and
// which clip the horses walk. Every scene, the renderer and the variator ask these functions
// instead of writing the rule again, so on any model they all read the same image and play the
// same clip.

#include <cstddef>
#include <string_view>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::anim {

/// The image herd varies as the coat (a copy): the base-colour texture of the first primitive,
/// meshes in order and primitives in order, whose material has one. A model with no such
/// texture gets a flat coat of `flat_size`² (RGB, sRGB-encoded): the first primitive's base colour
/// factor, with every primitive's own factor, times its vertex colours (COLOR_0) where it has
/// them, painted at its UVs. An Error naming the primitive for one without UVs, or for a
/// `flat_size` outside 1..8192 when the flat coat is needed.
[[nodiscard]] Result<Image> base_coat_image(const Model& model, int flat_size);

/// Whether `primitive` is drawn with the coat base_coat_image() returns, and so varied: its
/// material uses the coat's image, or the model has no base-colour texture at all (the flat coat
/// paints every primitive).
[[nodiscard]] bool on_base_coat(const Model& model, const Primitive& primitive);

/// Index in model.images of the image base_coat_image() returns, for callers that replace it
/// (a resized or varied coat); the same Error as base_coat_image() when the model has none.
[[nodiscard]] Result<std::size_t> base_coat_index(const Model& model);

/// Makes a model with no base-colour texture an ordinary textured one: base_coat_image()'s flat
/// coat appended to model.images as "flat_coat", and every primitive's material (a new one for a
/// primitive with none) drawing it, with a white factor since the coat carries the colours. So
/// every pass, the renderer and the glTF writer treat the model as any other. A textured model
/// is left as it is; an Error as base_coat_image()'s, with `model` unchanged.
[[nodiscard]] Status bake_flat_coat(Model& model, int flat_size);

/// Index in model.clips of the clip herd walks: the one named `requested` when it is not empty,
/// else the first whose name contains "walk" in any case, else the first. The Error "model:
/// animations: no clip to walk" when the model has none, and "model: animations: no clip
/// 'NAME' (the clips: 'A', 'B')" when the requested one is not there.
[[nodiscard]] Result<std::size_t> walk_clip(const Model& model, std::string_view requested = {});

}  // namespace herd::anim
