#include "plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "herd/render/image_io.hpp"

namespace herd::scenes {
namespace {

Rgb pixel(const anim::Image& image, int x, int y) {
  const std::size_t at =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 4;
  return {image.pixels[at], image.pixels[at + 1], image.pixels[at + 2]};
}

constexpr Rgb red{214, 39, 40};
constexpr Rgb blue{31, 119, 180};
constexpr Rgb green{44, 160, 44};

// Two panels: a flat red line at 50 and a blue ramp 0 → 100 on the left, a green line at 80 on
// the right, over 0..10 s.
std::vector<PlotPanel> two_panels() {
  PlotPanel left{"VARIATIONS OFF", {}};
  PlotSeries flat{"flat", red, {}, {}};
  PlotSeries ramp{"ramp", blue, {}, {}};
  for (int i = 0; i <= 10; ++i) {
    flat.x.push_back(i);
    flat.y.push_back(50.0);
    ramp.x.push_back(i);
    ramp.y.push_back(10.0 * i);
  }
  left.series = {flat, ramp};
  PlotPanel right{"VARIATIONS ON", {PlotSeries{"high", green, {0.0, 10.0}, {80.0, 80.0}}}};
  return {left, right};
}

ChartConfig config() {
  ChartConfig chart;
  chart.width = 1200;
  chart.height = 600;
  chart.title = "TEST CHART";
  chart.x_label = "TIME (S)";
  chart.y_label = "MB";
  return chart;
}

TEST(Plot, OutputHasTheRequestedSizeAndIsOpaque) {
  const auto panels = two_panels();
  const anim::Image image = draw_chart(config(), panels);
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.height, 600);
  EXPECT_EQ(image.channels, 4);
  ASSERT_EQ(image.pixels.size(), 1200u * 600u * 4u);
  for (std::size_t i = 3; i < image.pixels.size(); i += 4) ASSERT_EQ(image.pixels[i], 255);
}

TEST(Plot, LayoutSharesRangesWithNiceTicks) {
  const auto panels = two_panels();
  const ChartLayout layout = layout_chart(config(), panels);
  ASSERT_EQ(layout.panels.size(), 2u);
  for (const PanelLayout& panel : layout.panels) {
    EXPECT_DOUBLE_EQ(panel.x_min, 0.0);
    EXPECT_DOUBLE_EQ(panel.x_max, 10.0);
    EXPECT_DOUBLE_EQ(panel.y_min, 0.0);
    EXPECT_DOUBLE_EQ(panel.y_max, 100.0);
    ASSERT_GE(panel.y_ticks.size(), 3u);
    EXPECT_DOUBLE_EQ(panel.y_ticks.front(), 0.0);
    EXPECT_DOUBLE_EQ(panel.y_ticks.back(), 100.0);
    EXPECT_DOUBLE_EQ(panel.x_ticks.front(), 0.0);
    EXPECT_DOUBLE_EQ(panel.x_ticks.back(), 10.0);
  }
  EXPECT_EQ(layout.panels[0].swatches.size(), 2u);
  EXPECT_EQ(layout.panels[1].swatches.size(), 1u);
  // Side by side, left one first, not overlapping.
  const PixelRect& a = layout.panels[0].plot;
  const PixelRect& b = layout.panels[1].plot;
  EXPECT_LT(a.x + a.width, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.height, b.height);
  // Data corners land on the plot area's corners.
  const Pixel bottom_left = to_pixel(layout.panels[0], 0.0, 0.0);
  const Pixel top_right = to_pixel(layout.panels[0], 10.0, 100.0);
  EXPECT_EQ(bottom_left.x, a.x);
  EXPECT_EQ(bottom_left.y, a.y + a.height - 1);
  EXPECT_EQ(top_right.x, a.x + a.width - 1);
  EXPECT_EQ(top_right.y, a.y);
}

TEST(Plot, LinesArePlacedWhereTheDataSays) {
  const auto panels = two_panels();
  const ChartConfig chart = config();
  const anim::Image image = draw_chart(chart, panels);
  const ChartLayout layout = layout_chart(chart, panels);
  const PanelLayout& left = layout.panels[0];
  const PanelLayout& right = layout.panels[1];
  // Along the flat line, away from the ramp's crossing at x = 5.
  for (double x : {1.0, 2.5, 8.0, 9.5}) {
    const Pixel at = to_pixel(left, x, 50.0);
    EXPECT_EQ(pixel(image, at.x, at.y), red) << x;
    // A few pixels above and below: not the line (background or grid).
    EXPECT_NE(pixel(image, at.x, at.y - 6), red) << x;
    EXPECT_NE(pixel(image, at.x, at.y + 6), red) << x;
  }
  // A slanted line's pixels are within one pixel of the exact point (Bresenham rounds).
  for (double x : {1.5, 3.0, 7.0, 8.5}) {
    const Pixel at = to_pixel(left, x, 10.0 * x);
    bool near = false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) near = near || pixel(image, at.x + dx, at.y + dy) == blue;
    EXPECT_TRUE(near) << x;
    EXPECT_NE(pixel(image, at.x, at.y - 8), blue) << x;
  }
  for (double x : {1.0, 5.0, 9.0}) {
    const Pixel at = to_pixel(right, x, 80.0);
    EXPECT_EQ(pixel(image, at.x, at.y), green) << x;
    // The left panel has no line at 80.
    const Pixel other = to_pixel(left, x, 80.0);
    EXPECT_NE(pixel(image, other.x, other.y), green);
  }
  // Nothing drawn in series colours outside the plot areas except the legend swatches.
  auto inside = [](const PixelRect& r, int x, int y) {
    return x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height;
  };
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Rgb c = pixel(image, x, y);
      if (c != red && c != blue && c != green) continue;
      bool allowed = inside(left.plot, x, y) || inside(right.plot, x, y);
      for (const PanelLayout* panel : {&left, &right})
        for (const PixelRect& swatch : panel->swatches) allowed = allowed || inside(swatch, x, y);
      ASSERT_TRUE(allowed) << x << "," << y;
    }
  }
}

TEST(Plot, LegendSwatchesShowTheSeriesColours) {
  const auto panels = two_panels();
  const ChartConfig chart = config();
  const anim::Image image = draw_chart(chart, panels);
  const ChartLayout layout = layout_chart(chart, panels);
  const std::vector<std::vector<Rgb>> colours = {{red, blue}, {green}};
  for (std::size_t p = 0; p < 2; ++p) {
    for (std::size_t s = 0; s < colours[p].size(); ++s) {
      const PixelRect& swatch = layout.panels[p].swatches[s];
      EXPECT_GT(swatch.width, 4);
      EXPECT_GT(swatch.height, 4);
      // Below the plot area: the legend never hides data.
      EXPECT_GT(swatch.y, layout.panels[p].plot.y + layout.panels[p].plot.height);
      for (int y = swatch.y; y < swatch.y + swatch.height; ++y)
        for (int x = swatch.x; x < swatch.x + swatch.width; ++x) ASSERT_EQ(pixel(image, x, y), colours[p][s]);
      // Its label follows in black, to the right.
      bool label = false;
      for (int y = swatch.y - 2; y < swatch.y + swatch.height + 2; ++y)
        for (int x = swatch.x + swatch.width + 2; x < swatch.x + swatch.width + 30; ++x)
          label = label || pixel(image, x, y) == Rgb{0, 0, 0};
      EXPECT_TRUE(label);
    }
  }
  // Swatches of one panel do not overlap.
  const auto& swatches = layout.panels[0].swatches;
  EXPECT_TRUE(swatches[0].x + swatches[0].width <= swatches[1].x || swatches[0].y != swatches[1].y);
}

TEST(Plot, GapsBreakTheLine) {
  PlotPanel panel{"GAP", {PlotSeries{"gappy", red, {0, 1, 2, 3, 4}, {10, 10, std::nan(""), 10, 10}}}};
  ChartConfig chart = config();
  chart.title.clear();
  const std::vector<PlotPanel> panels = {panel};
  const anim::Image image = draw_chart(chart, panels);
  const PanelLayout layout = layout_chart(chart, panels).panels[0];
  EXPECT_EQ(pixel(image, to_pixel(layout, 0.5, 10).x, to_pixel(layout, 0.5, 10).y), red);
  EXPECT_NE(pixel(image, to_pixel(layout, 2.0, 10).x, to_pixel(layout, 2.0, 10).y), red);
  EXPECT_EQ(pixel(image, to_pixel(layout, 3.5, 10).x, to_pixel(layout, 3.5, 10).y), red);
}

TEST(Plot, PngReadsBack) {
  const auto panels = two_panels();
  const anim::Image image = draw_chart(config(), panels);
  const std::filesystem::path folder = std::filesystem::path(testing::TempDir()) / "herd_plot_test";
  std::filesystem::create_directories(folder);
  const std::filesystem::path file = folder / "chart.png";
  ASSERT_TRUE(write_png(image, file));
  const Result<anim::Image> loaded = render::load_image(file, 4);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->width, image.width);
  EXPECT_EQ(loaded->height, image.height);
  EXPECT_EQ(loaded->pixels, image.pixels);
}

}  // namespace
}  // namespace herd::scenes
