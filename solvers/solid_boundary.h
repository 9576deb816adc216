#pragma once
// Solid boundary stage (before the projection): the friction law of the seed's Eq. (10) on the
// faces within one cell of a wall or collider. At such a face, with the full velocity u
// (own component plus the interpolated other one), the solid's outward normal n, v_n = u.n and
// the tangential part u_t = u - v_n n:
//   u_t <- max(1 - lambda * max(-v_n, 0) / |u_t|, 0) * u_t
// so fluid pressing into a solid (v_n < 0) loses tangential speed in proportion to how hard it
// presses (Coulomb-like); lambda = 0 is free slip, lambda = inf stops the tangential motion of
// fluid pressing into the solid. The normal part is left to the projection (no-flux, [BBB07]).
// All faces are updated from the velocities before the stage (order-independent).
//
// After extrapolation, constrain_solid_faces sets the faces closed by solids: the domain-wall
// faces to 0 (the wall's normal velocity) and collider-interior faces to the tangential part of
// the extrapolated velocity there (Batty's constrain_velocity), so particles near a solid
// interpolate a velocity that does not point into it.

#include "grids/grid.h"
#include "grids/solid_geometry.h"

namespace tide {

void apply_friction(const Grid& grid, const SolidGeometry& solids, double friction,
                    FaceField& face_velocity);

void constrain_solid_faces(const Grid& grid, const SolidGeometry& solids, FaceField& face_velocity);

}  // namespace tide
