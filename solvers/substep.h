#pragma once
// Adaptive substeps from a CFL number (the seed's rule, made self-consistent): the step dt is
// the largest with (v_max + |g| dt) dt <= cfl * h, i.e. no particle, after the body force's
// acceleration over the step, travels more than `cfl` cells. v_max is the largest particle speed.

#include "core/particles.h"

namespace tide {

double max_particle_speed(const Particles& particles);

// Largest dt with (v_max + |g| dt) dt <= cfl * h, capped at max_dt.
double cfl_time_step(double max_speed, double gravity_magnitude, double cfl, double h,
                     double max_dt);

// Splits the remaining time of a frame: the next substep length given the CFL step, avoiding a
// sliver of a step at the end (a step longer than half the remainder is split in two equal ones).
double next_substep(double remaining, double cfl_dt);

}  // namespace tide
