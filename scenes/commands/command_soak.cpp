// `herd soak --seconds T [--horses N] [--recycle-rate R] [--out DIR]`: the memory-stability soak
// (issue 6). Runs the parade headless with recycling sped up, first with variations off, then on,
// each for half of T, sampling memory every 100 ms; writes samples.csv, soak.png and summary.json
// and prints the verdict as its last line (exit 1 when it fails).
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "output_file.hpp"
#include "output_folder.hpp"
#include "plot.hpp"
#include "process_memory.hpp"
#include "soak.hpp"
#include "soak_plot.hpp"
#include "soak_report.hpp"
#include "soak_runner.hpp"
#include "walk_report.hpp"

namespace herd::cli {

namespace {

constexpr std::array<OptionSpec, 15> options = {{
    {"--seconds", "T", "wall time of both runs together, split evenly (required)"},
    {"--horses", "N", "horses in the parade (default 9)"},
    clip_option,
    no_foot_lock_option,
    {"--recycle-rate", "R", "target recycles per second (default 4)"},
    {"--texture-size", "PX", "coat texture edge, a power of two (default 1024)"},
    coat_format_option,
    {"--seed", "S", "run seed (default 1)"},
    {"--interval", "S", "seconds between samples (default 0.1)"},
    {"--fps", "F", "frames per second the runs are paced to (default 30)"},
    {"--prime", "S", "seconds each run steps unsampled before its clock starts (default 2)"},
    {"--status-every", "S", "seconds between the status lines printed during each run (default 60)"},
    {"--out", "DIR", "where samples.csv, soak.png and summary.json go (default herd-soak)"},
    {"--default-malloc", "",
     "keep the C library's allocator defaults (no fixed mmap threshold, no heap release)"},
    {"--lp-threads", "N", "llvmpipe rasterizer threads (default 0: the rendering thread; -1: its default)"},
}};

int run_soak_command(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  scenes::SoakOptions options;
  if (!args.has("--seconds")) throw UsageError("--seconds is required");
  options.seconds = args.number("--seconds", 0.0, 0.0, 86400.0 * 7);
  if (!(options.seconds >= 1.0)) throw UsageError("--seconds: expected at least 1");
  options.horses = static_cast<int>(args.integer("--horses", 9, 1, 2047));
  options.clip = clip_name(args);
  options.foot_lock = !args.has(no_foot_lock_option.name);
  options.recycle_rate = args.number("--recycle-rate", 4.0, 0.01, 1000.0);
  options.texture_size = texture_size(args, 1024);
  options.coat_format = coat_format(args);
  options.seed =
      static_cast<std::uint64_t>(args.integer("--seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  options.sample_interval = args.number("--interval", 0.1, 0.01, 60.0);
  if (options.sample_interval * 4.0 > options.seconds / 2.0)
    throw UsageError("--interval: expected at most a quarter of each run (" +
                     std::to_string(options.seconds / 8.0) + " s)");
  options.frame_rate = args.number("--fps", 30.0, 1.0, 1000.0);
  options.prime_seconds = args.number("--prime", 2.0, 0.0, 3600.0);
  const std::int64_t threads = args.integer("--lp-threads", 0, -1, 64);
  const std::filesystem::path out_dir = args.value("--out").value_or("herd-soak");
  if (out_dir.empty()) throw UsageError("--out: expected a folder name");

  options.progress_interval = args.number("--status-every", 60.0, 1.0, 86400.0);

  // The files appear together once the soak is done; a run that fails or is killed leaves the
  // folder as it was.
  Result<scenes::OutputFolder> folder = scenes::OutputFolder::open(out_dir);
  if (!folder) {
    err << "herd soak: " << folder.error().message << '\n';
    return 1;
  }

  // Before anything large is allocated: see tune_allocator() for why the soak fixes glibc's mmap
  // threshold. --default-malloc measures the untuned process, for comparison.
  const scenes::AllocatorSettings allocator =
      args.has("--default-malloc") ? scenes::AllocatorSettings{} : scenes::tune_allocator();
  options.release_interval = allocator.release_interval;

  if (allocator.tuned) {
    out << "herd soak: allocator: mmap threshold " << allocator.mmap_threshold / 1024
        << " KiB, trim threshold " << allocator.trim_threshold / (1024 * 1024)
        << " MiB, free heap released every " << allocator.release_interval << " s\n";
  } else {
    out << "herd soak: allocator: not tuned (the C library's defaults, or a sanitizer's allocator)\n";
  }

  // Before the first GL context: llvmpipe reads LP_NUM_THREADS when it starts. A scene (the
  // commands of a frame's draws, up to 36 MiB) is binned on the rendering thread and rasterized
  // by the threads; with threads, how many full scenes are in flight at once depends on timing,
  // and the C library's heap keeps the space of the most there ever were, so RSS steps up by a
  // scene at moments that have nothing to do with herd. Rasterized on the rendering thread
  // there is one scene at a time, and its space is reached on the first frames. An
  // LP_NUM_THREADS already set is kept unless --lp-threads is given.
  std::string rasterizer_threads = "llvmpipe's default";
  if (threads >= 0 && (args.has("--lp-threads") || std::getenv("LP_NUM_THREADS") == nullptr)) {
    setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  }
  if (const char* set = std::getenv("LP_NUM_THREADS"); set != nullptr) rasterizer_threads = set;
  out << "herd soak: llvmpipe rasterizer threads: " << rasterizer_threads << '\n';

  render::StderrLogger logger;
  Result<scenes::SoakOutcome> outcome = scenes::run_soak(options, logger, [&out](const std::string& line) {
    out << line << '\n' << std::flush;
  });
  if (!outcome) {
    err << "herd soak: " << outcome.error().message << '\n';
    return 1;
  }
  scenes::VerdictLimits limits;
  limits.object_band = outcome->object_band;
  const scenes::SoakSummary summary = scenes::summarise(
      outcome->runs, static_cast<std::size_t>(options.horses), outcome->layer_bytes, limits);

  nlohmann::json classes = nlohmann::json::array();
  for (const scenes::CoatClassStats& c : outcome->coat_classes) {
    classes.push_back({{"size", c.size}, {"layers", c.layers}, {"bytes_per_horse", c.layer_bytes}});
  }
  const nlohmann::json settings = {
      {"seconds", options.seconds},
      {"seconds_per_run", options.seconds / 2.0},
      {"horses", options.horses},
      {"model", outcome->model},
      {"clip", outcome->clip},
      {"walk", scenes::foot_lock_json(outcome->foot_lock)},
      {"recycle_rate_target", options.recycle_rate},
      {"texture_size", options.texture_size},
      {"coat_format", std::string(render::to_string(options.coat_format))},
      {"layer_bytes", outcome->layer_bytes},
      {"coat_classes", std::move(classes)},
      {"seed", options.seed},
      {"sample_interval", options.sample_interval},
      {"frame_rate", options.frame_rate},
      {"prime_seconds", options.prime_seconds},
      {"frame_size", {options.frame.width, options.frame.height}},
      {"time_scale", outcome->time_scale},
      {"calibrated_recycles_per_simulated_second", outcome->calibrated_rate},
      {"texture_array_bytes", outcome->texture_array_bytes},
      {"driver", outcome->driver},
      {"driver_memory_extension", outcome->driver_memory},
      {"llvmpipe_threads", rasterizer_threads},
      {"allocator", allocator.tuned ? nlohmann::json{{"tuned", true},
                                                     {"mmap_threshold", allocator.mmap_threshold},
                                                     {"trim_threshold", allocator.trim_threshold},
                                                     {"release_interval_s", allocator.release_interval}}
                                    : nlohmann::json{{"tuned", false}}},
  };
  const auto fail = [&](const std::string& message) {
    err << "herd soak: " << message << '\n';
    return 1;  // `folder` removes its partial files
  };
  if (Status written =
          scenes::write_text_file(folder->path() / "samples.csv", scenes::soak_csv(outcome->runs));
      !written)
    return fail(written.error().message);
  if (Status written =
          scenes::write_png(scenes::soak_plot(options, summary, outcome->runs), folder->path() / "soak.png");
      !written)
    return fail(written.error().message);
  // Names that are not UTF-8 come out as U+FFFD instead of failing the dump.
  const std::string text =
      scenes::soak_json(summary, settings).dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  if (Status written = scenes::write_text_file(folder->path() / "summary.json", text + "\n"); !written)
    return fail(written.error().message);
  if (Status committed = folder->commit(); !committed) return fail(committed.error().message);
  out << "herd soak: wrote " << (out_dir / "samples.csv").string() << ", " << (out_dir / "soak.png").string()
      << ", " << (out_dir / "summary.json").string() << '\n';
  out << summary.verdict_line() << '\n';
  return summary.pass() ? 0 : 1;
}

}  // namespace

const Command& soak_command() {
  static const Command command{
      "soak",
      "memory over time with endless variation: CSV, PNG plot, summary JSON, verdict",
      "",
      "Runs the parade headless (a small offscreen frame, no readback) with recycling sped up to about\n"
      "--recycle-rate horses a second, first with variations off (every horse shows the base coat),\n"
      "then with variations on, each for half of --seconds after --prime seconds unsampled (shader\n"
      "compilation, the pool's first targets), and samples every --interval seconds: GL\n"
      "textures and framebuffers alive, the resource manager's bytes by category, pool hits and misses,\n"
      "process RSS and the driver's own memory figure where it offers one (GL_NVX_gpu_memory_info,\n"
      "GL_ATI_meminfo). A short calibration first measures how fast the scene recycles. Writes\n"
      "samples.csv, soak.png (memory over time, both runs side by side) and summary.json (peak, mean,\n"
      "drift over the second half, pool hit rate, recycles, variations per second, memory per horse)\n"
      "into --out. The last line is the verdict: after the first 10% of each run, RSS and tracked GPU\n"
      "bytes within 2% of their mean, GL object counts within the free stack's bound, pool hit rate at\n"
      "least 95%. Exits 1 when it fails. The soak fixes glibc's mmap threshold at 256 KiB (and its trim\n"
      "threshold at 64 MiB) so that freed texture storage goes back to the system instead of\n"
      "fragmenting the heap; --default-malloc keeps the defaults (summary.json settings.allocator).\n"
      "On llvmpipe it rasterizes on the rendering thread (LP_NUM_THREADS=0, --lp-threads):\n"
      "with rasterizer threads the number of 36 MiB scenes in flight, whose space the heap keeps,\n"
      "depends on timing, and RSS would step up by a scene at random moments.",
      options,
      0,
      run_soak_command,
  };
  return command;
}

}  // namespace herd::cli
