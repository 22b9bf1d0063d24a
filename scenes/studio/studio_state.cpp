#include "studio_state.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

#include "herd/systems/random.hpp"

namespace herd::scenes {
namespace {

using systems::Range;
namespace domains = systems::field_domains;

constexpr std::array<std::string_view, studio_panel_count> panel_names = {"filter", "texture", "shape",
                                                                          "recipe"};
constexpr std::array<char, 3> axis_names = {'x', 'y', 'z'};

// The limits of the controls that are no recipe field.
constexpr Range speed_domain{0.0, 4.0};
constexpr Range degrees_domain{-360.0, 360.0};
constexpr Range seed_domain{0.0, 9007199254740992.0};  // 2^53: every integer a double holds exactly

// Where Randomize draws from (the demos' own ranges; the shape panel draws the recipe's shape).
constexpr Range random_lightness{-0.6, 0.6};
constexpr Range random_saturation{-0.5, 0.5};
constexpr Range random_frequency{0.8, 4.0};
constexpr Range random_displacement{0.0, 200.0};
constexpr Range random_threshold{0.0, 0.5};
constexpr Range random_sharpness{2.0, 10.0};
constexpr Range random_distortion{0.0, 0.5};

// A quarter turn in 3 seconds.
constexpr double turn_degrees_per_second = 30.0;

// The path's number: the whole text must be one finite number.
Result<double> parse_number(std::string_view path, std::string_view text) {
  double x = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, x);
  if (ec != std::errc() || stop != end || !std::isfinite(x) || text.empty()) {
    return Error{std::string(path) + ": '" + std::string(text) + "' is not a number"};
  }
  return x;
}

Status in_domain(std::string_view path, double x, Range domain) {
  if (Status inside = systems::check_in_domain(x, domain); !inside) {
    return Error{std::string(path) + ": " + inside.error().message};
  }
  return Ok{};
}

Result<StudioPanel> panel_named(std::string_view name) {
  for (int p = 0; p < studio_panel_count; ++p) {
    if (panel_names[static_cast<std::size_t>(p)] == name) return static_cast<StudioPanel>(p);
  }
  return Error{"unknown panel '" + std::string(name) + "' (filter, texture, shape or recipe)"};
}

float draw(systems::Rng& rng, Range range) { return static_cast<float>(rng.uniform(range.min, range.max)); }

// A control: its path and its domain.
struct Control {
  std::string_view path;
  Range domain;
};

// Every number control but the per-axis ones, which follow from texture_axes.
constexpr std::array<Control, 13> float_controls = {{
    {"filter.lightness", domains::lightness},
    {"filter.saturation", domains::saturation},
    {"texture.threshold", domains::threshold},
    {"texture.sharpness", domains::sharpness},
    {"texture.distortion", domains::distortion},
    {"texture.falloff", domains::falloff},
    {"texture.lightness", domains::lightness},
    {"texture.saturation", domains::saturation},
    {"shape.height", domains::shape},
    {"shape.weight", domains::shape},
    {"shape.tail", domains::shape},
    {"view.speed", speed_domain},
    {"view.turn", degrees_domain},
}};

// The texture's vectors: "texture.NAME" sets every axis, "texture.NAME.x" one.
constexpr std::array<Control, 4> texture_axes = {{
    {"texture.frequency", domains::frequency},
    {"texture.displacement", domains::displacement},
    {"texture.bounds_min", domains::bound},
    {"texture.bounds_max", domains::bound},
}};

// The other controls: flags, integers, the frame.
constexpr std::array<std::string_view, 6> other_controls = {
    "texture.enabled", "recipe.coat", "recipe.seed", "recipe.horse", "recipe.subsystem", "view.frame"};

}  // namespace

std::string_view to_string(StudioPanel panel) { return panel_names[static_cast<std::size_t>(panel)]; }

render::ProceduralTexture TextureControls::default_texture() {
  render::ProceduralTexture t;
  t.frequency = glm::vec3(3.0f);
  t.displacement = glm::vec3(0.0f);
  t.threshold = 0.25f;
  t.sharpness = 6.0f;
  t.distortion = 0.0f;
  t.bounds_min = glm::vec3(static_cast<float>(domains::bound.min));
  t.bounds_max = glm::vec3(static_cast<float>(domains::bound.max));
  t.bounds_falloff = 0.1f;
  return t;
}

Result<StudioState> StudioState::create(std::string document, std::string source,
                                        std::filesystem::path directory, int walk_frames) {
  Result<systems::Recipe> recipe = systems::parse_recipe(document, source, directory);
  if (!recipe) return recipe.error();
  return create(std::move(document), std::move(*recipe), std::move(directory), walk_frames);
}

StudioState StudioState::create(std::string document, systems::Recipe recipe, std::filesystem::path directory,
                                int walk_frames) {
  StudioState state;
  // The recipe parsed, so the JSON does.
  state.document_ = nlohmann::ordered_json::parse(document);
  state.source_ = recipe.source;
  state.directory_ = std::move(directory);
  state.recipe_ = std::move(recipe);
  state.walk_frames_ = walk_frames > 0 ? walk_frames : 1;
  state.reroll(false);
  return state;
}

Result<StudioState> StudioState::builtin(int walk_frames) {
  return create(std::string(systems::builtin_recipe_json()), std::string(systems::builtin_recipe_name), {},
                walk_frames);
}

Result<StudioState> StudioState::load(const std::filesystem::path& path, int walk_frames) {
  Result<std::string> text = systems::read_recipe_file(path);
  if (!text) return text.error();
  return create(std::move(*text), path.string(), path.parent_path(), walk_frames);
}

Status StudioState::load_recipe(const std::filesystem::path& path) {
  Result<StudioState> loaded = load(path, walk_frames_);
  if (!loaded) return loaded.error();
  if (recipe_check_) {
    if (Status fits = recipe_check_(loaded->recipe_); !fits) return fits;
  }
  document_ = std::move(loaded->document_);
  source_ = std::move(loaded->source_);
  directory_ = std::move(loaded->directory_);
  recipe_ = std::move(loaded->recipe_);
  recipe_controls_.horse = 0;
  recipe_controls_.subsystem.reset();
  reroll(false);
  return Ok{};
}

void StudioState::reroll(bool keep_shape) {
  systems::RollOverrides overrides;
  overrides.subsystem = recipe_controls_.subsystem;
  if (keep_shape) overrides.shape = shape_;
  roll_ = systems::roll_horse(recipe_, systems::horse_seed(recipe_controls_.seed, recipe_controls_.horse),
                              overrides);
  shape_ = roll_.shape;
  // Held shape values change the skeleton only: the coat's values are drawn as before.
  if (!keep_shape) {
    ++recipe_coat_revision_;
    ++coat_revision_;
  }
  ++shape_revision_;
}

std::string StudioState::subsystem_choices() const {
  std::string names;
  for (const systems::Subsystem& subsystem : recipe_.subsystems) {
    if (!names.empty()) names += ", ";
    names += subsystem.name;
  }
  return "is no subsystem (auto, one of " + names + ", or an index from 0)";
}

std::vector<std::string> StudioState::control_paths() {
  std::vector<std::string> paths;
  for (const Control& c : float_controls) paths.emplace_back(c.path);
  for (const Control& c : texture_axes) {
    paths.emplace_back(c.path);
    for (const char axis : axis_names) paths.push_back(std::string(c.path) + '.' + axis);
  }
  for (const std::string_view c : other_controls) paths.emplace_back(c);
  return paths;
}

Status StudioState::set(std::string_view path, std::string_view text) {
  if (path == "recipe.subsystem") {
    // By name, "auto" (chosen by weight), or by index.
    if (text == "auto") return set(path, -1.0);
    for (std::size_t i = 0; i < recipe_.subsystems.size(); ++i) {
      if (recipe_.subsystems[i].name == text) return set(path, static_cast<double>(i));
    }
    if (!parse_number(path, text))
      return Error{std::string(path) + ": '" + std::string(text) + "' " + subsystem_choices()};
  }
  Result<double> x = parse_number(path, text);
  if (!x) return x.error();
  return set(path, *x);
}

Status StudioState::set(std::string_view path, double value) {
  if (!std::isfinite(value)) return Error{std::string(path) + ": not a finite number"};
  if (path.starts_with('/')) return set_recipe_value(path, value);
  return set_control(path, value);
}

Status StudioState::set_control(std::string_view path, double value) {
  const auto as_flag = [&](std::string_view name) -> Result<bool> {
    if (Status inside = in_domain(name, value, domains::flag); !inside) return inside.error();
    return value >= 0.5;
  };
  const auto as_integer = [&](std::string_view name, Range domain) -> Result<std::uint64_t> {
    if (Status inside = in_domain(name, value, domain); !inside) return inside.error();
    if (value != std::floor(value))
      return Error{std::string(name) + ": " + systems::format_number(value) + " is not a whole number"};
    return static_cast<std::uint64_t>(value);
  };

  if (path == "texture.enabled") {
    Result<bool> on = as_flag(path);
    if (!on) return on.error();
    texture_.enabled = *on;
    ++texture_revision_;
    ++coat_revision_;
    return Ok{};
  }
  if (path == "recipe.coat") {
    Result<bool> on = as_flag(path);
    if (!on) return on.error();
    recipe_controls_.coat = *on;
    ++recipe_coat_revision_;
    ++coat_revision_;
    return Ok{};
  }
  if (path == "recipe.seed" || path == "recipe.horse") {
    Result<std::uint64_t> n = as_integer(path, seed_domain);
    if (!n) return n.error();
    (path == "recipe.seed" ? recipe_controls_.seed : recipe_controls_.horse) = *n;
    panel_ = StudioPanel::recipe;
    reroll(false);
    return Ok{};
  }
  if (path == "recipe.subsystem") {
    const Range domain{-1.0, static_cast<double>(recipe_.subsystems.size()) - 1.0};
    if (value != std::floor(value) || value < domain.min || value > domain.max) {
      return Error{std::string(path) + ": " + systems::format_number(value) + " " + subsystem_choices()};
    }
    recipe_controls_.subsystem =
        value < 0.0 ? std::nullopt : std::optional<std::size_t>(static_cast<std::size_t>(value));
    panel_ = StudioPanel::recipe;
    reroll(false);
    return Ok{};
  }
  if (path == "view.frame") {
    if (Status inside = in_domain(path, value, Range{0.0, static_cast<double>(walk_frames_ - 1)}); !inside)
      return inside;
    view_.frame = static_cast<float>(value);
    return Ok{};
  }

  for (const Control& c : texture_axes) {
    if (!path.starts_with(c.path)) continue;
    const std::string_view rest = path.substr(c.path.size());
    int axis = -1;  // every axis
    if (!rest.empty()) {
      if (rest.size() != 2 || rest[0] != '.') continue;
      for (int a = 0; a < 3; ++a) axis = rest[1] == axis_names[static_cast<std::size_t>(a)] ? a : axis;
      if (axis < 0) continue;
    }
    if (Status inside = in_domain(path, value, c.domain); !inside) return inside;
    render::ProceduralTexture& t = texture_.texture;
    glm::vec3& v = c.path == "texture.frequency"      ? t.frequency
                   : c.path == "texture.displacement" ? t.displacement
                   : c.path == "texture.bounds_min"   ? t.bounds_min
                                                      : t.bounds_max;
    for (int a = 0; a < 3; ++a) {
      if (axis < 0 || axis == a) v[a] = static_cast<float>(value);
    }
    texture_.enabled = true;
    panel_ = StudioPanel::texture;
    ++texture_revision_;
    ++coat_revision_;
    return Ok{};
  }

  for (const Control& c : float_controls) {
    if (c.path != path) continue;
    if (Status inside = in_domain(path, value, c.domain); !inside) return inside;
    const auto x = static_cast<float>(value);
    if (path == "view.speed") {
      view_.speed = x;
    } else if (path == "view.turn") {
      view_.turn_degrees = x;
    } else if (path.starts_with("filter.")) {
      (path == "filter.lightness" ? filter_.lightness : filter_.saturation) = x;
      panel_ = StudioPanel::filter;
      ++coat_revision_;
    } else if (path.starts_with("texture.")) {
      render::ProceduralTexture& t = texture_.texture;
      float& field = path == "texture.threshold"    ? t.threshold
                     : path == "texture.sharpness"  ? t.sharpness
                     : path == "texture.distortion" ? t.distortion
                     : path == "texture.falloff"    ? t.bounds_falloff
                     : path == "texture.lightness"  ? texture_.lightness
                                                    : texture_.saturation;
      field = x;
      texture_.enabled = true;
      panel_ = StudioPanel::texture;
      ++texture_revision_;
      ++coat_revision_;
    } else {
      float& field = path == "shape.height"   ? shape_.height
                     : path == "shape.weight" ? shape_.weight
                                              : shape_.tail;
      field = x;
      panel_ = StudioPanel::shape;
      reroll(true);
    }
    return Ok{};
  }
  return Error{std::string(path) +
               ": no such control (herd studio --help lists them; a recipe value is a "
               "JSON pointer such as /shape/height)"};
}

Status StudioState::set_recipe_value(std::string_view pointer, double value) {
  if (!roll_.value(pointer)) {
    return Error{std::string(pointer) + ": not a value of this horse's roll (" + roll_.subsystem +
                 "); the recipe panel lists them"};
  }
  nlohmann::ordered_json edited = document_;
  nlohmann::ordered_json::json_pointer at;
  try {
    at = nlohmann::ordered_json::json_pointer(std::string(pointer));
    // A flag is written as one, so the recipe reads it as one.
    const bool flag = pointer.ends_with("/enabled");
    if (flag && value != 0.0 && value != 1.0) {
      return Error{std::string(pointer) + ": " + systems::format_number(value) + " is not a flag (0 or 1)"};
    }
    if (flag) {
      edited[at] = value != 0.0;
    } else {
      edited[at] = value;
    }
  } catch (const nlohmann::json::exception& e) {
    return Error{std::string(pointer) + ": " + e.what()};
  }
  Result<systems::Recipe> parsed = systems::parse_recipe(edited.dump(), source_, directory_);
  if (!parsed) return parsed.error();
  if (recipe_check_) {
    if (Status fits = recipe_check_(*parsed); !fits) return fits;
  }
  document_ = std::move(edited);
  recipe_ = std::move(*parsed);
  panel_ = StudioPanel::recipe;
  reroll(false);
  return Ok{};
}

std::optional<double> StudioState::value(std::string_view path) const {
  if (path.starts_with('/')) return roll_.value(path);
  const render::ProceduralTexture& t = texture_.texture;
  for (const Control& c : texture_axes) {
    if (!path.starts_with(c.path)) continue;
    const bool every_axis = path.size() == c.path.size();
    if (!every_axis && (path.size() != c.path.size() + 2 || path[c.path.size()] != '.')) continue;
    const glm::vec3& v = c.path == "texture.frequency"      ? t.frequency
                         : c.path == "texture.displacement" ? t.displacement
                         : c.path == "texture.bounds_min"   ? t.bounds_min
                                                            : t.bounds_max;
    if (every_axis) return v.x;  // what a slider over every axis shows
    for (int a = 0; a < 3; ++a) {
      if (path.back() == axis_names[static_cast<std::size_t>(a)]) return v[a];
    }
  }
  const std::pair<std::string_view, double> known[] = {
      {"filter.lightness", filter_.lightness},
      {"filter.saturation", filter_.saturation},
      {"texture.threshold", t.threshold},
      {"texture.sharpness", t.sharpness},
      {"texture.distortion", t.distortion},
      {"texture.falloff", t.bounds_falloff},
      {"texture.lightness", texture_.lightness},
      {"texture.saturation", texture_.saturation},
      {"texture.enabled", texture_.enabled},
      {"shape.height", shape_.height},
      {"shape.weight", shape_.weight},
      {"shape.tail", shape_.tail},
      {"view.speed", view_.speed},
      {"view.turn", view_.turn_degrees},
      {"view.frame", view_.frame},
      {"recipe.coat", recipe_controls_.coat},
      {"recipe.seed", static_cast<double>(recipe_controls_.seed)},
      {"recipe.horse", static_cast<double>(recipe_controls_.horse)},
      {"recipe.subsystem",
       recipe_controls_.subsystem ? static_cast<double>(*recipe_controls_.subsystem) : -1.0},
  };
  for (const auto& [name, x] : known) {
    if (name == path) return x;
  }
  return std::nullopt;
}

Status StudioState::press(std::string_view name) {
  if (name == "next_horse" || name == "previous_horse") {
    if (name == "previous_horse" && recipe_controls_.horse == 0)
      return Error{"previous_horse: already at horse 0"};
    if (name == "next_horse") {
      ++recipe_controls_.horse;
    } else {
      --recipe_controls_.horse;
    }
    panel_ = StudioPanel::recipe;
    reroll(false);
    return Ok{};
  }
  if (name == "reset_view") {
    view_.turn_degrees = 0.0f;
    view_reset_ = true;
    return Ok{};
  }
  if (name == "randomize" || name == "clear") return press_on(panel_, name);
  const std::size_t dot = name.find('.');
  if (dot != std::string_view::npos) {
    Result<StudioPanel> panel = panel_named(name.substr(0, dot));
    if (!panel) return Error{std::string(name) + ": " + panel.error().message};
    return press_on(*panel, name.substr(dot + 1));
  }
  return Error{
      std::string(name) +
      ": no such button (randomize, clear, PANEL.randomize, PANEL.clear, next_horse, previous_horse, "
      "reset_view)"};
}

Status StudioState::press_on(StudioPanel panel, std::string_view button) {
  const bool randomize = button == "randomize";
  if (!randomize && button != "clear") {
    return Error{std::string(to_string(panel)) + "." + std::string(button) +
                 ": no such button (randomize, clear)"};
  }
  // Each press draws from its own stream of the recipe's seed: a script presses the same way twice.
  systems::Rng rng(
      systems::stream_seed(recipe_controls_.seed, "/studio/randomize/" + std::to_string(randomized_)));
  if (randomize) ++randomized_;
  switch (panel) {
    case StudioPanel::filter:
      filter_ = randomize ? FilterControls{draw(rng, random_lightness), draw(rng, random_saturation)}
                          : FilterControls{};
      ++coat_revision_;
      break;
    case StudioPanel::texture:
      texture_ = TextureControls{};
      if (randomize) {
        render::ProceduralTexture& t = texture_.texture;
        t.frequency = glm::vec3(draw(rng, random_frequency));
        t.displacement = {draw(rng, random_displacement), draw(rng, random_displacement),
                          draw(rng, random_displacement)};
        t.threshold = draw(rng, random_threshold);
        t.sharpness = draw(rng, random_sharpness);
        t.distortion = draw(rng, random_distortion);
        texture_.lightness = draw(rng, random_lightness);
        texture_.saturation = draw(rng, random_saturation);
        texture_.enabled = true;
      }
      ++texture_revision_;
      ++coat_revision_;
      break;
    case StudioPanel::shape:
      // Randomize draws the recipe's own shape rules, as a new horse would get them.
      shape_ = randomize ? systems::roll_horse(recipe_, rng.next_u64()).shape : systems::ShapeValues{};
      reroll(true);
      break;
    case StudioPanel::recipe:
      if (randomize) {
        recipe_controls_.seed = rng.next_u64() >> 11;  // within seed_domain
        recipe_controls_.horse = 0;
      } else {
        recipe_controls_ = RecipeControls{};
      }
      reroll(false);
      break;
  }
  panel_ = panel;
  return Ok{};
}

Status StudioState::toggle(std::string_view name) {
  bool* flag = name == "rotate"         ? &view_.rotate
               : name == "skeleton"     ? &view_.skeleton
               : name == "view_texture" ? &view_.view_texture
               : name == "walk"         ? &view_.walk
               : name == "horse"        ? &view_.horse
               : name == "recipe_coat"  ? &recipe_controls_.coat
                                        : nullptr;
  if (flag == nullptr) {
    return Error{std::string(name) +
                 ": no such switch (rotate, skeleton, view_texture, walk, horse, recipe_coat)"};
  }
  *flag = !*flag;
  if (flag == &recipe_controls_.coat) {
    ++recipe_coat_revision_;
    ++coat_revision_;
  }
  return Ok{};
}

Status StudioState::show(std::string_view panel) {
  Result<StudioPanel> found = panel_named(panel);
  if (!found) return found.error();
  show(*found);
  return Ok{};
}

bool StudioState::take_view_reset() { return std::exchange(view_reset_, false); }

void StudioState::advance(double seconds, double frames_per_second) {
  if (view_.walk) {
    const double frames =
        std::fmod(view_.frame + seconds * frames_per_second * view_.speed, static_cast<double>(walk_frames_));
    view_.frame = static_cast<float>(frames < 0.0 ? frames + walk_frames_ : frames);
  }
  if (view_.rotate) {
    view_.turn_degrees =
        static_cast<float>(std::fmod(view_.turn_degrees + seconds * turn_degrees_per_second, 360.0));
  }
}

render::TextureVariation StudioState::coat() const {
  render::TextureVariation coat = recipe_coat();
  for (render::TextureModifier& layer : studio_layers().modifiers) coat.modifiers.push_back(std::move(layer));
  return coat;
}

render::TextureVariation StudioState::recipe_coat() const {
  return recipe_controls_.coat ? roll_.texture : render::TextureVariation{};
}

render::TextureVariation StudioState::studio_layers() const {
  render::TextureVariation layers;
  if (std::optional<render::TextureModifier> spots = texture_modifier())
    layers.modifiers.push_back(std::move(*spots));
  // A filter that changes nothing is left out, so Clear gives back the coat bit for bit.
  if (filter_.lightness != 0.0f || filter_.saturation != 0.0f) {
    render::TextureModifier whole;
    whole.lightness = filter_.lightness;
    whole.saturation = filter_.saturation;
    layers.modifiers.push_back(std::move(whole));
  }
  return layers;
}

std::optional<render::TextureModifier> StudioState::texture_modifier() const {
  if (!texture_.enabled) return std::nullopt;
  render::TextureModifier spots;
  spots.lightness = texture_.lightness;
  spots.saturation = texture_.saturation;
  spots.procedural.push_back(texture_.texture);
  return spots;
}

std::string StudioState::recipe_json(const std::filesystem::path& folder) const {
  nlohmann::ordered_json out = document_;
  // Mask files are named from the file's own folder, as load_recipe resolves them.
  for (const systems::ImageMaskFile& mask : recipe_.image_masks) {
    std::error_code ec;
    const std::filesystem::path absolute_folder = std::filesystem::absolute(folder, ec);
    std::filesystem::path name =
        std::filesystem::relative(std::filesystem::absolute(mask.file, ec), absolute_folder, ec);
    if (ec || name.empty()) name = std::filesystem::absolute(mask.file, ec);
    out[nlohmann::ordered_json::json_pointer(mask.path)] = name.generic_string();
  }
  return out.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace herd::scenes
