// `herd parade`: the endless parade (issue 5 §5). With no arguments, nine horses in a window when
// a display exists, headless otherwise, until Esc / the window is closed / SIGINT or SIGTERM.
// `--frames N --out DIR` writes frame_00000.png ... and stats.json.
#include <array>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>

#include "coat_memory.hpp"
#include "commands.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/log.hpp"
#include "output_file.hpp"
#include "output_folder.hpp"
#include "parade.hpp"
#include "parade_report.hpp"
#include "stop_on_signal.hpp"
#include "walk_report.hpp"

namespace herd::cli {
namespace {

using scenes::StopOnSignal;

constexpr std::array<OptionSpec, 25> options = {{
    {"--headless", "", "render offscreen (EGL), even when a display exists"},
    {"--window", "", "open a window (fails without a display)"},
    {"--view", "side|field", "the side view of a few lanes (default), or a wide field from high up"},
    {"--horses", "N", "horses in the parade (default 9; 1000 in the field view)"},
    {"--seed", "S", "run seed: the same seed gives the same parade (default 1)"},
    {"--frames", "N", "stop after N frames (default: endless)"},
    {"--out", "DIR", "write frame_00000.png ... and stats.json to DIR (needs --frames)"},
    {"--model", "FILE.glb", "a skinned glTF with a walk clip (default: the built-in horse)"},
    {"--recipe", "FILE.json", "variation recipe (default: the built-in parade recipe)"},
    clip_option,
    no_foot_lock_option,
    {"--size", "WxH", "frame size in pixels (default 1280x720)"},
    {"--msaa", "N", "samples a pixel, 1, 2, 4 or 8 (default 1): above 1 the edges are antialiased"},
    {"--texture-size", "PX", "the largest coat's edge, a power of two (default 1024)"},
    mask_scale_option,
    coat_format_option,
    {"--texture-budget", "MiB",
     "memory for the coats (default 512): far horses get smaller coats, the farthest step down first"},
    {"--time-scale", "X", "simulated seconds per frame x 30: above 1 horses walk and recycle faster"},
    {"--variations-per-frame", "N", "texture generations a frame may start (default 1)"},
    {"--variation-steps", "N",
     "coat passes a frame may run (default 2): a coat is spread over frames; 0 = whole coats"},
    {"--no-variations", "", "every horse keeps the base coat"},
    {"--lod-error", "PX", "the most pixels a level of detail's error may cover on screen (default 1)"},
    {"--no-lod", "", "every horse draws the full mesh"},
    {"--no-cull", "", "horses outside the view are drawn too"},
    {"--quiet", "", "no status lines"},
}};

std::string frame_name(std::uint64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05llu.png", static_cast<unsigned long long>(frame));
  return name;
}

void print_status(std::ostream& out, const scenes::Parade& parade, const char* prefix) {
  const scenes::ParadeStats stats = parade.stats();
  char line[256];
  std::snprintf(
      line, sizeof line,
      "%sframe %llu: %.1f ms median, %.1f ms p99, %llu recycles, %llu variations, %.0f MiB textures", prefix,
      static_cast<unsigned long long>(stats.frames), stats.frame_ms_median, stats.frame_ms_p99,
      static_cast<unsigned long long>(stats.counters.recycles),
      static_cast<unsigned long long>(stats.counters.variations_generated),
      static_cast<double>(stats.texture_bytes) / (1024.0 * 1024.0));
  out << line << std::endl;
}

int run_parade(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  scenes::ParadeOptions o;
  if (args.has("--headless") && args.has("--window"))
    throw UsageError("--headless and --window exclude each other");
  if (args.has("--headless")) o.display = scenes::DisplayMode::headless;
  if (args.has("--window")) o.display = scenes::DisplayMode::window;
  if (auto view = args.value("--view")) {
    if (*view == "field") {
      o.view = scenes::View::field;
    } else if (*view != "side") {
      throw UsageError("--view: expected side or field, got '" + *view + "'");
    }
  }
  o.horses = static_cast<int>(
      args.integer("--horses", o.view == scenes::View::field ? 1000 : 9, 1, scenes::max_parade_horses));
  o.seed = static_cast<std::uint64_t>(args.integer("--seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  o.frames = static_cast<std::uint64_t>(args.integer("--frames", 0, 1, 100000000));
  if (auto dir = args.value("--out")) {
    if (dir->empty()) throw UsageError("--out: expected a directory");
    if (!args.has("--frames")) throw UsageError("--out needs --frames N (the frames go to DIR)");
    o.out = *dir;
  }
  o.model = path_option(args, "--model");
  o.recipe = path_option(args, "--recipe");
  o.clip = clip_name(args);
  o.foot_lock = !args.has(no_foot_lock_option.name);
  if (const std::optional<scenes::FrameSize> size = frame_size(args)) o.size = *size;
  if (auto samples = args.value("--msaa")) {
    if (*samples != "1" && *samples != "2" && *samples != "4" && *samples != "8")
      throw UsageError("--msaa: expected 1, 2, 4 or 8, got '" + *samples + "'");
    o.samples = std::stoi(*samples);
  }
  o.texture_size = texture_size(args, 0);
  o.mask_scale = mask_scale(args);
  o.coat_format = coat_format(args);
  const double budget_mib = args.number("--texture-budget", 512.0, 0.0, 1024.0 * 1024.0);
  o.texture_budget = static_cast<std::uint64_t>(budget_mib * 1024.0 * 1024.0);
  // A budget that holds no coat of the smallest class is a bad command line (exit 2).
  if (Result<scenes::ParadeCoats> coats =
          scenes::plan_parade_coats(o.texture_size > 0 ? o.texture_size : scenes::auto_texture_size, o.horses,
                                    o.texture_budget, o.coat_format);
      !coats) {
    // "texture budget: 0.5 MiB (...) holds no ..." as "--texture-budget 0.5 MiB (...) holds no ...".
    const std::string& reason = coats.error().message;
    throw UsageError("--texture-budget " + reason.substr(reason.find(": ") + 2));
  }
  o.time_scale = args.number("--time-scale", 1.0, 0.001, 1000.0);
  o.budget.max_per_frame = static_cast<int>(args.integer("--variations-per-frame", 1, 0, 64));
  o.budget.steps_per_frame =
      static_cast<int>(args.integer("--variation-steps", o.budget.steps_per_frame, 0, 1024));
  o.variations = !args.has("--no-variations");
  o.lod_error = static_cast<float>(args.number("--lod-error", 1.0, 0.001, 1000.0));
  o.lod = !args.has("--no-lod");
  o.cull = !args.has("--no-cull");
  const bool quiet = args.has("--quiet");
  // A window shows the frames; reading them back is only needed to save them.
  o.capture = o.display == scenes::DisplayMode::headless || !o.out.empty();

  render::StderrLogger logger(render::LogLevel::warning);
  Result<std::unique_ptr<scenes::Parade>> created = scenes::Parade::create(o, logger);
  if (!created) {
    err << "herd parade: " << created.error().message << '\n';
    return 1;
  }
  scenes::Parade& parade = **created;
  const scenes::ParadeOptions& resolved = parade.options();

  // The output folder appears only now that everything checked out, and only complete.
  std::optional<scenes::OutputFolder> frames;
  if (!o.out.empty()) {
    Result<scenes::OutputFolder> opened = scenes::OutputFolder::open(o.out);
    if (!opened) {
      err << "herd parade: " << opened.error().message << '\n';
      return 1;
    }
    frames.emplace(std::move(*opened));
  }
  const auto fail = [&](const std::string& message) {
    err << "herd parade: " << message << '\n';
    return 1;  // `frames`, if any, removes its partial folder
  };

  if (!quiet) {
    out << "herd parade: " << resolved.horses << " horses, " << to_string(resolved.display) << ", "
        << resolved.size.width << "x" << resolved.size.height << ", textures " << resolved.texture_size
        << "px " << render::to_string(resolved.coat_format) << " on " << parade.context_info().renderer
        << (o.frames == 0 ? " (endless: Ctrl-C to stop)" : "") << std::endl;
    out << "herd parade: " << parade.model_name() << " "
        << scenes::walk_note(parade.clip_name(), parade.foot_lock()) << std::endl;
  }
  StopOnSignal signals;
  auto last_status = std::chrono::steady_clock::now();
  std::uint64_t frame = 0;
  while ((o.frames == 0 || frame < o.frames) && !signals.stopped() && !parade.should_close()) {
    Result<scenes::FrameTimings> step = parade.step();
    if (!step) return fail(step.error().message);
    if (frames) {
      const std::filesystem::path file = frames->path() / frame_name(frame);
      if (Status written = render::write_image(parade.last_frame(), file); !written) {
        return fail(written.error().message);
      }
    }
    ++frame;
    const auto now = std::chrono::steady_clock::now();
    if (!quiet && now - last_status >= std::chrono::seconds(2)) {
      print_status(out, parade, "herd parade: ");
      last_status = now;
    }
  }
  if (frames) {
    if (Status written =
            scenes::write_text_file(frames->path() / "stats.json", scenes::parade_report_json(parade) + "\n");
        !written)
      return fail(written.error().message);
    if (Status committed = frames->commit(); !committed) return fail(committed.error().message);
  }
  if (!quiet) {
    print_status(out, parade, signals.stopped() ? "herd parade: stopped by signal, " : "herd parade: done, ");
    if (!o.out.empty())
      out << "herd parade: wrote " << frame << " frames and stats.json to " << o.out.string() << '\n';
  }
  return 0;
}

}  // namespace

const Command& parade_command() {
  static const Command command{
      "parade",
      "the endless parade: horses walking across the screen, each one different",
      "",
      "Runs the parade: horses (9 by default) walk across a side view in three lanes; one that\n"
      "leaves the scene comes back as a new horse, with a fresh coat made on the GPU and a fresh\n"
      "shape. With no arguments it runs forever, in a window when a display exists (Esc or closing\n"
      "the window stops it; drag to orbit the view, wheel to zoom, R or Home to put it back),\n"
      "headless otherwise (SIGINT/SIGTERM stops it; a status line every 2 s).\n"
      "--frames N stops after N frames; with --out DIR it writes every frame as frame_00000.png ...\n"
      "and stats.json (frame time median and p99, variations generated, recycles, texture memory,\n"
      "the options and the renderer). DIR's files appear once the run ends (stopped by a signal\n"
      "too); a run that fails leaves DIR as it was. The same --seed gives the same frames.\n"
      "--view field shows a plain of 1,000 horses from high up. Each horse draws the coarsest level\n"
      "of detail whose error covers at most --lod-error pixels, and none when it is out of view.\n"
      "Coats come in sizes from --texture-size down to an eighth of it, each horse's following how\n"
      "large it is drawn, all within --texture-budget; --coat-format bc1 or bc7 keeps them\n"
      "compressed (an eighth or a quarter of RGBA8's memory). A bad recipe, model or size is one\n"
      "error line and exit status 1, with nothing written.",
      options,
      0,
      &run_parade,
  };
  return command;
}

}  // namespace herd::cli
