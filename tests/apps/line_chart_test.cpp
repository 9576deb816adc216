// The layout of `tide plot`'s line charts (apps/line_chart.h): the legend never covers a point
// when a corner of the axes is free, and when none is, the y axis is raised until a top corner
// is; every point stays inside the axes; the y axis covers the data from whole ticks or decades.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "apps/axis_ticks.h"
#include "apps/bitmap_font.h"
#include "apps/line_chart.h"

namespace tide {
namespace {

constexpr PixelRect kPanel{0.0, 0.0, 600.0, 360.0};
constexpr int kScale = 1;

// Points under the layout's legend box, and points outside its axes, counted by brute force.
struct Coverage {
  int under_legend = 0, outside = 0;
};
// Along the lines as drawn: each point and 50 samples on each segment between two points.
Coverage coverage(const ChartLayout& layout, const LineChart& chart) {
  Coverage c;
  auto count = [&](double X, double Y) {
    const PixelRect& b = layout.legend;
    c.under_legend += X >= b.x0 && X <= b.x1 && Y >= b.y0 && Y <= b.y1;
    const PixelRect& a = layout.area;
    c.outside += X < a.x0 - 1e-9 || X > a.x1 + 1e-9 || Y < a.y0 - 1e-9 || Y > a.y1 + 1e-9;
  };
  for (const Series& s : chart.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      auto plotted = [&](std::size_t k) { return chart.log_y ? std::log10(s.y[k]) : s.y[k]; };
      count(layout.px(s.x[i]), layout.py(plotted(i)));
      if (i + 1 < s.x.size())
        for (int k = 1; k < 50; ++k) {
          const double t = k / 50.0;
          count(layout.px((1 - t) * s.x[i] + t * s.x[i + 1]),
                layout.py((1 - t) * plotted(i) + t * plotted(i + 1)));
        }
    }
  return c;
}

// n series of uniform noise in [lo, hi] over x in [0, 8], as the per-stage timings look.
LineChart noisy_chart(int n, double lo, double hi, bool log_y, unsigned seed) {
  LineChart chart{"stages", "t", "ms", {}, log_y};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  for (int k = 0; k < n; ++k) {
    Series s{"series " + std::to_string(k), {}, {}, series_colour(k)};
    for (int i = 0; i <= 400; ++i) {
      s.x.push_back(0.02 * i);
      s.y.push_back(log_y ? std::pow(10.0, u(rng)) : u(rng));
    }
    chart.series.push_back(s);
  }
  return chart;
}

TEST(LineChartLayout, DataInEveryCornerRaiseTheAxisUntilTheLegendCoversNone) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const LineChart chart = noisy_chart(8, 0.0, 10.0, false, seed);
    const ChartLayout layout = layout_line_chart(kPanel, chart, kScale);
    ASSERT_TRUE(layout.has_data && layout.has_legend);
    const Coverage c = coverage(layout, chart);
    EXPECT_EQ(c.under_legend, 0) << "seed " << seed;
    EXPECT_EQ(layout.legend_hidden, 0u);
    EXPECT_EQ(c.outside, 0);
    // Raised (the noise reaches 10 in every corner), on a whole tick, and the data keep at least
    // half the axis.
    EXPECT_GT(layout.y_hi, 10.0);
    EXPECT_NEAR(layout.y_hi / layout.y_step, std::round(layout.y_hi / layout.y_step), 1e-9);
    EXPECT_LE(layout.y_hi - layout.y_lo, 2.0 * 10.0 + layout.y_step);
    EXPECT_LE(layout.legend.y1, layout.area.y0 + 0.5 * layout.area.height());  // a top corner
  }
}

TEST(LineChartLayout, DataBelowZeroAreClearedToo) {
  // Data from below zero: a coarser tick step after the raise can lower the axis' bottom, which
  // lifts the data in the picture a little; rounding the top up to a whole tick has left room
  // for it (400 bottoms in [-20, 0] were checked once; none came back under the legend).
  for (double lo : {-3.0, -0.7, -12.0}) {
    const LineChart chart = noisy_chart(8, lo, 10.0, false, 7);
    const ChartLayout layout = layout_line_chart(kPanel, chart, kScale);
    EXPECT_EQ(coverage(layout, chart).under_legend, 0) << lo;
    EXPECT_EQ(coverage(layout, chart).outside, 0) << lo;
  }
}

TEST(LineChartLayout, AFreeCornerTakesTheLegendAndLeavesTheAxisAtTheData) {
  // A decaying curve: the top right is empty.
  LineChart chart{"energy", "t", "J", {}};
  for (int k = 0; k < 3; ++k) {
    Series s{"curve " + std::to_string(k), {}, {}, series_colour(k)};
    for (int i = 0; i <= 200; ++i) {
      s.x.push_back(0.04 * i);
      s.y.push_back((1.0 + 0.1 * k) * std::exp(-0.04 * i));
    }
    chart.series.push_back(s);
  }
  const ChartLayout layout = layout_line_chart(kPanel, chart, kScale);
  EXPECT_EQ(layout.legend_hidden, 0u);
  EXPECT_EQ(coverage(layout, chart).under_legend, 0);
  EXPECT_GT(layout.legend.x0, layout.area.x0 + 0.5 * layout.area.width());  // right
  EXPECT_LT(layout.legend.y1, layout.area.y0 + 0.5 * layout.area.height());  // top
  // The data's range, widened to whole ticks only: [0, 1.2] in steps of 0.2.
  EXPECT_DOUBLE_EQ(layout.y_lo, 0.0);
  EXPECT_NEAR(layout.y_hi, 1.2, 1e-12);
}

TEST(LineChartLayout, ALogAxisIsRaisedByWholeDecades) {
  const LineChart chart = noisy_chart(6, -7.0, -6.0, true, 4);  // values in [1e-7, 1e-6]
  const ChartLayout layout = layout_line_chart(kPanel, chart, kScale);
  EXPECT_EQ(coverage(layout, chart).under_legend, 0);
  EXPECT_EQ(coverage(layout, chart).outside, 0);
  EXPECT_DOUBLE_EQ(layout.y_lo, -7.0);
  EXPECT_GT(layout.y_hi, -6.0);
  EXPECT_DOUBLE_EQ(layout.y_hi, std::round(layout.y_hi));
}

TEST(LineChartLayout, ALegendTooTallToClearIsPlacedWhereItHidesFewest) {
  // Forty series of noise (two columns of twenty lines): clearing a top corner would take more
  // than twice the data's span, so the axis stays at the data and the legend covers some of the
  // lines, the least of any corner.
  const LineChart chart = noisy_chart(40, 0.0, 1.0, false, 5);
  const ChartLayout layout = layout_line_chart(kPanel, chart, kScale);
  EXPECT_NEAR(layout.y_hi, 1.0, 1e-12);
  EXPECT_GT(layout.legend_hidden, 0u);
  EXPECT_GT(coverage(layout, chart).under_legend, 0);
}

TEST(LineChartLayout, ASegmentCrossingTheLegendBetweenItsPointsCounts) {
  // Two frames (the shortest run): each line is one segment, its two points at the axes' left
  // and right edges, outside every corner's box, while the segments run through all four corners
  // (one near the top of the axis [0, 1], one near the bottom).
  LineChart chart{"two frames", "t", "ms", {{"high", {0.0, 1.0}, {0.97, 0.97}, series_colour(0)},
                                            {"low", {0.0, 1.0}, {0.03, 0.03}, series_colour(1)}}};
  const ChartLayout layout = layout_line_chart(kPanel, chart, kScale);
  EXPECT_EQ(coverage(layout, chart).under_legend, 0);
  EXPECT_EQ(layout.legend_hidden, 0u);
  EXPECT_GT(layout.y_hi, 1.0);  // raised (from [0, 1]): the top line is below the legend now
}

TEST(LineChartLayout, XTickLabelsDoNotRunIntoEachOther) {
  // tide plot's panel at --width 900 (text scale 2) over a 20-frame run: t in [0.017, 0.333].
  LineChart chart{"short", "t", "y", {{"", {}, {}, series_colour(0)}}};
  for (int i = 1; i <= 20; ++i) {
    chart.series[0].x.push_back(i / 60.0);
    chart.series[0].y.push_back(i);
  }
  for (int scale : {1, 2, 3}) {
    const ChartLayout layout = layout_line_chart({0.0, 0.0, 450.0, 270.0}, chart, scale);
    ASSERT_GE(layout.x_ticks.size(), 2u) << scale;
    double previous_end = -1e300;
    for (double v : layout.x_ticks) {
      const double half = 0.5 * text_width(tick_label(v, layout.x_step), scale);
      EXPECT_GT(layout.px(v) - half, previous_end + scale) << "scale " << scale << " tick " << v;
      previous_end = layout.px(v) + half;
    }
  }
}

TEST(LineChartLayout, ALegendTallerThanFortyPercentOfTheAxesIsSetInSmallerText) {
  const LineChart chart = noisy_chart(8, 0.0, 10.0, false, 6);
  // A large panel keeps the chart's text scale for the legend.
  const ChartLayout roomy = layout_line_chart({0.0, 0.0, 1600.0, 1200.0}, chart, 2);
  EXPECT_EQ(roomy.legend_scale, 2);
  EXPECT_EQ(roomy.legend_columns, 1);
  // tide plot's panel at --width 1000 (text scale 2): eight lines at scale 2 would take 87% of
  // the axes' height, and 43% at scale 1, the smallest: two columns of four lines (22%), and
  // the raised axis clears them.
  const ChartLayout small = layout_line_chart({0.0, 0.0, 500.0, 300.0}, chart, 2);
  EXPECT_EQ(small.legend_scale, 1);
  EXPECT_GT(2.0 + 8 * 11.0, 0.4 * small.area.height());
  EXPECT_EQ(small.legend_columns, 2);
  EXPECT_DOUBLE_EQ(small.legend.height(), 2.0 + 4 * 11.0);  // 4 lines of 11 px at scale 1
  EXPECT_DOUBLE_EQ(small.legend.width(), 2 * small.legend_column_width);
  EXPECT_EQ(coverage(small, chart).under_legend, 0);
  EXPECT_GT(small.y_hi, 10.0);
}

TEST(LineChartLayout, TwoColumnsOnlyWhereTheyFitAcross) {
  // A narrow panel: two columns of names would not fit across the axes, so one stays.
  const LineChart chart = noisy_chart(8, 0.0, 10.0, false, 8);
  const ChartLayout narrow = layout_line_chart({0.0, 0.0, 190.0, 300.0}, chart, 1);
  EXPECT_GT(2.0 * narrow.legend_column_width, narrow.area.width() - 4.0);
  EXPECT_EQ(narrow.legend_columns, 1);
}

TEST(LineChartLayout, AChartWithoutFinitePointsHasNoData) {
  LineChart chart{"none", "t", "y", {{"a", {0.0, 1.0}, {NAN, INFINITY}, series_colour(0)}}};
  EXPECT_FALSE(layout_line_chart(kPanel, chart, kScale).has_data);
  chart.log_y = true;
  chart.series[0].y = {0.0, -1.0};  // not drawable on a log axis
  EXPECT_FALSE(layout_line_chart(kPanel, chart, kScale).has_data);
}

}  // namespace
}  // namespace tide
