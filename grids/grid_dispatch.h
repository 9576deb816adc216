#pragma once
// Hands a hot loop the concrete grid type, so that per-particle stencil calls are direct
// (inlined) calls instead of virtual ones. One dynamic_cast per stage, not per particle.
//
//   with_concrete_grid(grid, [&](const auto& g) { ... g.face_stencil(axis, x) ... });
//
// A grid type without a fast path runs the same lambda through the virtual interface.

#include "grids/grid.h"
#include "grids/mac_grid.h"

namespace tide {

template <class Fn>
decltype(auto) with_concrete_grid(const Grid& grid, Fn&& fn) {
  if (const auto* mac = dynamic_cast<const MacGrid*>(&grid)) return fn(*mac);
  return fn(grid);
}

}  // namespace tide
