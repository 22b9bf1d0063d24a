#pragma once
// The coats' memory: which coat arrays a parade keeps within its texture budget (size classes,
// systems/coat_classes.hpp, each class in arrays of at most coat_array_layers layers), and the
// size new coats are made at.

#include <cstdint>
#include <string>
#include <vector>

#include "herd/anim/result.hpp"
#include "herd/render/coat_encoder.hpp"
#include "herd/render/crowd_renderer.hpp"
#include "herd/systems/coat_classes.hpp"

namespace herd::scenes {

/// "N MiB", for messages.
[[nodiscard]] std::string describe_bytes(std::uint64_t bytes);

/// Coat edges the automatic choice starts from and stops at.
inline constexpr int auto_texture_size = 1024;
inline constexpr int min_auto_texture_size = 64;

/// Layers of one coat array at most: GL 4.5's least GL_MAX_ARRAY_TEXTURE_LAYERS, so every driver
/// has them (and the plan is made before there is a context to ask).
inline constexpr int coat_array_layers = 2048;

/// The largest coat edge: `requested` when non-zero, else auto_texture_size halved while above the
/// base coat's `base_width` (not below min_auto_texture_size).
[[nodiscard]] int largest_coat_size(int requested, int base_width);

/// A parade's coat arrays.
struct ParadeCoats {
  systems::CoatClassPlan plan;                ///< its classes
  int first_slots = 0;                        ///< layers of the first array besides its base layer
  std::vector<render::CoatArrayConfig> more;  ///< the other arrays, class by class
  /// The edge new coats are made at: the largest class that holds every horse, else the smallest.
  int initial_size = 0;
};

/// The arrays for `horses` coats of at most `largest`² in `format` within `budget` bytes, in at
/// most `classes` size classes (1: every coat `largest`²) (systems::plan_coat_classes, whose
/// Error it returns for a budget that holds no coat).
[[nodiscard]] Result<ParadeCoats> plan_parade_coats(int largest, int horses, std::uint64_t budget,
                                                    render::CoatFormat format,
                                                    int classes = systems::max_coat_classes);

/// The budget that gives every one of `classes` classes from `largest` a layer for each of `horses`.
[[nodiscard]] std::uint64_t every_class_budget(int largest, int horses, render::CoatFormat format,
                                               int classes = systems::max_coat_classes);

}  // namespace herd::scenes
