#pragma once
// Particle density correction: moves particles (positions only, velocities untouched) so that
// their number density returns to the rest density, undoing the slow volume drift of FLIP
// (particles random-walk on the grid-scale noise of the velocity field and spread out; the
// projection keeps the velocity divergence-free but cannot see a density error). After the
// implicit density projection of Kugelstadt, Longva, Thuerey & Bender 2021 ("Implicit density
// projection for volume conserving liquids", IEEE TVCG 27(4)), applied to positions:
//
//   -laplacian(q) = strength * (d - 1)   in the fluid,   q = 0 at the free surface (ghost fluid),
//   dq/dn = 0 at solids (fractional weights),            x_p += interpolate(-grad q)(x_p),
//
// where d_c = (sum over particles of the bilinear cell-centre kernel weights) / particles-per-cell
// is the particle density of cell c relative to the seeding density, and its rest value 1 is
// replaced by the kernel's mass over the cells of c's 3 x 3 block that can hold liquid (not air,
// not the particle-free band the level set's radius adds around the liquid): a pool's top layer
// of particles is at rest at d = 7/8. Cells next to air are only ever partly filled, and cells a
// collider cuts are counted whole, so there (and wherever the 3 x 3 block touches a collider)
// only over-density (d above the rest value) is corrected; elsewhere, both signs are. The error
// is first averaged over the cell's 3 x 3 block and its first noise_tolerance (0.05) dropped:
// only the drift is corrected, not the particles' sampling noise (which, corrected every frame,
// stirred a resting pool without end).
// One Poisson solve over the fluid cells, with the pressure operator; run once per frame.

#include "core/particles.h"
#include "grids/grid.h"
#include "grids/solid_geometry.h"
#include "solvers/linear_solver.h"
#include "solvers/sim_state.h"

namespace tide {

struct DensityCorrectionParams {
  double strength = 1.0;        // fraction of the density error removed per call; 0 = off
  // Block-averaged density error left alone as sampling noise (1.7 times the 0.029 standard
  // deviation of a jittered sample at rest, 4 particles per cell); see the .cpp.
  double noise_tolerance = 0.05;
  double rest_per_cell = 4.0;   // particles per cell at rest density (the seeding density)
  double min_surface_fraction = 0.01;
  LiquidSurfaceParams surface;
  int extrapolation_layers = 2;
  bool whole_grid = false;  // as StepParams::whole_grid
};

struct DensityCorrectionStats {
  SolveReport solve;
  double max_displacement = 0.0;  // [m]
  double mean_interior_density = 0.0;  // d averaged over interior fluid cells (before)
};

// Reads grid, solids, params; writes state.particles.position (and the bins, liquid_phi and
// face_valid scratch of state, rebuilt at the current positions, on the region near the liquid,
// which becomes state.scratch_region (with whole_grid: every region of state is forgotten);
// solvers/active_fields.h. Its own scratch fields are back at their background at the end.)
DensityCorrectionStats correct_particle_density(const Grid& grid, const SolidGeometry& solids,
                                                const DensityCorrectionParams& params,
                                                LinearSolver& solver, SimState& state);

}  // namespace tide
