// `herd vary --count N --out DIR`: N horses of a run, each as its coat texture (PNG) and as a GLB
// with its own skeleton shape and the walk as it plays it, plus report.json with the rolls and
// the time each variation took. Horse i is serial i of the run, rolled exactly as the parade
// rolls it, so `herd vary --seed S` shows the parade's horses of seed S.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <numeric>
#include <ostream>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/context.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/log.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_variator.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/horse_roller.hpp"
#include "herd/systems/recipe.hpp"
#include "herd/systems/scene_config.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "stop_on_signal.hpp"
#include "vary.hpp"
#include "vary_report.hpp"

namespace herd::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::int64_t max_count = 100'000;
constexpr int default_texture_size = 1024;
constexpr const char* builtin_model_name = "built-in horse";

constexpr OptionSpec options[] = {
    {"--count", "N", "how many horses to write (required, at least 1)"},
    {"--seed", "S", "run seed; horse i is the parade's horse i of this seed (default 1)"},
    {"--model", "FILE.glb", "skinned, textured glTF model with a walk (default: the built-in horse)"},
    {"--recipe", "FILE.json", "variation recipe (default: the built-in parade recipe)"},
    clip_option,
    {"--texture-size", "PX", "width and height of each coat texture (default 1024)"},
    mask_scale_option,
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

double milliseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// "horse_0007": zero-padded so the files sort by serial.
std::string horse_stem(std::uint64_t serial, std::int64_t count) {
  std::string digits = std::to_string(serial);
  const std::size_t width = std::max<std::size_t>(4, std::to_string(count - 1).size());
  if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
  return "horse_" + digits;
}

int fail(std::ostream& err, const std::string& message) {
  err << "herd vary: " << message << '\n';
  return 1;
}

int run_vary(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  // Everything is checked before the first file is written: arguments, recipe, model, every
  // horse's shape and coat, the GL limits and the output folder.
  if (!args.has("--count")) throw UsageError("--count is required");
  const std::int64_t count = args.integer("--count", 0, 1, max_count);
  const std::uint64_t seed = parse_seed(args);
  const int coat_size = texture_size(args, default_texture_size);
  const int mask_downscale = mask_scale(args);
  const fs::path out_dir = args.required("--out");
  if (out_dir.empty()) throw UsageError("--out: expected a folder name");

  const auto recipe_file = args.value("--recipe");
  Result<systems::Recipe> recipe =
      recipe_file ? systems::load_recipe(*recipe_file) : systems::builtin_recipe();
  if (!recipe) return fail(err, recipe.error().message);

  const auto model_file = args.value("--model");
  std::vector<std::string> warnings;
  Result<anim::Model> loaded = model_file ? anim::load_gltf(*model_file, &warnings) : anim::build_horse();
  if (!loaded) return fail(err, loaded.error().message);
  for (const std::string& warning : warnings) err << "herd vary: warning: " << warning << '\n';
  if (Status ready = systems::prepare_model_for_recipe(*recipe, *loaded, coat_size); !ready) {
    // The recipe's mask files are named by the recipe; the model's own faults by the model.
    const std::string& message = ready.error().message;
    if (!message.starts_with("model: ")) return fail(err, message);
    return fail(err, scenes::name_model(message, model_file ? *model_file : std::string(builtin_model_name)));
  }
  Result<scenes::VaryModel> source = scenes::prepare_vary_model(
      std::move(*loaded), model_file ? *model_file : builtin_model_name, *recipe, clip_name(args));
  if (!source) return fail(err, source.error().message);

  // Horse i is serial i of the run, as the parade numbers its horses. Rolls are cheap and
  // deterministic: made once to check them (below, with the coat's GL limits), and again when
  // each horse is written.
  const systems::HorseRoller roller(systems::recipe_roller(*recipe), seed);
  const auto roll_of = [&](std::uint64_t serial) { return roller.roll(serial); };
  const auto horse_label = [](std::uint64_t serial, const systems::HorseRoll& roll) {
    return "horse " + std::to_string(serial) + " (seed " + std::to_string(roll.seed) + "): ";
  };

  StreamLogger logger(err);
  render::ContextConfig context_config;
  context_config.debug = false;  // the debug layer slows llvmpipe down and says nothing vary acts on
  Result<std::unique_ptr<render::Context>> context = render::create_headless_context(logger, context_config);
  if (!context) return fail(err, "cannot create a GL context: " + context.error().message);
  const render::ContextInfo& info = (*context)->info();
  render::SteadyClock clock;
  render::ResourceManager resources(clock, logger);
  Result<render::TextureVariator> variator =
      render::TextureVariator::create(resources, info, {.mask_downscale = mask_downscale});
  if (!variator) return fail(err, variator.error().message);
  Result<render::PreparedModel> prepared = variator->prepare(source->model);
  if (!prepared) return fail(err, scenes::name_model(prepared.error().message, source->name));
  for (std::uint64_t serial = 0; serial < static_cast<std::uint64_t>(count); ++serial) {
    const systems::HorseRoll roll = roll_of(serial);
    if (Result<scenes::HorseShape> shape = scenes::shape_horse(source->skeleton, roll.skeleton, source->gait);
        !shape) {
      return fail(err, horse_label(serial, roll) + shape.error().message);
    }
    if (Status valid = variator->validate(*prepared, roll.texture); !valid) {
      return fail(err, horse_label(serial, roll) + "coat: " + valid.error().message);
    }
  }

  // Everything is written into DIR.partial and moved into DIR once complete (report included):
  // a failure or a stop by SIGINT/SIGTERM removes DIR.partial and leaves DIR as it was.
  std::error_code made;
  if (fs::exists(fs::symlink_status(out_dir, made)) && !fs::is_directory(out_dir, made)) {
    return fail(err, out_dir.string() + ": exists and is not a folder");
  }
  fs::path partial_dir = out_dir;
  partial_dir += ".partial";
  if (const auto status = fs::symlink_status(partial_dir, made); fs::exists(status)) {
    if (!fs::is_directory(status)) return fail(err, partial_dir.string() + ": exists and is not a folder");
    fs::remove_all(partial_dir, made);  // left by a run that was killed outright
  }
  made.clear();
  fs::create_directories(partial_dir, made);
  if (made || !fs::is_directory(partial_dir)) {
    return fail(err, out_dir.string() + ": cannot make the folder" + (made ? " (" + made.message() + ")" : ""));
  }
  const auto fail_clean = [&](const std::string& message) {
    std::error_code ignored;
    fs::remove_all(partial_dir, ignored);
    return fail(err, message);
  };
  scenes::StopOnSignal signals;

  const anim::Image& base = source->model.images[source->base_image];
  const int channels = base.channels == 4 ? 4 : 3;
  const bool terminal = &err == &std::cerr && scenes::stderr_is_terminal();
  scenes::Progress progress(err, "herd vary", static_cast<std::size_t>(count),
                            terminal ? scenes::ProgressStyle::terminal : scenes::ProgressStyle::plain,
                            terminal ? scenes::stderr_columns() : 80);
  scenes::VaryReport report;
  for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(count); ++i) {
    if (signals.stopped()) return fail_clean("stopped by signal; " + out_dir.string() + " not written");
    const Clock::time_point start = Clock::now();
    const systems::HorseRoll roll = roll_of(i);
    const std::string stem = horse_stem(i, count);

    Result<render::TargetHandle> target =
        variator->generate(*prepared, roll.texture, coat_size, static_cast<render::OwnerId>(i) + 1);
    if (!target) return fail_clean(stem + ": coat: " + target.error().message);
    Result<anim::Image> texture = render::read_texture(resources.get(*target)->texture, channels);
    resources.release(*target);
    if (!texture) return fail_clean(stem + ": coat: " + texture.error().message);
    texture->name = stem;
    const double coat_ms = milliseconds_since(start);

    Result<std::vector<std::uint8_t>> png = anim::encode_png(*texture);
    if (!png) return fail_clean(stem + ": " + png.error().message);
    if (Status written = scenes::write_file(partial_dir / (stem + ".png"), *png); !written) {
      return fail_clean(written.error().message);
    }

    Result<scenes::HorseShape> shape = scenes::shape_horse(source->skeleton, roll.skeleton, source->gait);
    if (!shape) return fail_clean(stem + ": " + shape.error().message);
    Result<anim::RawClip> walk = scenes::horse_walk_clip(source->skeleton, source->walk, *shape);
    if (!walk) return fail_clean(stem + ": " + walk.error().message);
    const anim::Model horse = scenes::horse_model(*source, *shape, std::move(*walk), std::move(*texture));
    // The coat goes in as the PNG written above, not encoded a second time (encoding is most
    // of a horse's time here); the model's other images, if any, are encoded as usual.
    std::vector<std::vector<std::uint8_t>> encoded(horse.images.size());
    encoded[source->base_image] = std::move(*png);
    if (Status saved = anim::save_glb(horse, partial_dir / (stem + ".glb"), encoded); !saved) {
      return fail_clean(saved.error().message);
    }
    const double ms = milliseconds_since(start);

    report.add(i, roll, shape->locomotion, stem, ms, coat_ms);

    char note[64];
    std::snprintf(note, sizeof note, " %.0f ms", ms);
    progress.step(stem + " " + roll.subsystem + note);
  }
  progress.finish();

  scenes::VaryRun run{
      seed,         count,
      coat_size,    mask_downscale,
      source->name, recipe_file ? *recipe_file : std::string(systems::builtin_recipe_name) + " (built-in)",
      info.renderer};
  // Names that are not UTF-8 come out as U+FFFD instead of failing the dump.
  const std::string text = report.json(run).dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  if (Status written = scenes::write_text_file(partial_dir / "report.json", text + "\n"); !written) {
    return fail_clean(written.error().message);
  }
  if (signals.stopped()) return fail_clean("stopped by signal; " + out_dir.string() + " not written");
  if (!fs::exists(out_dir)) {
    fs::rename(partial_dir, out_dir, made);
    if (made) return fail_clean(out_dir.string() + ": cannot write: " + made.message());
  } else {
    // An existing folder keeps what else it holds; each file of this run replaces its namesake.
    for (const auto& entry : fs::directory_iterator(partial_dir)) {
      const fs::path target = out_dir / entry.path().filename();
      if (Status ok = scenes::check_output_file(target); !ok) return fail_clean(ok.error().message);
    }
    for (const auto& entry : fs::directory_iterator(partial_dir)) {
      fs::rename(entry.path(), out_dir / entry.path().filename(), made);
      if (made) return fail_clean(out_dir.string() + ": cannot write: " + made.message());
    }
    fs::remove(partial_dir, made);
  }

  char figures[128];
  std::snprintf(figures, sizeof figures, "%.1f ms per variation (median %.1f ms)", report.mean_ms(),
                report.median_ms());
  out << "herd vary: " << source->name << " walks its clip '" << source->walk.name() << "'\n";
  out << "herd vary: wrote " << count << (count == 1 ? " horse" : " horses") << " to " << out_dir.string()
      << ", " << figures << '\n';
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
      "rolled values, files and milliseconds, and the mean and median per variation. Everything\n"
      "is checked before the first file is written; files appear only once complete.",
      options,
      0,
      run_vary,
  };
  return command;
}

}  // namespace herd::cli
