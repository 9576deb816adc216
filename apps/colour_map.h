#pragma once
// Perceptual colour maps for scalar fields: viridis (sequential; van der Walt & Smith 2015, CC0)
// for speed and pressure, cool-warm (diverging; Moreland 2009) for signed fields such as
// vorticity. Tables sampled from the published maps, linearly interpolated in sRGB between
// samples (under 1/255 from the 256-entry originals).

#include <string>
#include <string_view>

#include "apps/image.h"

namespace tide {

enum class ColourMap { kViridis, kCoolWarm };

// The map's colour at t in [0, 1] (clamped).
Rgba colour_at(ColourMap map, double t);

// A colour map over [min, max] of a quantity with its label and unit, e.g. "speed [m/s]".
struct ColourScale {
  ColourMap map = ColourMap::kViridis;
  double min = 0.0;
  double max = 1.0;
  std::string label;
  Rgba colour(double value) const {
    return colour_at(map, max > min ? (value - min) / (max - min) : 0.0);
  }
};

}  // namespace tide
