#include "soak_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "coat_memory.hpp"
#include "herd/render/coat_encoder.hpp"
#include "herd/render/driver_memory.hpp"
#include "herd/render/resource_manager.hpp"
#include "process_memory.hpp"
#include "walk_report.hpp"

namespace herd::scenes {

namespace {

using SteadyClock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// Enough simulated time for a steady recycle rate: several crossings of the scene by each horse.
constexpr double calibration_seconds = 600.0;
// Coarse steps: the rate is what matters, and a fine step would cost minutes under sanitizers.
constexpr double calibration_frame_rate = 5.0;
constexpr double max_time_scale = 1000.0;
// The time scale runs this many times faster than the target rate needs at frame_rate, and the
// runner holds frames back while it is ahead: the rate holds down to 1/headroom of frame_rate.
constexpr double headroom = 3.0;

ParadeOptions parade_options(const SoakOptions& options, bool variations, double time_scale) {
  ParadeOptions parade;
  parade.display = DisplayMode::headless;
  parade.horses = options.horses;
  parade.clip = options.clip;
  parade.foot_lock = options.foot_lock;
  parade.seed = options.seed;
  parade.size = options.frame;
  parade.texture_size = options.texture_size;
  parade.coat_format = options.coat_format;
  // One coat size, a layer per horse: the soak measures texture_size coats, however small its
  // frame draws them.
  parade.coat_classes = false;
  parade.texture_budget = every_class_budget(options.texture_size, options.horses, options.coat_format, 1);
  parade.variations = variations;
  parade.time_scale = time_scale;
  parade.frame_rate = options.frame_rate;
  parade.render = true;    // the RenderSystem adopts each coat into its layer: the real ownership path
  parade.capture = false;  // no readback: the soak measures memory, not frames
  parade.simulated_clock = false;  // the 500 ms expiry runs on real time, as in a real parade
  // Whole coats, each within its frame: at the soak's sped-up recycling a coat spread over frames
  // falls behind (at 10 frames a second and two steps a frame, under 3 coats a second), and the
  // soak is about every recycled horse getting a new coat, not about smooth frames.
  parade.budget.steps_per_frame = 0;
  return parade;
}

// Recycles per simulated second of this scene: the simulation alone, stepped quickly.
Result<double> calibrate(const SoakOptions& options, render::Logger& logger) {
  ParadeOptions parade = parade_options(options, false, 1.0);
  parade.render = false;
  parade.simulated_clock = true;
  parade.frame_rate = calibration_frame_rate;
  Result<std::unique_ptr<Parade>> created = Parade::create(parade, logger);
  if (!created) return created.error();
  Parade& calibration = **created;
  const auto frames = static_cast<std::uint64_t>(calibration_seconds * calibration_frame_rate);
  // The first crossing starts from the spawn layout; count from the first recycle on.
  std::uint64_t first_frame = 0;
  std::uint64_t first_recycles = 0;
  for (std::uint64_t frame = 1; frame <= frames; ++frame) {
    Result<FrameTimings> stepped = calibration.step();
    if (!stepped) return stepped.error();
    const std::uint64_t recycles = calibration.counters().recycles;
    if (first_frame == 0 && recycles > 0) {
      first_frame = frame;
      first_recycles = recycles;
    }
  }
  const std::uint64_t recycles = calibration.counters().recycles - first_recycles;
  if (first_frame == 0 || recycles == 0) {
    return Error{"calibration: no horse was recycled in " +
                 std::to_string(static_cast<int>(calibration_seconds)) + " simulated seconds"};
  }
  return static_cast<double>(recycles) / (static_cast<double>(frames - first_frame) / calibration_frame_rate);
}

// What the counters were when the run's clock started.
struct Baseline {
  ParadeCounters counters;
  std::uint64_t hits = 0;
  std::uint64_t misses = 0;
  std::vector<render::KeyStats> keys;
};

Baseline baseline_of(const Parade& parade) {
  const render::ResourceStats& stats = parade.resource_stats();
  return {parade.counters(), stats.hits, stats.misses, stats.keys};
}

std::string describe(const render::TargetKey& key) {
  return std::to_string(key.width) + "x" + std::to_string(key.height) + " " +
         std::string(render::to_string(key.format)) + (key.mipmapped ? " mipmapped" : "");
}

// Each key's counters since the baseline; keys untouched during the run are left out.
std::vector<SoakKeyCounts> key_counts(const Parade& parade, const Baseline& base) {
  std::vector<SoakKeyCounts> counts;
  for (const render::KeyStats& now : parade.resource_stats().keys) {
    render::KeyStats before{now.key};
    for (const render::KeyStats& k : base.keys) {
      if (k.key == now.key) before = k;
    }
    SoakKeyCounts c{describe(now.key),          render::target_bytes(now.key), now.hits - before.hits,
                    now.misses - before.misses, now.expired - before.expired,  now.evicted - before.evicted};
    if (c.hits + c.misses + c.expired + c.evicted > 0) counts.push_back(std::move(c));
  }
  return counts;
}

// The counters count from the run's start (after priming); the gauges are as they are.
SoakSample sample_of(const Parade& parade, const Baseline& base, double seconds, std::uint64_t fixed_bytes,
                     bool driver_memory) {
  const render::ResourceStats& stats = parade.resource_stats();
  const ParadeCounters counters = parade.counters();
  SoakSample s;
  s.seconds = seconds;
  s.frame = counters.frames - base.counters.frames;
  s.gl_textures = stats.live_textures;
  s.gl_framebuffers = stats.live_framebuffers;
  s.assigned_bytes = stats.assigned.bytes;
  s.intermediate_bytes = stats.intermediate.bytes;
  s.idle_bytes = stats.idle.bytes;
  s.free_stack_bytes = stats.free_stack.bytes;
  s.fixed_gpu_bytes = fixed_bytes;
  s.pool_hits = stats.hits - base.hits;
  s.pool_misses = stats.misses - base.misses;
  s.rss_bytes = resident_set_bytes();
  if (driver_memory) {
    if (const std::optional<render::DriverMemory> driver = render::query_driver_memory()) {
      s.driver_free_bytes = driver->free_bytes;
      s.driver_total_bytes = driver->total_bytes;
    }
  }
  if (const std::optional<HeapFigures> heap = heap_figures()) {
    s.heap_in_use_bytes = heap->in_use_bytes;
    s.heap_free_bytes = heap->free_bytes;
    s.heap_mmapped_bytes = heap->mmapped_bytes;
  }
  s.recycles = counters.recycles - base.counters.recycles;
  s.variations = counters.variations_generated - base.counters.variations_generated;
  s.filter_programs = counters.filter_programs;
  return s;
}

// "herd soak: variations_on: 60 s of 1800 s, 2210 frames, 240 recycles, rss 412.3 MB"
std::string describe_progress(const std::string& run, const SoakSample& sample, double seconds) {
  char line[192];
  std::snprintf(line, sizeof line, "herd soak: %s: %.0f s of %.0f s, %llu frames, %llu recycles, rss %.1f MB",
                run.c_str(), sample.seconds, seconds, static_cast<unsigned long long>(sample.frame),
                static_cast<unsigned long long>(sample.recycles),
                static_cast<double>(sample.rss_bytes) / 1e6);
  return line;
}

// One run: `seconds` of wall time, frames paced at options.frame_rate, a sample every interval,
// a line to `report` every options.progress_interval (a long soak is never silent for minutes).
Result<SoakRun> run_once(const SoakOptions& options, bool variations, double time_scale, double seconds,
                         render::Logger& logger, SoakOutcome& outcome,
                         const std::function<void(const std::string&)>& report) {
  Result<std::unique_ptr<Parade>> created =
      Parade::create(parade_options(options, variations, time_scale), logger);
  if (!created) return created.error();
  Parade& parade = **created;
  const std::uint64_t fixed_bytes = parade.texture_array_bytes();
  outcome.texture_array_bytes = fixed_bytes;
  outcome.coat_classes = parade.coat_classes();
  outcome.driver = parade.context_info().renderer;
  if (outcome.clip.empty())
    report("herd soak: " + parade.model_name() + " " + walk_note(parade.clip_name(), parade.foot_lock()));
  outcome.model = parade.model_name();
  outcome.clip = parade.clip_name();
  outcome.foot_lock = parade.foot_lock();
  const bool nvx = render::has_gl_extension("GL_NVX_gpu_memory_info");
  const bool ati = render::has_gl_extension("GL_ATI_meminfo");
  outcome.driver_memory = nvx ? "GL_NVX_gpu_memory_info" : ati ? "GL_ATI_meminfo" : "none";

  // Priming, unsampled: the driver compiles its shader variants on the first draws that need them
  // and the pool makes its first targets; a start-up cost, not what the soak is about.
  const auto primed =
      SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(Seconds(options.prime_seconds));
  while (SteadyClock::now() < primed) {
    Result<FrameTimings> stepped = parade.step();
    if (!stepped)
      return Error{std::string(variations ? "variations_on" : "variations_off") + ": " +
                   stepped.error().message};
  }
  const Baseline base = baseline_of(parade);

  SoakRun run;
  run.name = variations ? "variations_on" : "variations_off";
  run.variations = variations;
  const auto frame_period =
      std::chrono::duration_cast<SteadyClock::duration>(Seconds(1.0 / options.frame_rate));
  const auto sample_period =
      std::chrono::duration_cast<SteadyClock::duration>(Seconds(options.sample_interval));
  // The samples' own memory is taken and touched before the clock starts: grown as samples came,
  // it rose through the resident set it measures (200 bytes ten times a second, 0.12 MB a minute,
  // most of what the run with variations off drifted by).
  run.samples.resize(static_cast<std::size_t>(seconds / options.sample_interval) + 16);
  run.samples.clear();
  const auto start = SteadyClock::now();
  const auto end = start + std::chrono::duration_cast<SteadyClock::duration>(Seconds(seconds));
  const auto release_period =
      std::chrono::duration_cast<SteadyClock::duration>(Seconds(options.release_interval));
  auto next_release = start + release_period;
  auto next_frame = start;
  auto next_sample = start;
  double next_progress = options.progress_interval;
  for (;;) {
    auto now = SteadyClock::now();
    if (now >= next_sample) {
      run.samples.push_back(sample_of(parade, base, Seconds(now - start).count(), fixed_bytes, nvx || ati));
      if (run.samples.back().seconds >= next_progress && now < end) {
        report(describe_progress(run.name, run.samples.back(), seconds));
        next_progress += options.progress_interval;
      }
      next_sample += sample_period;
      // A frame longer than the interval: the next sample comes a whole interval later, not at once.
      if (next_sample <= now) next_sample = now + sample_period;
    }
    if (now >= end) break;
    // Ahead of the target recycle rate: hold the parade still until the clock catches up (the time
    // scale has headroom so that a machine slower than frame_rate still reaches the rate).
    const double elapsed = Seconds(now - start).count();
    const bool ahead = static_cast<double>(parade.counters().recycles - base.counters.recycles) >=
                       options.recycle_rate * elapsed + 1.0;
    if (now < next_frame || ahead) {
      std::this_thread::sleep_until(
          std::min({now < next_frame ? next_frame : now + frame_period, next_sample, end}));
      continue;
    }
    Result<FrameTimings> stepped = parade.step();
    if (!stepped) return Error{run.name + ": " + stepped.error().message};
    if (options.release_interval > 0.0 && SteadyClock::now() >= next_release) {
      release_free_heap();
      next_release += release_period;
    }
    next_frame += frame_period;
    // Behind schedule (a slow frame): carry on from now rather than rushing frames to catch up.
    if (next_frame + frame_period < SteadyClock::now()) next_frame = SteadyClock::now();
  }
  run.keys = key_counts(parade, base);
  return run;
}

std::string describe_run(const SoakRun& run) {
  const SoakSample& last = run.samples.back();
  char line[256];
  std::snprintf(
      line, sizeof line,
      "herd soak: %s: %.1f s, %llu frames, %llu recycles, %llu variations, %zu samples, rss %.1f MB, "
      "tracked gpu %.1f MB",
      run.name.c_str(), last.seconds, static_cast<unsigned long long>(last.frame),
      static_cast<unsigned long long>(last.recycles), static_cast<unsigned long long>(last.variations),
      run.samples.size(), static_cast<double>(last.rss_bytes) / 1e6,
      static_cast<double>(last.tracked_gpu_bytes()) / 1e6);
  std::string text = line;
  for (const SoakKeyCounts& k : run.keys) {
    std::snprintf(line, sizeof line, "\n  %s: %llu hits, %llu misses, %llu expired, %llu evicted",
                  k.key.c_str(), static_cast<unsigned long long>(k.hits),
                  static_cast<unsigned long long>(k.misses), static_cast<unsigned long long>(k.expired),
                  static_cast<unsigned long long>(k.evicted));
    text += line;
  }
  return text;
}

}  // namespace

Result<SoakOutcome> run_soak(const SoakOptions& options, render::Logger& logger,
                             const std::function<void(const std::string&)>& progress) {
  const std::function<void(const std::string&)> report = [&](const std::string& line) {
    if (progress) progress(line);
  };
  if (!(options.seconds > 0.0) || !std::isfinite(options.seconds))
    return Error{"seconds: expected a positive number"};
  if (!(options.recycle_rate > 0.0) || !std::isfinite(options.recycle_rate))
    return Error{"recycle rate: expected a positive number"};
  if (!(options.sample_interval > 0.0) || options.sample_interval * 4.0 > options.seconds)
    return Error{"sample interval: expected a positive number, at most a quarter of each run"};
  if (!(options.frame_rate >= 1.0) || options.frame_rate > 1000.0)
    return Error{"frame rate: expected 1 to 1000"};

  SoakOutcome outcome;
  outcome.layer_bytes = static_cast<double>(render::coat_bytes(options.texture_size, options.coat_format));
  outcome.object_band = render::ResourceManager::default_free_stack_capacity;
  Result<double> rate = calibrate(options, logger);
  if (!rate) return rate.error();
  outcome.calibrated_rate = *rate;
  outcome.time_scale = std::min(max_time_scale, headroom * options.recycle_rate / *rate);
  char line[160];
  std::snprintf(
      line, sizeof line,
      "herd soak: %.3f recycles per simulated second; time scale %.2f for %.2f recycles/s at %.0f fps", *rate,
      outcome.time_scale, options.recycle_rate, options.frame_rate);
  report(line);

  const double half = options.seconds / 2.0;
  for (bool variations : {false, true}) {
    Result<SoakRun> run = run_once(options, variations, outcome.time_scale, half, logger, outcome, report);
    if (!run) return run.error();
    report(describe_run(*run));
    outcome.runs.push_back(std::move(run).value());
  }
  return outcome;
}

}  // namespace herd::scenes
