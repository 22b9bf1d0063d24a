#include "herd/systems/recipe.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/skeleton.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/context.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/log.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_variator.hpp"
#include "herd/render/variation.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/random.hpp"

namespace herd::systems {
namespace {

std::vector<std::string> mask_names() {
  return {std::begin(render::image_mask_names), std::end(render::image_mask_names)};
}

const anim::Skeleton& horse_skeleton() {
  static const anim::Skeleton skeleton = [] {
    auto built = anim::build_skeleton(anim::build_horse_skeleton());
    EXPECT_TRUE(built) << built.error().message;
    return std::move(built).value();
  }();
  return skeleton;
}

// A small valid recipe; the error tests break one thing in it at a time.
const char* const small_recipe = R"({
  "version": 1,
  "name": "small",
  "shape": {"height": {"normal": [0, 0.04]}, "weight": {"bind": "/shape/height", "scale": 0.8}},
  "skeleton_modifiers": [
    {"name": "height", "input": "height",
     "operations": [{"op": "scale", "bones": ["humerus_fl"], "gain": [0, 1, 0]}]}
  ],
  "subsystems": [
    {"name": "bay", "weight": 2,
     "texture_modifiers": [
       {"name": "body", "lightness": {"uniform": [-0.5, -0.1]}, "saturation": 0.1, "masks": ["coat"]},
       {"name": "spots", "enabled": {"probability": 0.25}, "lightness": 1, "saturation": -1,
        "procedural": [{"frequency": [1.75, 1.75, 1.75], "displacement": {"uniform": [0, 100]},
                        "threshold": 0.85, "sharpness": 10,
                        "bounds": {"min": [null, null, -1], "max": [null, null, 1.0], "falloff": 0.05}}]}
     ]},
    {"name": "white", "weight": 1,
     "texture_modifiers": [{"name": "body", "lightness": 1, "saturation": -1, "masks": ["coat"]}]}
  ]
})";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string parse_error(const std::string& text) {
  Result<Recipe> r = parse_recipe(text, "r.json");
  if (r) return "(parsed)";
  return r.error().message;
}

TEST(Recipe, SmallRecipeParses) {
  Result<Recipe> r = parse_recipe(small_recipe, "r.json");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->name, "small");
  EXPECT_EQ(r->source, "r.json");
  ASSERT_EQ(r->subsystems.size(), 2u);
  EXPECT_EQ(r->subsystems[0].name, "bay");
  EXPECT_EQ(r->subsystems[0].weight, 2.0);
  ASSERT_EQ(r->subsystems[0].texture_modifiers.size(), 2u);
  const TextureModifierSpec& spots = r->subsystems[0].texture_modifiers[1];
  ASSERT_EQ(spots.procedural.size(), 1u);
  // An isotropic vector uses one parameter for the three axes; an array one per axis.
  const ProceduralSpec& p = spots.procedural[0];
  EXPECT_EQ(p.displacement.axes[0], p.displacement.axes[1]);
  EXPECT_NE(p.frequency.axes[0], p.frequency.axes[1]);
  EXPECT_FALSE(p.bounds_min.axes[0].has_value());
  EXPECT_TRUE(p.bounds_min.axes[2].has_value());
  EXPECT_TRUE(validate_recipe(*r, horse_skeleton(), mask_names()));
  // Every parameter is addressable by its JSON pointer.
  EXPECT_TRUE(r->parameters.find("/subsystems/0/texture_modifiers/1/procedural/0/frequency/2"));
  EXPECT_TRUE(r->parameters.find("/subsystems/0/texture_modifiers/1/procedural/0/displacement"));
  EXPECT_TRUE(r->parameters.find("/shape/tail"));  // absent keys take their defaults
}

// A recipe of `modifiers` texture modifiers, each with `masks` procedural masks and `repeat`.
std::string recipe_of_work(int modifiers, int masks, int repeat) {
  std::string list;
  for (int m = 0; m < modifiers; ++m) {
    std::string procedural;
    for (int k = 0; k < masks; ++k) procedural += std::string(k ? "," : "") + R"({"threshold": 0.5})";
    list += std::string(m ? "," : "") + R"({"name": "m)" + std::to_string(m) +
            R"(", "lightness": 0.2, "repeat": )" + std::to_string(repeat) + R"(, "procedural": [)" +
            procedural + "]}";
  }
  return R"({"name": "work", "subsystems": [{"name": "heavy", "texture_modifiers": [)" + list + "]}]}";
}

TEST(Recipe, ACoatsPassesAreBounded) {
  // 50 modifiers of 50 masks repeated 8 times: every field within its domain, 2,900 passes.
  EXPECT_EQ(
      parse_error(recipe_of_work(50, 50, 8)),
      "r.json: /subsystems/0/texture_modifiers: a coat of this subsystem takes 2900 passes (one per mask, "
      "one per repeat of each filter), more than 256");
  // Exactly the bound parses: 32 modifiers of 7 masks repeated once.
  Result<Recipe> at_bound = parse_recipe(recipe_of_work(32, 7, 1), "r.json");
  ASSERT_TRUE(at_bound) << at_bound.error().message;
  EXPECT_EQ(coat_passes(at_bound->subsystems[0]), max_coat_passes);
  EXPECT_NE(parse_error(recipe_of_work(32, 7, 2)), "(parsed)");
  // The built-in recipe is far inside it.
  Result<Recipe> builtin = builtin_recipe();
  ASSERT_TRUE(builtin) << builtin.error().message;
  for (const Subsystem& subsystem : builtin->subsystems)
    EXPECT_LE(coat_passes(subsystem), 39u) << subsystem.name;
}

TEST(Recipe, BuiltinLoadsAndValidatesAgainstTheHorse) {
  Result<Recipe> r = builtin_recipe();
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->name, "parade");
  ASSERT_EQ(r->subsystems.size(), 4u);
  EXPECT_EQ(r->subsystems[0].name, "bay");
  EXPECT_EQ(r->subsystems[1].name, "white");
  EXPECT_EQ(r->subsystems[2].name, "grey");
  EXPECT_EQ(r->subsystems[3].name, "dun");
  const Status s = validate_recipe(*r, horse_skeleton(), mask_names());
  EXPECT_TRUE(s) << s.error().message;
  // Against the bare list of the contract's joint names too.
  const auto joints = horse_skeleton().joint_names();
  EXPECT_TRUE(validate_recipe(*r, std::vector<std::string>(joints.begin(), joints.end()), mask_names()));
  // Each coat feature of seed 8.2.1 is there.
  std::vector<std::string> names;
  for (const Subsystem& sub : r->subsystems) {
    for (const TextureModifierSpec& m : sub.texture_modifiers) names.push_back(sub.name + "." + m.name);
  }
  for (const char* expected :
       {"bay.points", "bay.sock_fl", "bay.sock_hr", "bay.star", "bay.blaze", "bay.patches", "bay.mane_tail",
        "white.body", "grey.dapples", "dun.dorsal_stripe", "dun.points"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
}

TEST(Recipe, LoadFromFileAndMissingFile) {
  const auto dir = std::filesystem::temp_directory_path() / "herd_systems_recipe_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "copy.json";
  {
    std::ofstream out(file, std::ios::binary);
    out << builtin_recipe_json();
  }
  Result<Recipe> r = load_recipe(file);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->source, file.string());
  EXPECT_EQ(r->subsystems.size(), 4u);

  const auto missing = dir / "missing.json";
  Result<Recipe> m = load_recipe(missing);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, missing.string() + ": cannot read recipe: no such file");
  Result<Recipe> d = load_recipe(dir);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().message, dir.string() + ": cannot read recipe: not a regular file");
  std::filesystem::remove_all(dir);
}

TEST(Recipe, SyntaxErrorsGiveLineAndColumn) {
  // Line 3 ends without a comma: the parser stops at the end of the next token, line 4's key.
  const std::string text = "{\n  \"version\": 1,\n  \"name\": \"x\"\n  \"subsystems\": []\n}";
  const std::string message = parse_error(text);
  EXPECT_EQ(message,
            "r.json:4:14: parse error: syntax error while parsing object - unexpected string literal; "
            "expected '}'");
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_EQ(parse_error("").rfind("r.json:1:1: parse error: ", 0), 0u) << parse_error("");
  EXPECT_EQ(parse_error("{\"a\": tru}").rfind("r.json:1:10: parse error: ", 0), 0u)
      << parse_error("{\"a\": tru}");
  // A multi-line document: the column counts from the last line break.
  EXPECT_EQ(parse_error("{\n\n   ]").rfind("r.json:3:4: parse error: ", 0), 0u) << parse_error("{\n\n   ]");
}

struct ErrorCase {
  const char* from;
  const char* to;
  const char* message;
};

TEST(Recipe, EveryErrorNamesFilePathAndReason) {
  const std::vector<ErrorCase> cases = {
      // Unknown keys, at several depths.
      {R"("name": "small",)", R"("name": "small", "colour": 1,)",
       "r.json: /: unknown key 'colour' (expected one of version, name, description, clip, speed, forward, "
       "shape, skeleton_modifiers, image_masks, subsystems)"},
      {R"("saturation": 0.1,)", R"("saturatoin": 0.1,)",
       "r.json: /subsystems/0/texture_modifiers/0: unknown key 'saturatoin' (expected one of name, "
       "description, "
       "enabled, lightness, saturation, masks, procedural, repeat)"},
      {R"("threshold": 0.85,)", R"("treshold": 0.85,)",
       "r.json: /subsystems/0/texture_modifiers/1/procedural/0: unknown key 'treshold' (expected one of "
       "frequency, "
       "displacement, threshold, sharpness, distortion, bounds)"},
      {R"({"uniform": [-0.5, -0.1]})", R"({"uniform": [-0.5, -0.1], "sd": 1})",
       "r.json: /subsystems/0/texture_modifiers/0/lightness: unknown key 'sd' (expected one of fixed, "
       "uniform, "
       "normal, bind, clamp, probability)"},
      // Wrong types.
      {R"("weight": 2,)", R"("weight": "heavy",)",
       "r.json: /subsystems/0/weight: expected a number, got a string"},
      {R"("saturation": 0.1,)", R"("saturation": [0.1],)",
       "r.json: /subsystems/0/texture_modifiers/0/saturation: expected a number or a parameter object, got "
       "an array"},
      {R"("masks": ["coat"]},)", R"("masks": "coat"},)",
       "r.json: /subsystems/0/texture_modifiers/0/masks: expected an array of mask names, got a string"},
      {R"({"uniform": [-0.5, -0.1]})", R"({"uniform": [-0.5]})",
       "r.json: /subsystems/0/texture_modifiers/0/lightness/uniform: expected an array of two numbers, got "
       "an array"},
      {R"("enabled": {"probability": 0.25})", R"("enabled": 0.25)",
       "r.json: /subsystems/0/texture_modifiers/1/enabled: expected true, false or an object with "
       "'probability' or "
       "'bind', got a number"},
      // Out-of-range values.
      {R"({"uniform": [-0.5, -0.1]})", R"({"uniform": [0.5, 0.2]})",
       "r.json: /subsystems/0/texture_modifiers/0/lightness/uniform: min 0.5 > max 0.2"},
      {R"({"uniform": [-0.5, -0.1]})", R"({"uniform": [-0.5, 1.5]})",
       "r.json: /subsystems/0/texture_modifiers/0/lightness/uniform: max 1.5 is outside [-1, 1]"},
      {R"({"normal": [0, 0.04]})", R"({"normal": [0, -0.04]})", "r.json: /shape/height/normal: sd -0.04 < 0"},
      {R"({"normal": [0, 0.04]})", R"({"normal": [0, 0.04], "clamp": [0.1, -0.1]})",
       "r.json: /shape/height/clamp: min 0.1 > max -0.1"},
      {R"({"probability": 0.25})", R"({"probability": 1.25})",
       "r.json: /subsystems/0/texture_modifiers/1/enabled/probability: 1.25 is outside [0, 1]"},
      {R"("saturation": 0.1,)", R"("saturation": 2,)",
       "r.json: /subsystems/0/texture_modifiers/0/saturation: 2 is outside [-1, 1]"},
      {R"("sharpness": 10,)", R"("sharpness": 1e300,)",
       "r.json: /subsystems/0/texture_modifiers/1/procedural/0/sharpness: 1e+300 is outside [-1e6, 1e6]"},
      {R"("weight": 2,)", R"("weight": 0,)", "r.json: /subsystems/0/weight: 0 is not > 0"},
      {R"("weight": 1,)", R"("weight": -1,)", "r.json: /subsystems/1/weight: -1 is not > 0"},
      {R"("version": 1,)", R"("version": 2,)",
       "r.json: /version: version 2 is not supported (this build reads version 1)"},
      {R"("lightness": 1, "saturation": -1, "masks": ["coat"]})",
       R"("lightness": 1, "saturation": -1, "masks": ["coat"], "repeat": 9})",
       "r.json: /subsystems/1/texture_modifiers/0/repeat: 9 is outside [1, 8]"},
      // Missing and malformed structure.
      {R"({"name": "white", "weight": 1,)", R"({"weight": 1,)", "r.json: /subsystems/1: missing key 'name'"},
      {R"({"name": "white", "weight": 1,)", R"({"name": "bay", "weight": 1,)",
       "r.json: /subsystems/1/name: duplicate subsystem name 'bay'"},
      {R"("op": "scale")", R"("op": "stretch")",
       "r.json: /skeleton_modifiers/0/operations/0/op: unknown operation 'stretch' (expected one of scale, "
       "translate, "
       "rotate)"},
      {R"("op": "scale")", R"("op": "translate")",
       "r.json: /skeleton_modifiers/0/operations/0: missing key 'base' (a translation sets the bone's "
       "position)"},
      {R"("input": "height")", R"("input": "length")",
       "r.json: /skeleton_modifiers/0/input: unknown shape value 'length' (expected one of height, weight, "
       "tail)"},
      {R"({"normal": [0, 0.04]})", R"({"normal": [0, 0.04], "uniform": [0, 1]})",
       "r.json: /shape/height: more than one of fixed, uniform, normal, bind"},
      {R"({"normal": [0, 0.04]})", R"({"clamp": [0, 1]})",
       "r.json: /shape/height: needs one of fixed, uniform, normal, bind"},
      {R"({"normal": [0, 0.04]})", R"({"probability": 0.5})",
       "r.json: /shape/height: 'probability' is not allowed here (expected one of fixed, uniform, normal, "
       "bind)"},
      // Bindings.
      {R"({"bind": "/shape/height", "scale": 0.8})", R"({"bind": "/shape/hieght", "scale": 0.8})",
       "r.json: /shape/weight/bind: no parameter at '/shape/hieght'"},
      {R"({"bind": "/shape/height", "scale": 0.8})", R"({"bind": "shape.height"})",
       "r.json: /shape/weight/bind: expected the JSON pointer of another parameter (such as "
       "'/shape/height'), got "
       "'shape.height'"},
      {R"({"normal": [0, 0.04]})", R"({"bind": "/shape/weight"})",
       "r.json: /shape/height/bind: binding cycle /shape/height -> /shape/weight -> /shape/height"},
      {R"("subsystems": [)", R"("subsystems": [], "x": [)",
       "r.json: /: unknown key 'x' (expected one of version, name, description, clip, speed, forward, shape, "
       "skeleton_modifiers, image_masks, subsystems)"},
      {R"("name": "small",)", R"("name": "small", "clip": "",)",
       "r.json: /clip: a clip name must not be empty"},
      {R"("name": "small",)", R"("name": "small", "speed": 0,)",
       "r.json: /speed: expected metres a second above 0 and at most 1000"},
      {R"("name": "small",)", R"("name": "small", "forward": "+y",)",
       "r.json: /forward: expected \"+x\", \"-x\", \"+z\" or \"-z\", got '+y'"},
  };
  for (const ErrorCase& c : cases) {
    EXPECT_EQ(parse_error(replaced(small_recipe, c.from, c.to)), c.message) << c.to;
  }
  EXPECT_EQ(parse_error(R"({"subsystems": []})"), "r.json: /subsystems: needs at least one subsystem");
  EXPECT_EQ(parse_error(R"([1, 2])"), "r.json: /: expected an object, got an array");
  EXPECT_EQ(parse_error(R"({"name": "x"})"), "r.json: /: missing key 'subsystems'");
}

TEST(Recipe, UnknownBonesAndMasksAreErrorsAtValidation) {
  Result<Recipe> bone =
      parse_recipe(replaced(small_recipe, R"(["humerus_fl"])", R"(["humerus_fl", "wing_l"])"), "r.json");
  ASSERT_TRUE(bone) << bone.error().message;
  const Status b = validate_recipe(*bone, horse_skeleton(), mask_names());
  ASSERT_FALSE(b);
  EXPECT_EQ(
      b.error().message,
      "r.json: /skeleton_modifiers/0/operations/0/bones/1: unknown bone 'wing_l' (not in skeleton 'horse'; "
      "nearest: spine_1, spine_2, spine_3)");
  const std::vector<std::string> joints = {"root", "pelvis"};
  const Status bl = validate_recipe(*bone, joints, mask_names());
  ASSERT_FALSE(bl);
  EXPECT_EQ(
      bl.error().message,
      "r.json: /skeleton_modifiers/0/operations/0/bones/0: unknown bone 'humerus_fl' (not in the skeleton; "
      "nearest: root, pelvis)");
  // Names that contain the one asked for come first: a misspelt or shortened bone finds its own.
  Result<Recipe> tail = parse_recipe(replaced(small_recipe, R"(["humerus_fl"])", R"(["Tail"])"), "r.json");
  ASSERT_TRUE(tail) << tail.error().message;
  const std::vector<std::string> fox_joints = {"b_Hip_01", "b_Tail01_012", "b_Tail02_013", "b_Spine01_02",
                                               "b_Tail03_014"};
  const Status t = validate_recipe(*tail, fox_joints, mask_names());
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().message,
            "r.json: /skeleton_modifiers/0/operations/0/bones/0: unknown bone 'Tail' (not in the skeleton; "
            "nearest: b_Tail01_012, b_Tail02_013, b_Tail03_014)");

  Result<Recipe> mask = parse_recipe(
      replaced(small_recipe, R"("masks": ["coat"]},)", R"("masks": ["coat", "tail"]},)"), "r.json");
  ASSERT_TRUE(mask) << mask.error().message;
  const Status m = validate_recipe(*mask, horse_skeleton(), mask_names());
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message,
            "r.json: /subsystems/0/texture_modifiers/0/masks/1: unknown mask 'tail' (the model has coat, "
            "mane_tail, "
            "forehead)");
  const Status none = validate_recipe(*mask, horse_skeleton(), {});
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().message,
            "r.json: /subsystems/0/texture_modifiers/0/masks/0: unknown mask 'coat' (the model has none)");
}

// The small recipe with its body painted through a mask read from a file.
std::string recipe_with_mask_file(const std::string& file) {
  return replaced(replaced(small_recipe, R"("masks": ["coat"]},)", R"("masks": ["coat", "belly"]},)"),
                  R"("subsystems": [)", R"("image_masks": {"belly": ")" + file + R"("}, "subsystems": [)");
}

anim::Image grey_image(int width, int height, int channels) {
  anim::Image image{"m", width, height, channels, {}};
  image.pixels.resize(std::size_t(width) * std::size_t(height) * std::size_t(channels));
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = std::uint8_t(i * 7);
  return image;
}

TEST(Recipe, ImageMaskFilesAreReadRelativeToTheRecipe) {
  const auto dir = std::filesystem::temp_directory_path() / "herd_systems_recipe_masks";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "masks");
  const anim::Image belly = grey_image(32, 32, 1);
  ASSERT_TRUE(render::write_image(belly, dir / "masks" / "belly.png"));
  const auto file = dir / "r.json";
  {
    std::ofstream out(file, std::ios::binary);
    out << recipe_with_mask_file("masks/belly.png");
  }
  Result<Recipe> r = load_recipe(file);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->image_masks.size(), 1u);
  EXPECT_EQ(r->image_masks[0].name, "belly");
  EXPECT_EQ(r->image_masks[0].file, dir / "masks" / "belly.png");
  // The recipe's own mask counts as known before it is added to the model.
  const Status valid = validate_recipe(*r, horse_skeleton(), mask_names());
  EXPECT_TRUE(valid) << valid.error().message;

  anim::Model model;
  model.masks.push_back(grey_image(32, 32, 1));
  model.masks.back().name = "coat";
  const Status added = add_image_masks(*r, model, 32, 32);
  ASSERT_TRUE(added) << added.error().message;
  ASSERT_EQ(model.masks.size(), 2u);
  EXPECT_EQ(model.masks[1].name, "belly");
  EXPECT_EQ(model.masks[1].channels, 1);
  EXPECT_EQ(model.masks[1].pixels, belly.pixels);
  // 0 x 0: a coat with no texels to line up with takes a mask of any size.
  anim::Model flat;
  ASSERT_TRUE(add_image_masks(*r, flat, 0, 0));
  EXPECT_EQ(flat.masks.size(), 1u);
  // Added again (a GLB herd vary wrote carries the recipe's masks): the file replaces it.
  model.masks[1].pixels.assign(model.masks[1].pixels.size(), 0);
  const Status again = add_image_masks(*r, model, 32, 32);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(model.masks[1].pixels, belly.pixels);
  EXPECT_EQ(model.masks.size(), 2u);
  std::filesystem::remove_all(dir);
}

TEST(Recipe, BadImageMaskFilesAreOneLineErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "herd_systems_recipe_bad_masks";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(render::write_image(grey_image(16, 16, 1), dir / "small.png"));
  ASSERT_TRUE(render::write_image(grey_image(32, 32, 3), dir / "rgb.png"));
  {
    std::ofstream out(dir / "broken.png", std::ios::binary);
    out << "not a png";
  }
  const auto error_for = [&](const std::string& mask_file) {
    Result<Recipe> r = parse_recipe(recipe_with_mask_file(mask_file), "r.json", dir);
    EXPECT_TRUE(r) << r.error().message;
    if (!r) return std::string("(no recipe)");
    anim::Model model;
    const Status added = add_image_masks(*r, model, 32, 32);
    EXPECT_TRUE(model.masks.empty());
    return added ? std::string("(added)") : added.error().message;
  };
  const std::string head = "r.json: /image_masks/belly: " + dir.string() + "/";
  EXPECT_EQ(error_for("missing.png"), head + "missing.png: no such file");
  EXPECT_EQ(error_for("small.png"),
            head + "small.png: 16x16, the base coat is 32x32 (a mask has the base coat's size)");
  EXPECT_EQ(error_for("rgb.png"), head + "rgb.png: 3 channels (a mask is one channel: save it as greyscale)");
  const std::string broken = error_for("broken.png");
  EXPECT_EQ(broken.rfind(head + "broken.png: cannot read image", 0), 0u) << broken;
  EXPECT_EQ(broken.find('\n'), std::string::npos) << broken;

  EXPECT_EQ(parse_error(
                replaced(small_recipe, R"("subsystems": [)", R"("image_masks": ["a.png"], "subsystems": [)")),
            "r.json: /image_masks: expected an object of mask names and image files, got an array");
  EXPECT_EQ(parse_error(replaced(small_recipe, R"("subsystems": [)",
                                 R"("image_masks": {"a/b": 3}, "subsystems": [)")),
            "r.json: /image_masks/a~1b: expected a string, got a number");
  EXPECT_EQ(parse_error(
                replaced(small_recipe, R"("subsystems": [)", R"("image_masks": {"a": ""}, "subsystems": [)")),
            "r.json: /image_masks/a: must not be empty");
  std::filesystem::remove_all(dir);
}

TEST(Recipe, FuzzedBuiltinRecipesLoadOrFailCleanly) {
  const std::string original(builtin_recipe_json());
  const std::string alphabet = "{}[]\",:0123456789.-eE truefalsn/\\x";
  Rng rng(2024);
  int parsed = 0;
  int failed = 0;
  for (int i = 0; i < 400; ++i) {
    std::string text = original;
    const int edits = 1 + static_cast<int>(rng.next_u64() % 4);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const std::size_t at = rng.next_u64() % text.size();
      switch (rng.next_u64() % 5) {
        case 0:  // delete a run of bytes
          text.erase(at, 1 + rng.next_u64() % 8);
          break;
        case 1:  // insert a JSON-ish byte
          text.insert(at, 1, alphabet[rng.next_u64() % alphabet.size()]);
          break;
        case 2:  // overwrite a byte with anything, control and high bytes included
          text[at] = static_cast<char>(rng.next_u64() % 256);
          break;
        case 3: {  // replace a digit with another, keeping the JSON valid more often
          const std::size_t digit = text.find_first_of("0123456789", at);
          if (digit != std::string::npos) text[digit] = static_cast<char>('0' + rng.next_u64() % 10);
          break;
        }
        default: {  // duplicate a slice somewhere else
          const std::size_t len = 1 + rng.next_u64() % 40;
          const std::string slice = text.substr(at, len);
          text.insert(rng.next_u64() % text.size(), slice);
          break;
        }
      }
    }
    Result<Recipe> r = parse_recipe(text, "fuzz.json");
    if (!r) {
      ++failed;
      EXPECT_EQ(r.error().message.rfind("fuzz.json", 0), 0u) << r.error().message;
      EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << r.error().message;
      continue;
    }
    ++parsed;
    // What loads must also roll and validate without crashing.
    (void)validate_recipe(*r, horse_skeleton(), mask_names());
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const HorseRoll roll = roll_horse(*r, seed);
      EXPECT_LT(roll.subsystem_index, r->subsystems.size());
    }
  }
  EXPECT_GT(parsed, 0);
  EXPECT_GT(failed, 0);
}

#if defined(HERD_FOX_MODEL)
// The shipped fox recipe on the Khronos sample Fox, a model herd did not make.
const anim::Model& fox() {
  static const anim::Model model = [] {
    auto loaded = anim::load_gltf(HERD_FOX_MODEL);
    EXPECT_TRUE(loaded) << loaded.error().message;
    return loaded ? std::move(loaded).value() : anim::Model{};
  }();
  return model;
}

Recipe fox_recipe() {
  Result<Recipe> r = load_recipe(std::filesystem::path(HERD_RECIPES_DIR) / "fox.json");
  EXPECT_TRUE(r) << r.error().message;
  return r ? std::move(r).value() : Recipe{};
}

TEST(Recipe, FoxRecipeValidatesAgainstTheFoxAndRollsEveryMorph) {
  const Recipe recipe = fox_recipe();
  ASSERT_EQ(recipe.subsystems.size(), 4u);
  auto skeleton = anim::build_skeleton(fox().skeleton);
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  const Status valid = validate_recipe(recipe, *skeleton, {});
  EXPECT_TRUE(valid) << valid.error().message;
  // Not the horse's: its bones are the fox's own.
  EXPECT_FALSE(validate_recipe(recipe, horse_skeleton(), mask_names()));

  std::set<std::string> morphs;
  std::set<std::string> shapes;
  for (std::uint64_t serial = 0; serial < 64; ++serial) {
    const HorseRoll roll = roll_horse(recipe, horse_seed(7, serial));
    morphs.insert(roll.subsystem);
    shapes.insert(std::to_string(roll.shape.height) + " " + std::to_string(roll.shape.tail));
    EXPECT_FALSE(roll.skeleton.operations().empty()) << "fox " << serial << " has no bone operations";
    const Result<std::vector<anim::Transform>> shaped = roll.skeleton.apply(*skeleton);
    EXPECT_TRUE(shaped) << "fox " << serial << ": " << shaped.error().message;
  }
  EXPECT_EQ(morphs, (std::set<std::string>{"red", "cross", "silver", "arctic_white"}));
  EXPECT_GT(shapes.size(), 60u);
}

// Mean of the coat's texels where the Fox's own texture is a body colour (orange, not the
// cream markings, the dark legs or the background outside the charts), as grey 0..255.
double mean_body_grey(const anim::Image& coat, const anim::Image& base) {
  double sum = 0.0;
  int count = 0;
  for (int y = 0; y < coat.height; ++y) {
    for (int x = 0; x < coat.width; ++x) {
      const std::size_t b = (std::size_t(y * base.height / coat.height) * std::size_t(base.width) +
                             std::size_t(x * base.width / coat.width)) *
                            std::size_t(base.channels);
      const bool orange = base.pixels[b] > 180 && base.pixels[b + 1] > 100 && base.pixels[b + 1] < 170 &&
                          base.pixels[b + 2] < 90;
      if (!orange) continue;
      const std::size_t c = (std::size_t(y) * std::size_t(coat.width) + std::size_t(x)) * 4;
      sum += (coat.pixels[c] + coat.pixels[c + 1] + coat.pixels[c + 2]) / 3.0;
      ++count;
    }
  }
  return count > 0 ? sum / count : -1.0;
}

TEST(Recipe, FoxRecipeMakesDistinctCoatsOfEachMorph) {
  render::MemoryLogger log;
  auto context = render::create_headless_context(log);
  ASSERT_TRUE(context) << context.error().message;
  render::ManualClock clock;
  render::ResourceManager resources(clock, log);
  auto variator = render::TextureVariator::create(resources, (*context)->info());
  ASSERT_TRUE(variator) << variator.error().message;
  auto prepared = variator->prepare(fox());
  ASSERT_TRUE(prepared) << prepared.error().message;
#if defined(__SANITIZE_ADDRESS__)
  __lsan_disable();  // llvmpipe's first draw keeps a little state for the process
#endif
  if (auto warm = variator->generate(*prepared, {}, 16, 1)) resources.release(*warm);
#if defined(__SANITIZE_ADDRESS__)
  __lsan_enable();
#endif
  const Recipe recipe = fox_recipe();
  const anim::Image& base = fox().images.at(0);
  std::set<std::uint64_t> hashes;
  std::map<std::string, std::vector<double>> greys;
  constexpr int coats = 10;
  for (std::uint64_t serial = 0; serial < coats; ++serial) {
    const HorseRoll roll = roll_horse(recipe, horse_seed(1, serial));
    auto coat = variator->generate(*prepared, roll.texture, 128, 1);
    ASSERT_TRUE(coat) << coat.error().message;
    auto image = render::read_texture(resources.get(*coat)->texture, 4);
    resources.release(*coat);
    ASSERT_TRUE(image) << image.error().message;
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (std::uint8_t b : image->pixels) h = (h ^ b) * 0x100000001b3ULL;
    hashes.insert(h);
    greys[roll.subsystem].push_back(mean_body_grey(*image, base));
  }
  EXPECT_EQ(hashes.size(), std::size_t(coats)) << "two foxes got the same coat";
  // Run seed 1 rolls each morph among its first ten foxes; each looks like its morph.
  ASSERT_EQ(greys.size(), 4u);
  for (const auto& [morph, values] : greys) {
    for (double grey : values) {
      if (morph == "arctic_white") {
        EXPECT_GT(grey, 215.0) << morph;
      } else if (morph == "silver") {
        EXPECT_LT(grey, 90.0) << morph;  // black, frosted
      } else {
        EXPECT_GT(grey, 60.0) << morph;
        EXPECT_LT(grey, 170.0) << morph;
      }
    }
  }
}
#endif

}  // namespace
}  // namespace herd::systems
