#include "studio_script.hpp"

#include <array>
#include <charconv>
#include <filesystem>
#include <utility>

namespace herd::scenes {
namespace {

struct VerbSpec {
  std::string_view word;
  ScriptVerb verb;
  std::size_t arguments;
  std::string_view usage;
};

constexpr std::array<VerbSpec, 10> verbs = {{
    {"set", ScriptVerb::set, 2, "set PATH VALUE"},
    {"drag", ScriptVerb::drag, 4, "drag PATH FROM TO FRAMES"},
    {"press", ScriptVerb::press, 1, "press NAME"},
    {"toggle", ScriptVerb::toggle, 1, "toggle NAME"},
    {"panel", ScriptVerb::panel, 1, "panel NAME"},
    {"load_recipe", ScriptVerb::load_recipe, 1, "load_recipe FILE.json"},
    {"frames", ScriptVerb::frames, 1, "frames N"},
    {"screenshot", ScriptVerb::screenshot, 1, "screenshot FILE.png"},
    {"save_recipe", ScriptVerb::save_recipe, 1, "save_recipe FILE.json"},
    {"export", ScriptVerb::export_horse, 1, "export DIR"},
}};

std::vector<std::string> words_of(std::string_view line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.emplace_back(line.substr(start, i - start));
  }
  return words;
}

// A name for a file in the output folder: relative, not climbing out of it, with `extension`
// (none for a folder).
Status check_output_name(std::string_view text, std::string_view extension) {
  const std::filesystem::path path(text);
  if (path.is_absolute())
    return Error{"'" + std::string(text) + "' is absolute; files go in the output folder (--out)"};
  for (const std::filesystem::path& part : path) {
    if (part == "..") return Error{"'" + std::string(text) + "' leaves the output folder (--out)"};
  }
  if (!extension.empty() && path.extension() != extension) {
    return Error{"'" + std::string(text) + "' does not end in " + std::string(extension)};
  }
  if (path.filename().empty() || path.filename() == ".")
    return Error{"'" + std::string(text) + "' names no file"};
  return Ok{};
}

Result<int> parse_count(std::string_view text) {
  int n = 0;
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, n);
  if (ec != std::errc() || stop != end || n < 1 || n > max_script_frames) {
    return Error{"'" + std::string(text) + "' is not a whole number from 1 to " +
                 std::to_string(max_script_frames)};
  }
  return n;
}

Result<double> parse_value(std::string_view text) {
  double x = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, x);
  if (ec != std::errc() || stop != end || text.empty())
    return Error{"'" + std::string(text) + "' is not a number"};
  return x;
}

std::string at_line(std::string_view name, int line) {
  return std::string(name) + ":" + std::to_string(line) + ": ";
}

}  // namespace

Result<std::vector<ScriptAction>> parse_studio_script(std::string_view text, std::string_view name) {
  std::vector<ScriptAction> actions;
  int line = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view content = text.substr(start, end - start);
    start = end + 1;
    ++line;
    if (!content.empty() && content.back() == '\r') content.remove_suffix(1);
    std::vector<std::string> words = words_of(content);
    if (words.empty() || words[0].starts_with('#')) continue;
    const std::string where = at_line(name, line);
    const VerbSpec* spec = nullptr;
    for (const VerbSpec& v : verbs) spec = v.word == words[0] ? &v : spec;
    if (spec == nullptr) {
      return Error{
          where + "unknown action '" + words[0] +
          "' (set, drag, press, toggle, panel, load_recipe, frames, screenshot, save_recipe, export)"};
    }
    if (words.size() - 1 != spec->arguments)
      return Error{where + "expected '" + std::string(spec->usage) + "'"};
    ScriptAction action{line, spec->verb, std::vector<std::string>(words.begin() + 1, words.end()), 0};
    Status checked = Ok{};
    switch (action.verb) {
      case ScriptVerb::frames:
      case ScriptVerb::drag: {
        Result<int> n = parse_count(action.arguments.back());
        if (!n) return Error{where + std::string(spec->word) + ": " + n.error().message};
        action.count = *n;
        if (action.verb == ScriptVerb::drag) {
          Result<double> from = parse_value(action.arguments[1]);
          Result<double> to = from ? parse_value(action.arguments[2]) : from;
          if (!to) return Error{where + "drag: " + to.error().message};
          action.from = *from;
          action.to = *to;
        }
        break;
      }
      case ScriptVerb::screenshot:
        checked = check_output_name(action.arguments[0], ".png");
        break;
      case ScriptVerb::save_recipe:
        checked = check_output_name(action.arguments[0], ".json");
        break;
      case ScriptVerb::export_horse:
        checked = check_output_name(action.arguments[0], "");
        break;
      default:
        break;
    }
    if (!checked) return Error{where + std::string(spec->word) + ": " + checked.error().message};
    actions.push_back(std::move(action));
  }
  return actions;
}

double drag_value(const ScriptAction& drag, int frame) {
  if (drag.count <= 1) return drag.to;
  return drag.from + (drag.to - drag.from) * static_cast<double>(frame) / static_cast<double>(drag.count - 1);
}

Status apply_script_action(StudioState& state, const ScriptAction& action) {
  const std::vector<std::string>& a = action.arguments;
  switch (action.verb) {
    case ScriptVerb::set:
      return state.set(a[0], a[1]);
    case ScriptVerb::drag:
      return state.set(a[0], action.from);
    case ScriptVerb::press:
      return state.press(a[0]);
    case ScriptVerb::toggle:
      return state.toggle(a[0]);
    case ScriptVerb::panel:
      return state.show(a[0]);
    case ScriptVerb::load_recipe:
      return state.load_recipe(a[0]);
    default:
      return Ok{};
  }
}

Status check_studio_script(const StudioState& state, const std::vector<ScriptAction>& actions,
                           std::string_view name) {
  StudioState scratch = state;
  for (const ScriptAction& action : actions) {
    Status applied = apply_script_action(scratch, action);
    // Both ends of a drag are values a slider must reach.
    if (applied && action.verb == ScriptVerb::drag) applied = scratch.set(action.arguments[0], action.to);
    if (!applied) return Error{at_line(name, action.line) + applied.error().message};
  }
  return Ok{};
}

}  // namespace herd::scenes
