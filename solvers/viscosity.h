#pragma once
// Implicit viscosity: one backward-Euler step of du/dt = nu * laplacian(u), nu = mu / rho, for
// each velocity component on its own faces (the seed's GridBackwardEulerDiffusionSolver; Bridson
// 2nd ed. Sec. 10.2 "decoupled" form):
//   (1 + sum_k c_k) u_f - sum_{k unknown} c_k u_k = u_f^old + sum_{k solid} c_k u_solid,
//   c_k = dt * nu / |x_f - x_k|^2,
// over the unknown faces: open faces (fluid fraction > 0) next to a fluid cell. Neighbours are
// the same-axis faces: unknown ones couple; faces closed by a solid are Dirichlet at the solid's
// velocity (a moving collider's rigid velocity at the wall point; 0 for the domain walls and
// static colliders), imposed where the collider's signed distance crosses zero between the two
// face centres (theta of the spacing: coefficient c_k / theta, and (c_k / theta) u_solid on the
// right); neighbours in air are free (zero normal derivative, the traction-free surface
// approximation). Where a face has no neighbour because a domain wall is there (the
// tangential component next to a wall), the wall is no-slip (ghost value -u_f at half a spacing:
// 2 c_k on the diagonal, the wall's viscous stress mu u_f / (h/2)) when `no_slip_walls` or when
// that wall's slip is `no` (viscous_no_slip_wall), else free slip. The matrix is symmetric with
// diagonal >= 1: SPD for any dt, so the step is unconditionally stable.
// Built and solved only when mu > 0.

#include "grids/grid.h"
#include "grids/solid_geometry.h"
#include "solvers/linear_solver.h"

namespace tide {

struct ViscosityParams {
  double viscosity = 0.0;  // dynamic mu [Pa*s]
  double density = 1000.0;  // [kg/m^3]
  bool no_slip_walls = false;  // every wall no-slip, whatever its slip condition
  // Start the solve from the explicit velocity (the right-hand side) rather than 0.
  bool warm_start = true;
};

// Whether the viscosity stage imposes no-slip at domain wall `wall` (kWallLeft .. kWallTop) by
// itself because of the wall's own material: its slip is `no`, and the grid knows where the wall
// ghost goes (the MAC grid; missing_wall_neighbours in the source). The boundary stage then
// leaves that wall's tangential faces to the viscous stress (apply_friction with `viscous`,
// solvers/solid_boundary.h); on another grid it keeps holding them at rest. (`no_slip_walls`,
// from boundary.friction .inf, also puts the ghost on every wall, but there the boundary stage
// keeps its friction law: infinite friction stops the tangential motion of fluid pressing into
// a wall, the seed's Eq. (10).)
bool viscous_no_slip_wall(const Grid& grid, const SolidGeometry& solids, int wall);

struct ViscositySystem {
  SparseMatrix matrix;
  Eigen::VectorXd rhs;
  std::vector<FaceId> row_face;
};

ViscositySystem assemble_viscosity_system(const Grid& grid, const SolidGeometry& solids,
                                          const CellField& liquid_phi,
                                          const FaceField& face_velocity, double dt,
                                          const ViscosityParams& params);

// Where the system's unknowns live (faces), for solvers that use the grid. Views `system` and
// `solids`.
SystemLayout viscosity_layout(const Grid& grid, const SolidGeometry& solids,
                              const ViscositySystem& system);

SolveReport apply_viscosity(const Grid& grid, const SolidGeometry& solids,
                            const CellField& liquid_phi, double dt, const ViscosityParams& params,
                            LinearSolver& solver, FaceField& face_velocity);

}  // namespace tide
