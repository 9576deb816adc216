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
// Per surface (SolidGeometry::material): `friction` replaces lambda (absent: the `friction`
// argument, the scene's boundary.friction), and slip: no removes the tangential velocity
// relative to the solid whatever the normal velocity (no-slip). A moving solid's velocity u_s
// is subtracted first: the law acts on u - u_s, then u_s is added back, so a no-slip surface
// drags the fluid to its own tangential velocity. A face whose surface has friction 0 and free
// slip is left exactly as it is, and so is a face of a wall whose slip is wall_law (its stress
// comes from apply_wall_law, solvers/wall_law.h). With `viscous` (a viscous fluid, mu > 0), a
// domain wall whose slip is `no` is left alone too (on the MAC grid, viscous_no_slip_wall): the viscosity stage has imposed u = 0 at
// the wall itself through the wall's viscous stress (solvers/viscosity.h), and zeroing the face
// half a cell from it would move the wall by half a cell into the fluid (a layer of h/2 at rest,
// a first-order error that brakes a flow along the wall in proportion to the cell size). An
// inviscid fluid has no stress to carry the condition: there the face is zeroed.
//
// After extrapolation, constrain_solid_faces sets the faces closed by solids: the domain-wall
// faces to 0 (the wall's normal velocity) and collider-interior faces to the tangential part of
// the extrapolated velocity there (Batty's constrain_velocity), so particles near a solid
// interpolate a velocity that does not point into it; with a moving collider the normal part is
// that of the collider's velocity instead (u <- u - ((u - u_s).n) n).

#include "grids/grid.h"
#include "grids/solid_geometry.h"

namespace tide {

void apply_friction(const Grid& grid, const SolidGeometry& solids, double friction, bool viscous,
                    FaceField& face_velocity);

void constrain_solid_faces(const Grid& grid, const SolidGeometry& solids, FaceField& face_velocity);

}  // namespace tide
