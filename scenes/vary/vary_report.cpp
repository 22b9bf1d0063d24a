#include "vary_report.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "walk_report.hpp"

namespace herd::scenes {
namespace {

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::ranges::sort(values);
  const std::size_t half = values.size() / 2;
  return values.size() % 2 == 1 ? values[half] : 0.5 * (values[half - 1] + values[half]);
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

// Milliseconds rounded to microseconds: enough for a report, short to read.
double rounded(double ms) { return std::round(ms * 1000.0) / 1000.0; }

nlohmann::ordered_json summary(const std::vector<double>& ms) {
  return {{"mean", rounded(mean(ms))},
          {"median", rounded(median(ms))},
          {"min", rounded(ms.empty() ? 0.0 : *std::ranges::min_element(ms))},
          {"max", rounded(ms.empty() ? 0.0 : *std::ranges::max_element(ms))}};
}

}  // namespace

void VaryReport::add(std::uint64_t serial, const systems::HorseRoll& roll, const anim::Locomotion& locomotion,
                     const std::string& stem, double ms, double coat_ms, std::optional<double> coat_psnr_db) {
  total_ms_.push_back(ms);
  texture_ms_.push_back(coat_ms);
  if (coat_psnr_db) psnr_db_.push_back(*coat_psnr_db);
  nlohmann::ordered_json entry;
  entry["serial"] = serial;
  const nlohmann::ordered_json rolled = nlohmann::ordered_json::parse(systems::roll_report_json(roll));
  for (const auto& [key, value] : rolled.items()) entry[key] = value;
  entry["locomotion"] = {{"front_ratio", locomotion.front_ratio},
                         {"hind_ratio", locomotion.hind_ratio},
                         {"ground_offset", locomotion.ground_offset},
                         {"pitch", locomotion.pitch},
                         {"stride_scale", locomotion.stride_scale}};
  entry["files"] = {{"texture", stem + ".png"}, {"model", stem + ".glb"}};
  entry["ms"] = {{"total", rounded(ms)}, {"texture", rounded(coat_ms)}};
  if (coat_psnr_db) entry["coat_psnr_db"] = rounded(*coat_psnr_db);
  horses_.push_back(std::move(entry));
}

double VaryReport::mean_ms() const { return mean(total_ms_); }
double VaryReport::median_ms() const { return median(total_ms_); }

nlohmann::ordered_json VaryReport::json(const VaryRun& run) const {
  nlohmann::ordered_json report;
  report["command"] = "vary";
  report["seed"] = run.seed;
  report["count"] = run.count;
  report["texture_size"] = run.texture_size;
  report["mask_scale"] = run.mask_scale;
  report["coat_format"] = run.coat_format;
  report["model"] = run.model;
  report["clip"] = run.clip;
  report["walk"] = foot_lock_json(run.foot_lock);
  report["recipe"] = run.recipe;
  report["renderer"] = run.renderer;
  nlohmann::ordered_json per_variation = summary(total_ms_);
  per_variation["each"] = nlohmann::ordered_json::array();
  for (double ms : total_ms_) per_variation["each"].push_back(rounded(ms));
  report["ms_per_variation"] = std::move(per_variation);
  report["texture_ms"] = summary(texture_ms_);
  if (!psnr_db_.empty()) {
    report["coat_psnr_db"] = {{"mean", rounded(mean(psnr_db_))},
                              {"min", rounded(*std::ranges::min_element(psnr_db_))},
                              {"max", rounded(*std::ranges::max_element(psnr_db_))}};
  }
  report["horses"] = horses_;
  return report;
}

}  // namespace herd::scenes
