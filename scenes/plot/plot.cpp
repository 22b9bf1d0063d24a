#include "plot.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>

#include "font.hpp"
#include "herd/render/image_io.hpp"

namespace herd::scenes {

namespace {

const Rgb black{0, 0, 0};
const Rgb grid{226, 226, 226};
const Rgb axis_text{40, 40, 40};

void fill(anim::Image& image, const PixelRect& rect, Rgb colour) {
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    for (int x = rect.x; x < rect.x + rect.width; ++x) put_pixel(image, x, y, colour);
  }
}

void outline(anim::Image& image, const PixelRect& rect, Rgb colour) {
  fill(image, {rect.x, rect.y, rect.width, 1}, colour);
  fill(image, {rect.x, rect.y + rect.height - 1, rect.width, 1}, colour);
  fill(image, {rect.x, rect.y, 1, rect.height}, colour);
  fill(image, {rect.x + rect.width - 1, rect.y, 1, rect.height}, colour);
}

// A line two pixels thick (Bresenham with a 2x2 brush), kept inside `clip`.
void line(anim::Image& image, Pixel a, Pixel b, Rgb colour, const PixelRect& clip) {
  auto plot = [&](int x, int y) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        const int px = x + dx;
        const int py = y + dy;
        if (px >= clip.x && px < clip.x + clip.width && py >= clip.y && py < clip.y + clip.height)
          put_pixel(image, px, py, colour);
      }
    }
  };
  const int dx = std::abs(b.x - a.x);
  const int dy = -std::abs(b.y - a.y);
  const int sx = a.x < b.x ? 1 : -1;
  const int sy = a.y < b.y ? 1 : -1;
  int error = dx + dy;
  int x = a.x;
  int y = a.y;
  for (;;) {
    plot(x, y);
    if (x == b.x && y == b.y) break;
    const int e2 = 2 * error;
    if (e2 >= dy) {
      error += dy;
      x += sx;
    }
    if (e2 <= dx) {
      error += dx;
      y += sy;
    }
  }
}

// A "nice" step near range / target: 1, 2, 2.5 or 5 times a power of ten.
double nice_step(double range, int target) {
  if (!(range > 0.0)) return 1.0;
  const double raw = range / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double factor : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (factor * power >= raw) return factor * power;
  }
  return 10.0 * power;
}

struct Range {
  double min = 0.0;
  double max = 1.0;
  double step = 0.2;
};

Range nice_range(double lo, double hi, int target) {
  if (!(hi > lo)) {
    // A flat line gets a band around it so it sits mid-chart.
    const double pad = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double step = nice_step(hi - lo, target);
  return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step, step};
}

std::vector<double> ticks_of(const Range& range) {
  std::vector<double> ticks;
  const int count = static_cast<int>(std::lround((range.max - range.min) / range.step));
  for (int i = 0; i <= count; ++i) ticks.push_back(range.min + range.step * i);
  return ticks;
}

std::string tick_label(double value, double step) {
  char text[32];
  int decimals = 0;
  while (decimals < 6 &&
         std::abs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-6)
    ++decimals;
  if (std::abs(value) < step * 1e-6) value = 0.0;  // no "-0"
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

constexpr int text_scale = 2;
constexpr int title_scale = 3;
constexpr int line_height = glyph_height * text_scale;
constexpr int swatch_width = 22;
constexpr int swatch_height = 12;
constexpr int legend_row = 22;

// Where a panel's legend entries go: rows from `top`, wrapping within [left, right).
std::vector<PixelRect> legend_swatches(const PlotPanel& panel, int left, int right, int top) {
  std::vector<PixelRect> swatches;
  int x = left;
  int y = top;
  for (const PlotSeries& series : panel.series) {
    const int entry = swatch_width + 6 + text_width(series.label, text_scale) + 18;
    if (x > left && x + entry > right) {
      x = left;
      y += legend_row;
    }
    swatches.push_back({x, y + (line_height - swatch_height) / 2, swatch_width, swatch_height});
    x += entry;
  }
  return swatches;
}

}  // namespace

ChartLayout layout_chart(const ChartConfig& config, std::span<const PlotPanel> panels) {
  ChartLayout layout;
  if (panels.empty()) return layout;
  double x_lo = std::numeric_limits<double>::infinity();
  double x_hi = -x_lo;
  double y_lo = x_lo;
  double y_hi = -x_lo;
  for (const PlotPanel& panel : panels) {
    for (const PlotSeries& series : panel.series) {
      for (std::size_t i = 0; i < std::min(series.x.size(), series.y.size()); ++i) {
        if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) continue;
        x_lo = std::min(x_lo, series.x[i]);
        x_hi = std::max(x_hi, series.x[i]);
        y_lo = std::min(y_lo, series.y[i]);
        y_hi = std::max(y_hi, series.y[i]);
      }
    }
  }
  if (!std::isfinite(x_lo)) {
    x_lo = 0.0;
    x_hi = 1.0;
    y_lo = 0.0;
    y_hi = 1.0;
  }
  if (config.y_from_zero && y_lo >= 0.0) y_lo = 0.0;
  if (config.x_from_zero && x_lo >= 0.0) x_lo = 0.0;
  // x: exactly the data's span when it has one (time axes start at 0), ticks inside it.
  Range x_range = nice_range(x_lo, x_hi, 6);
  if (x_hi > x_lo) {
    x_range.min = x_lo;
    x_range.max = x_hi;
  }
  const Range y_range = nice_range(y_lo, y_hi, 6);

  std::size_t legend_rows = 1;
  const int panel_width = config.width / static_cast<int>(panels.size());
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const int left = static_cast<int>(p) * panel_width;
    const auto swatches = legend_swatches(panels[p], left + 20, left + panel_width - 20, 0);
    if (!swatches.empty())
      legend_rows =
          std::max<std::size_t>(legend_rows, static_cast<std::size_t>(swatches.back().y / legend_row + 1));
  }
  const int title_bottom = config.title.empty() ? 10 : 16 + glyph_height * title_scale;
  const int plot_top = title_bottom + 12 + line_height + 12 + line_height + 8;  // panel title, y label
  const int legend_top = config.height - 12 - static_cast<int>(legend_rows) * legend_row;
  const int plot_bottom = legend_top - 14 - 2 * line_height - 14;  // tick values, x label

  for (std::size_t p = 0; p < panels.size(); ++p) {
    const int left = static_cast<int>(p) * panel_width;
    PanelLayout panel;
    // Room on the left for the widest tick value.
    int label_width = 0;
    for (double tick : ticks_of(y_range))
      label_width = std::max(label_width, text_width(tick_label(tick, y_range.step), text_scale));
    panel.plot.x = left + 16 + label_width + 10;
    panel.plot.y = plot_top;
    panel.plot.width = std::max(10, left + panel_width - 24 - panel.plot.x);
    panel.plot.height = std::max(10, plot_bottom - plot_top);
    panel.x_min = x_range.min;
    panel.x_max = x_range.max;
    panel.y_min = y_range.min;
    panel.y_max = y_range.max;
    for (double tick : ticks_of(nice_range(x_range.min, x_range.max, 6))) {
      if (tick >= x_range.min - 1e-9 && tick <= x_range.max + 1e-9) panel.x_ticks.push_back(tick);
    }
    panel.y_ticks = ticks_of(y_range);
    panel.swatches = legend_swatches(panels[p], panel.plot.x, left + panel_width - 20, legend_top);
    layout.panels.push_back(std::move(panel));
  }
  return layout;
}

Pixel to_pixel(const PanelLayout& panel, double x, double y) {
  const double u = (x - panel.x_min) / (panel.x_max - panel.x_min);
  const double v = (y - panel.y_min) / (panel.y_max - panel.y_min);
  return {panel.plot.x + static_cast<int>(std::lround(u * (panel.plot.width - 1))),
          panel.plot.y + panel.plot.height - 1 - static_cast<int>(std::lround(v * (panel.plot.height - 1)))};
}

anim::Image draw_chart(const ChartConfig& config, std::span<const PlotPanel> panels) {
  assert(config.width >= 320 && config.height >= 240 &&
         "draw_chart: the chart needs at least 320 x 240 pixels");
  anim::Image image;
  image.name = config.title;
  image.width = config.width;
  image.height = config.height;
  image.channels = 4;
  image.pixels.assign(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4,
                      255);

  if (!config.title.empty()) {
    draw_text(image, (config.width - text_width(config.title, title_scale)) / 2, 12, config.title, black,
              title_scale);
  }
  const ChartLayout layout = layout_chart(config, panels);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const PlotPanel& panel = panels[p];
    const PanelLayout& at = layout.panels[p];
    const PixelRect& plot = at.plot;
    const int title_y = plot.y - 8 - line_height - 12 - line_height;
    draw_text(image, plot.x + (plot.width - text_width(panel.title, text_scale)) / 2, title_y, panel.title,
              black, text_scale);
    draw_text(image, plot.x - 10 - text_width(tick_label(at.y_max, 1.0), text_scale) / 2,
              plot.y - 8 - line_height, config.y_label, axis_text, text_scale);

    const double y_step = at.y_ticks.size() > 1 ? at.y_ticks[1] - at.y_ticks[0] : 1.0;
    for (double tick : at.y_ticks) {
      const Pixel p0 = to_pixel(at, at.x_min, tick);
      fill(image, {plot.x, p0.y, plot.width, 1}, grid);
      const std::string label = tick_label(tick, y_step);
      draw_text(image, plot.x - 10 - text_width(label, text_scale), p0.y - line_height / 2, label, axis_text,
                text_scale);
    }
    const double x_step = at.x_ticks.size() > 1 ? at.x_ticks[1] - at.x_ticks[0] : 1.0;
    for (double tick : at.x_ticks) {
      const Pixel p0 = to_pixel(at, tick, at.y_min);
      fill(image, {p0.x, plot.y, 1, plot.height}, grid);
      fill(image, {p0.x, plot.y + plot.height, 1, 6}, black);
      const std::string label = tick_label(tick, x_step);
      draw_text(image, p0.x - text_width(label, text_scale) / 2, plot.y + plot.height + 10, label, axis_text,
                text_scale);
    }
    draw_text(image, plot.x + (plot.width - text_width(config.x_label, text_scale)) / 2,
              plot.y + plot.height + 10 + line_height + 10, config.x_label, axis_text, text_scale);

    for (const PlotSeries& series : panel.series) {
      bool have_previous = false;
      Pixel previous;
      for (std::size_t i = 0; i < std::min(series.x.size(), series.y.size()); ++i) {
        if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) {
          have_previous = false;
          continue;
        }
        const Pixel current = to_pixel(at, series.x[i], series.y[i]);
        line(image, have_previous ? previous : current, current, series.colour, plot);
        previous = current;
        have_previous = true;
      }
    }
    // Axes last, over the grid and any line on the edge.
    fill(image, {plot.x - 1, plot.y, 2, plot.height + 1}, black);
    fill(image, {plot.x - 1, plot.y + plot.height - 1, plot.width + 1, 2}, black);
    for (double tick : at.y_ticks) fill(image, {plot.x - 7, to_pixel(at, at.x_min, tick).y, 6, 1}, black);

    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const PixelRect& swatch = at.swatches[s];
      fill(image, swatch, panel.series[s].colour);
      outline(image, {swatch.x - 1, swatch.y - 1, swatch.width + 2, swatch.height + 2}, axis_text);
      draw_text(image, swatch.x + swatch.width + 6, swatch.y + (swatch.height - line_height) / 2,
                panel.series[s].label, black, text_scale);
    }
  }
  return image;
}

Status write_png(const anim::Image& image, const std::filesystem::path& file) {
  return render::write_image(image, file);
}

}  // namespace herd::scenes
