// herd studio's state and scripts, without a window: what every widget and script line calls.
#include "studio_state.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "herd/systems/horse_roll.hpp"
#include "herd/systems/recipe.hpp"
#include "studio_script.hpp"

namespace herd::scenes {
namespace {

constexpr int walk_frames = 130;

StudioState builtin() {
  Result<StudioState> state = StudioState::builtin(walk_frames);
  EXPECT_TRUE(state.has_value()) << state.error().message;
  return std::move(state).value();
}

std::string error_of(const Status& status) { return status ? std::string("ok") : status.error().message; }

std::filesystem::path scratch_folder(const std::string& name) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("herd_studio_state_" + name);
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

TEST(StudioState, StartsOnTheRecipesFirstHorseAsTheParadeRollsIt) {
  const StudioState state = builtin();
  const Result<systems::Recipe> recipe = systems::builtin_recipe();
  ASSERT_TRUE(recipe.has_value());
  const systems::HorseRoll parade = systems::roll_horse(*recipe, systems::horse_seed(1, 0));
  EXPECT_EQ(systems::roll_report_json(state.roll()), systems::roll_report_json(parade));
  EXPECT_EQ(state.shape().height, parade.shape.height);
  // The coat is the roll's with nothing of the demos on it.
  EXPECT_EQ(state.coat().modifiers.size(), parade.texture.modifiers.size());
  EXPECT_FALSE(state.texture_modifier().has_value());
  EXPECT_EQ(state.panel(), StudioPanel::filter);
}

TEST(StudioState, TheFilterAddsOneModifierOverTheWholeCoatAndClearTakesItOff) {
  StudioState state = builtin();
  const render::TextureVariation before = state.coat();
  const std::uint64_t revision = state.coat_revision();
  ASSERT_EQ(error_of(state.set("filter.lightness", "0.6")), "ok");
  EXPECT_GT(state.coat_revision(), revision) << "a coat to make";
  const render::TextureVariation lit = state.coat();
  ASSERT_EQ(lit.modifiers.size(), before.modifiers.size() + 1);
  EXPECT_FLOAT_EQ(lit.modifiers.back().lightness, 0.6f);
  EXPECT_TRUE(lit.modifiers.back().procedural.empty() && lit.modifiers.back().image_masks.empty())
      << "over the whole coat";
  ASSERT_EQ(error_of(state.press("clear")), "ok");
  EXPECT_EQ(state.coat().modifiers.size(), before.modifiers.size()) << "a filter of zeros is left out";
  EXPECT_EQ(*state.value("filter.lightness"), 0.0);
}

TEST(StudioState, TheTextureTurnsOnWhenTouchedAndTakesEveryParameter) {
  StudioState state = builtin();
  ASSERT_EQ(error_of(state.set("texture.frequency", 2.0)), "ok");
  ASSERT_EQ(error_of(state.set("texture.frequency.y", 5.0)), "ok");
  ASSERT_EQ(error_of(state.set("texture.displacement.z", 12.0)), "ok");
  ASSERT_EQ(error_of(state.set("texture.bounds_min.y", 0.8)), "ok");
  ASSERT_EQ(error_of(state.set("texture.falloff", 0.2)), "ok");
  ASSERT_EQ(error_of(state.set("texture.lightness", -0.4)), "ok");
  EXPECT_EQ(state.panel(), StudioPanel::texture);
  const std::optional<render::TextureModifier> spots = state.texture_modifier();
  ASSERT_TRUE(spots.has_value());
  ASSERT_EQ(spots->procedural.size(), 1u);
  const render::ProceduralTexture& t = spots->procedural[0];
  EXPECT_EQ(t.frequency, glm::vec3(2.0f, 5.0f, 2.0f));
  EXPECT_EQ(t.displacement.z, 12.0f);
  EXPECT_EQ(t.bounds_min.y, 0.8f);
  EXPECT_EQ(t.bounds_falloff, 0.2f);
  EXPECT_EQ(spots->lightness, -0.4f);
  EXPECT_EQ(state.coat().modifiers.size(), state.roll().texture.modifiers.size() + 1);
  const std::uint64_t texture = state.texture_revision();
  ASSERT_EQ(error_of(state.set("filter.lightness", 0.3)), "ok");
  EXPECT_EQ(state.texture_revision(), texture) << "the filter leaves the texture's mask as it is";
  ASSERT_EQ(error_of(state.press("texture.clear")), "ok");
  EXPECT_GT(state.texture_revision(), texture);
  EXPECT_FALSE(state.texture_modifier().has_value());
}

TEST(StudioState, EveryControlHasAValueItTakesBack) {
  StudioState state = builtin();
  const std::vector<std::string> paths = StudioState::control_paths();
  EXPECT_EQ(paths.size(), 35u);
  for (const std::string& path : paths) {
    const std::optional<double> value = state.value(path);
    ASSERT_TRUE(value.has_value()) << path;
    EXPECT_EQ(error_of(state.set(path, *value)), "ok") << path;
    EXPECT_EQ(state.value(path), value) << path;
  }
}

TEST(StudioState, ValuesOutsideTheirFieldsDomainAreRefusedInTheRecipesWords) {
  StudioState state = builtin();
  EXPECT_EQ(error_of(state.set("filter.lightness", "1.5")), "filter.lightness: 1.5 is outside [-1, 1]");
  EXPECT_EQ(error_of(state.set("shape.height", "0.6")), "shape.height: 0.6 is outside [-0.5, 0.5]");
  EXPECT_EQ(error_of(state.set("texture.frequency.x", "-1")), "texture.frequency.x: -1 is outside [0, 1000]");
  EXPECT_EQ(error_of(state.set("filter.lightness", "bright")), "filter.lightness: 'bright' is not a number");
  EXPECT_EQ(error_of(state.set("view.frame", "130")), "view.frame: 130 is outside [0, 129]");
  EXPECT_EQ(error_of(state.set("recipe.horse", "1.5")), "recipe.horse: 1.5 is not a whole number");
  EXPECT_NE(error_of(state.set("filter.lightnes", "0.1")).find("filter.lightnes: no such control"),
            std::string::npos);
  EXPECT_NE(error_of(state.press("jump")).find("jump: no such button"), std::string::npos);
  EXPECT_NE(error_of(state.toggle("lights")).find("lights: no such switch"), std::string::npos);
  EXPECT_NE(error_of(state.show("tail")).find("unknown panel 'tail'"), std::string::npos);
  EXPECT_EQ(*state.value("filter.lightness"), 0.0) << "a refused value changes nothing";
}

TEST(StudioState, ShapeValuesDriveTheRecipesSkeletonModifiers) {
  StudioState state = builtin();
  const std::uint64_t coat = state.coat_revision();
  const std::uint64_t shape = state.shape_revision();
  ASSERT_EQ(error_of(state.set("shape.height", 0.1)), "ok");
  EXPECT_GT(state.shape_revision(), shape);
  EXPECT_EQ(state.coat_revision(), coat) << "a shape slider leaves the coat as it is";
  const anim::SkeletonModifier tall = state.skeleton();
  ASSERT_EQ(error_of(state.set("shape.height", -0.1)), "ok");
  const anim::SkeletonModifier short_one = state.skeleton();
  ASSERT_FALSE(tall.operations().empty());
  // The height modifier scales the upper legs along y by 1 + height.
  EXPECT_FLOAT_EQ(tall.operations()[0].value.y, 1.1f);
  EXPECT_FLOAT_EQ(short_one.operations()[0].value.y, 0.9f);
  ASSERT_EQ(error_of(state.press("shape.clear")), "ok");
  EXPECT_EQ(state.shape().height, 0.0f);
  EXPECT_FLOAT_EQ(state.skeleton().operations()[0].value.y, 1.0f);
  // Randomize draws the recipe's own shape rules, the same way twice from the same state.
  StudioState again = state;
  ASSERT_EQ(error_of(state.press("shape.randomize")), "ok");
  ASSERT_EQ(error_of(again.press("shape.randomize")), "ok");
  EXPECT_EQ(state.shape().height, again.shape().height);
  EXPECT_NE(state.shape().height, 0.0f);
  EXPECT_LE(std::abs(state.shape().height), 0.1f) << "within the parade recipe's clamp";
}

TEST(StudioState, HorsesSeedsAndSubsystemsRollAsTheParadeRollsThem) {
  StudioState state = builtin();
  const Result<systems::Recipe> recipe = systems::builtin_recipe();
  ASSERT_TRUE(recipe.has_value());
  ASSERT_EQ(error_of(state.press("next_horse")), "ok");
  ASSERT_EQ(error_of(state.press("next_horse")), "ok");
  EXPECT_EQ(systems::roll_report_json(state.roll()),
            systems::roll_report_json(systems::roll_horse(*recipe, systems::horse_seed(1, 2))));
  ASSERT_EQ(error_of(state.set("recipe.seed", "7")), "ok");
  EXPECT_EQ(state.roll().seed, systems::horse_seed(7, 2));
  ASSERT_EQ(error_of(state.set("recipe.subsystem", "grey")), "ok");
  EXPECT_EQ(state.roll().subsystem, "grey");
  EXPECT_EQ(error_of(state.set("recipe.subsystem", "piebald")).substr(0, 20), "recipe.subsystem: 'p");
  ASSERT_EQ(error_of(state.set("recipe.subsystem", "auto")), "ok");
  EXPECT_EQ(state.roll().subsystem_index, systems::choose_subsystem(*recipe, systems::horse_seed(7, 2)));
  StudioState first = builtin();
  EXPECT_EQ(error_of(first.press("previous_horse")), "previous_horse: already at horse 0");
}

TEST(StudioState, AnEditedValueIsHeldInTheRecipeWhichSavesAndReloadsToTheSameRoll) {
  StudioState state = builtin();
  ASSERT_EQ(error_of(state.set("recipe.subsystem", "bay")), "ok");
  const std::string pointer = "/subsystems/0/texture_modifiers/0/lightness";
  ASSERT_TRUE(state.value(pointer).has_value());
  ASSERT_EQ(error_of(state.set(pointer, "-0.3")), "ok");
  EXPECT_EQ(*state.value(pointer), -0.3);
  EXPECT_EQ(*state.roll().value(pointer), -0.3);
  // A flag is written as a flag.
  ASSERT_EQ(error_of(state.set("/subsystems/0/texture_modifiers/1/enabled", 1.0)), "ok");
  EXPECT_EQ(*state.value("/subsystems/0/texture_modifiers/1/enabled"), 1.0);
  EXPECT_EQ(error_of(state.set("/subsystems/0/texture_modifiers/1/enabled", 0.5)),
            "/subsystems/0/texture_modifiers/1/enabled: 0.5 is not a flag (0 or 1)");
  // The recipe's own checks, and its own message.
  EXPECT_EQ(error_of(state.set("/shape/height", 0.9)),
            "parade.json: /shape/height: 0.9 is outside [-0.5, 0.5]");
  EXPECT_NE(error_of(state.set("/subsystems/9/lightness", 0.1)).find("not a value of this horse's roll"),
            std::string::npos);

  const std::filesystem::path folder = scratch_folder("save");
  const std::filesystem::path file = folder / "edited.json";
  std::ofstream(file) << state.recipe_json(folder);
  Result<StudioState> reloaded = StudioState::load(file, walk_frames);
  ASSERT_TRUE(reloaded.has_value()) << reloaded.error().message;
  ASSERT_EQ(error_of(reloaded->set("recipe.subsystem", "bay")), "ok");
  EXPECT_EQ(systems::roll_report_json(reloaded->roll()), systems::roll_report_json(state.roll()));
  EXPECT_EQ(reloaded->recipe_json(folder), state.recipe_json(folder)) << "saved again, the same file";
  // load_recipe reads it into a running state the same way.
  StudioState other = builtin();
  ASSERT_EQ(error_of(other.load_recipe(file)), "ok");
  ASSERT_EQ(error_of(other.set("recipe.subsystem", "bay")), "ok");
  EXPECT_EQ(systems::roll_report_json(other.roll()), systems::roll_report_json(state.roll()));
  EXPECT_NE(error_of(other.load_recipe(folder / "missing.json")).find("missing.json"), std::string::npos);
  std::filesystem::remove_all(folder);
}

TEST(StudioState, ARecipeTheModelCannotTakeIsRefusedByTheCheck) {
  StudioState state = builtin();
  state.check_recipes_with([](const systems::Recipe&) -> Status { return Error{"model has no such bone"}; });
  EXPECT_EQ(error_of(state.set("/shape/height", 0.05)), "model has no such bone");
  EXPECT_NE(*state.value("/shape/height"), 0.05) << "the refused edit is not kept";
}

TEST(StudioState, TheWalkAndTheTurntableAdvanceAsTheirSwitchesSay) {
  StudioState state = builtin();
  state.advance(0.5, 100.0);
  EXPECT_FLOAT_EQ(state.view().frame, 50.0f);
  state.advance(1.0, 100.0);
  EXPECT_FLOAT_EQ(state.view().frame, 20.0f) << "the cycle wraps";
  ASSERT_EQ(error_of(state.toggle("walk")), "ok");
  ASSERT_EQ(error_of(state.toggle("rotate")), "ok");
  state.advance(1.0, 100.0);
  EXPECT_FLOAT_EQ(state.view().frame, 20.0f);
  EXPECT_FLOAT_EQ(state.view().turn_degrees, 30.0f);
  ASSERT_EQ(error_of(state.press("reset_view")), "ok");
  EXPECT_TRUE(state.take_view_reset());
  EXPECT_FALSE(state.take_view_reset());
}

TEST(StudioScript, LinesBecomeActionsAndBadOnesNameTheirLine) {
  const Result<std::vector<ScriptAction>> actions = parse_studio_script(
      "# a comment\n\nset filter.lightness 0.6\r\ndrag shape.height -0.1 0.1 5\nframes 3\nscreenshot "
      "a/b.png\n"
      "export horse\n",
      "s.txt");
  ASSERT_TRUE(actions.has_value()) << actions.error().message;
  ASSERT_EQ(actions->size(), 5u);
  EXPECT_EQ((*actions)[0].line, 3);
  EXPECT_EQ((*actions)[1].verb, ScriptVerb::drag);
  EXPECT_EQ((*actions)[1].count, 5);
  EXPECT_DOUBLE_EQ(drag_value((*actions)[1], 0), -0.1);
  EXPECT_DOUBLE_EQ(drag_value((*actions)[1], 4), 0.1);
  EXPECT_EQ((*actions)[2].count, 3);

  const auto error = [](std::string_view text) {
    const Result<std::vector<ScriptAction>> parsed = parse_studio_script(text, "s.txt");
    return parsed ? std::string("ok") : parsed.error().message;
  };
  EXPECT_EQ(error("frames 1\njump 3\n").substr(0, 31), "s.txt:2: unknown action 'jump' ");
  EXPECT_EQ(error("set filter.lightness\n"), "s.txt:1: expected 'set PATH VALUE'");
  EXPECT_EQ(error("frames 0\n"), "s.txt:1: frames: '0' is not a whole number from 1 to 100000");
  EXPECT_EQ(error("frames 2x\n"), "s.txt:1: frames: '2x' is not a whole number from 1 to 100000");
  EXPECT_EQ(error("screenshot shot.jpg\n"), "s.txt:1: screenshot: 'shot.jpg' does not end in .png");
  EXPECT_EQ(error("screenshot ../shot.png\n"),
            "s.txt:1: screenshot: '../shot.png' leaves the output folder (--out)");
  EXPECT_EQ(error("save_recipe /tmp/r.json\n"),
            "s.txt:1: save_recipe: '/tmp/r.json' is absolute; files go in the output folder (--out)");
  EXPECT_EQ(error("drag shape.height low 0.1 3\n"), "s.txt:1: drag: 'low' is not a number");
}

TEST(StudioScript, TheWholeScriptIsCheckedOnACopyOfTheState) {
  const StudioState state = builtin();
  const auto check = [&](std::string_view text) {
    const Result<std::vector<ScriptAction>> parsed = parse_studio_script(text, "s.txt");
    if (!parsed) return parsed.error().message;
    const Status checked = check_studio_script(state, *parsed, "s.txt");
    return checked ? std::string("ok") : checked.error().message;
  };
  EXPECT_EQ(check("set filter.lightness 0.2\npress next_horse\nscreenshot a.png\n"), "ok");
  EXPECT_EQ(check("screenshot a.png\nset filter.lightness 1.5\n"),
            "s.txt:2: filter.lightness: 1.5 is outside [-1, 1]");
  EXPECT_EQ(check("drag filter.saturation 0 2 10\n"), "s.txt:1: filter.saturation: 2 is outside [-1, 1]")
      << "both ends of a drag are checked";
  EXPECT_EQ(check("set /shape/tail 0.7\n"), "s.txt:1: parade.json: /shape/tail: 0.7 is outside [-0.5, 0.5]");
  EXPECT_EQ(check("toggle lights\n").substr(0, 24), "s.txt:1: lights: no such");
  EXPECT_EQ(*state.value("filter.lightness"), 0.0) << "the state itself is untouched";
}

}  // namespace
}  // namespace herd::scenes
