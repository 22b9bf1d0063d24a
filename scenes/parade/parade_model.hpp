#pragma once
// The model a parade shows, loaded and inspected: the built-in horse or a glTF file, named once
// for messages, with its coat (anim::base_coat_image, square) and its walk (anim::walk_clip).
// Everything about the model that can be wrong without a GL context is found here.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "herd/anim/clip.hpp"
#include "herd/anim/foot_lock.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"
#include "herd/render/log.hpp"
#include "herd/systems/recipe.hpp"
#include "herd/systems/render_system.hpp"

namespace herd::scenes {

/// A model checked for the parade.
struct ParadeModel {
  anim::Model model;
  std::string name;           ///< "built-in horse" or the file, for messages
  std::size_t base_coat = 0;  ///< index in model.images of the coat
  std::size_t walk = 0;       ///< index in model.clips of the walk
  anim::WalkLock foot_lock;   ///< what anim::lock_walk did to the walk

  /// `message` (from a part that may not know the file) as one line naming the model.
  [[nodiscard]] Error error(const std::string& message) const;
};

/// Loads `file` (the built-in horse when empty; glTF warnings go to `logger`), readies it for
/// `recipe` (systems::prepare_model_for_recipe: its mask files, a flat coat of `coat_size`, 0 for
/// automatic, for a model with no texture) and checks it has a square base coat and a walk: the
/// clip `clip` names, else the recipe's, else anim::walk_clip's choice; with `foot_lock`, an
/// in-place walk gets its feet held on the ground at the recipe's speed or its own
/// (anim::lock_walk). Errors name the file (the recipe's own mask files are named by the recipe).
[[nodiscard]] Result<ParadeModel> load_parade_model(const std::filesystem::path& file,
                                                    const systems::Recipe& recipe, std::string_view clip,
                                                    int coat_size, bool foot_lock, render::Logger& logger);

/// How the parade chooses levels of `model` (with anim::build_levels' chain) walking `clip` on
/// `skeleton`: the chain's errors, at most `error_px` pixels, and the model's bound over the
/// walk with a quarter more for what the rolled shapes and the stride's locomotion move the
/// bones off the sampled clip (longer legs, a lowered neck). Levels chosen and culling on.
[[nodiscard]] systems::LevelOfDetail parade_level_of_detail(const anim::Model& model,
                                                            const anim::Skeleton& skeleton,
                                                            const anim::Clip& clip, float error_px);

}  // namespace herd::scenes
