#pragma once
// The liquid's signed distance at cell centres, from the particles; negative in the liquid.
// Cells with phi < 0 are the fluid cells of the step (the pressure unknowns). Two
// reconstructions (`solver.surface.method`):
//
// - kNearest, the seed's: phi_c = min_p |x_c - x_p| - r, r = radius * h (the seed's r is
//   1.2 h / sqrt(2) = 0.85 h).
// - kAveraged (default), Zhu & Bridson 2005 ("Animating sand as a fluid", Sec. 6.2):
//   phi_c = |x_c - xbar_c| - r, xbar_c = sum_p k_p x_p / sum_p k_p,
//   k_p = max(0, 1 - |x_c - x_p|^2 / R^2)^3, R = 2 h, r = radius * h (default 1.2 h).
//   Averaging over ~50 particles makes a flat layer of jittered particles a flat surface: the
//   resting pool's spurious currents drop from ~0.07 to ~0.01 m/s (README, "Measured"). The
//   mirror images of the particles across the domain walls count too (walls are not air).
//
// Work is proportional to the particles: only cells within 2 cells of a particle are visited,
// and phi is exact there (clamped to 2.5 h - r, positive, beyond). Deep inside the liquid (a
// cell whose 3 x 3 block all holds particles) phi is only guaranteed negative: it is the
// distance to the cell's own nearest particle minus max(r, 0.75 h, 1.01 c), where c is half
// the cell's diagonal (0.71 h on square cells, more on others), the farthest a particle of
// the cell can be from its centre. On square cells (r >= 0.75 h > c) every occupied cell is
// liquid, so no deep cell borders air and no interface fraction reads that value. On cells of
// another aspect with r below c an occupied cell beside a deep one can come out as air (its
// particles beyond r) and the interface between them reads the deep cell's value: such grids
// want solver.surface.radius of at least c / h.
//
// Inside colliders: a cell whose centre is in a collider and that has an open face (fluid
// fraction > 0) to a liquid cell is marked liquid (phi = -h/2), as Batty extends the liquid into
// solids, so the pressure sees no spurious free surface against a collider.

#include "core/particles.h"
#include "grids/active_region.h"
#include "grids/grid.h"
#include "grids/solid_geometry.h"
#include "solvers/step_params.h"
#include "transfer/particle_bins.h"

namespace tide {

// With a region (grids/active_region.h; it must hold every cell within 2 cells of a
// particle) only its cells are written: the rest must already hold liquid_phi_far.
void liquid_level_set(const Grid& grid, const Particles& particles, const ParticleBins& bins,
                      const SolidGeometry& solids, const LiquidSurfaceParams& params,
                      CellField& liquid_phi, const ActiveRegion* region = nullptr);

// The value of liquid_phi beyond 2.5 cells of every particle (positive: air).
double liquid_phi_far(const Grid& grid, const LiquidSurfaceParams& params);

// How far from a particle liquid_phi is computed (the cells within this many cells of an
// occupied one; the rest hold liquid_phi_far), and how far beyond that a collider cell can be
// marked liquid (extend_into_colliders: a cell beside a liquid one).
inline constexpr int kLiquidBandCells = 2;
inline constexpr int kColliderLiquidCells = 1;

// The same field through the generic Grid interface and the seed's PointHashGrid (the path a
// non-MAC grid takes); exposed for tests that compare the two.
void liquid_level_set_hashed(const Grid& grid, const Particles& particles,
                             const ParticleBins& bins, const LiquidSurfaceParams& params,
                             CellField& liquid_phi);

}  // namespace tide
