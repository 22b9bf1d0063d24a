#pragma once
// Studio scripts: UI actions one a line, run through the same calls the widgets make
// (StudioState::set, press, toggle, show), then the frames and the files:
//   set PATH VALUE            a control or a recipe value (a JSON pointer), as a slider sets it
//   drag PATH FROM TO FRAMES  a slider dragged from FROM to TO over FRAMES frames, one value each
//   press NAME                randomize, clear, PANEL.randomize, PANEL.clear, next_horse, ...
//   toggle NAME               rotate, skeleton, view_texture, walk, horse, recipe_coat
//   panel NAME                filter, texture, shape, recipe
//   load_recipe FILE.json     another recipe
//   frames N                  N frames drawn
//   screenshot FILE.png       the window as it shows now (UI included)
//   save_recipe FILE.json     the edited recipe
//   export DIR                the horse as herd vary writes it: DIR/horse.png and DIR/horse.glb
// Blank lines and lines starting with # are skipped. Files are named relative to the output
// folder (--out). parse_studio_script checks the form of every line; check_studio_script runs
// the whole script on a copy of the state, so a line the state refuses stops the run before a
// window opens and before any file is written.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "herd/anim/result.hpp"
#include "studio_state.hpp"

namespace herd::scenes {

/// What a script line does.
enum class ScriptVerb : std::uint8_t {
  set,
  drag,
  press,
  toggle,
  panel,
  load_recipe,
  frames,
  screenshot,
  save_recipe,
  export_horse
};

/// One line of a script.
struct ScriptAction {
  int line = 0;  ///< 1-based, for messages
  ScriptVerb verb = ScriptVerb::frames;
  std::vector<std::string> arguments;  ///< as written
  int count = 0;                       ///< frames, drag: the number of frames
  double from = 0.0;                   ///< drag: the first value and the last
  double to = 0.0;
};

/// Frames one `frames` or `drag` line may ask for at most.
inline constexpr int max_script_frames = 100000;

/// The lines of `text` as actions. An Error "NAME:LINE: reason" for an unknown action, a wrong
/// number of arguments, a count that is not a whole number from 1 to max_script_frames, a file
/// name that is absolute, leaves the output folder or has the wrong extension.
[[nodiscard]] Result<std::vector<ScriptAction>> parse_studio_script(std::string_view text,
                                                                    std::string_view name);

/// Applies one action's change to `state` (set, drag's first value, press, toggle, panel,
/// load_recipe); the rest change nothing there. An Error is the state's message.
Status apply_script_action(StudioState& state, const ScriptAction& action);

/// Runs `actions` on a copy of `state`: an Error "NAME:LINE: reason" at the first the state
/// refuses (every value of a drag is checked).
[[nodiscard]] Status check_studio_script(const StudioState& state, const std::vector<ScriptAction>& actions,
                                         std::string_view name);

/// The value a drag sets on its `frame` (0 .. count−1): FROM to TO evenly.
[[nodiscard]] double drag_value(const ScriptAction& drag, int frame);

}  // namespace herd::scenes
