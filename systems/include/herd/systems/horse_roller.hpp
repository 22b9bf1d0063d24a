#pragma once
// The horses of one run as one thing: the recipe's roll function and the run seed. Horse number
// `serial` of the run is roll(horse_seed(run seed, serial)); the spawn, the recycling, the coats
// made ahead and `herd vary` all ask a HorseRoller for it, so none of them can roll a horse
// another way (another seed, another recipe) than the others.

#include <cstdint>
#include <functional>
#include <utility>

#include "herd/systems/horse_roll.hpp"
#include "herd/systems/random.hpp"
#include "herd/systems/recipe.hpp"

namespace herd::systems {

/// Makes a horse's roll from its seed (e.g. roll_horse with the run's recipe).
using RollFunction = std::function<HorseRoll(std::uint64_t seed)>;

/// A roll function drawing from `recipe` (roll_horse), sharing the recipe between copies.
[[nodiscard]] RollFunction recipe_roller(Recipe recipe);

/// Rolls the horses of a run: a roll function and the run seed. Cheap to copy (copies share the
/// roll function's state).
class HorseRoller {
 public:
  /// A roller that rolls nothing (operator bool is false).
  HorseRoller() = default;
  /// Horses of the run seeded `run_seed`, rolled by `roll`.
  HorseRoller(RollFunction roll, std::uint64_t run_seed) : roll_(std::move(roll)), run_seed_(run_seed) {}

  /// Horse `serial`'s seed: horse_seed(run_seed(), serial).
  [[nodiscard]] std::uint64_t seed(std::uint64_t serial) const { return horse_seed(run_seed_, serial); }
  /// Horse `serial`'s roll (asserts a roll function).
  [[nodiscard]] HorseRoll roll(std::uint64_t serial) const;
  /// The run seed.
  [[nodiscard]] std::uint64_t run_seed() const { return run_seed_; }
  /// Whether there is a roll function.
  explicit operator bool() const { return static_cast<bool>(roll_); }

 private:
  RollFunction roll_;
  std::uint64_t run_seed_ = 0;
};

}  // namespace herd::systems
