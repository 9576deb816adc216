#pragma once
// Line charts drawn by Tide's rasteriser (for `tide plot`): axes with nice ticks and labels, a
// title, one antialiased polyline per series and a legend. Linear or logarithmic y.

#include <cmath>
#include <string>
#include <vector>

#include "apps/image.h"
#include "apps/raster.h"

namespace tide {

struct Series {
  std::string name;
  std::vector<double> x, y;  // same length; non-finite points (and y <= 0 on a log axis) break
                             // the line
  Rgba colour;
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  bool log_y = false;
  // The x range the axis spans at least, where finite (so that panels side by side share one
  // axis though some have no point at the first x); otherwise the data's range.
  double x_from = NAN, x_to = NAN;
};

// A qualitative palette (ten distinguishable colours) for series k.
Rgba series_colour(int k);

// Where the data go inside a panel (the axes' box), given the text scale.
PixelRect chart_plot_area(const PixelRect& panel, int text_scale);

// Where everything of a chart goes in its panel: the axes' box, the axis ranges and ticks (on a
// log axis in decades, log10 of the values) and the legend's box. The legend takes the corner
// of the axes that hides the least of the lines (their points, and samples at most 2 px apart
// between them); when every corner hides some, the y range is raised
// (to at most twice the data's span) until a top corner is clear of them. The legend's text is
// drawn smaller than the chart's (down to scale 1) where it would take over 40% of the height,
// and in two columns where even that would (and two fit across the axes).
struct ChartLayout {
  PixelRect area;
  bool has_data = false;  // false: no finite point (nothing below is set)
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
  double x_step = 0.0, y_step = 0.0;  // y_step 0 on a log axis
  std::vector<double> x_ticks, y_ticks;
  bool has_legend = false;
  PixelRect legend;
  int legend_scale = 1;           // the legend's text scale
  int legend_columns = 1;         // 2 when one column would still take over 40% of the height
  double legend_column_width = 0.0;
  std::size_t legend_hidden = 0;  // line samples the legend covers

  double px(double x) const { return area.x0 + (x - x_lo) / (x_hi - x_lo) * area.width(); }
  double py(double y) const { return area.y1 - (y - y_lo) / (y_hi - y_lo) * area.height(); }
};
ChartLayout layout_line_chart(const PixelRect& panel, const LineChart& chart, int text_scale);

// Draws `chart` into `panel` of `image`. An empty chart (no finite point) says so in the panel.
void draw_line_chart(Image& image, const PixelRect& panel, const LineChart& chart, int text_scale);

}  // namespace tide
