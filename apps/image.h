#pragma once
// An 8-bit RGBA raster, row 0 at the top (the order of PNG files and screenshots). Pixel
// (x, y) covers [x, x + 1) x [y, y + 1) in pixel coordinates, its centre at (x + 0.5, y + 0.5).

#include <cstdint>
#include <vector>

namespace tide {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<Rgba> pixels;  // width * height, row-major

  Image() = default;
  Image(int w, int h, Rgba fill) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, fill) {}
  Rgba& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  const Rgba& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
};

}  // namespace tide
