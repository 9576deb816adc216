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

void draw_line_chart(Image& image, const PixelRect& panel, const LineChart& chart, int s) {
  const PixelRect area = chart_plot_area(panel, s);
  // Title centred on the axes, y label reading upwards at the left, x label below.
  draw_text(image, static_cast<int>(0.5 * (area.x0 + area.x1) - 0.5 * text_width(chart.title, s)),
            static_cast<int>(panel.y0 + 4 * s), chart.title, kInkColour, s);
  draw_text(image, static_cast<int>(panel.x0 + 4 * s),
            static_cast<int>(0.5 * (area.y0 + area.y1) + 0.5 * text_width(chart.y_label, s)),
            chart.y_label, kInkColour, s, TextDirection::kUp);
  draw_text(image,
            static_cast<int>(0.5 * (area.x0 + area.x1) - 0.5 * text_width(chart.x_label, s)),
            static_cast<int>(area.y1 + 3 * s + kLineHeight * s), chart.x_label, kInkColour, s);

  Range xr, yr;
  for (const Series& series : chart.series)
    for (std::size_t i = 0; i < series.x.size() && i < series.y.size(); ++i)
      if (std::isfinite(series.x[i]) && usable(series.y[i], chart.log_y)) {
        xr.add(series.x[i]);
        yr.add(chart.log_y ? std::log10(series.y[i]) : series.y[i]);
      }
  stroke_rect(image, {area.x0 - 1, area.y0 - 1, area.x1 + 1, area.y1 + 1}, 1.0, kInkColour);
  if (!xr.valid()) {
    const std::string none = "no data";
    draw_text(image, static_cast<int>(0.5 * (area.x0 + area.x1) - 0.5 * text_width(none, s)),
              static_cast<int>(0.5 * (area.y0 + area.y1)), none, kInkColour, s);
    return;
  }
  if (xr.hi == xr.lo) xr = {xr.lo - 1.0, xr.hi + 1.0};
  if (yr.hi == yr.lo) {
    const double pad = chart.log_y ? 1.0 : std::max(std::abs(yr.lo) * 0.1, 1e-12);
    yr = {yr.lo - pad, yr.hi + pad};
  }
  // Axis ranges: the data's, widened to whole tick steps on y (whole decades on a log axis).
  const AxisTicks xt = nice_ticks(xr.lo, xr.hi, 6);
  std::vector<double> y_ticks;
  double y_step = 0.0;
  if (chart.log_y) {
    yr = {std::floor(yr.lo), std::ceil(yr.hi)};
    for (double v : decade_ticks(std::pow(10.0, yr.lo), std::pow(10.0, yr.hi)))
      y_ticks.push_back(std::log10(v));
    // At most about six labelled decades.
    const std::size_t stride = (y_ticks.size() + 5) / 6;
    std::vector<double> kept;
    for (std::size_t k = 0; k < y_ticks.size(); k += std::max<std::size_t>(1, stride))
      kept.push_back(y_ticks[k]);
    y_ticks = kept;
  } else {
    AxisTicks yt = nice_ticks(yr.lo, yr.hi, 5);
    y_step = yt.step;
    yr = {std::floor(yr.lo / y_step + 1e-9) * y_step, std::ceil(yr.hi / y_step - 1e-9) * y_step};
    y_ticks = nice_ticks(yr.lo, yr.hi, 5).values;
  }
  auto px = [&](double x) { return area.x0 + (x - xr.lo) / (xr.hi - xr.lo) * area.width(); };
  auto py = [&](double y) { return area.y1 - (y - yr.lo) / (yr.hi - yr.lo) * area.height(); };

  for (double v : xt.values) {
    const double x = px(v);
    fill_rect(image, {x - 0.5, area.y0, x + 0.5, area.y1}, kGridColour);
    fill_rect(image, {x - 0.5 * s, area.y1, x + 0.5 * s, area.y1 + 2 * s}, kInkColour);
    const std::string label = tick_label(v, xt.step);
    draw_text(image, static_cast<int>(x - 0.5 * text_width(label, s)),
              static_cast<int>(area.y1 + 3 * s), label, kInkColour, s);
  }
  for (double v : y_ticks) {
    const double y = py(v);
    fill_rect(image, {area.x0, y - 0.5, area.x1, y + 0.5}, kGridColour);
    fill_rect(image, {area.x0 - 2 * s, y - 0.5 * s, area.x0, y + 0.5 * s}, kInkColour);
    const std::string label = chart.log_y ? tick_label(std::pow(10.0, v), std::pow(10.0, v))
                                          : tick_label(v, y_step);
    draw_text(image, static_cast<int>(area.x0 - 3 * s - text_width(label, s)),
              static_cast<int>(std::lround(y - 0.5 * kGlyphCapHeight * s)), label, kInkColour, s);
  }
  stroke_rect(image, {area.x0 - 1, area.y0 - 1, area.x1 + 1, area.y1 + 1}, 1.0, kInkColour);

  for (const Series& series : chart.series) {
    std::vector<Vec2> run;
    auto flush = [&] {
      if (run.size() == 1) fill_disc(image, run[0], std::max(1.0, 0.75 * s), series.colour);
      draw_polyline(image, run, std::max(1.25, 0.75 * s), series.colour);
      run.clear();
    };
    for (std::size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
      if (!std::isfinite(series.x[i]) || !usable(series.y[i], chart.log_y)) {
        flush();
        continue;
      }
      run.emplace_back(px(series.x[i]), py(chart.log_y ? std::log10(series.y[i]) : series.y[i]));
    }
    flush();
  }

  // Legend on a translucent white box, in the corner of the axes that hides the fewest points.
  if (!chart.series.empty() && (chart.series.size() > 1 || !chart.series[0].name.empty())) {
    int widest = 0;
    for (const Series& series : chart.series) widest = std::max(widest, text_width(series.name, s));
    const double line = kLineHeight * s;
    const double w = widest + 14.0 * s, h = 2.0 * s + line * chart.series.size();
    const double m = 2.0 * s;
    const std::array<PixelRect, 4> corners{{{area.x1 - m - w, area.y0 + m, area.x1 - m, area.y0 + m + h},
                                            {area.x0 + m, area.y0 + m, area.x0 + m + w, area.y0 + m + h},
                                            {area.x1 - m - w, area.y1 - m - h, area.x1 - m, area.y1 - m},
                                            {area.x0 + m, area.y1 - m - h, area.x0 + m + w, area.y1 - m}}};
    PixelRect box = corners[0];
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    for (const PixelRect& candidate : corners) {
      std::size_t hidden = 0;
      for (const Series& series : chart.series)
        for (std::size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
          if (!std::isfinite(series.x[i]) || !usable(series.y[i], chart.log_y)) continue;
          const double x = px(series.x[i]);
          const double y = py(chart.log_y ? std::log10(series.y[i]) : series.y[i]);
          hidden += x >= candidate.x0 && x <= candidate.x1 && y >= candidate.y0 && y <= candidate.y1;
        }
      if (hidden < fewest) {
        fewest = hidden;
        box = candidate;
      }
    }
    fill_rect(image, box, Rgba{255, 255, 255, 220});
    for (std::size_t k = 0; k < chart.series.size(); ++k) {
      const double y = box.y0 + 2.0 * s + line * k;
      fill_rect(image, {box.x0 + 2.0 * s, y + 2.0 * s, box.x0 + 10.0 * s, y + 5.0 * s},
                chart.series[k].colour);
      draw_text(image, static_cast<int>(box.x0 + 12.0 * s), static_cast<int>(y),
                chart.series[k].name, kInkColour, s);
    }
  }
}

}  // namespace tide
