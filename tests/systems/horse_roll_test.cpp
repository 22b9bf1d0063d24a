#include "herd/systems/horse_roll.hpp"

#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "herd/anim/horse.hpp"
#include "herd/anim/skeleton.hpp"
#include "herd/render/noise.hpp"
#include "herd/systems/random.hpp"

namespace herd::systems {
namespace {

const Recipe& parade() {
  static const Recipe recipe = [] {
    auto r = builtin_recipe();
    EXPECT_TRUE(r) << r.error().message;
    return std::move(r).value();
  }();
  return recipe;
}

bool same_procedural(const render::ProceduralTexture& a, const render::ProceduralTexture& b) {
  return a.frequency == b.frequency && a.displacement == b.displacement && a.threshold == b.threshold &&
         a.sharpness == b.sharpness && a.distortion == b.distortion && a.bounds_min == b.bounds_min &&
         a.bounds_max == b.bounds_max && a.bounds_falloff == b.bounds_falloff;
}

bool same_texture(const render::TextureVariation& a, const render::TextureVariation& b) {
  if (a.modifiers.size() != b.modifiers.size()) return false;
  for (std::size_t i = 0; i < a.modifiers.size(); ++i) {
    const render::TextureModifier& x = a.modifiers[i];
    const render::TextureModifier& y = b.modifiers[i];
    if (x.enabled != y.enabled || x.lightness != y.lightness || x.saturation != y.saturation ||
        x.image_masks != y.image_masks || x.procedural.size() != y.procedural.size()) {
      return false;
    }
    for (std::size_t p = 0; p < x.procedural.size(); ++p) {
      if (!same_procedural(x.procedural[p], y.procedural[p])) return false;
    }
  }
  return true;
}

bool same_skeleton(const anim::SkeletonModifier& a, const anim::SkeletonModifier& b) {
  const auto x = a.operations();
  const auto y = b.operations();
  if (x.size() != y.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i].op != y[i].op || x[i].bone != y[i].bone || x[i].value != y[i].value ||
        x[i].rotation != y[i].rotation || x[i].scale_children != y[i].scale_children) {
      return false;
    }
  }
  return true;
}

TEST(HorseRoll, SameSeedSameHorseBitForBit) {
  for (std::uint64_t serial = 0; serial < 20; ++serial) {
    const std::uint64_t seed = horse_seed(11, serial);
    const HorseRoll a = roll_horse(parade(), seed);
    const HorseRoll b = roll_horse(parade(), seed);
    EXPECT_EQ(a.seed, seed);
    EXPECT_EQ(a.subsystem, b.subsystem);
    EXPECT_EQ(a.subsystem_index, b.subsystem_index);
    ASSERT_EQ(a.values.size(), b.values.size());
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      EXPECT_EQ(a.values[i].path, b.values[i].path);
      EXPECT_EQ(a.values[i].value, b.values[i].value);  // exact, not near
    }
    EXPECT_TRUE(same_texture(a.texture, b.texture));
    EXPECT_TRUE(same_skeleton(a.skeleton, b.skeleton));
    EXPECT_EQ(a.shape.height, b.shape.height);
  }
}

TEST(HorseRoll, TheBuiltInRecipesHorsesArePinned) {
  // The determinism contract (README, "Determinism"): horses 0-2 of run seed 1 from the built-in
  // recipe, worked out by tests/systems/determinism_golden.py from the documented formulas, not
  // by this code. A change to any of them changes every horse of every saved seed.
  struct Golden {
    std::uint64_t serial;
    const char* subsystem;
    double height, weight, tail;
    const char* lightness_path;
    double lightness;
  };
  const Golden golden[] = {
      {0, "dun", -0.005926481868028525, 0.0094125429364549, -0.09640821223929841,
       "/subsystems/3/texture_modifiers/0/lightness", 0.6134430880176853},
      {1, "white", -0.005546645520366245, 0.037921918270248156, 0.08315713332342989,
       "/subsystems/1/texture_modifiers/0/lightness", 0.9791274000921868},
      {2, "white", -0.0019080587323317421, 0.012276040258827786, 0.0822871941842796,
       "/subsystems/1/texture_modifiers/0/lightness", 0.934104030042142},
  };
  for (const Golden& g : golden) {
    const HorseRoll roll = roll_horse(parade(), horse_seed(1, g.serial));
    EXPECT_EQ(roll.subsystem, g.subsystem) << g.serial;
    // Exact: the contract is bit for bit.
    EXPECT_EQ(roll.value("/shape/height").value(), g.height) << g.serial;
    EXPECT_EQ(roll.value("/shape/weight").value(), g.weight) << g.serial;
    EXPECT_EQ(roll.value("/shape/tail").value(), g.tail) << g.serial;
    EXPECT_EQ(roll.value(g.lightness_path).value(), g.lightness) << g.serial;
  }
}

TEST(HorseRoll, DifferentSeedsGiveDifferentCoats) {
  std::vector<HorseRoll> rolls;
  for (std::uint64_t serial = 0; serial < 30; ++serial)
    rolls.push_back(roll_horse(parade(), horse_seed(3, serial)));
  for (std::size_t i = 0; i < rolls.size(); ++i) {
    for (std::size_t j = i + 1; j < rolls.size(); ++j) {
      EXPECT_FALSE(same_texture(rolls[i].texture, rolls[j].texture)) << i << " and " << j;
    }
  }
  // Neighbouring run seeds give different herds.
  EXPECT_FALSE(same_texture(roll_horse(parade(), horse_seed(3, 0)).texture,
                            roll_horse(parade(), horse_seed(4, 0)).texture));
}

TEST(HorseRoll, SubsystemWeightsAreRespected) {
  const Recipe& r = parade();
  double total = 0.0;
  for (const Subsystem& s : r.subsystems) total += s.weight;
  std::vector<int> counts(r.subsystems.size(), 0);
  const int n = 20000;
  for (int i = 0; i < n; ++i) ++counts[choose_subsystem(r, horse_seed(5, static_cast<std::uint64_t>(i)))];
  for (std::size_t s = 0; s < counts.size(); ++s) {
    EXPECT_NEAR(counts[s] / static_cast<double>(n), r.subsystems[s].weight / total, 0.012)
        << r.subsystems[s].name;
  }
}

TEST(HorseRoll, TextureFollowsTheChosenSubsystem) {
  const Recipe& r = parade();
  int whites = 0;
  for (std::uint64_t serial = 0; serial < 200; ++serial) {
    const HorseRoll roll = roll_horse(r, horse_seed(6, serial));
    const Subsystem& sub = r.subsystems[roll.subsystem_index];
    EXPECT_EQ(roll.subsystem, sub.name);
    std::size_t expected = 0;
    for (const TextureModifierSpec& m : sub.texture_modifiers) expected += static_cast<std::size_t>(m.repeat);
    ASSERT_EQ(roll.texture.modifiers.size(), expected);  // disabled ones kept, repeats expanded
    // Reported values: the shared ones and the chosen subsystem's only.
    for (const RolledValue& v : roll.values) {
      const bool shared = v.path.starts_with("/shape/") || v.path.starts_with("/skeleton_modifiers/");
      EXPECT_TRUE(shared || v.path.starts_with(sub.path + "/")) << v.path;
    }
    if (roll.subsystem == "white") {
      ++whites;
      const render::TextureModifier& body = roll.texture.modifiers[0];
      EXPECT_TRUE(body.enabled);
      EXPECT_GE(body.lightness, 0.9f);
      EXPECT_LE(body.saturation, -0.45f);
      EXPECT_EQ(body.image_masks, std::vector<std::string>{"coat"});
    }
    for (const render::TextureModifier& m : roll.texture.modifiers) {
      EXPECT_GE(m.lightness, -1.0f);
      EXPECT_LE(m.lightness, 1.0f);
      EXPECT_GE(m.saturation, -1.0f);
      EXPECT_LE(m.saturation, 1.0f);
    }
  }
  EXPECT_GT(whites, 0);
}

TEST(HorseRoll, WeightFollowsHeightInTheParade) {
  double sxy = 0.0;
  double sxx = 0.0;
  double syy = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const HorseRoll roll = roll_horse(parade(), horse_seed(8, static_cast<std::uint64_t>(i)));
    EXPECT_LE(std::abs(roll.shape.height), 0.1f);
    EXPECT_LE(std::abs(roll.shape.weight), 0.2f);
    EXPECT_LE(std::abs(roll.shape.tail), 0.2f);
    sxy += roll.shape.height * roll.shape.weight;
    sxx += roll.shape.height * roll.shape.height;
    syy += roll.shape.weight * roll.shape.weight;
  }
  const double correlation = sxy / std::sqrt(sxx * syy);
  EXPECT_GT(correlation, 0.5);   // taller horses are heavier
  EXPECT_LT(correlation, 0.95);  // but not exactly: the weight has its own noise
}

TEST(HorseRoll, SkeletonModifiersApplyToTheHorse) {
  auto skeleton = anim::build_skeleton(anim::build_horse_skeleton());
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  const int humerus = skeleton->find_joint("humerus_fl");
  const int belly = skeleton->find_joint("belly");
  const int tail = skeleton->find_joint("tail_3");
  for (std::uint64_t serial = 0; serial < 50; ++serial) {
    const HorseRoll roll = roll_horse(parade(), horse_seed(9, serial));
    auto pose = roll.skeleton.apply(*skeleton);
    ASSERT_TRUE(pose) << pose.error().message;
    const auto h = static_cast<std::size_t>(humerus);
    // Height scales the leg along y by 1 + height; weight thickens it (x, z) by 1 + 0.5 weight.
    EXPECT_NEAR((*pose)[h].scale.y, 1.0f + roll.shape.height, 1e-6f);
    EXPECT_NEAR((*pose)[h].scale.x, 1.0f + 0.5f * roll.shape.weight, 1e-6f);
    EXPECT_NEAR((*pose)[static_cast<std::size_t>(belly)].scale.x, 1.0f + roll.shape.weight, 1e-6f);
    EXPECT_NEAR((*pose)[static_cast<std::size_t>(tail)].scale.y, 1.0f + roll.shape.tail, 1e-6f);
  }
}

// The recipe's "solid" masks (frequency 0, a displacement where the noise is near its maximum)
// must cover their whole box, or the markings would come out patchy.
TEST(HorseRoll, SolidMasksOfTheParadeAreSolidInsideTheirBounds) {
  int checked = 0;
  for (std::uint64_t serial = 0; serial < 40; ++serial) {
    const HorseRoll roll = roll_horse(parade(), horse_seed(10, serial));
    for (const render::TextureModifier& m : roll.texture.modifiers) {
      for (const render::ProceduralTexture& t : m.procedural) {
        if (t.frequency != glm::vec3(0.0f)) continue;
        const glm::vec3 lo = glm::max(t.bounds_min, glm::vec3(-3.0f));
        const glm::vec3 hi = glm::min(t.bounds_max, glm::vec3(3.0f));
        if (glm::any(glm::lessThanEqual(hi - lo, glm::vec3(2.0f * t.bounds_falloff + 0.01f)))) continue;
        EXPECT_EQ(render::procedural_value(t, 0.5f * (lo + hi)), 1.0f);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(HorseRoll, PointsStartWhereTheSockEnds) {
  const Recipe& r = parade();
  int socks = 0;
  int bare = 0;
  for (std::uint64_t serial = 0; serial < 300; ++serial) {
    const HorseRoll roll = roll_horse(r, horse_seed(12, serial));
    if (roll.subsystem != "bay") continue;
    const std::string base = r.subsystems[roll.subsystem_index].path + "/texture_modifiers/";
    // Modifier 3 is the points (four legs), 4..7 the socks of fl, fr, hl, hr.
    for (int leg = 0; leg < 4; ++leg) {
      const std::string sock = base + std::to_string(4 + leg);
      const double enabled = roll.value(sock + "/enabled").value();
      const double top = roll.value(sock + "/procedural/0/bounds/max/1").value();
      const double points_from =
          roll.value(base + "3/procedural/" + std::to_string(leg) + "/bounds/min/1").value();
      EXPECT_EQ(points_from, top);
      if (enabled == 1.0) {
        EXPECT_GE(top, 0.1);
        EXPECT_LE(top, 0.5);
        ++socks;
      } else {
        EXPECT_EQ(top, 0.0);
        ++bare;
      }
    }
  }
  EXPECT_GT(socks, 10);
  EXPECT_GT(bare, socks);
}

TEST(HorseRoll, MasksWithEmptyBoundsAreDropped) {
  // A sock taller than the dark points of its leg leaves that leg's points mask empty (its min y
  // is the sock's top, above the points' max y). The roll drops such masks, so every variation
  // the parade hands the variator has bounds it accepts.
  const Recipe& r = parade();
  int dropped = 0;
  for (std::uint64_t serial = 0; serial < 3000; ++serial) {
    const HorseRoll roll = roll_horse(r, horse_seed(5, serial));
    for (const render::TextureModifier& m : roll.texture.modifiers) {
      for (const render::ProceduralTexture& t : m.procedural) {
        for (int axis = 0; axis < 3; ++axis) ASSERT_LE(t.bounds_min[axis], t.bounds_max[axis]) << serial;
      }
    }
    if (roll.subsystem != "bay") continue;
    // The bay's modifier 3 (the points, four legs) comes third after body, patches, mane.
    if (roll.texture.modifiers[3].procedural.size() < 4) ++dropped;
  }
  EXPECT_GT(dropped, 0);
}

TEST(HorseRoll, DisabledSkeletonModifiersAddNoOperations) {
  Result<Recipe> r = parse_recipe(R"({
    "skeleton_modifiers": [
      {"name": "on", "input": "tail", "operations": [{"op": "scale", "bones": ["tail_1", "tail_2"], "gain": [0, 0, 1]}]},
      {"name": "off", "input": "tail", "enabled": false,
       "operations": [{"op": "rotate", "bones": ["head"], "gain": [10, 0, 0]}]},
      {"name": "move", "input": "height",
       "operations": [{"op": "translate", "bones": ["root"], "base": [0, 0, -0.45], "gain": [0, 2, 0]},
                      {"op": "rotate", "bones": ["neck_1"], "base": [90, 0, 0]}]}
    ],
    "shape": {"tail": 0.25, "height": 0.1},
    "subsystems": [{"name": "only"}]
  })",
                                  "t.json");
  ASSERT_TRUE(r) << r.error().message;
  const HorseRoll roll = roll_horse(*r, 1);
  const auto ops = roll.skeleton.operations();
  ASSERT_EQ(ops.size(), 4u);
  EXPECT_EQ(ops[0].bone, "tail_1");
  EXPECT_EQ(ops[1].bone, "tail_2");
  EXPECT_EQ(ops[1].value, glm::vec3(1.0f, 1.0f, 1.25f));
  EXPECT_EQ(ops[2].op, anim::BoneOp::translate);
  EXPECT_NEAR(ops[2].value.y, 0.2f, 1e-7f);
  EXPECT_EQ(ops[3].op, anim::BoneOp::rotate);
  EXPECT_NEAR(std::abs(ops[3].rotation.w), std::sqrt(0.5f), 1e-6f);  // 90° about x
  EXPECT_NEAR(std::abs(ops[3].rotation.x), std::sqrt(0.5f), 1e-6f);
  EXPECT_TRUE(roll.texture.modifiers.empty());
}

TEST(HorseRoll, ReportJsonCarriesEveryRolledValue) {
  const HorseRoll roll = roll_horse(parade(), horse_seed(13, 0));
  const nlohmann::json report = nlohmann::json::parse(roll_report_json(roll));
  EXPECT_EQ(report["seed"].get<std::uint64_t>(), roll.seed);
  EXPECT_EQ(report["subsystem"], roll.subsystem);
  EXPECT_EQ(report["shape"]["height"].get<float>(), roll.shape.height);
  EXPECT_EQ(report["bone_operations"].get<std::size_t>(), roll.skeleton.operations().size());
  ASSERT_EQ(report["values"].size(), roll.values.size());
  for (const RolledValue& v : roll.values)
    EXPECT_EQ(report["values"][v.path].get<double>(), v.value) << v.path;
}

// RollOverrides hold what a tool sets by hand; everything else is drawn as roll_horse draws it.
TEST(HorseRoll, OverridesHoldTheSubsystemAndTheShapeAndDrawTheRest) {
  const Recipe& recipe = parade();
  const std::uint64_t seed = horse_seed(5, 3);
  const HorseRoll drawn = roll_horse(recipe, seed);
  EXPECT_EQ(roll_report_json(roll_horse(recipe, seed, {})), roll_report_json(drawn)) << "no override, no change";

  const std::size_t other = (drawn.subsystem_index + 1) % recipe.subsystems.size();
  const HorseRoll picked = roll_horse(recipe, seed, {.subsystem = other});
  EXPECT_EQ(picked.subsystem_index, other);
  EXPECT_EQ(picked.subsystem, recipe.subsystems[other].name);
  EXPECT_EQ(picked.shape.height, drawn.shape.height) << "the shape does not depend on the subsystem";

  const ShapeValues tall{0.1f, -0.05f, 0.2f};
  const HorseRoll shaped = roll_horse(recipe, seed, {.shape = tall});
  EXPECT_EQ(shaped.shape.height, tall.height);
  EXPECT_EQ(shaped.shape.weight, tall.weight);
  EXPECT_EQ(shaped.shape.tail, tall.tail);
  EXPECT_EQ(*shaped.value("/shape/height"), static_cast<double>(tall.height)) << "the report gives the held value";
  EXPECT_TRUE(same_texture(shaped.texture, drawn.texture)) << "the coat is drawn as before";
  // The skeleton takes the held shape: the same operations as a horse drawn with it would get.
  ASSERT_EQ(shaped.skeleton.operations().size(), drawn.skeleton.operations().size());
  bool changed = false;
  for (std::size_t i = 0; i < shaped.skeleton.operations().size(); ++i)
    changed = changed || shaped.skeleton.operations()[i].value != drawn.skeleton.operations()[i].value;
  EXPECT_TRUE(changed);
}

TEST(Parameter, DomainsAreCheckedInTheRecipesWords) {
  EXPECT_TRUE(check_in_domain(0.5, field_domains::lightness).has_value());
  EXPECT_TRUE(check_in_domain(-1.0, field_domains::lightness).has_value()) << "the ends are inside";
  const Status outside = check_in_domain(1.5, field_domains::lightness);
  ASSERT_FALSE(outside.has_value());
  EXPECT_EQ(outside.error().message, "1.5 is outside [-1, 1]");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_range(field_domains::shape), "[-0.5, 0.5]");
}

}  // namespace
}  // namespace herd::systems
