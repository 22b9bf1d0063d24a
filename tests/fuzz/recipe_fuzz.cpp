// Fuzz target: a variation recipe from bytes, parsed and checked (systems::parse_recipe), checked
// against the built-in horse's joints and masks (validate_recipe), then rolled for a few seeds
// (roll_horse) and reported. Errors must be one line naming the recipe.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "herd/anim/horse.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/recipe.hpp"

namespace {

void expect_one_line(const std::string& message) {
  if (message.rfind("fuzz.json", 0) != 0 || message.find('\n') != std::string::npos) std::abort();
}

std::vector<std::string> horse_joints() {
  std::vector<std::string> names;
  for (const auto& joint : herd::anim::build_horse_skeleton().joints) names.push_back(joint.name);
  return names;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::string> joints = horse_joints();
  static const std::vector<std::string> masks = {"coat", "mane_tail", "forehead"};
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto recipe = herd::systems::parse_recipe(text, "fuzz.json");
  if (!recipe) {
    expect_one_line(recipe.error().message);
    return 0;
  }
  if (auto valid = herd::systems::validate_recipe(*recipe, joints, masks); !valid) {
    expect_one_line(valid.error().message);
    return 0;
  }
  for (std::uint64_t seed : {std::uint64_t{0}, std::uint64_t{7}, ~std::uint64_t{0}}) {
    const herd::systems::HorseRoll roll = herd::systems::roll_horse(*recipe, seed);
    (void)herd::systems::roll_report_json(roll);
  }
  return 0;
}
