#pragma once
// report.json of `herd vary`, apart from the loop that writes the horses: every horse's roll,
// locomotion, files and milliseconds, and the run's figures per variation.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "herd/anim/foot_lock.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/systems/horse_roll.hpp"

namespace herd::scenes {

/// What a `herd vary` run was, for its report.
struct VaryRun {
  std::uint64_t seed = 0;
  std::int64_t count = 0;
  int texture_size = 0;
  int mask_scale = 1;
  std::string coat_format;   ///< whose PSNR the horses report ("rgba8": none)
  std::string model;         ///< the model's name
  std::string clip;          ///< the clip its horses walk
  anim::WalkLock foot_lock;  ///< what foot locking did to it
  std::string recipe;        ///< the recipe's file, or "parade.json (built-in)"
  std::string renderer;      ///< the GL renderer string
};

/// The horses written so far and their times.
class VaryReport {
 public:
  /// Horse `serial`: its roll, the locomotion of its shape, its files "STEM.png" and "STEM.glb",
  /// the milliseconds it took in all and for its coat, and its coat's PSNR in the run's coat
  /// format (none for rgba8).
  void add(std::uint64_t serial, const systems::HorseRoll& roll, const anim::Locomotion& locomotion,
           const std::string& stem, double ms, double coat_ms, std::optional<double> coat_psnr_db = {});
  /// Mean and median milliseconds per horse.
  [[nodiscard]] double mean_ms() const;
  [[nodiscard]] double median_ms() const;
  /// report.json: the run, the milliseconds per variation (mean, median, min, max, each) and per
  /// coat, the coats' PSNR in the coat format (mean, min, max), and every horse.
  [[nodiscard]] nlohmann::ordered_json json(const VaryRun& run) const;

 private:
  std::vector<double> total_ms_;
  std::vector<double> texture_ms_;
  std::vector<double> psnr_db_;
  nlohmann::ordered_json horses_ = nlohmann::ordered_json::array();
};

}  // namespace herd::scenes
