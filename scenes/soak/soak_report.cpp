#include "soak_report.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

namespace herd::scenes {
namespace {

nlohmann::json series_json(const SeriesStats& stats) {
  return {{"peak", stats.peak},
          {"min", stats.minimum},
          {"mean", stats.mean},
          {"steady_mean", stats.steady_mean},
          {"steady_min", stats.steady_minimum},
          {"steady_max", stats.steady_maximum},
          {"steady_deviation", std::isfinite(stats.steady_deviation) ? nlohmann::json(stats.steady_deviation)
                                                                     : nlohmann::json(nullptr)},
          {"drift_per_second", stats.drift_per_second}};
}

nlohmann::json keys_json(std::span<const SoakKeyCounts> keys) {
  nlohmann::json list = nlohmann::json::array();
  for (const SoakKeyCounts& k : keys) {
    list.push_back({{"key", k.key},
                    {"target_bytes", k.target_bytes},
                    {"hits", k.hits},
                    {"misses", k.misses},
                    {"expired", k.expired},
                    {"evicted", k.evicted}});
  }
  return list;
}

template <class T>
nlohmann::json optional_json(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

}  // namespace

std::span<const std::string_view> soak_csv_columns() {
  static const std::array<std::string_view, 22> names = {"run",
                                                         "seconds",
                                                         "frame",
                                                         "gl_textures",
                                                         "gl_framebuffers",
                                                         "assigned_bytes",
                                                         "intermediate_bytes",
                                                         "idle_bytes",
                                                         "free_stack_bytes",
                                                         "fixed_gpu_bytes",
                                                         "tracked_gpu_bytes",
                                                         "pool_hits",
                                                         "pool_misses",
                                                         "rss_bytes",
                                                         "driver_free_bytes",
                                                         "driver_total_bytes",
                                                         "heap_in_use_bytes",
                                                         "heap_free_bytes",
                                                         "heap_mmapped_bytes",
                                                         "recycles",
                                                         "variations",
                                                         "filter_programs"};
  return names;
}

std::string soak_csv(std::span<const SoakRun> runs) {
  std::ostringstream csv;
  const auto names = soak_csv_columns();
  for (std::size_t i = 0; i < names.size(); ++i) csv << (i == 0 ? "" : ",") << names[i];
  csv << '\n';
  auto optional = [](const std::optional<std::uint64_t>& value) {
    return value ? std::to_string(*value) : std::string();
  };
  for (const SoakRun& run : runs) {
    for (const SoakSample& s : run.samples) {
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%.3f", s.seconds);
      csv << run.name << ',' << seconds << ',' << s.frame << ',' << s.gl_textures << ',' << s.gl_framebuffers
          << ',' << s.assigned_bytes << ',' << s.intermediate_bytes << ',' << s.idle_bytes << ','
          << s.free_stack_bytes << ',' << s.fixed_gpu_bytes << ',' << s.tracked_gpu_bytes() << ','
          << s.pool_hits << ',' << s.pool_misses << ',' << s.rss_bytes << ',' << optional(s.driver_free_bytes)
          << ',' << optional(s.driver_total_bytes) << ',' << optional(s.heap_in_use_bytes) << ','
          << optional(s.heap_free_bytes) << ',' << optional(s.heap_mmapped_bytes) << ',' << s.recycles << ','
          << s.variations << ',' << s.filter_programs << '\n';
    }
  }
  return csv.str();
}

nlohmann::json soak_json(const SoakSummary& summary, const nlohmann::json& settings) {
  nlohmann::json runs = nlohmann::json::object();
  for (const RunSummary& run : summary.runs) {
    nlohmann::json memory = {
        {"rss_bytes", series_json(run.rss)},
        {"tracked_gpu_bytes", series_json(run.tracked_gpu)},
        {"assigned_bytes", series_json(run.assigned)},
        {"intermediate_bytes", series_json(run.intermediate)},
        {"idle_bytes", series_json(run.idle)},
        {"free_stack_bytes", series_json(run.free_stack)},
        {"driver_used_bytes", run.driver_used ? series_json(*run.driver_used) : nlohmann::json(nullptr)}};
    runs[run.name] = {
        {"variations", run.variations},
        {"samples", run.samples},
        {"seconds", run.seconds},
        {"frames", run.frames},
        {"recycles", run.recycles},
        {"recycles_per_second", run.recycles_per_second},
        {"variations_generated", run.variations_generated},
        {"variations_per_second", run.variations_per_second},
        {"memory", memory},
        {"filter_programs",
         {{"at_warm_up_end", run.filter_programs_steady}, {"at_end", run.filter_programs}}},
        {"gl_objects",
         {{"textures", series_json(run.gl_textures)}, {"framebuffers", series_json(run.gl_framebuffers)}}},
        {"pool",
         {{"hits", run.hits},
          {"misses", run.misses},
          {"hit_rate", optional_json(run.hit_rate)},
          {"steady_acquires", run.steady_acquires},
          {"steady_hit_rate", optional_json(run.steady_hit_rate)},
          {"keys", keys_json(run.keys)}}},
        {"checks",
         {{"rss_within_tolerance", run.rss_ok},
          {"tracked_gpu_within_tolerance", run.tracked_ok},
          {"gl_objects_within_band", run.objects_ok},
          {"hit_rate_at_least_minimum", run.hit_rate_ok},
          {"pass", run.pass()}}},
    };
  }
  return {
      {"settings", settings},
      {"limits",
       {{"warm_up_fraction", summary.limits.warm_up_fraction},
        {"tolerance", summary.limits.tolerance},
        {"object_band", summary.limits.object_band},
        {"min_hit_rate", summary.limits.min_hit_rate}}},
      {"runs", runs},
      {"memory_per_horse",
       {{"horses", summary.per_horse.horses},
        {"layer_bytes", summary.per_horse.layer_bytes},
        {"rss_bytes", summary.per_horse.rss_bytes},
        {"tracked_gpu_bytes", summary.per_horse.tracked_gpu_bytes}}},
      {"pass", summary.pass()},
      {"verdict", summary.verdict_line()},
  };
}

}  // namespace herd::scenes
