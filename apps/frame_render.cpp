#include "apps/frame_render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "apps/axis_ticks.h"
#include "apps/bitmap_font.h"

namespace tide {
namespace {

// Room reserved for the colour bar's tick labels: six glyphs ("-12.5", "1e-06").
int tick_label_width(int scale) { return kGlyphAdvance * 6 * scale; }
// From the bar's edge: the tick mark's length, and where its label starts (a clear gap after
// the mark, which would otherwise read as a minus sign).
constexpr double kTickLength = 3.0, kTickLabelOffset = 6.0;

}  // namespace

FrameLayout frame_layout(const Box2& domain, int width) {
  FrameLayout l;
  l.width = width;
  l.text_scale = std::max(1, static_cast<int>(std::lround(width / 400.0)));
  const int s = l.text_scale;
  const double margin = 8.0 * s;
  const double bar_width = 8.0 * s;
  // gap, bar, tick and gap, labels, gap, rotated unit label, margin
  const double column = margin + bar_width + kTickLabelOffset * s + tick_label_width(s) + 2.0 * s +
                        kLineHeight * s + margin;
  const double dw = std::max(16.0, width - margin - column);
  const Vec2 size = domain.size();
  const double dh = std::round(dw * size.y() / std::max(size.x(), 1e-300));
  l.domain = {margin, margin, margin + dw, margin + dh};
  l.height = static_cast<int>(dh + 2.0 * margin);
  const double bar_x = l.domain.x1 + margin;
  // Whole pixels: the bar's rows are filled one by one, a fractional edge would blend two.
  l.colour_bar = {bar_x, std::round(l.domain.y0 + 0.1 * dh), bar_x + bar_width,
                  std::round(l.domain.y1 - 0.1 * dh)};
  return l;
}

namespace {

void draw_colour_bar(Image& image, const FrameLayout& l, const ColourScale& scale) {
  const PixelRect& bar = l.colour_bar;
  const int s = l.text_scale;
  const int rows = static_cast<int>(std::lround(bar.height()));
  for (int k = 0; k < rows; ++k) {
    const double t = 1.0 - (k + 0.5) / rows;  // top = max
    fill_rect(image, {bar.x0, bar.y0 + k, bar.x1, bar.y0 + k + 1}, colour_at(scale.map, t));
  }
  stroke_rect(image, {bar.x0 - 1, bar.y0 - 1, bar.x1 + 1, bar.y1 + 1}, 1.0, kInkColour);
  // About five ticks, fewer on a short bar (a wide, low domain): 1.5 lines of text apart.
  const int target =
      std::clamp(static_cast<int>(std::lround(bar.height() / (1.5 * kLineHeight * s))), 2, 5);
  const AxisTicks ticks = nice_ticks(scale.min, scale.max, target);
  for (double v : ticks.values) {
    const double y = bar.y1 - (v - scale.min) / (scale.max - scale.min) * bar.height();
    fill_rect(image, {bar.x1, y - 0.5 * s, bar.x1 + kTickLength * s, y + 0.5 * s}, kInkColour);
    draw_text(image, static_cast<int>(bar.x1 + kTickLabelOffset * s),
              static_cast<int>(std::lround(y - 0.5 * kGlyphCapHeight * s)),
              tick_label(v, ticks.step), kInkColour, s);
  }
  // The quantity and unit, reading upwards, centred on the bar; where the bar is shorter than
  // the label (a wide, low domain) it may reach past the bar's ends but stays inside the
  // picture, in smaller text if need be (a picture lower than the label at scale 1, 66 px for
  // "speed [m/s]", cuts it at the bottom).
  const int label_x = static_cast<int>(bar.x1 + (kTickLabelOffset + 2.0) * s + tick_label_width(s));
  const int room = l.height - 2;  // a pixel clear at the top and bottom
  int label_scale = s;
  while (label_scale > 1 && text_width(scale.label, label_scale) > room) --label_scale;
  const int length = text_width(scale.label, label_scale);
  const int centred =
      static_cast<int>(std::lround(0.5 * (bar.y0 + bar.y1) + 0.5 * length));  // the baseline end
  const int label_y = std::max(std::min(centred, l.height - 1), length + 1);
  draw_text(image, label_x, label_y, scale.label, kInkColour, label_scale, TextDirection::kUp);
}

}  // namespace

Image render_frame(const FrameScene& scene, int width) {
  const FrameLayout l = frame_layout(scene.domain, width);
  Image image(l.width, l.height, kPageColour);
  fill_rect(image, l.domain, domain_colour(scene.scale.map));
  const Vec2 dmin = scene.domain.min;
  const double px_per_m = l.domain.width() / scene.domain.size().x();
  auto to_px = [&](const Vec2& x) {
    return Vec2(l.domain.x0 + (x.x() - dmin.x()) * px_per_m,
                l.domain.y1 - (x.y() - dmin.y()) * px_per_m);
  };
  auto to_world = [&](const Vec2& p) {
    return Vec2(dmin.x() + (p.x() - l.domain.x0) / px_per_m,
                dmin.y() + (l.domain.y1 - p.y()) / px_per_m);
  };
  if (scene.solids && scene.solids->has_colliders())
    fill_signed_distance(
        image, l.domain,
        [&](const Vec2& p) { return scene.solids->collider_distance(to_world(p)) * px_per_m; },
        kSolidColour);
  const double radius_px = std::max(scene.particle_radius * px_per_m, 1.0);
  for (std::size_t i = 0; i < scene.positions.size(); ++i) {
    const double v = i < scene.values.size() ? scene.values[i] : scene.scale.min;
    fill_disc(image, to_px(scene.positions[i]), radius_px, scene.scale.colour(v));
  }
  // Particles are kept inside the domain, but a disc near a wall would overhang it.
  fill_rect(image, {0, 0, double(l.width), l.domain.y0}, kPageColour);
  fill_rect(image, {0, l.domain.y1, double(l.width), double(l.height)}, kPageColour);
  fill_rect(image, {0, l.domain.y0, l.domain.x0, l.domain.y1}, kPageColour);
  fill_rect(image, {l.domain.x1, l.domain.y0, double(l.width), l.domain.y1}, kPageColour);
  const double outline = std::max(1.0, 0.75 * l.text_scale);
  stroke_rect(image, {l.domain.x0 - outline, l.domain.y0 - outline, l.domain.x1 + outline,
                      l.domain.y1 + outline},
              outline, kInkColour);

  const int s = l.text_scale;
  char label[96];
  std::snprintf(label, sizeof(label), "t = %.3f s   frame %d", scene.time, scene.frame);
  const double pad = 2.0 * s;
  const double box_w = 2 * pad + text_width(label, s), box_h = 2 * pad + kGlyphCapHeight * s;
  // Top left, unless fewer than half as many particles lie under the top right (spray thrown
  // into that corner; the margin keeps a video's label from flipping sides with every frame of
  // spray spread over both, as the double dam break's did at "fewer": 8 flips in 240 frames
  // against 4 sustained ones); in a picture too narrow for the two boxes to lie apart, always
  // the top left.
  const PixelRect left{l.domain.x0 + pad, l.domain.y0 + pad, l.domain.x0 + pad + box_w,
                       l.domain.y0 + pad + box_h};
  const PixelRect right{l.domain.x1 - pad - box_w, l.domain.y0 + pad, l.domain.x1 - pad,
                        l.domain.y0 + pad + box_h};
  std::size_t under_left = 0, under_right = 0;
  for (const Vec2& x : scene.positions) {
    const Vec2 p = to_px(x);
    if (p.y() > left.y1 + radius_px) continue;
    under_left += p.x() < left.x1 + radius_px;
    under_right += p.x() > right.x0 - radius_px;
  }
  const PixelRect box = right.x0 > left.x1 && 2 * under_right < under_left ? right : left;
  fill_rect(image, box, Rgba{255, 255, 255, 200});
  draw_text(image, static_cast<int>(box.x0 + pad), static_cast<int>(box.y0 + pad), label,
            kInkColour, s);
  draw_colour_bar(image, l, scene.scale);
  return image;
}

}  // namespace tide
