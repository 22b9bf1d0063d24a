#include "soak.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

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

}  // namespace herd::scenes
