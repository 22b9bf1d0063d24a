#include "herd/systems/horse_roller.hpp"

#include <cassert>
#include <memory>
#include <utility>

namespace herd::systems {

RollFunction recipe_roller(Recipe recipe) {
  auto shared = std::make_shared<const Recipe>(std::move(recipe));
  return [shared](std::uint64_t seed) { return roll_horse(*shared, seed); };
}

HorseRoll HorseRoller::roll(std::uint64_t serial) const {
  assert(roll_ && "HorseRoller::roll: no roll function");
  return roll_(seed(serial));
}

}  // namespace herd::systems
