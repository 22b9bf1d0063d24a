#pragma once
// What herd studio shows, as plain data with no GL and no window: the three tuning demos of the
// thesis (seed 2.4, 3.4, 5.2: a colour filter over the whole coat, one procedural texture, the
// shape values) over a recipe's horse, and the view's switches. Every widget of the studio and
// every line of a studio script changes it through the same four calls: set(PATH, VALUE),
// press(NAME), toggle(NAME) and show(PANEL), each checked as the recipe checks its fields
// (systems::field_domains), so a value a script cannot set is one a slider cannot reach either.
// The scene (studio_scene.hpp) makes the coat and the shape from coat() and skeleton() whenever
// their revisions change.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "herd/anim/result.hpp"
#include "herd/anim/skeleton_modifier.hpp"
#include "herd/render/variation.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/recipe.hpp"

namespace herd::scenes {

/// The studio's panels, in the order its tabs show them.
enum class StudioPanel : std::uint8_t { filter, texture, shape, recipe };
inline constexpr int studio_panel_count = 4;
/// "filter", "texture", "shape", "recipe".
[[nodiscard]] std::string_view to_string(StudioPanel panel);

/// Demo 1: a colour filter over the whole coat, applied last.
struct FilterControls {
  float lightness = 0.0f;
  float saturation = 0.0f;
};

/// Demo 2: one procedural texture and the filter it paints through, applied after the recipe's
/// coat. Off until one of its values is set (or Randomize); Clear turns it off again.
struct TextureControls {
  bool enabled = false;
  render::ProceduralTexture texture = default_texture();
  float lightness = 0.7f;
  float saturation = -0.4f;

  /// The panel's starting texture: spots of about a third of a metre, unbounded. Its bounds are
  /// the recipe's field domain (field_domains::bound), which no model reaches.
  [[nodiscard]] static render::ProceduralTexture default_texture();
};

/// The recipe's horse: horse `horse` of the run seeded `seed`, rolled as the parade rolls it, with
/// the subsystem held when one is picked.
struct RecipeControls {
  std::uint64_t seed = 1;
  std::uint64_t horse = 0;
  std::optional<std::size_t> subsystem;  ///< none: chosen by weight, as in the parade
  bool coat = true;                      ///< the roll's texture modifiers under the demos'
};

/// The view: the turntable, the overlays and the walk.
struct ViewControls {
  bool rotate = false;        ///< the turntable turns (a quarter turn in 3 s)
  bool skeleton = false;      ///< the bones drawn over the mesh
  bool view_texture = false;  ///< the coat and the texture panel's mask shown flat beside the view
  bool walk = true;           ///< the walk plays
  bool horse = true;          ///< the horse is drawn (off: the empty stage, to compare against)
  float speed = 1.0f;         ///< the walk's playback speed
  float frame = 0.0f;         ///< where the walk is, in frames of its cycle
  float turn_degrees = 0.0f;  ///< the turntable's angle
};

/// The studio's state. Copyable: a script is checked on a copy before anything runs.
class StudioState {
 public:
  /// A state for `recipe` (parsed from `document`, the JSON it was read from, named `source` in
  /// messages, its mask files relative to `directory`) on a model whose walk has `walk_frames`
  /// frames, horse 0 of seed 1 rolled. An Error when the document does not parse to a recipe.
  [[nodiscard]] static Result<StudioState> create(std::string document, std::string source,
                                                  std::filesystem::path directory, int walk_frames);
  /// The same for a recipe its caller has already parsed from `document` (recipe.source names it).
  [[nodiscard]] static StudioState create(std::string document, systems::Recipe recipe,
                                          std::filesystem::path directory, int walk_frames);
  /// The built-in parade recipe.
  [[nodiscard]] static Result<StudioState> builtin(int walk_frames);
  /// The recipe file at `path`.
  [[nodiscard]] static Result<StudioState> load(const std::filesystem::path& path, int walk_frames);

  /// Sets the value at `path` from its text: "filter.lightness", "texture.frequency" (every axis)
  /// or "texture.frequency.x", "shape.height", "view.frame", "recipe.seed", ..., or a JSON pointer
  /// "/subsystems/0/..." naming one of the current roll's values, which the recipe then holds
  /// fixed at it (the edited recipe is parsed again: its own message when it refuses). An Error
  /// naming the path and the reason for an unknown path, a value that is not a number or is
  /// outside its field's domain; the state is unchanged then.
  Status set(std::string_view path, std::string_view value);
  /// The same with a number (what a slider gives).
  Status set(std::string_view path, double value);
  /// Presses a button: "randomize" and "clear" (the shown panel's, or "filter.clear",
  /// "texture.randomize", "shape.clear", ...), "next_horse", "previous_horse", "reset_view".
  Status press(std::string_view name);
  /// Flips a switch: "rotate", "skeleton", "view_texture", "walk", "horse", "recipe_coat".
  Status toggle(std::string_view name);
  /// Shows a panel by name ("filter", "texture", "shape", "recipe").
  Status show(std::string_view panel);
  /// The same by value (the tab bar's pick).
  void show(StudioPanel panel) { panel_ = panel; }
  /// Reads the recipe at `path` in place of the current one (horse 0 of the same seed): the
  /// recipe's own message when it cannot, and the state is unchanged then.
  Status load_recipe(const std::filesystem::path& path);

  /// What a recipe must pass besides its own checks to replace the current one (load_recipe, an
  /// edited value): herd studio checks it against the model it has loaded.
  using RecipeCheck = std::function<Status(const systems::Recipe&)>;
  void check_recipes_with(RecipeCheck check) { recipe_check_ = std::move(check); }

  /// Every path set() takes besides the roll's JSON pointers.
  [[nodiscard]] static std::vector<std::string> control_paths();
  /// The number at a path (a JSON pointer: the roll's value; recipe.subsystem: its index, −1 for
  /// auto), if there is one.
  [[nodiscard]] std::optional<double> value(std::string_view path) const;

  /// The coat: the roll's texture modifiers (when RecipeControls::coat), the texture panel's
  /// modifier (when enabled), then the filter over the whole coat (unless it does nothing). The
  /// scene makes it in two parts, recipe_coat() and, over that, studio_layers(): a slider moved
  /// remakes only the second.
  [[nodiscard]] render::TextureVariation coat() const;
  [[nodiscard]] render::TextureVariation recipe_coat() const;
  [[nodiscard]] render::TextureVariation studio_layers() const;
  /// The texture panel's modifier, what View texture shows the mask of (when enabled).
  [[nodiscard]] std::optional<render::TextureModifier> texture_modifier() const;
  /// The skeleton modifier: the roll's, its shape values those of the shape panel.
  [[nodiscard]] const anim::SkeletonModifier& skeleton() const { return roll_.skeleton; }
  /// Changes each time coat() or skeleton() would give something new.
  [[nodiscard]] std::uint64_t coat_revision() const { return coat_revision_; }
  [[nodiscard]] std::uint64_t recipe_coat_revision() const { return recipe_coat_revision_; }
  /// Changes each time texture_modifier() would give something new (its mask, View texture's).
  [[nodiscard]] std::uint64_t texture_revision() const { return texture_revision_; }
  [[nodiscard]] std::uint64_t shape_revision() const { return shape_revision_; }

  /// The edited recipe as JSON (2-space indent, newline-terminated) that load_recipe reads back
  /// as this recipe, for a file in `folder`: mask files are named relative to it.
  [[nodiscard]] std::string recipe_json(const std::filesystem::path& folder) const;

  [[nodiscard]] const FilterControls& filter() const { return filter_; }
  [[nodiscard]] const TextureControls& texture() const { return texture_; }
  [[nodiscard]] const systems::ShapeValues& shape() const { return shape_; }
  [[nodiscard]] const RecipeControls& recipe_controls() const { return recipe_controls_; }
  [[nodiscard]] const ViewControls& view() const { return view_; }
  [[nodiscard]] StudioPanel panel() const { return panel_; }
  [[nodiscard]] const systems::Recipe& recipe() const { return recipe_; }
  [[nodiscard]] const systems::HorseRoll& roll() const { return roll_; }
  [[nodiscard]] int walk_frames() const { return walk_frames_; }
  /// Whether reset_view was pressed since the last take (the scene puts its camera back).
  [[nodiscard]] bool take_view_reset();

  /// Moves the walk (at `frames_per_second` of its cycle, times the speed) and the turntable on
  /// by `seconds`, each as its switch says.
  void advance(double seconds, double frames_per_second);

 private:
  StudioState() = default;
  // The recipe's horse rolled again: from the recipe when `keep_shape` is false (the shape panel
  // takes the roll's shape), else with the shape panel's values.
  void reroll(bool keep_shape);
  Status set_recipe_value(std::string_view pointer, double value);
  Status set_control(std::string_view path, double value);
  Status press_on(StudioPanel panel, std::string_view button);
  // "is no subsystem (auto, one of bay, white, ..., or an index from 0)".
  [[nodiscard]] std::string subsystem_choices() const;

  nlohmann::ordered_json document_;
  std::string source_;
  std::filesystem::path directory_;
  systems::Recipe recipe_;
  systems::HorseRoll roll_;
  FilterControls filter_;
  TextureControls texture_;
  systems::ShapeValues shape_;
  RecipeControls recipe_controls_;
  ViewControls view_;
  StudioPanel panel_ = StudioPanel::filter;
  int walk_frames_ = 1;
  std::uint64_t randomized_ = 0;  // presses of Randomize so far: each draws from its own stream
  std::uint64_t coat_revision_ = 0;
  std::uint64_t recipe_coat_revision_ = 0;
  std::uint64_t texture_revision_ = 0;
  std::uint64_t shape_revision_ = 0;
  bool view_reset_ = false;
  RecipeCheck recipe_check_;
};

}  // namespace herd::scenes
