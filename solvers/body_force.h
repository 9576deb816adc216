#pragma once
// External body force (gravity): u_f += dt * g[axis(f)] on every face that received particle
// weight. (Measured: adding it also to the weightless faces of liquid cells, which the level
// set's radius puts just beyond the particles, makes a lattice-seeded resting pool slosh at
// 0.02 m/s instead of resting to 4e-9 m/s.)

#include "grids/grid.h"

namespace tide {

void add_body_force(const Grid& grid, const Vec2& gravity, double dt, const FaceField& face_weight,
                    FaceField& face_velocity);

}  // namespace tide
