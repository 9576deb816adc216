#pragma once
// External body force (gravity): u_f += dt * g[axis(f)] on every face the pressure projection
// treats as liquid, i.e. every face with a liquid cell (liquid_phi < 0) on either side. A body
// force acts on all of the fluid, and the level set makes cells liquid up to r beyond the
// particles: those cells' faces received no particle weight, but the projection couples them to
// the rest, so without gravity they brake a falling blob (a lone particle fell at 0.88 g, a
// one-cell sheet at 0.72 g). Bridson's book and Batty's flip2d likewise add g dt to every
// vertical face; faces with no liquid next to them are left alone (extrapolation writes them).

#include "grids/active_region.h"
#include "grids/grid.h"

namespace tide {

// With a region (grids/active_region.h; it must hold every liquid cell) only its faces are
// visited.
void add_body_force(const Grid& grid, const Vec2& gravity, double dt, const CellField& liquid_phi,
                    FaceField& face_velocity, const ActiveRegion* region = nullptr);

}  // namespace tide
