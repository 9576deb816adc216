#pragma once
// Tide's own antialiased rasteriser: every primitive computes, per pixel, the coverage of the
// pixel from a signed distance in pixels (coverage = clamp(0.5 - d, 0, 1), d < 0 inside) and
// blends its colour over the image with that weight ("source over"). Shapes are given in pixel
// coordinates (x right, y down; see image.h).

#include <algorithm>
#include <cmath>
#include <vector>

#include "apps/image.h"
#include "core/types.h"

namespace tide {

// A pixel rectangle [x0, x1) x [y0, y1) (fractional edges allowed).
struct PixelRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

// Blends `colour` (its alpha times `coverage` in [0, 1]) over pixel (x, y); outside: nothing.
void blend_pixel(Image& image, int x, int y, Rgba colour, double coverage);

// Pixels whose centre p has signed_distance(p) < 0.5, blended by coverage clamp(0.5 - d, 0, 1),
// within `bounds` (the caller's bounding box of the shape, grown by a pixel). A template so that
// the per-pixel distance inlines (the renderer calls it once per particle).
template <class SignedDistance>
void fill_signed_distance(Image& image, const PixelRect& bounds,
                          const SignedDistance& signed_distance, Rgba colour) {
  const int x0 = std::max(0, static_cast<int>(std::floor(bounds.x0)));
  const int y0 = std::max(0, static_cast<int>(std::floor(bounds.y0)));
  const int x1 = std::min(image.width, static_cast<int>(std::ceil(bounds.x1)));
  const int y1 = std::min(image.height, static_cast<int>(std::ceil(bounds.y1)));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const double d = signed_distance(Vec2(x + 0.5, y + 0.5));
      if (d < 0.5) blend_pixel(image, x, y, colour, std::clamp(0.5 - d, 0.0, 1.0));
    }
}

// An axis-aligned rectangle; partial pixels at fractional edges get partial coverage.
void fill_rect(Image& image, const PixelRect& rect, Rgba colour);

// A disc of radius `radius` [px] about `centre`.
void fill_disc(Image& image, const Vec2& centre, double radius, Rgba colour);

// A segment of width `width` [px] with round caps.
void draw_line(Image& image, const Vec2& a, const Vec2& b, double width, Rgba colour);

// Segments between consecutive points.
void draw_polyline(Image& image, const std::vector<Vec2>& points, double width, Rgba colour);

// The outline of `rect`, `width` px wide, inside the rectangle's edge.
void stroke_rect(Image& image, const PixelRect& rect, double width, Rgba colour);

}  // namespace tide
