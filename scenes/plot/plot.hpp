#pragma once
// Line charts drawn by the project itself into an RGBA8 image: one or more panels side by side,
// each with labelled axes, tick values, a line per series and a legend, under a common title.
// Text comes from the bitmap font in font.hpp. Used by `herd soak` for its memory-over-time plot
// (scenes/soak/soak_plot.cpp says what it shows).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "font.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::scenes {

/// One line: points (x[i], y[i]) joined in order; a non-finite y breaks the line.
struct PlotSeries {
  std::string label;
  Rgb colour;
  std::vector<double> x;
  std::vector<double> y;
};

/// One panel: its own title and lines; the axes' labels and ranges come from the chart.
struct PlotPanel {
  std::string title;
  std::vector<PlotSeries> series;
};

/// The whole chart.
struct ChartConfig {
  int width = 1600;
  int height = 720;
  std::string title;
  std::string x_label;
  std::string y_label;
  bool y_from_zero = true;  ///< the y axis starts at 0 when no value is negative
  bool x_from_zero = true;  ///< the x axis starts at 0 when no value is negative (time axes)
};

/// A rectangle in pixels: [x, x + width) × [y, y + height).
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

/// Where one panel's parts are, and the data range its plot area shows.
struct PanelLayout {
  PixelRect plot;  ///< the plot area inside the axes
  double x_min = 0.0;
  double x_max = 1.0;
  double y_min = 0.0;
  double y_max = 1.0;
  std::vector<double> x_ticks;
  std::vector<double> y_ticks;
  std::vector<PixelRect> swatches;  ///< the legend's colour swatch of each series, in order
};

/// Every panel's layout. All panels share the x and y ranges, so they compare at a glance.
struct ChartLayout {
  std::vector<PanelLayout> panels;
};

/// Places the panels, picks the ranges and ticks from the data (1, 2, 2.5 or 5 × 10^k steps).
[[nodiscard]] ChartLayout layout_chart(const ChartConfig& config, std::span<const PlotPanel> panels);

/// The pixel (column, row; row 0 at the top) of data point (x, y) in a panel.
struct Pixel {
  int x = 0;
  int y = 0;
};
[[nodiscard]] Pixel to_pixel(const PanelLayout& panel, double x, double y);

/// Draws the chart: white background, grid, axes with tick values, lines, legends, titles.
/// Asserts a size of at least 320 × 240.
[[nodiscard]] anim::Image draw_chart(const ChartConfig& config, std::span<const PlotPanel> panels);

/// Writes the chart as PNG (through the project's image I/O: temporary file, then rename).
[[nodiscard]] Status write_png(const anim::Image& image, const std::filesystem::path& file);

}  // namespace herd::scenes
