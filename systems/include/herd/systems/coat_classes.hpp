#pragma once
// Coat sizes that follow the screen (issue 18 §2): live coats are kept in a few coat arrays by
// size (size classes: the largest first, each half the one before), and each horse's coat is made
// in the class that fits how large it is drawn.
//
// plan_coat_classes() shares a memory budget between the classes: first a layer for every horse
// in the smallest class (so every horse has a coat), then the rest in equal shares to the larger
// ones, smallest first, each taking at most a layer a horse (what a class cannot use goes on to
// the larger ones).
//
// CoatClassJob chooses the classes of one frame, a job over spans like LodJob (no GL, no
// registry). A horse wants the smallest class whose edge is at least texels_per_pixel × the
// pixels its bounding sphere's diameter covers; it moves to a larger class at once and to a
// smaller one only when that one's edge still covers 1/coarsen_band of what it needs, so a horse
// at a threshold keeps its coat instead of having it remade every few frames. A class holds at
// most its capacity: horses are placed largest on screen first, and one that finds its class full
// takes the next smaller class with room, so the farthest step down first. Horses out of view keep
// their class (nobody would see a coat remade for them) and are placed last.

#include <cstdint>
#include <span>
#include <vector>

#include "herd/anim/result.hpp"
#include "herd/render/coat_encoder.hpp"

namespace herd::systems {

/// The coat arrays of a crowd: their edges and how many coats each holds.
struct CoatClassPlan {
  std::vector<int> sizes;       ///< edges in texels, largest first, each half the one before
  std::vector<int> capacities;  ///< coats each class holds (its layers besides its arrays' base layers)
  std::uint64_t bytes = 0;      ///< what the arrays take, their base layers included
};

/// Classes a plan has at most, and the smallest edge it goes down to.
inline constexpr int max_coat_classes = 4;
inline constexpr int min_coat_class_size = 32;

/// The class edges from `largest` (a power of two): it, halved while there are fewer than
/// `classes` (at most max_coat_classes) and the half is at least min_coat_class_size.
[[nodiscard]] std::vector<int> coat_class_sizes(int largest, int classes = max_coat_classes);

/// Layers `coats` coats take in arrays of at most `max_array_layers` layers, a base layer each.
[[nodiscard]] int coat_class_layers(int coats, int max_array_layers);

/// The classes of `horses` coats in `format` within `budget` bytes: coat_class_sizes(largest, classes),
/// capacities as the header says, each class's coats in arrays of at most `max_array_layers`
/// layers (a base layer each, counted in the budget). A class that would hold no coat is left
/// out. An Error for a budget that holds no coat of the smallest class (with its base layer), for
/// no horses, or an edge that is not a power of two.
[[nodiscard]] Result<CoatClassPlan> plan_coat_classes(std::uint64_t budget, int horses, int largest,
                                                      render::CoatFormat format, int max_array_layers = 2048,
                                                      int classes = max_coat_classes);

/// A horse with no class: no coat of its own (the base coat).
inline constexpr std::uint8_t no_coat_class = 0xFF;

/// One frame's choice of coat classes for a set of horses. Owns nothing; allocates nothing.
struct CoatClassJob {
  std::span<const int> sizes;       ///< edges, largest first (CoatClassPlan::sizes)
  std::span<const int> capacities;  ///< per class (CoatClassPlan::capacities)
  /// Coat texels wanted per pixel of the horse's diameter. 4: a coat's atlas holds the whole
  /// horse, and the side in view spans about a quarter of the atlas across, so its texels come
  /// about one to a pixel.
  float texels_per_pixel = 4.0f;
  float coarsen_band = 0.8f;               ///< go smaller only within this fraction, in (0, 1]
  std::span<const float> screen_px;        ///< per horse: its bounding sphere's diameter on screen
  std::span<const std::uint8_t> visible;   ///< per horse: 1 in view, 0 not
  std::span<const std::uint8_t> previous;  ///< per horse: the class of its coat now, or no_coat_class
  std::span<std::uint32_t> order;          ///< scratch, per horse
  std::span<std::uint8_t> classes;  ///< out, per horse: the class its coat belongs in, or no_coat_class

  /// True when the per-horse spans have one length, sizes and capacities one length of 1 to
  /// max_coat_classes, sizes fall, texels_per_pixel > 0 and coarsen_band in (0, 1].
  [[nodiscard]] bool validate() const;
  /// Computes; returns false (writing nothing) when validate() fails.
  bool run() const;
};

}  // namespace herd::systems
