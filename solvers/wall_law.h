#pragma once
// Wall-law boundary stage: the shear stress of a smooth wall's boundary layer on the first row
// of tangential faces beside a domain wall whose slip is `wall_law` (core/collider.h).
//
// A face half a cell from the wall does not resolve a boundary layer thinner than the cell. A
// wall function supplies the stress the layer would exert instead: with the face's tangential speed |u| at distance y from
// the wall and the kinematic viscosity nu, the friction velocity u_tau solves Spalding's (1961)
// law of the wall, one formula for the viscous sublayer, the buffer layer and the log region:
//   y+ = u+ + e^(-kappa B) [ e^(kappa u+) - 1 - kappa u+ - (kappa u+)^2 / 2 - (kappa u+)^3 / 6 ]
// with u+ = |u| / u_tau, y+ = y u_tau / nu and the standard constants kappa = 0.41, B = 5.2
// (Pope, "Turbulent Flows", 2000, Sec. 7.1). For y+ below about 5 it is the laminar u+ = y+
// (tau = mu |u| / y, the no-slip wall's viscous stress); above about 30, the log law
// u+ = ln(y+) / kappa + B. The wall stress tau_w = rho u_tau^2 acts on the face's control volume,
// which reaches from the wall to 2y, and is applied implicitly (linearised in |u|):
//   u <- u / (1 + dt u_tau^2 / (|u| 2y))
// so the face slows, never reverses, at any dt. Only faces with liquid on at least one side
// (liquid_phi < 0) are touched; the normal velocity is left to the projection, and the faces of
// other walls, colliders and walls of other slip conditions are left exactly as they are.
// The law replaces the friction law on its wall (boundary.friction does not act there).
//
// What it assumes: an equilibrium turbulent boundary layer beside a smooth wall, with the first
// face in the log region (y+ above about 30; nearer the wall the formula is still continuous,
// but the flow above the face has no resolved layer, so the stress for the face's speed is
// overestimated). It does not model the layer above the first face (no turbulent viscosity).
// The first row is found by distance: a tangential face closer to the wall than its own length
// (the cell spacing along the wall's normal), so on cells of any aspect. (A graded grid, the
// quadtree still to come, would need the spacing of the cells at the wall instead.)
// [S61] D. B. Spalding, "A single formula for the law of the wall", J. Appl. Mech. 28 (1961)
// 455-458.

#include "grids/grid.h"
#include "grids/solid_geometry.h"

namespace tide {

inline constexpr double kWallLawKappa = 0.41;  // von Karman constant
inline constexpr double kWallLawB = 5.2;       // log-law intercept of a smooth wall

// u+ = |u| / u_tau of Spalding's law at Reynolds number re_y = y |u| / nu >= 0 (0 at 0, NaN at
// NaN). Newton's method on u+ f(u+) = re_y from an upper bound of the root (the source).
double spalding_u_plus(double re_y);

// The friction velocity u_tau [m/s] of a tangential speed `speed` [m/s] at distance y [m] > 0
// from the wall, kinematic viscosity nu [m^2/s] > 0.
double wall_friction_velocity(double speed, double y, double nu);

// Applies the wall stress for dt [s] to face_velocity on the faces described above; nu is the
// fluid's kinematic viscosity [m^2/s] (mu / rho), > 0 when any wall uses the law. A no-op when
// no wall does; returns whether one does.
bool apply_wall_law(const Grid& grid, const SolidGeometry& solids, double nu, double dt,
                    const CellField& liquid_phi, FaceField& face_velocity);

}  // namespace tide
