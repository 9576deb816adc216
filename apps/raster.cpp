#include "apps/raster.h"

#include <algorithm>
#include <cmath>

namespace tide {

void blend_pixel(Image& image, int x, int y, Rgba colour, double coverage) {
  if (!image.inside(x, y) || coverage <= 0.0) return;
  Rgba& d = image.at(x, y);
  if (coverage >= 1.0 && colour.a == 255) {  // the common case inside shapes
    d = colour;
    return;
  }
  const double a = std::min(coverage, 1.0) * colour.a / 255.0;
  auto mix = [a](std::uint8_t dst, std::uint8_t src) {
    return static_cast<std::uint8_t>(dst + (src - dst) * a + 0.5);
  };
  d.r = mix(d.r, colour.r);
  d.g = mix(d.g, colour.g);
  d.b = mix(d.b, colour.b);
  d.a = static_cast<std::uint8_t>(d.a + (255 - d.a) * a + 0.5);
}

void fill_rect(Image& image, const PixelRect& rect, Rgba colour) {
  const int x0 = std::max(0, static_cast<int>(std::floor(rect.x0)));
  const int y0 = std::max(0, static_cast<int>(std::floor(rect.y0)));
  const int x1 = std::min(image.width, static_cast<int>(std::ceil(rect.x1)));
  const int y1 = std::min(image.height, static_cast<int>(std::ceil(rect.y1)));
  for (int y = y0; y < y1; ++y) {
    const double cy = std::min<double>(y + 1, rect.y1) - std::max<double>(y, rect.y0);
    for (int x = x0; x < x1; ++x) {
      const double cx = std::min<double>(x + 1, rect.x1) - std::max<double>(x, rect.x0);
      blend_pixel(image, x, y, colour, cx * cy);
    }
  }
}

void fill_disc(Image& image, const Vec2& centre, double radius, Rgba colour) {
  const double r = radius + 1.0;
  fill_signed_distance(
      image, {centre.x() - r, centre.y() - r, centre.x() + r, centre.y() + r},
      [&](const Vec2& p) { return (p - centre).norm() - radius; }, colour);
}

void draw_line(Image& image, const Vec2& a, const Vec2& b, double width, Rgba colour) {
  const double half = 0.5 * width;
  const Vec2 ab = b - a;
  const double len2 = std::max(ab.squaredNorm(), 1e-12);
  const PixelRect bounds{std::min(a.x(), b.x()) - half - 1, std::min(a.y(), b.y()) - half - 1,
                         std::max(a.x(), b.x()) + half + 1, std::max(a.y(), b.y()) + half + 1};
  fill_signed_distance(
      image, bounds,
      [&](const Vec2& p) {
        const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
        return (p - (a + t * ab)).norm() - half;
      },
      colour);
}

void draw_polyline(Image& image, const std::vector<Vec2>& points, double width, Rgba colour) {
  for (std::size_t i = 1; i < points.size(); ++i)
    draw_line(image, points[i - 1], points[i], width, colour);
}

void stroke_rect(Image& image, const PixelRect& r, double width, Rgba colour) {
  fill_rect(image, {r.x0, r.y0, r.x1, r.y0 + width}, colour);
  fill_rect(image, {r.x0, r.y1 - width, r.x1, r.y1}, colour);
  fill_rect(image, {r.x0, r.y0 + width, r.x0 + width, r.y1 - width}, colour);
  fill_rect(image, {r.x1 - width, r.y0 + width, r.x1, r.y1 - width}, colour);
}

}  // namespace tide
