#pragma once
// External body force (gravity): u_f += dt * g[axis(f)] on every face that received particle
// weight (the faces that carry fluid velocity this substep).

#include "grids/grid.h"

namespace tide {

void add_body_force(const Grid& grid, const Vec2& gravity, double dt, const FaceField& face_weight,
                    FaceField& face_velocity);

}  // namespace tide
