#pragma once
// Particle advection and the constraints that keep particles where fluid can be.

#include "core/particles.h"
#include "grids/grid.h"
#include "grids/solid_geometry.h"

namespace tide {

// Midpoint rule (RK2) through the grid velocity u (held fixed over the step):
//   x_mid = x + dt/2 * u(x),   x <- x + dt * u(x_mid).
// Parallel over particles.
void advect_particles(const Grid& grid, const FaceField& face_velocity, double dt,
                      Particles& particles);

// Moves every particle strictly inside the domain (at least `margin` [m] from each wall) and out
// of every collider: a particle with collider distance d < margin is moved along the collider's
// outward normal to distance `margin` (repeated a few times for concave corners). Only particles
// whose node-interpolated collider distance is within 2 cells pay for an exact distance.
// Returns the number of particles moved out of colliders.
std::size_t keep_particles_in_fluid_domain(const Grid& grid, const SolidGeometry& solids,
                                           double margin, Particles& particles);

}  // namespace tide
