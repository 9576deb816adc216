#pragma once
// Adaptive substeps from a CFL number (the seed's rule, made self-consistent): the step dt is
// the largest with (v + |g| dt) dt <= cfl * h, where v is the largest velocity component at the
// centres of the fluid cells, so that after the body force's acceleration over the step the
// cell-centre velocity carries nothing more than `cfl` cells per axis. It bounds the mean of
// each cell's two faces, as the seed and Jet do, not every face: a particle beside a face faster
// than that mean (a blob squeezed from both sides, as where the double dam break's columns
// meet) can go further. Bounding the largest face value instead took 3%, 2% and 18% more
// substeps on the dam break, water drop and double dam break (480 frames each); the seed's rule
// is kept, so that `time.cfl` means what it means in the seed and Jet.
//
// With surface tension the step is also kept below the capillary limit of Brackbill, Kothe &
// Zemach 1992 ("A continuum method for modeling surface tension", J. Comput. Phys. 100):
// dt <= sqrt(rho h^3 / (2 pi sigma)), the time a capillary wave of the shortest resolved
// wavelength takes to cross a cell; surface tension is explicit (the jump is taken from the
// surface at the start of the step), so a longer step lets grid-scale ripples grow.

#include "core/particles.h"
#include "grids/active_region.h"
#include "grids/grid.h"
#include "solvers/step_params.h"

namespace tide {

double max_particle_speed(const Particles& particles);

// Largest |velocity component| over particles (the CFL speed before any grid velocity exists).
double max_particle_velocity_component(const Particles& particles);

// Largest |component| of the cell-centre velocity (mean of the two faces per axis) over cells
// with liquid_phi < 0 (those of the region, which must hold them all, given one).
double max_fluid_cell_velocity_component(const Grid& grid, const CellField& liquid_phi,
                                         const FaceField& face_velocity,
                                         const ActiveRegion* region = nullptr);

// Largest dt with (v_max + |g| dt) dt <= cfl * h, capped at max_dt.
double cfl_time_step(double max_speed, double gravity_magnitude, double cfl, double h,
                     double max_dt);

// sqrt(density h^3 / (2 pi surface_tension)) [s]; +infinity when surface_tension <= 0.
double capillary_time_step(double density, double surface_tension, double h);

// The substep's limit from both: min(cfl_time_step(max_speed, |p.gravity|, cfl, h, max_dt),
// capillary_time_step(p.density, p.surface_tension, h)).
double stable_time_step(double max_speed, double cfl, double h, double max_dt,
                        const StepParams& p);

// Splits the remaining time of a frame: the next substep length given the CFL step, avoiding a
// sliver of a step at the end (a step longer than half the remainder is split in two equal ones).
// A remainder within 1e-12 (relative) of the CFL step is one step.
double next_substep(double remaining, double cfl_dt);

}  // namespace tide
