#pragma once
// One picture of the fluid: particles as antialiased discs coloured by a scalar through a
// perceptual colour map, colliders filled, the domain outlined, a colour bar with its quantity
// and unit, and the simulated time and frame number in the top-left corner (the top-right one
// when fewer than half as many particles lie under it there and the picture is wide enough for
// the two to lie apart). Drawn by Tide's own
// rasteriser (apps/raster.h); `tide run --render png` and `tide view` show the same picture.

#include <span>

#include "apps/colour_map.h"
#include "apps/image.h"
#include "apps/raster.h"
#include "core/types.h"
#include "grids/solid_geometry.h"

namespace tide {

struct FrameScene {
  Box2 domain;                                // world box shown [m]
  const SolidGeometry* solids = nullptr;      // colliders filled when non-null and present
  std::span<const Vec2> positions;            // particle centres [m]
  std::span<const double> values;             // one per particle, coloured by `scale`
  double particle_radius = 0.0;               // disc radius [m] (at least one pixel is drawn)
  ColourScale scale;
  double time = 0.0;                          // [s]
  int frame = 0;
};

// Where things go in a picture `width` px wide (the height follows the domain's aspect).
struct FrameLayout {
  int width = 0;
  int height = 0;
  int text_scale = 1;     // bitmap-font scale
  PixelRect domain;       // the simulation box
  PixelRect colour_bar;   // the bar itself (labels to its right)
};

FrameLayout frame_layout(const Box2& domain, int width);

inline constexpr Rgba kPageColour{255, 255, 255, 255};
inline constexpr Rgba kDomainColour{243, 245, 248, 255};  // the empty inside of the domain
// Behind a diverging map, whose middle (zero) is a light grey that a light background would
// hide: a dark one.
inline constexpr Rgba kDarkDomainColour{46, 48, 54, 255};

// The empty inside of the domain behind particles coloured by `map`.
constexpr Rgba domain_colour(ColourMap map) {
  return map == ColourMap::kCoolWarm ? kDarkDomainColour : kDomainColour;
}
inline constexpr Rgba kSolidColour{128, 128, 132, 255};
inline constexpr Rgba kInkColour{40, 40, 40, 255};

Image render_frame(const FrameScene& scene, int width);

}  // namespace tide
