#include "parade_model.hpp"

#include <algorithm>
#include <string_view>
#include <utility>
#include <vector>

#include "coat_memory.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/levels.hpp"
#include "herd/anim/model_queries.hpp"

namespace herd::scenes {

Error ParadeModel::error(const std::string& message) const {
  // Most messages come from parts that do not know the file; name it once, in place of the
  // "model: " of the parts that say only that much.
  if (message.find(name) != std::string::npos) return Error{message};
  constexpr std::string_view prefix = "model: ";
  if (message.starts_with(prefix)) return Error{name + ": " + message.substr(prefix.size())};
  return Error{name + ": " + message};
}

Result<ParadeModel> load_parade_model(const std::filesystem::path& file, const systems::Recipe& recipe,
                                      std::string_view clip, int coat_size, bool foot_lock,
                                      render::Logger& logger) {
  ParadeModel out;
  if (file.empty()) {
    out.model = anim::build_horse();
    out.name = "built-in horse";
  } else {
    out.name = file.string();
    std::vector<std::string> warnings;
    Result<anim::Model> loaded = anim::load_gltf(file, &warnings);
    if (!loaded) return loaded.error();
    out.model = std::move(loaded).value();
    for (const std::string& warning : warnings) logger.log(render::LogLevel::warning, warning);
  }
  const int flat_size = coat_size > 0 ? coat_size : auto_texture_size;
  std::vector<std::string> packing;
  const Status ready = systems::prepare_model_for_recipe(recipe, out.model, flat_size, &packing);
  for (const std::string& warning : packing) logger.log(render::LogLevel::warning, out.name + ": " + warning);
  if (!ready) {
    // The recipe's mask files are named by the recipe; the model's own faults by the model.
    if (!ready.error().message.starts_with("model: ")) return ready.error();
    return out.error(ready.error().message);
  }
  Result<std::size_t> base = anim::base_coat_index(out.model);
  if (!base) return out.error(base.error().message);
  out.base_coat = *base;
  Result<anim::Image> base_coat = anim::base_coat_image(out.model, flat_size);
  if (!base_coat) return out.error(base_coat.error().message);
  if (base_coat->width <= 0 || base_coat->width != base_coat->height)
    return out.error("images: base colour texture " + std::to_string(base_coat->width) + "x" +
                     std::to_string(base_coat->height) + " is not square");
  Result<std::size_t> walk = anim::walk_clip(out.model, !clip.empty() ? clip : std::string_view(recipe.clip));
  if (!walk) return out.error(walk.error().message);
  out.walk = *walk;
  Result<anim::WalkLock> locked = systems::lock_walk_for_recipe(recipe, out.model, out.walk, foot_lock);
  if (!locked) return out.error(locked.error().message);
  out.foot_lock = *locked;
  return out;
}

systems::LevelOfDetail parade_level_of_detail(const anim::Model& model, const anim::Skeleton& skeleton,
                                              const anim::Clip& clip, float error_px) {
  const anim::RootBound bound = anim::clip_bound(model, skeleton, clip);
  return {.level_errors = anim::level_errors(model),
          .bound_centre = bound.centre,
          .bound_radius = std::max(bound.radius, 1e-3f) * 1.25f,
          .error_px = error_px};
}

}  // namespace herd::scenes
