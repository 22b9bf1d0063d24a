// `herd vary --count N --out DIR`: N horses of a run, each as its coat texture (PNG) and as a GLB
// with its own skeleton shape and the walk as it plays it, plus report.json with the rolls and
// the time each variation took. Horse i is serial i of the run, rolled exactly as the parade
// rolls it, so `herd vary --seed S` shows the parade's horses of seed S. This file reads the
// command line; the run is scenes/vary/vary_runner.hpp.
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <ostream>
#include <string>
#include <system_error>

#include "commands.hpp"
#include "herd/render/log.hpp"
#include "herd/systems/scene_config.hpp"
#include "progress.hpp"
#include "vary_runner.hpp"
#include "walk_report.hpp"

namespace herd::cli {
namespace {

constexpr std::int64_t max_count = 100'000;
constexpr int default_texture_size = 1024;

constexpr OptionSpec options[] = {
    {"--count", "N", "how many horses to write (required, at least 1)"},
    {"--seed", "S", "run seed; horse i is the parade's horse i of this seed (default 1)"},
    {"--model", "FILE.glb", "skinned, textured glTF model with a walk (default: the built-in horse)"},
    {"--recipe", "FILE.json", "variation recipe (default: the built-in parade recipe)"},
    clip_option,
    no_foot_lock_option,
    {"--texture-size", "PX", "width and height of each coat texture (default 1024)"},
    mask_scale_option,
    {coat_format_option.name, coat_format_option.value_name,
     "report each coat's PSNR as a live horse would keep it: rgba8 (default, lossless), bc1 or bc7"},
    {"--out", "DIR", "folder for the PNGs, GLBs and report.json (required; made if missing)"},
};

// GL messages worth a look (warnings and errors) go to the command's error stream.
class StreamLogger final : public render::Logger {
 public:
  explicit StreamLogger(std::ostream& err) : err_(err) {}
  void log(render::LogLevel level, std::string_view message) override {
    if (level >= render::LogLevel::warning)
      err_ << "herd vary: " << to_string(level) << ": " << message << '\n';
  }

 private:
  std::ostream& err_;
};

std::uint64_t parse_seed(const ParsedArgs& args) {
  const auto text = args.value("--seed");
  if (!text) return systems::SceneConfig{}.seed;  // the parade's default seed
  std::uint64_t seed = 0;
  auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), seed);
  if (error != std::errc{} || end != text->data() + text->size() || text->empty()) {
    throw UsageError("--seed: expected an integer from 0 to " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max()) + ", got '" + *text + "'");
  }
  return seed;
}

int run_vary_command(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  if (!args.has("--count")) throw UsageError("--count is required");
  scenes::VaryOptions options;
  options.count = args.integer("--count", 0, 1, max_count);
  options.seed = parse_seed(args);
  options.texture_size = texture_size(args, default_texture_size);
  options.mask_scale = mask_scale(args);
  options.coat_format = coat_format(args);
  options.out = args.required("--out");
  if (options.out.empty()) throw UsageError("--out: expected a folder name");
  options.model = path_option(args, "--model");
  options.recipe = path_option(args, "--recipe");
  options.clip = clip_name(args);
  options.foot_lock = !args.has(no_foot_lock_option.name);
  const bool terminal = &err == &std::cerr && scenes::stderr_is_terminal();
  options.progress = terminal ? scenes::ProgressStyle::terminal : scenes::ProgressStyle::plain;
  options.progress_columns = terminal ? scenes::stderr_columns() : 80;

  StreamLogger logger(err);
  Result<scenes::VaryOutcome> outcome = scenes::run_vary(options, logger, err);
  if (!outcome) {
    err << "herd vary: " << outcome.error().message << '\n';
    return 1;
  }
  char figures[128];
  std::snprintf(figures, sizeof figures, "%.1f ms per variation (median %.1f ms)", outcome->mean_ms,
                outcome->median_ms);
  out << "herd vary: " << outcome->model << " " << scenes::walk_note(outcome->clip, outcome->foot_lock)
      << '\n';
  out << "herd vary: wrote " << options.count << (options.count == 1 ? " horse" : " horses") << " to "
      << options.out.string() << ", " << figures << '\n';
  return 0;
}

}  // namespace

const Command& vary_command() {
  static const Command command{
      "vary",
      "write N horse variations: coat PNGs, GLBs and a report",
      "",
      "Rolls horses 0..N-1 of the run seeded S from the recipe, exactly as the parade does, and\n"
      "writes each one's coat texture (horse_NNNN.png, PX x PX) and the horse as a GLB\n"
      "(horse_NNNN.glb: its own skeleton shape, the walk as it plays it with its hooves on the\n"
      "ground, the coat as its base colour), then report.json: the seed, each horse's subsystem,\n"
      "rolled values, files and milliseconds, and the mean and median per variation. The PNGs\n"
      "are lossless; with --coat-format bc1 or bc7 the report also gives each coat's PSNR encoded\n"
      "so (over its chart texels), as the parade would keep it. Everything is checked before the\n"
      "first file is written; files appear only once complete.",
      options,
      0,
      run_vary_command,
  };
  return command;
}

}  // namespace herd::cli
