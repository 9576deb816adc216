#pragma once
// Adaptive substeps from a CFL number (the seed's rule, made self-consistent): the step dt is
// the largest with (v + |g| dt) dt <= cfl * h, where v is the largest velocity component at the
// centres of the fluid cells (the field particles are advected through), so that after the body
// force's acceleration over the step no particle crosses more than `cfl` cells per axis.

#include "core/particles.h"
#include "grids/grid.h"

namespace tide {

double max_particle_speed(const Particles& particles);

// Largest |velocity component| over particles (the CFL speed before any grid velocity exists).
double max_particle_velocity_component(const Particles& particles);

// Largest |component| of the cell-centre velocity (mean of the two faces per axis) over cells
// with liquid_phi < 0.
double max_fluid_cell_velocity_component(const Grid& grid, const CellField& liquid_phi,
                                         const FaceField& face_velocity);

// Largest dt with (v_max + |g| dt) dt <= cfl * h, capped at max_dt.
double cfl_time_step(double max_speed, double gravity_magnitude, double cfl, double h,
                     double max_dt);

// Splits the remaining time of a frame: the next substep length given the CFL step, avoiding a
// sliver of a step at the end (a step longer than half the remainder is split in two equal ones).
double next_substep(double remaining, double cfl_dt);

}  // namespace tide
