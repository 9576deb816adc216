#pragma once
// Line charts drawn by Tide's rasteriser (for `tide plot`): axes with nice ticks and labels, a
// title, one antialiased polyline per series and a legend. Linear or logarithmic y.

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
};

// A qualitative palette (ten distinguishable colours) for series k.
Rgba series_colour(int k);

// Where the data go inside a panel (the axes' box), given the text scale.
PixelRect chart_plot_area(const PixelRect& panel, int text_scale);

// Draws `chart` into `panel` of `image`. An empty chart (no finite point) says so in the panel.
void draw_line_chart(Image& image, const PixelRect& panel, const LineChart& chart, int text_scale);

}  // namespace tide
