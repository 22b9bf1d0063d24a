#pragma once
// The memory soak's runs (issue 6): the parade headless with recycling sped up, once with
// variations off and once on, sampled at a fixed interval: the soak's loop. The bookkeeping is in
// soak.hpp, the report in soak_report.hpp.
//
// Recycling speed: a short calibration (the same scene, simulation only) measures recycles per
// simulated second; the time scale is three times the requested recycle rate over that, frames
// are paced at `frame_rate` per second of wall time at most, and the runner holds the parade
// still whenever it has recycled more than rate × elapsed time. So the rate holds on a machine
// that keeps a third of frame_rate; a slower one recycles less (the summary reports the rate).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "herd/anim/result.hpp"
#include "herd/render/context.hpp"
#include "herd/render/log.hpp"
#include "parade.hpp"
#include "soak.hpp"

namespace herd::scenes {

/// How a soak runs.
struct SoakOptions {
  double seconds = 60.0;  ///< both runs together: half with variations off, then half on
  int horses = 9;
  std::string clip;                                            ///< the clip to walk (ParadeOptions::clip)
  bool foot_lock = true;                                       ///< ParadeOptions::foot_lock
  double recycle_rate = 4.0;                                   ///< target recycles per second of wall time
  int texture_size = 1024;                                     ///< coat texture edge
  render::CoatFormat coat_format = render::CoatFormat::rgba8;  ///< ParadeOptions::coat_format
  std::uint64_t seed = 1;
  double sample_interval = 0.1;  ///< seconds between samples
  double frame_rate = 30.0;      ///< frames per second of wall time the runner paces to
  double prime_seconds =
      2.0;  ///< each run first steps this long unsampled (shader compilation, first targets)
  FrameSize frame{320, 180};        ///< the (small) offscreen frame each step draws
  double progress_interval = 60.0;  ///< seconds between the status lines of a run
  /// Seconds between release_free_heap() calls (0: never; tune_allocator()'s release_interval).
  double release_interval = 0.0;
};

/// What the soak measured.
struct SoakOutcome {
  std::vector<SoakRun> runs;     ///< variations off, then on
  double time_scale = 1.0;       ///< simulated seconds per frame × frame_rate
  double calibrated_rate = 0.0;  ///< recycles per simulated second (calibration)
  double layer_bytes = 0.0;      ///< one coat layer with its mips, in the soak's coat format
  std::uint64_t texture_array_bytes = 0;
  std::vector<CoatClassStats> coat_classes;  ///< the coat arrays (one class: texture_size)
  std::string model;                         ///< the model's name (Parade::model_name)
  std::string clip;                          ///< the clip its horses walk
  anim::WalkLock foot_lock;                  ///< what foot locking did to it
  std::string driver;                        ///< GL_RENDERER
  std::string driver_memory;                 ///< the extension the driver figure came from, or "none"
  std::uint64_t object_band = 0;             ///< the pool's bound on GL object counts (its free stack)
};

/// Runs the calibration and both runs. `progress` (may be empty) gets one line per phase and,
/// during each run, one every progress_interval (seconds, frames, recycles, RSS so far). An
/// Error for bad options, a parade that cannot be created, or a frame that fails.
[[nodiscard]] Result<SoakOutcome> run_soak(const SoakOptions& options, render::Logger& logger,
                                           const std::function<void(const std::string&)>& progress = {});

}  // namespace herd::scenes
