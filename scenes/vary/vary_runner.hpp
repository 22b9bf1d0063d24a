#pragma once
// `herd vary`'s loop: horses 0..N-1 of a run, each written as its coat (PNG) and as a GLB, then
// report.json, into a folder that appears only once complete (output_folder.hpp). The pieces of
// one horse are vary.hpp, the report vary_report.hpp; the command line that fills VaryOptions is
// scenes/commands/command_vary.cpp.

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>

#include "herd/anim/foot_lock.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/coat_encoder.hpp"
#include "herd/render/log.hpp"
#include "progress.hpp"

namespace herd::scenes {

/// What `herd vary` writes.
struct VaryOptions {
  std::int64_t count = 1;   ///< horses 0..count-1
  std::uint64_t seed = 1;   ///< the run seed (the parade's)
  int texture_size = 1024;  ///< coat edge in texels, already checked (cli::texture_size)
  int mask_scale = 1;       ///< masks drawn at 1/mask_scale of the coat size
  /// The format whose PSNR the report gives for each coat (the PNGs are lossless whatever it is).
  render::CoatFormat coat_format = render::CoatFormat::rgba8;
  std::filesystem::path out;  ///< the folder
  std::string model;          ///< glTF file; empty: the built-in horse
  std::string recipe;         ///< recipe file; empty: the built-in parade recipe
  std::string clip;           ///< the clip to walk; empty: the recipe's, else the rule
  bool foot_lock = true;      ///< hold an in-place walk's feet on the ground (anim::lock_walk)
  ProgressStyle progress = ProgressStyle::none;
  int progress_columns = 80;  ///< width of the terminal bar
};

/// What a run wrote.
struct VaryOutcome {
  std::string model;         ///< the model's name (its file, or "built-in horse")
  std::string clip;          ///< the clip its horses walk
  anim::WalkLock foot_lock;  ///< what foot locking did to it
  double mean_ms = 0.0;
  double median_ms = 0.0;
};

/// Checks everything before the first file is written (recipe, model, every horse's shape and
/// coat against the GL limits, the folder), then writes the horses. `err` gets the model's load
/// warnings and the progress. An Error (one line naming the file or horse, the field and the
/// reason) leaves `options.out` as it was; so does SIGINT or SIGTERM during the run.
[[nodiscard]] Result<VaryOutcome> run_vary(const VaryOptions& options, render::Logger& logger,
                                           std::ostream& err);

}  // namespace herd::scenes
