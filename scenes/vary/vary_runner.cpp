#include "vary_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/context.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_variator.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/horse_roller.hpp"
#include "herd/systems/recipe.hpp"
#include "output_file.hpp"
#include "output_folder.hpp"
#include "stop_on_signal.hpp"
#include "vary.hpp"
#include "vary_report.hpp"

namespace herd::scenes {
namespace {

using Clock = std::chrono::steady_clock;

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

std::string horse_label(std::uint64_t serial, const systems::HorseRoll& roll) {
  return "horse " + std::to_string(serial) + " (seed " + std::to_string(roll.seed) + "): ";
}

// The recipe and the model, checked against each other and built for variation.
Result<VaryModel> load_source(const VaryOptions& options, const systems::Recipe& recipe, std::ostream& err) {
  std::vector<std::string> warnings;
  Result<VaryModel> source =
      load_vary_model(options.model, recipe, options.texture_size, options.clip, options.foot_lock, &warnings);
  for (const std::string& warning : warnings) err << "herd vary: warning: " << warning << '\n';
  return source;
}

// The PSNR over its chart texels (read back as RGBA: the alpha marks them) of level 0 of `coat`, an
// RGBA8 texture of size², encoded in `format` by `encoder` and decoded by GL.
Result<double> encoded_psnr(const render::CoatEncoder& encoder, render::ResourceManager& resources,
                            std::uint32_t coat, int size, render::CoatFormat format) {
  Result<anim::Image> texels = render::read_texture(coat, 4);
  if (!texels) return texels.error();
  Result<render::TargetHandle> blocks =
      resources.acquire(render::TargetKey{size, size, render::texture_format(format), false});
  if (!blocks) return blocks.error();
  const std::uint32_t encoded = resources.get(*blocks)->texture;
  Status done = encoder.encode_level(coat, 0, size, format, encoded, 0);
  Result<anim::Image> decoded = done ? render::read_coat_layer(encoded, size, 0, 0) : done.error();
  resources.release(*blocks);
  if (!decoded) return decoded.error();
  return render::chart_psnr(std::span(&*texels, 1), std::span(&*decoded, 1));
}

// One horse's coat (read back), shape and walk, written as STEM.png and STEM.glb into `folder`.
struct WrittenHorse {
  anim::Locomotion locomotion;
  double coat_ms = 0.0;
  std::optional<double> coat_psnr_db;  // with an encoder: the coat's PSNR in its format
};

Result<WrittenHorse> write_horse(const VaryModel& source, render::TextureVariator& variator,
                                 render::ResourceManager& resources, const render::PreparedModel& prepared,
                                 const render::CoatEncoder* encoder, render::CoatFormat format,
                                 const systems::HorseRoll& roll, std::uint64_t serial, int coat_size,
                                 const std::filesystem::path& folder, const std::string& stem) {
  const Clock::time_point start = Clock::now();
  Result<render::TargetHandle> target =
      variator.generate(prepared, roll.texture, coat_size, static_cast<render::OwnerId>(serial) + 1);
  if (!target) return Error{stem + ": coat: " + target.error().message};
  const std::uint32_t coat = resources.get(*target)->texture;
  WrittenHorse written;
  if (encoder != nullptr) {
    Result<double> psnr = encoded_psnr(*encoder, resources, coat, coat_size, format);
    if (!psnr) {
      resources.release(*target);
      return Error{stem + ": coat: " + std::string(render::to_string(format)) + ": " + psnr.error().message};
    }
    written.coat_psnr_db = *psnr;
  }
  Result<anim::Image> texture = read_horse_coat(source, coat);
  resources.release(*target);
  if (!texture) return Error{stem + ": coat: " + texture.error().message};
  written.coat_ms = milliseconds_since(start);

  Result<HorseShape> shape = shape_horse(source.skeleton, roll.skeleton, source.gait, &source.walk);
  if (!shape) return Error{stem + ": " + shape.error().message};
  if (Status saved = write_horse_files(source, *shape, std::move(*texture), folder, stem); !saved)
    return saved.error();
  written.locomotion = shape->locomotion;
  return written;
}

}  // namespace

Result<VaryOutcome> run_vary(const VaryOptions& options, render::Logger& logger, std::ostream& err) {
  // Everything is checked before the first file is written: recipe, model, every horse's shape
  // and coat, the GL limits and the output folder.
  Result<systems::Recipe> recipe =
      options.recipe.empty() ? systems::builtin_recipe() : systems::load_recipe(options.recipe);
  if (!recipe) return recipe.error();
  Result<VaryModel> source = load_source(options, *recipe, err);
  if (!source) return source.error();

  render::ContextConfig context_config;
  context_config.debug = false;  // the debug layer slows llvmpipe down and says nothing vary acts on
  Result<std::unique_ptr<render::Context>> context = render::create_headless_context(logger, context_config);
  if (!context) return Error{"cannot create a GL context: " + context.error().message};
  const render::ContextInfo& info = (*context)->info();
  render::SteadyClock clock;
  render::ResourceManager resources(clock, logger);
  Result<render::TextureVariator> variator =
      render::TextureVariator::create(resources, info, {.mask_downscale = options.mask_scale});
  if (!variator) return variator.error();
  Result<render::PreparedModel> prepared = variator->prepare(source->model);
  if (!prepared) return Error{name_model(prepared.error().message, source->name)};
  std::optional<render::CoatEncoder> encoder;
  if (options.coat_format != render::CoatFormat::rgba8) {
    Result<render::CoatEncoder> made = render::CoatEncoder::create();
    if (!made) return made.error();
    encoder.emplace(std::move(made).value());
  }

  // Horse i is serial i of the run, as the parade numbers its horses. Rolls are cheap and
  // deterministic: made once here to check them, and again when each horse is written.
  const systems::HorseRoller roller(systems::recipe_roller(*recipe), options.seed);
  const auto count = static_cast<std::uint64_t>(options.count);
  for (std::uint64_t serial = 0; serial < count; ++serial) {
    const systems::HorseRoll roll = roller.roll(serial);
    if (Result<HorseShape> shape = shape_horse(source->skeleton, roll.skeleton, source->gait, &source->walk);
        !shape)
      return Error{horse_label(serial, roll) + shape.error().message};
    if (Status valid = variator->validate(*prepared, roll.texture); !valid)
      return Error{horse_label(serial, roll) + "coat: " + valid.error().message};
  }

  Result<OutputFolder> folder = OutputFolder::open(options.out);
  if (!folder) return folder.error();
  StopOnSignal signals;
  const auto stopped = [&] { return Error{"stopped by signal; " + options.out.string() + " not written"}; };
  Progress progress(err, "herd vary", static_cast<std::size_t>(count), options.progress,
                    options.progress_columns);
  VaryReport report;
  for (std::uint64_t serial = 0; serial < count; ++serial) {
    if (signals.stopped()) return stopped();
    const Clock::time_point start = Clock::now();
    const systems::HorseRoll roll = roller.roll(serial);
    const std::string stem = horse_stem(serial, options.count);
    Result<WrittenHorse> horse =
        write_horse(*source, *variator, resources, *prepared, encoder ? &*encoder : nullptr,
                    options.coat_format, roll, serial, options.texture_size, folder->path(), stem);
    if (!horse) return horse.error();
    const double ms = milliseconds_since(start);
    report.add(serial, roll, horse->locomotion, stem, ms, horse->coat_ms, horse->coat_psnr_db);
    char note[64];
    std::snprintf(note, sizeof note, " %.0f ms", ms);
    progress.step(stem + " " + roll.subsystem + note);
  }
  progress.finish();

  const VaryRun run{
      options.seed,
      options.count,
      options.texture_size,
      options.mask_scale,
      std::string(render::to_string(options.coat_format)),
      source->name,
      source->walk.name(),
      source->foot_lock,
      options.recipe.empty() ? std::string(systems::builtin_recipe_name) + " (built-in)" : options.recipe,
      info.renderer};
  // Names that are not UTF-8 come out as U+FFFD instead of failing the dump.
  const std::string text = report.json(run).dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  if (Status written = write_text_file(folder->path() / "report.json", text + "\n"); !written)
    return written.error();
  if (signals.stopped()) return stopped();
  if (Status committed = folder->commit(); !committed) return committed.error();
  return VaryOutcome{source->name, source->walk.name(), source->foot_lock, report.mean_ms(),
                     report.median_ms()};
}

}  // namespace herd::scenes
