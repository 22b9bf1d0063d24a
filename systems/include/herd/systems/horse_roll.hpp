#pragma once
// One horse's roll of a recipe: the subsystem chosen by weight, every parameter drawn from the
// horse's own seed, and the result as the texture variation and skeleton modifier that the
// render and anim modules apply.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "herd/anim/skeleton_modifier.hpp"
#include "herd/render/variation.hpp"
#include "herd/systems/recipe.hpp"

namespace herd::systems {

/// The horse's shape values (relative: 0 = as modelled, 0.1 = +10 %).
struct ShapeValues {
  float height = 0.0f;
  float weight = 0.0f;
  float tail = 0.0f;
};

/// One rolled parameter, by its JSON pointer in the recipe.
struct RolledValue {
  std::string path;
  double value = 0.0;  ///< flags: 1 enabled, 0 disabled
};

/// Everything rolled for one horse.
struct HorseRoll {
  std::uint64_t seed = 0;           ///< the horse's seed
  std::size_t subsystem_index = 0;  ///< index into Recipe::subsystems
  std::string subsystem;            ///< its name ("bay", ...)
  /// The shared parameters (shape, shared skeleton modifiers) and the chosen subsystem's, in
  /// document order.
  std::vector<RolledValue> values;
  /// The subsystem's texture modifiers in order; disabled ones stay, with enabled = false.
  render::TextureVariation texture;
  /// The enabled skeleton modifiers' operations (shared ones first), one per bone listed.
  anim::SkeletonModifier skeleton;
  ShapeValues shape;

  /// The rolled value at `path`, if this roll has one.
  [[nodiscard]] std::optional<double> value(std::string_view path) const;
};

/// The subsystem a horse seeded `seed` gets: the first whose cumulative weight exceeds
/// u · (sum of weights), u uniform from the stream "/subsystems".
[[nodiscard]] std::size_t choose_subsystem(const Recipe& recipe, std::uint64_t seed);

/// Rolls the horse seeded `seed` (see horse_seed()). Same recipe and seed, same roll, bit for bit.
[[nodiscard]] HorseRoll roll_horse(const Recipe& recipe, std::uint64_t seed);

/// What a tool may hold fixed in a roll instead of drawing it (herd studio: a subsystem picked by
/// hand, shape values set by sliders).
struct RollOverrides {
  std::optional<std::size_t> subsystem = std::nullopt;  ///< an index into Recipe::subsystems (checked by the caller)
  std::optional<ShapeValues> shape = std::nullopt;      ///< the shape the skeleton modifiers take as their inputs
};

/// roll_horse with what `overrides` names held fixed; every other value is drawn as roll_horse
/// draws it. The shape's values in HorseRoll::values are the overriding ones.
[[nodiscard]] HorseRoll roll_horse(const Recipe& recipe, std::uint64_t seed, const RollOverrides& overrides);

/// The roll as a JSON object for reports: {"seed", "subsystem", "shape": {"height", "weight",
/// "tail"}, "enabled_texture_modifiers", "bone_operations", "values": {JSON pointer: value}}.
[[nodiscard]] std::string roll_report_json(const HorseRoll& roll, int indent = -1);

}  // namespace herd::systems
