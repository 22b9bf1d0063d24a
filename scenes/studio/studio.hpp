#pragma once
// herd studio (issue 19): the thesis' three tuning demos and a recipe workbench, live, in a GLFW
// window with Dear ImGui on the same GL 4.5 context as the pipeline. The state is
// studio_state.hpp, the horse studio_scene.hpp, the panels studio_ui.hpp, scripts
// studio_script.hpp; this file is the loop. The command line is scenes/commands/command_studio.cpp.

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>

#include "herd/anim/result.hpp"
#include "herd/render/log.hpp"

namespace herd::scenes {

/// What `herd studio` runs.
struct StudioOptions {
  std::string model;        ///< glTF file; empty: the built-in horse
  std::string recipe;       ///< recipe file; empty: the built-in parade recipe
  std::string clip;         ///< the clip to walk; empty: the recipe's, else the rule
  bool foot_lock = true;    ///< hold an in-place walk's feet on the ground
  int texture_size = 1024;  ///< the coat's edge, already checked
  int width = 1280;         ///< the window
  int height = 720;
  std::filesystem::path script;  ///< a studio script to run, then exit; empty: interactive
  std::filesystem::path out;     ///< where screenshots, recipes and horses go (empty: the current folder)
  bool stats = false;            ///< write OUT/stats.json (frame times, coat latency) at the end
};

/// What a run did.
struct StudioOutcome {
  std::uint64_t frames = 0;
  double frame_ms_median = 0.0;  ///< every frame
  double frame_ms_p99 = 0.0;
  double drag_frame_ms_median = 0.0;  ///< frames that made a new coat (a slider dragged)
  double drag_frame_ms_p99 = 0.0;
  std::uint64_t coats = 0;  ///< coats made
  double coat_ms_median = 0.0;
  int coat_latency_frames = 0;  ///< most frames from a change of the coat to its showing
};

/// Runs the studio. With a script: the script is read and checked whole (every line against a
/// copy of the state) before the window opens, so a bad line writes nothing; it is one Error
/// "FILE:LINE: reason". An Error also for a bad model or recipe, or no display.
[[nodiscard]] Result<StudioOutcome> run_studio(const StudioOptions& options, render::Logger& logger,
                                               std::ostream& err);

}  // namespace herd::scenes
