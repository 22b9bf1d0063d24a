#pragma once
// The memory soak's bookkeeping (issue 6): what one sample holds, the summary of a run (peak,
// mean, drift), the verdict, and the figure of memory per live horse. Pure arithmetic over
// samples. Beside it: the loop that takes them (soak_runner.hpp), the report they are written to
// (soak_report.hpp: samples.csv, summary.json), the plot (soak_plot.hpp) and the process's
// memory figures (process_memory.hpp). The command line is scenes/commands/command_soak.cpp.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "herd/anim/result.hpp"

namespace herd::scenes {

/// One look at the process and the resource manager, taken between frames.
struct SoakSample {
  double seconds = 0.0;                  ///< since the run's first frame
  std::uint64_t frame = 0;               ///< frames stepped since the run's start
  std::uint64_t gl_textures = 0;         ///< GL textures alive in the resource manager
  std::uint64_t gl_framebuffers = 0;     ///< GL framebuffers alive in the resource manager
  std::uint64_t assigned_bytes = 0;      ///< held, assigned to an owner (coats, position maps)
  std::uint64_t intermediate_bytes = 0;  ///< held, transient (a generation in flight)
  std::uint64_t idle_bytes = 0;          ///< released, younger than the lifetime
  std::uint64_t free_stack_bytes = 0;    ///< expired, kept for reuse
  std::uint64_t fixed_gpu_bytes = 0;     ///< allocated once outside the pool (the coat layers)
  std::uint64_t pool_hits = 0;           ///< acquires served from idle or the free stack, since the start
  std::uint64_t pool_misses = 0;         ///< acquires that allocated, since the start
  std::uint64_t rss_bytes = 0;           ///< process resident set
  std::optional<std::uint64_t> driver_free_bytes;   ///< the driver's free video memory, if it says
  std::optional<std::uint64_t> driver_total_bytes;  ///< the driver's total video memory, if it says
  std::uint64_t recycles = 0;                       ///< horses recycled since the start
  std::uint64_t variations = 0;                     ///< coat textures generated since the start
  std::optional<std::uint64_t> heap_in_use_bytes;   ///< the C library's heap: allocated, every arena
  std::optional<std::uint64_t> heap_free_bytes;     ///< free inside the heap (kept from the system)
  std::optional<std::uint64_t> heap_mmapped_bytes;  ///< allocations served by their own mmap
  std::uint64_t filter_programs = 0;  ///< colour filter programs compiled (llvmpipe keeps each one's code)

  /// GPU bytes the project accounts for: the pool's four categories plus the fixed allocations.
  [[nodiscard]] std::uint64_t tracked_gpu_bytes() const {
    return assigned_bytes + intermediate_bytes + idle_bytes + free_stack_bytes + fixed_gpu_bytes;
  }
};

/// One render-target key's pool counters over a run (from the run's start, after priming): which
/// acquires allocate, and which targets the full free stack pushes off.
struct SoakKeyCounts {
  std::string key;                 ///< e.g. "1024x1024 rgba8 mipmapped"
  std::uint64_t target_bytes = 0;  ///< one target of this key
  std::uint64_t hits = 0;          ///< acquires served by an idle or free-stack target
  std::uint64_t misses = 0;        ///< acquires that allocated
  std::uint64_t expired = 0;       ///< idle targets that reached the lifetime (onto the free stack)
  std::uint64_t evicted = 0;       ///< deleted to make room on the full free stack
};

/// The samples of one run and what it was.
struct SoakRun {
  std::string name;  ///< "variations_off" or "variations_on"
  bool variations = false;
  std::vector<SoakSample> samples;
  std::vector<SoakKeyCounts> keys;  ///< every key acquired during the run, in first-acquired order
};

/// Peak, mean and drift of one quantity over a run.
struct SeriesStats {
  double peak = 0.0;
  double minimum = 0.0;
  double mean = 0.0;              ///< over every sample
  double steady_mean = 0.0;       ///< over the samples after the warm-up
  double steady_deviation = 0.0;  ///< largest |x − steady_mean| / steady_mean after the warm-up (0 when the
                                  ///< mean is 0 and so is every x)
  double steady_minimum = 0.0;
  double steady_maximum = 0.0;
  double drift_per_second = 0.0;  ///< least-squares slope over the second half of the run (units per second)
};

/// The limits the verdict applies (issue 6 §3).
struct VerdictLimits {
  double warm_up_fraction = 0.10;  ///< the first part of the run, not judged
  double tolerance = 0.02;         ///< host RSS and tracked GPU bytes stay within ±this of their mean
  std::uint64_t object_band = 7;   ///< GL object counts may move by at most this (the free stack's size)
  double min_hit_rate = 0.95;      ///< pool hits / acquires after the warm-up
};

/// One run's summary and its part of the verdict.
struct RunSummary {
  std::string name;
  bool variations = false;
  std::size_t samples = 0;
  double seconds = 0.0;  ///< time of the last sample
  std::uint64_t frames = 0;
  std::uint64_t recycles = 0;
  std::uint64_t variations_generated = 0;
  double variations_per_second = 0.0;
  double recycles_per_second = 0.0;
  SeriesStats rss;
  SeriesStats tracked_gpu;
  SeriesStats gl_textures;
  SeriesStats gl_framebuffers;
  SeriesStats assigned;
  SeriesStats intermediate;
  SeriesStats idle;
  SeriesStats free_stack;
  std::optional<SeriesStats> driver_used;  ///< total − free, when the driver gives both
  std::uint64_t hits = 0;                  ///< over the whole run
  std::uint64_t misses = 0;
  std::optional<double> hit_rate;            ///< over the whole run; none when nothing was acquired
  std::uint64_t steady_acquires = 0;         ///< acquires after the warm-up
  std::optional<double> steady_hit_rate;     ///< after the warm-up; none when nothing was acquired
  std::vector<SoakKeyCounts> keys;           ///< the run's per-key counters
  std::uint64_t filter_programs_steady = 0;  ///< colour filter programs compiled by the warm-up's end
  std::uint64_t filter_programs = 0;         ///< by the run's end (each one's code stays in RSS)
  // The verdict's checks.
  bool rss_ok = false;
  bool tracked_ok = false;
  bool objects_ok = false;
  bool hit_rate_ok = false;
  [[nodiscard]] bool pass() const { return rss_ok && tracked_ok && objects_ok && hit_rate_ok; }
};

/// Memory per live unique horse: the variations-on run's steady means minus the off run's, per horse.
struct PerHorse {
  std::size_t horses = 0;
  double layer_bytes =
      0.0;  ///< one coat layer of the texture array, mips included (what a horse holds by design)
  double tracked_gpu_bytes = 0.0;  ///< (tracked on − tracked off) / horses: the pool's share per horse
  double rss_bytes = 0.0;  ///< (RSS on − RSS off) / horses: what the process really grew by per horse
};

/// Both runs, the per-horse figure and the verdict.
struct SoakSummary {
  std::vector<RunSummary> runs;
  PerHorse per_horse;
  VerdictLimits limits;
  [[nodiscard]] bool pass() const;
  /// The verdict and the figures on one line (no newline), e.g. "herd soak: PASS off: ... | on: ...".
  [[nodiscard]] std::string verdict_line() const;
};

/// Least-squares slope of y over x; 0 with fewer than two points or no spread in x.
[[nodiscard]] double least_squares_slope(std::span<const double> x, std::span<const double> y);

/// Summarises one run and judges it. The warm-up ends at warm_up_fraction of the last sample's
/// time; the drift is the slope over the samples in the second half of that time.
[[nodiscard]] RunSummary summarise_run(const SoakRun& run, const VerdictLimits& limits = {});

/// Summaries of every run; the per-horse figure when both an off and an on run are present.
[[nodiscard]] SoakSummary summarise(std::span<const SoakRun> runs, std::size_t horses, double layer_bytes,
                                    const VerdictLimits& limits = {});

}  // namespace herd::scenes
