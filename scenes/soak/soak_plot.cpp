#include "soak_plot.hpp"

#include <array>
#include <cstdio>
#include <limits>
#include <string>

#include "plot.hpp"

namespace herd::scenes {
namespace {

struct Category {
  const char* label;
  Rgb colour;
  double (*value)(const SoakSample&);
};

double mb(std::uint64_t bytes) { return static_cast<double>(bytes) / 1e6; }

const std::array<Category, 7> categories = {{
    {"host rss", {31, 119, 180}, [](const SoakSample& s) { return mb(s.rss_bytes); }},
    {"tracked gpu", {255, 127, 14}, [](const SoakSample& s) { return mb(s.tracked_gpu_bytes()); }},
    {"coat layers", {127, 127, 127}, [](const SoakSample& s) { return mb(s.fixed_gpu_bytes); }},
    {"assigned", {44, 160, 44}, [](const SoakSample& s) { return mb(s.assigned_bytes); }},
    {"intermediate", {214, 39, 40}, [](const SoakSample& s) { return mb(s.intermediate_bytes); }},
    {"idle", {148, 103, 189}, [](const SoakSample& s) { return mb(s.idle_bytes); }},
    {"free stack", {140, 86, 75}, [](const SoakSample& s) { return mb(s.free_stack_bytes); }},
}};

}  // namespace

anim::Image soak_plot(const SoakOptions& options, const SoakSummary& summary,
                      const std::vector<SoakRun>& runs) {
  std::vector<PlotPanel> panels;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const SoakRun& run = runs[r];
    PlotPanel panel;
    panel.title = std::string(run.variations ? "variations on" : "variations off") + ": " +
                  (summary.runs[r].pass() ? "pass" : "fail");
    for (const Category& category : categories) {
      PlotSeries series{category.label, category.colour, {}, {}};
      for (const SoakSample& s : run.samples) {
        series.x.push_back(s.seconds);
        series.y.push_back(category.value(s));
      }
      panel.series.push_back(std::move(series));
    }
    const bool driver = !run.samples.empty() && run.samples.front().driver_total_bytes.has_value();
    if (driver) {
      PlotSeries series{"driver used", {227, 119, 194}, {}, {}};
      for (const SoakSample& s : run.samples) {
        series.x.push_back(s.seconds);
        series.y.push_back(s.driver_total_bytes && s.driver_free_bytes
                               ? mb(*s.driver_total_bytes - *s.driver_free_bytes)
                               : std::numeric_limits<double>::quiet_NaN());
      }
      panel.series.push_back(std::move(series));
    }
    panels.push_back(std::move(panel));
  }
  ChartConfig chart;
  chart.width = 1600;
  chart.height = 720;
  char title[160];
  std::snprintf(title, sizeof title, "herd soak: memory over time (%d horses, %d px coats, %.1f recycles/s)",
                options.horses, options.texture_size, options.recycle_rate);
  chart.title = title;
  chart.x_label = "time (s)";
  chart.y_label = "MB";
  return draw_chart(chart, panels);
}

}  // namespace herd::scenes
