#include "apps/line_chart.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "apps/axis_ticks.h"
#include "apps/bitmap_font.h"
#include "apps/frame_render.h"

namespace tide {
namespace {

constexpr Rgba kGridColour{225, 225, 228, 255};
constexpr int kYTickGlyphs = 7;  // room for y tick labels such as "-0.0025" or "1e-06"

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

bool usable(double y, bool log_y) { return std::isfinite(y) && (!log_y || y > 0.0); }

}  // namespace

Rgba series_colour(int k) {
  static constexpr std::array<Rgba, 10> kPalette{{{31, 119, 180, 255},
                                                  {255, 127, 14, 255},
                                                  {44, 160, 44, 255},
                                                  {214, 39, 40, 255},
                                                  {148, 103, 189, 255},
                                                  {140, 86, 75, 255},
                                                  {227, 119, 194, 255},
                                                  {127, 127, 127, 255},
                                                  {188, 189, 34, 255},
                                                  {23, 190, 207, 255}}};
  return kPalette[static_cast<std::size_t>(k) % kPalette.size()];
}

PixelRect chart_plot_area(const PixelRect& panel, int s) {
  const double left = panel.x0 + 4 * s + kLineHeight * s + kGlyphAdvance * kYTickGlyphs * s + 4 * s;
  const double top = panel.y0 + 4 * s + kLineHeight * s + 2 * s;
  const double bottom = panel.y1 - (4 * s + 2 * kLineHeight * s + 3 * s);
  const double right = panel.x1 - 14 * s;  // room for half of the last x tick label
  return {left, top, std::max(left + 10, right), std::max(top + 10, bottom)};
}

namespace {

// Calls f(x, y, starts_line) for every point of `series` that is drawn, in order, y as plotted
// (log10 on a log axis); starts_line is true at the first point and after every gap (a point
// that cannot be drawn breaks the line).
template <class F>
void for_each_drawn(const Series& series, bool log_y, F&& f) {
  bool starts_line = true;
  for (std::size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
    if (!std::isfinite(series.x[i]) || !usable(series.y[i], log_y)) {
      starts_line = true;
      continue;
    }
    f(series.x[i], log_y ? std::log10(series.y[i]) : series.y[i], starts_line);
    starts_line = false;
  }
}

// Calls f(x, y) for every point of the chart that is drawn, y as plotted.
template <class F>
void for_each_point(const LineChart& chart, F&& f) {
  for (const Series& series : chart.series)
    for_each_drawn(series, chart.log_y, [&](double x, double y, bool) { f(x, y); });
}

// The y axis over [lo, hi] (plotted units): widened to whole tick steps (whole decades on a log
// axis), with its ticks.
void set_y_axis(ChartLayout& layout, double lo, double hi, bool log_y) {
  layout.y_ticks.clear();
  if (log_y) {
    layout.y_lo = std::floor(lo);
    layout.y_hi = std::ceil(hi);
    layout.y_step = 0.0;
    std::vector<double> ticks;
    for (double v : decade_ticks(std::pow(10.0, layout.y_lo), std::pow(10.0, layout.y_hi)))
      ticks.push_back(std::log10(v));
    // At most about six labelled decades.
    const std::size_t stride = std::max<std::size_t>(1, (ticks.size() + 5) / 6);
    for (std::size_t k = 0; k < ticks.size(); k += stride) layout.y_ticks.push_back(ticks[k]);
  } else {
    const double step = nice_ticks(lo, hi, 5).step;
    layout.y_step = step;
    layout.y_lo = std::floor(lo / step + 1e-9) * step;
    layout.y_hi = std::ceil(hi / step - 1e-9) * step;
    layout.y_ticks = nice_ticks(layout.y_lo, layout.y_hi, 5).values;
  }
}

// Calls f(x, y) along every drawn line of the chart, in plotted units: each point, and between
// two consecutive drawable points samples at most 2 px apart under `layout`, so that a segment
// crossing a box between its ends is seen (a run of few frames has long segments).
template <class F>
void for_each_sample(const LineChart& chart, const ChartLayout& layout, F&& f) {
  for (const Series& series : chart.series) {
    double px0 = 0.0, py0 = 0.0;
    for_each_drawn(series, chart.log_y, [&](double x, double y, bool starts_line) {
      if (!starts_line) {
        const double len = std::hypot(layout.px(x) - layout.px(px0), layout.py(y) - layout.py(py0));
        const int pieces = static_cast<int>(std::min(1e4, std::ceil(len / 2.0)));
        for (int k = 1; k < pieces; ++k) {
          const double t = static_cast<double>(k) / pieces;
          f(px0 + t * (x - px0), py0 + t * (y - py0));
        }
      }
      f(x, y);
      px0 = x;
      py0 = y;
    });
  }
}

}  // namespace

ChartLayout layout_line_chart(const PixelRect& panel, const LineChart& chart, int s) {
  ChartLayout layout;
  layout.area = chart_plot_area(panel, s);
  Range xr, yr;
  for_each_point(chart, [&](double x, double y) {
    xr.add(x);
    yr.add(y);
  });
  if (!xr.valid()) return layout;
  for (double x : {chart.x_from, chart.x_to})
    if (std::isfinite(x)) xr.add(x);
  layout.has_data = true;
  if (xr.hi == xr.lo) xr = {xr.lo - 1.0, xr.hi + 1.0};
  if (yr.hi == yr.lo) {
    const double pad = chart.log_y ? 1.0 : std::max(std::abs(yr.lo) * 0.1, 1e-12);
    yr = {yr.lo - pad, yr.hi + pad};
  }
  // About six x ticks, fewer where their labels would run into each other (a short run's
  // "0.05, 0.10, ..." at a large text scale).
  AxisTicks xt = nice_ticks(xr.lo, xr.hi, 6);
  for (int target = 5; target >= 2; --target) {
    int widest = 0;
    for (double v : xt.values) widest = std::max(widest, text_width(tick_label(v, xt.step), s));
    if (static_cast<double>(widest + 4 * s) * static_cast<double>(xt.values.size()) <=
        layout.area.width())
      break;
    xt = nice_ticks(xr.lo, xr.hi, target);
  }
  layout.x_lo = xr.lo;
  layout.x_hi = xr.hi;
  layout.x_step = xt.step;
  layout.x_ticks = xt.values;
  set_y_axis(layout, yr.lo, yr.hi, chart.log_y);

  layout.has_legend = !chart.series.empty() && (chart.series.size() > 1 || !chart.series[0].name.empty());
  if (!layout.has_legend) return layout;
  const PixelRect& a = layout.area;
  const double m = 2.0 * s;
  const std::size_t n = chart.series.size();
  auto rows_for = [&](int columns) { return static_cast<double>((n + columns - 1) / columns); };
  int ls = s;
  while (ls > 1 && (2.0 + kLineHeight * rows_for(1)) * ls > 0.4 * a.height()) --ls;
  layout.legend_scale = ls;
  int widest = 0;
  for (const Series& series : chart.series) widest = std::max(widest, text_width(series.name, ls));
  layout.legend_column_width = widest + 14.0 * ls;
  // Still over 40% at the smallest text: two columns where they fit across the axes.
  layout.legend_columns =
      (2.0 + kLineHeight * rows_for(1)) * ls > 0.4 * a.height() && n > 1 &&
              2.0 * layout.legend_column_width <= a.width() - 2.0 * m
          ? 2
          : 1;
  const double w = layout.legend_column_width * layout.legend_columns,
               h = (2.0 + kLineHeight * rows_for(layout.legend_columns)) * ls;
  // Top right, top left, bottom right, bottom left: the first that hides fewest wins.
  const std::array<PixelRect, 4> corners{{{a.x1 - m - w, a.y0 + m, a.x1 - m, a.y0 + m + h},
                                          {a.x0 + m, a.y0 + m, a.x0 + m + w, a.y0 + m + h},
                                          {a.x1 - m - w, a.y1 - m - h, a.x1 - m, a.y1 - m},
                                          {a.x0 + m, a.y1 - m - h, a.x0 + m + w, a.y1 - m}}};
  auto hidden_by = [&](const PixelRect& box) {
    std::size_t hidden = 0;
    for_each_sample(chart, layout, [&](double x, double y) {
      const double X = layout.px(x), Y = layout.py(y);
      hidden += X >= box.x0 && X <= box.x1 && Y >= box.y0 && Y <= box.y1;
    });
    return hidden;
  };
  auto choose_corner = [&] {
    layout.legend_hidden = std::numeric_limits<std::size_t>::max();
    for (const PixelRect& candidate : corners) {
      const std::size_t hidden = hidden_by(candidate);
      if (hidden < layout.legend_hidden) {
        layout.legend_hidden = hidden;
        layout.legend = candidate;
      }
    }
  };
  choose_corner();
  if (layout.legend_hidden == 0) return layout;
  // Every corner covers data: raise the top of the y axis until the highest point under a top
  // corner's columns lies a margin below that corner's box (the corner that needs less), as long
  // as the data keep at least half the height.
  const double below = a.y1 - (corners[0].y1 + m);  // pixels left under a top corner's box
  double needed_hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    double top = -std::numeric_limits<double>::infinity();
    for_each_sample(chart, layout, [&](double x, double y) {
      const double X = layout.px(x);
      if (X >= corners[k].x0 && X <= corners[k].x1) top = std::max(top, y);
    });
    if (!std::isfinite(top)) continue;  // no point under that corner (it hid none then)
    // py(top) = a.y1 - below  <=>  hi = lo + (top - lo) * height / below
    needed_hi = std::min(needed_hi, layout.y_lo + (top - layout.y_lo) * a.height() / below);
  }
  if (!(below > 0.0) || !std::isfinite(needed_hi) ||
      needed_hi > layout.y_lo + 2.0 * (layout.y_hi - layout.y_lo))
    return layout;
  set_y_axis(layout, layout.y_lo, std::max(layout.y_hi, needed_hi), chart.log_y);
  choose_corner();
  return layout;
}

void draw_line_chart(Image& image, const PixelRect& panel, const LineChart& chart, int s) {
  const ChartLayout layout = layout_line_chart(panel, chart, s);
  const PixelRect& area = layout.area;
  // Title centred on the axes, y label reading upwards at the left, x label below.
  draw_text(image, static_cast<int>(0.5 * (area.x0 + area.x1) - 0.5 * text_width(chart.title, s)),
            static_cast<int>(panel.y0 + 4 * s), chart.title, kInkColour, s);
  draw_text(image, static_cast<int>(panel.x0 + 4 * s),
            static_cast<int>(0.5 * (area.y0 + area.y1) + 0.5 * text_width(chart.y_label, s)),
            chart.y_label, kInkColour, s, TextDirection::kUp);
  draw_text(image,
            static_cast<int>(0.5 * (area.x0 + area.x1) - 0.5 * text_width(chart.x_label, s)),
            static_cast<int>(area.y1 + 3 * s + kLineHeight * s), chart.x_label, kInkColour, s);
  stroke_rect(image, {area.x0 - 1, area.y0 - 1, area.x1 + 1, area.y1 + 1}, 1.0, kInkColour);
  if (!layout.has_data) {
    const std::string none = "no data";
    draw_text(image, static_cast<int>(0.5 * (area.x0 + area.x1) - 0.5 * text_width(none, s)),
              static_cast<int>(0.5 * (area.y0 + area.y1)), none, kInkColour, s);
    return;
  }

  for (double v : layout.x_ticks) {
    const double x = layout.px(v);
    fill_rect(image, {x - 0.5, area.y0, x + 0.5, area.y1}, kGridColour);
    fill_rect(image, {x - 0.5 * s, area.y1, x + 0.5 * s, area.y1 + 2 * s}, kInkColour);
    const std::string label = tick_label(v, layout.x_step);
    draw_text(image, static_cast<int>(x - 0.5 * text_width(label, s)),
              static_cast<int>(area.y1 + 3 * s), label, kInkColour, s);
  }
  for (double v : layout.y_ticks) {
    const double y = layout.py(v);
    fill_rect(image, {area.x0, y - 0.5, area.x1, y + 0.5}, kGridColour);
    fill_rect(image, {area.x0 - 2 * s, y - 0.5 * s, area.x0, y + 0.5 * s}, kInkColour);
    const std::string label = chart.log_y ? tick_label(std::pow(10.0, v), std::pow(10.0, v))
                                          : tick_label(v, layout.y_step);
    // Centred on its tick, except that the lowest ends above the x labels' row (at y1 + 3 s):
    // centred on the corner it ran into the first x label ("1e-07" and "0" read "1e-070").
    const double top =
        std::min(y - 0.5 * kGlyphCapHeight * s, area.y1 + 2.0 * s - kGlyphCapHeight * s);
    draw_text(image, static_cast<int>(area.x0 - 3 * s - text_width(label, s)),
              static_cast<int>(std::lround(top)), label, kInkColour, s);
  }
  stroke_rect(image, {area.x0 - 1, area.y0 - 1, area.x1 + 1, area.y1 + 1}, 1.0, kInkColour);

  for (const Series& series : chart.series) {
    std::vector<Vec2> run;
    auto flush = [&] {
      if (run.size() == 1) fill_disc(image, run[0], std::max(1.0, 0.75 * s), series.colour);
      draw_polyline(image, run, std::max(1.25, 0.75 * s), series.colour);
      run.clear();
    };
    for_each_drawn(series, chart.log_y, [&](double x, double y, bool starts_line) {
      if (starts_line) flush();
      run.emplace_back(layout.px(x), layout.py(y));
    });
    flush();
  }

  // Legend on a translucent white box.
  if (layout.has_legend) {
    const PixelRect& box = layout.legend;
    const int ls = layout.legend_scale;
    fill_rect(image, box, Rgba{255, 255, 255, 220});
    const std::size_t rows =
        (chart.series.size() + layout.legend_columns - 1) / layout.legend_columns;
    for (std::size_t k = 0; k < chart.series.size(); ++k) {  // column by column
      const double x = box.x0 + layout.legend_column_width * static_cast<double>(k / rows);
      const double y = box.y0 + 2.0 * ls + kLineHeight * ls * static_cast<double>(k % rows);
      fill_rect(image, {x + 2.0 * ls, y + 2.0 * ls, x + 10.0 * ls, y + 5.0 * ls},
                chart.series[k].colour);
      draw_text(image, static_cast<int>(x + 12.0 * ls), static_cast<int>(y), chart.series[k].name,
                kInkColour, ls);
    }
  }
}

}  // namespace tide
