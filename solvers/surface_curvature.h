#pragma once
// Curvature of the liquid's free surface where it crosses the grid, for surface tension as a
// ghost-fluid pressure jump (Kang, Fedkiw & Liu 2000, "A boundary condition capturing method for
// multiphase incompressible flow", J. Sci. Comput. 15; Hong & Kim 2005, "Discontinuous fluids",
// SIGGRAPH; Bridson 2015, "Fluid Simulation for Computer Graphics", 2nd ed., surface tension as
// the free surface's pressure condition): the liquid's pressure at the surface is sigma * kappa
// above the air's.
//
// Sign: kappa = div(n), n = grad phi / |grad phi| the unit normal into the air (liquid_phi < 0 in
// the liquid), so kappa = +1/R on a circular drop of radius R and -1/R on a bubble; then
// p_liquid - p_air = sigma kappa is Laplace's law (2D: sigma / R).
//
// Where it is evaluated: at the surface point x_I of every face between a fluid cell c
// (phi_c < 0) and an air cell n (phi_n >= 0), theta = phi_c / (phi_c - phi_n) of the way from c's
// centre to n's, the point where the ghost-fluid pressure projection imposes its Dirichlet value.
//
// How (a robust variant of differentiating phi twice): the particle level set is a signed
// distance only near the surface (deep in the liquid it is only negative, see
// liquid_level_set.h), and differentiating it twice across a sheet one or two cells thick mixes
// the sheet's two sides. So the curvature is taken from the surface points themselves: every
// face crossing x_j (the theta point above) with its normal n_j (the phi gradient there: the
// difference across the face, the tangential central differences of the two cells averaged) is
// collected, and around each x_I a circle is fitted, by weighted linear least squares, to the
// crossings within 3 h whose normal is within about 105 degrees of n_I (so a thin sheet's other
// side does not count; the rounded end of a sheet does). In the local frame (t along the
// surface, s along n_I) the circle is s = F + D t + A (t^2 + s^2), linear in (F, D, A), exact for
// circles and lines, and kappa = -2 A / sqrt(1 + D^2 - 4 A F). Weights (1 - d^2 / (3 h)^2)^2.
// Fewer than three crossings, or a degenerate fit, give kappa = 0; |kappa| is clamped to 1/h
// (h the smaller cell side), the finest curvature the grid resolves.
//
// Domain walls: the crossings within 3 h of a wall count with their mirror images, as the level
// set counts the particles' (a wall is not air). The surface then meets a wall at 90 degrees: a
// neutral contact angle, the only one this model has. Colliders: no mirror (the level set
// extends the liquid into them instead).
//
// MAC grids only (the level set's own fast path); on other grids both functions below throw
// NotImplementedError (see require_surface_curvature_grid).

#include "grids/grid.h"

namespace tide {

// Throws NotImplementedError, naming the grid type, unless grid is a MAC grid: for a caller to
// refuse a scene with surface tension before it runs.
void require_surface_curvature_grid(const Grid& grid);

// face_curvature (out, resized to num_faces): kappa [1/m] at x_I on every fluid-air face, 0 on
// every other face.
void free_surface_curvature(const Grid& grid, const CellField& liquid_phi,
                            FaceField& face_curvature);

// face_surface_pressure (out, resized to num_faces): the Laplace pressure jump sigma * kappa [Pa]
// on every fluid-air face (0 elsewhere), the projection's ProjectionParams::face_surface_pressure.
// surface_tension: sigma [N/m].
void laplace_pressure_on_faces(const Grid& grid, const CellField& liquid_phi,
                               double surface_tension, FaceField& face_surface_pressure);

}  // namespace tide
