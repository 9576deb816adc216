#pragma once
// The liquid's signed distance at cell centres from the particles, as in the seed (after Zhu &
// Bridson 2005): phi_c = min_p |x_c - x_p| - r, r = 1.2 h / sqrt(2), h the cell size; negative in
// the liquid. Cells with phi < 0 are the fluid cells of the step (the pressure unknowns).
//
// Work is proportional to the particles: only cells within 2 cells of a particle are visited;
// phi is exact where the nearest particle is closer than 2.5 h and is clamped to 2.5 h - r
// (positive) beyond, which covers every cell that touches a fluid cell (the ghost-fluid
// interface fraction needs those). Deep inside the liquid (a cell whose 3 x 3 block all holds
// particles) phi is only guaranteed negative: it is the distance to the cell's own nearest
// particle minus r; no interface fraction ever reads it.
//
// Inside colliders: a cell whose centre is in a collider and that has an open face (fluid
// fraction > 0) to a liquid cell is marked liquid (phi = -h/2), as Batty extends the liquid into
// solids, so the pressure sees no spurious free surface against a collider.

#include "core/particles.h"
#include "grids/grid.h"
#include "grids/solid_geometry.h"
#include "transfer/particle_bins.h"

namespace tide {

inline constexpr double kLiquidRadiusFactor = 1.2 / 1.4142135623730951;  // r / h

void liquid_level_set(const Grid& grid, const Particles& particles, const ParticleBins& bins,
                      const SolidGeometry& solids, CellField& liquid_phi);

// The same field through the generic Grid interface and the seed's PointHashGrid (the path a
// non-MAC grid takes); exposed for tests that compare the two.
void liquid_level_set_hashed(const Grid& grid, const Particles& particles,
                             const ParticleBins& bins, CellField& liquid_phi);

}  // namespace tide
