// `herd studio`: the thesis' tuning demos (a colour filter, a procedural texture, the shape) and a
// recipe workbench on one horse, live in a window; with --script, a run of UI actions that writes
// screenshots, recipes and horses, then exits. This file reads the command line; the studio is
// scenes/studio/studio.hpp.
#include <cstdio>
#include <ostream>
#include <string>

#include "commands.hpp"
#include "herd/render/log.hpp"
#include "studio.hpp"

namespace herd::cli {
namespace {

constexpr int default_texture_size = 1024;

constexpr OptionSpec options[] = {
    {"--model", "FILE.glb", "skinned, textured glTF model with a walk (default: the built-in horse)"},
    {"--recipe", "FILE.json", "variation recipe (default: the built-in parade recipe)"},
    clip_option,
    no_foot_lock_option,
    {"--texture-size", "PX", "the coat's edge, a power of two (default 1024)"},
    {"--size", "WxH", "window size in pixels (default 1280x720)"},
    {"--script", "FILE", "run the UI actions in FILE (one a line), then exit; see the README"},
    {"--out", "DIR", "where screenshots, saved recipes and exported horses go (default: the current folder)"},
    {"--stats", "", "with --script: write DIR/stats.json, frame times and the coat's latency"},
};

int run_studio_command(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  scenes::StudioOptions options;
  options.model = path_option(args, "--model");
  options.recipe = path_option(args, "--recipe");
  options.clip = clip_name(args);
  options.foot_lock = !args.has(no_foot_lock_option.name);
  options.texture_size = texture_size(args, default_texture_size);
  if (const std::optional<scenes::FrameSize> size = frame_size(args)) {
    options.width = size->width;
    options.height = size->height;
  }
  options.script = path_option(args, "--script");
  options.out = path_option(args, "--out", "folder");
  options.stats = args.has("--stats");
  if (options.stats && options.script.empty()) throw UsageError("--stats: only with --script");

  render::StderrLogger logger(render::LogLevel::warning);
  Result<scenes::StudioOutcome> outcome = scenes::run_studio(options, logger, err);
  if (!outcome) {
    err << "herd studio: " << outcome.error().message << '\n';
    return 1;
  }
  if (!options.script.empty()) {
    char figures[160];
    std::snprintf(figures, sizeof figures,
                  "%llu frames, median %.1f ms (%.1f ms while the coat changed), %llu coats",
                  static_cast<unsigned long long>(outcome->frames), outcome->frame_ms_median,
                  outcome->drag_frame_ms_median, static_cast<unsigned long long>(outcome->coats));
    out << "herd studio: ran " << options.script.string() << ": " << figures << '\n';
  }
  return 0;
}

}  // namespace

const Command& studio_command() {
  static const Command command{
      "studio",
      "tune a horse by hand: colour filter, procedural texture, shape, recipe",
      "",
      "Opens a window with one horse walking on a turntable and four panels: a colour filter over\n"
      "the whole coat, one procedural texture (frequency, displacement, threshold, sharpness,\n"
      "distortion, bounds; View texture shows the coat and its mask flat), the shape values\n"
      "(height, weight, tail; Show skeleton), and the recipe (roll horse N of a seed, pick a\n"
      "subsystem, edit any rolled value, save the recipe, export the horse as GLB + PNG). Drag to\n"
      "orbit, wheel to zoom, R to reset the view, Esc to quit. Every change goes through the real\n"
      "texture variator and skeleton modifier. --script FILE runs the same controls from a file,\n"
      "one action a line (set PATH VALUE, drag PATH FROM TO FRAMES, press NAME, toggle NAME,\n"
      "panel NAME, load_recipe FILE, frames N, screenshot FILE.png, save_recipe FILE.json,\n"
      "export DIR), checked whole before the window opens; a bad line is one error naming it.\n"
      "Needs a display (xvfb-run gives one).",
      options,
      0,
      run_studio_command,
  };
  return command;
}

}  // namespace herd::cli
