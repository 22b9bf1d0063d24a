#include "soak.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

// glibc's allocator is the one in use: not under AddressSanitizer, which brings its own (its
// mallopt does nothing and glibc's figures would describe a heap nobody allocates from).
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define HERD_GLIBC_MALLOC 1
#else
#define HERD_GLIBC_MALLOC 0
#endif

namespace herd::scenes {

namespace {

SeriesStats stats_of(std::span<const SoakSample> samples, double warm_up_end, double half,
                     const std::function<double(const SoakSample&)>& value) {
  SeriesStats stats;
  if (samples.empty()) return stats;
  double sum = 0.0;
  double steady_sum = 0.0;
  std::size_t steady = 0;
  stats.peak = stats.minimum = value(samples.front());
  std::vector<double> x;
  std::vector<double> y;
  for (const SoakSample& sample : samples) {
    const double v = value(sample);
    stats.peak = std::max(stats.peak, v);
    stats.minimum = std::min(stats.minimum, v);
    sum += v;
    if (sample.seconds >= warm_up_end) {
      steady_sum += v;
      if (steady == 0) stats.steady_minimum = stats.steady_maximum = v;
      stats.steady_minimum = std::min(stats.steady_minimum, v);
      stats.steady_maximum = std::max(stats.steady_maximum, v);
      ++steady;
    }
    if (sample.seconds >= half) {
      x.push_back(sample.seconds);
      y.push_back(v);
    }
  }
  stats.mean = sum / static_cast<double>(samples.size());
  if (steady > 0) {
    stats.steady_mean = steady_sum / static_cast<double>(steady);
    const double spread =
        std::max(stats.steady_maximum - stats.steady_mean, stats.steady_mean - stats.steady_minimum);
    if (stats.steady_mean > 0.0) {
      stats.steady_deviation = spread / stats.steady_mean;
    } else {
      // A mean of zero with anything non-zero around it is an unbounded relative swing.
      stats.steady_deviation = spread > 0.0 ? INFINITY : 0.0;
    }
  }
  stats.drift_per_second = least_squares_slope(x, y);
  return stats;
}

std::string megabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
  return text;
}

std::string percent(double fraction) {
  if (!std::isfinite(fraction)) return "inf%";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f%%", fraction * 100.0);
  return text;
}

std::string signed_megabytes_per_minute(double bytes_per_second) {
  char text[40];
  std::snprintf(text, sizeof text, "%+.2f MB/min", bytes_per_second * 60.0 / 1e6);
  return text;
}

std::string run_line(const RunSummary& run) {
  std::ostringstream line;
  line << (run.variations ? "on" : "off") << ": rss " << megabytes(run.rss.steady_mean) << " ±"
       << percent(run.rss.steady_deviation) << " drift "
       << signed_megabytes_per_minute(run.rss.drift_per_second) << (run.rss_ok ? "" : " FAIL") << ", gpu "
       << megabytes(run.tracked_gpu.steady_mean) << " ±" << percent(run.tracked_gpu.steady_deviation)
       << " drift " << signed_megabytes_per_minute(run.tracked_gpu.drift_per_second)
       << (run.tracked_ok ? "" : " FAIL") << ", textures "
       << static_cast<std::uint64_t>(run.gl_textures.steady_minimum) << ".."
       << static_cast<std::uint64_t>(run.gl_textures.steady_maximum) << (run.objects_ok ? "" : " FAIL")
       << ", hits ";
  if (run.steady_hit_rate) {
    line << percent(*run.steady_hit_rate) << " of " << run.steady_acquires;
  } else {
    line << "n/a (no acquires)";
  }
  line << (run.hit_rate_ok ? "" : " FAIL");
  char rates[64];
  std::snprintf(rates, sizeof rates, ", %.2f variations/s, %llu recycles", run.variations_per_second,
                static_cast<unsigned long long>(run.recycles));
  line << rates;
  return line.str();
}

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

double least_squares_slope(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return 0.0;
  double mean_x = 0.0;
  double mean_y = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean_x += x[i];
    mean_y += y[i];
  }
  mean_x /= static_cast<double>(n);
  mean_y /= static_cast<double>(n);
  double sxy = 0.0;
  double sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mean_x) * (y[i] - mean_y);
    sxx += (x[i] - mean_x) * (x[i] - mean_x);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

RunSummary summarise_run(const SoakRun& run, const VerdictLimits& limits) {
  RunSummary summary;
  summary.name = run.name;
  summary.variations = run.variations;
  summary.samples = run.samples.size();
  if (run.samples.empty()) return summary;  // every check stays false: no evidence is no pass
  const SoakSample& first = run.samples.front();
  const SoakSample& last = run.samples.back();
  summary.seconds = last.seconds;
  summary.frames = last.frame;
  summary.recycles = last.recycles;
  summary.variations_generated = last.variations;
  if (last.seconds > 0.0) {
    summary.variations_per_second = static_cast<double>(last.variations) / last.seconds;
    summary.recycles_per_second = static_cast<double>(last.recycles) / last.seconds;
  }
  const double warm_up_end = limits.warm_up_fraction * last.seconds;
  const double half = 0.5 * last.seconds;
  const std::span<const SoakSample> samples = run.samples;
  auto of = [&](auto member) {
    return stats_of(samples, warm_up_end, half,
                    [member](const SoakSample& s) { return static_cast<double>(std::invoke(member, s)); });
  };
  summary.rss = of(&SoakSample::rss_bytes);
  summary.tracked_gpu = of(&SoakSample::tracked_gpu_bytes);
  summary.gl_textures = of(&SoakSample::gl_textures);
  summary.gl_framebuffers = of(&SoakSample::gl_framebuffers);
  summary.assigned = of(&SoakSample::assigned_bytes);
  summary.intermediate = of(&SoakSample::intermediate_bytes);
  summary.idle = of(&SoakSample::idle_bytes);
  summary.free_stack = of(&SoakSample::free_stack_bytes);
  const bool driver = std::ranges::all_of(
      run.samples, [](const SoakSample& s) { return s.driver_free_bytes && s.driver_total_bytes; });
  if (driver) {
    summary.driver_used = stats_of(samples, warm_up_end, half, [](const SoakSample& s) {
      return static_cast<double>(*s.driver_total_bytes) - static_cast<double>(*s.driver_free_bytes);
    });
  }

  summary.keys = run.keys;
  summary.hits = last.pool_hits;
  summary.misses = last.pool_misses;
  if (last.pool_hits + last.pool_misses > 0) {
    summary.hit_rate =
        static_cast<double>(last.pool_hits) / static_cast<double>(last.pool_hits + last.pool_misses);
  }
  // The pool's counters at the end of the warm-up: the last sample taken before it ends.
  const SoakSample* start = &first;
  for (const SoakSample& sample : run.samples) {
    if (sample.seconds > warm_up_end) break;
    start = &sample;
  }
  const std::uint64_t hits = last.pool_hits - start->pool_hits;
  const std::uint64_t misses = last.pool_misses - start->pool_misses;
  summary.steady_acquires = hits + misses;
  if (summary.steady_acquires > 0) {
    summary.steady_hit_rate = static_cast<double>(hits) / static_cast<double>(summary.steady_acquires);
  }
  summary.filter_programs_steady = start->filter_programs;
  summary.filter_programs = last.filter_programs;

  summary.rss_ok = summary.rss.steady_deviation <= limits.tolerance;
  summary.tracked_ok = summary.tracked_gpu.steady_deviation <= limits.tolerance;
  const auto band = static_cast<double>(limits.object_band);
  summary.objects_ok =
      summary.gl_textures.steady_maximum - summary.gl_textures.steady_minimum <= band &&
      summary.gl_framebuffers.steady_maximum - summary.gl_framebuffers.steady_minimum <= band;
  // With nothing acquired after the warm-up (variations off) the pool had nothing to miss.
  summary.hit_rate_ok = !summary.steady_hit_rate || *summary.steady_hit_rate >= limits.min_hit_rate;
  return summary;
}

SoakSummary summarise(std::span<const SoakRun> runs, std::size_t horses, double layer_bytes,
                      const VerdictLimits& limits) {
  SoakSummary summary;
  summary.limits = limits;
  for (const SoakRun& run : runs) summary.runs.push_back(summarise_run(run, limits));
  summary.per_horse.horses = horses;
  summary.per_horse.layer_bytes = layer_bytes;
  const RunSummary* off = nullptr;
  const RunSummary* on = nullptr;
  for (const RunSummary& run : summary.runs) (run.variations ? on : off) = &run;
  if (off != nullptr && on != nullptr && horses > 0) {
    const auto n = static_cast<double>(horses);
    summary.per_horse.tracked_gpu_bytes = (on->tracked_gpu.steady_mean - off->tracked_gpu.steady_mean) / n;
    summary.per_horse.rss_bytes = (on->rss.steady_mean - off->rss.steady_mean) / n;
  }
  return summary;
}

bool SoakSummary::pass() const {
  return !runs.empty() && std::ranges::all_of(runs, [](const RunSummary& run) { return run.pass(); });
}

std::string SoakSummary::verdict_line() const {
  std::ostringstream line;
  line << "herd soak: " << (pass() ? "PASS" : "FAIL");
  for (std::size_t i = 0; i < runs.size(); ++i) line << (i == 0 ? " " : " | ") << run_line(runs[i]);
  if (per_horse.horses > 0) {
    line << " | per horse: layer " << megabytes(per_horse.layer_bytes) << ", rss "
         << megabytes(per_horse.rss_bytes) << ", pool " << megabytes(per_horse.tracked_gpu_bytes);
  }
  return line.str();
}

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
        {"filter_programs", {{"at_warm_up_end", run.filter_programs_steady}, {"at_end", run.filter_programs}}},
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

std::uint64_t resident_set_bytes() {
  // statm: size resident shared text lib data dt, in pages.
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size = 0;
  std::uint64_t resident = 0;
  if (!(statm >> size >> resident)) return 0;
  const long page = sysconf(_SC_PAGESIZE);
  return resident * static_cast<std::uint64_t>(page > 0 ? page : 4096);
}

AllocatorSettings tune_allocator() {
#if HERD_GLIBC_MALLOC
  constexpr int mmap_threshold = 256 * 1024;
  constexpr int trim_threshold = 64 * 1024 * 1024;
  if (mallopt(M_MMAP_THRESHOLD, mmap_threshold) == 1 && mallopt(M_TRIM_THRESHOLD, trim_threshold) == 1) {
    return {true, mmap_threshold, trim_threshold};
  }
#endif
  return {};
}

std::optional<HeapFigures> heap_figures() {
#if HERD_GLIBC_MALLOC && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 info = mallinfo2();
  return HeapFigures{info.uordblks, info.fordblks, info.hblkhd};
#else
  return std::nullopt;
#endif
}

}  // namespace herd::scenes
