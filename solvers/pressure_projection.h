#pragma once
// Pressure projection: the variational, fractional single-phase solve of Batty, Bertails &
// Bridson 2007 ([BBB07]) with a ghost-fluid free surface (Gibou et al. 2002; Enright et al. 2003).
//
// Unknowns: pressure in fluid cells (liquid_phi < 0) that have at least one open face. For each
// such cell c and open face f (fluid fraction w_f > 0, area L_f, cell-centre distance d_f,
// outward sign s_f), the finite-volume form of div(w grad p) = (rho/dt) div(w u) is
//   sum_f (w_f L_f / d_f) (p_c - p_n) / theta_f = -(rho/dt) sum_f s_f w_f L_f u_f    [BBB07 Eq. 9]
// with p_n = 0 and theta_f = phi_c / (phi_c - phi_n) (clamped below by min_surface_fraction)
// where the neighbour n is air, theta_f = 1 where it is fluid. With moving colliders the flux
// of a face is w_f u_f + (1 - w_f) u_solid,f (SolidGeometry::face_solid_velocity), the solid's
// share moving at the solid's normal velocity, so u.n = u_solid.n holds in the weak sense of
// [BBB07]; divergence below is measured with the same flux. The matrix is symmetric positive
// definite once a component of the fluid touches air; a component that touches no air (a closed
// box full of fluid: all-Neumann, singular) gets its right-hand side projected to zero mean and
// one pressure pinned to 0, which leaves the velocity update exact.
//
// After the solve, every open face next to a fluid cell gets u_f -= dt/rho (p_+ - p_-) / (theta d)
// and is marked valid; the others are left for extrapolation. Pressure is in Pa (per metre of
// depth).
//
// A pressure at the free surface (ProjectionParams::face_surface_pressure, e.g. surface tension's
// sigma kappa, solvers/surface_curvature.h) replaces the ghost value 0 by p_I on each fluid-air
// face, at the same theta in the matrix row and in the gradient: the row's air term
// (w L / (theta d)) (p_c - p_I) puts (w L / (theta d)) p_I on the right-hand side, and the face's
// update reads (p_I - p_c) / (theta d) (Kang, Fedkiw & Liu 2000, the jump [p] = sigma kappa).
//
// Divergence reported: the fractional-weighted divergence (sum_f s_f w_f L_f u_f) / V_c [1/s],
// the quantity the projection drives to zero. With the solver's relative residual tolerance tol,
// max_c |div_c| <= tol * ||b||_2 * dt / (rho * min_c V_c).

#include <cstdint>
#include <optional>
#include <vector>

#include "grids/active_region.h"
#include "grids/grid.h"
#include "grids/solid_geometry.h"
#include "solvers/linear_solver.h"

namespace tide {

struct ProjectionParams {
  double density = 1000.0;             // [kg/m^3]
  double min_surface_fraction = 0.01;  // lower clamp of theta
  // Start the solve from cell_pressure (the last substep's pressure) rather than 0.
  bool warm_start = true;
  // The liquid's pressure at the free surface [Pa] on each face between a fluid unknown and an
  // air cell (read only there); null = 0 (the plain free surface). Must outlive the call.
  const FaceField* face_surface_pressure = nullptr;
  // Where the liquid is (grids/active_region.h): it must hold every cell with liquid_phi < 0
  // and its neighbours; null = the whole grid. Must outlive the call.
  const ActiveRegion* region = nullptr;
  // Where cell_pressure may be nonzero on entry (the last solve's cells; nullopt: anywhere), and
  // this solve's cells on exit; null: cell_pressure is cleared whole. Must outlive the call.
  std::optional<std::vector<CellId>>* pressure_cells = nullptr;
};

struct PressureSystem {
  SparseMatrix matrix;                 // dimensionless in 2D (w L / d)
  Eigen::VectorXd rhs;                 // [Pa]: -(rho/dt) * weighted flux
  std::vector<CellId> row_cell;        // cell of each unknown
  std::vector<Index> cell_row;         // unknown of each cell, or -1
  std::vector<Index> pinned_rows;      // one per all-Neumann component
  std::vector<Index> row_component;    // connected component of each unknown
  std::vector<std::uint8_t> component_touches_air;
};

struct ProjectionStats {
  SolveReport solve;
  Index unknowns = 0;
  double divergence_max = 0.0;  // after projection, over fluid cells [1/s]
};

// Builds the system above (exposed for tests and solver benchmarks).
PressureSystem assemble_pressure_system(const Grid& grid, const SolidGeometry& solids,
                                        const CellField& liquid_phi, const FaceField& face_velocity,
                                        double dt, const ProjectionParams& params);

// The matrix, unknowns and closed components of the system above, with rhs = 0. The same
// operator serves any cell potential with a Dirichlet free surface and Neumann solids.
PressureSystem assemble_fluid_laplacian(const Grid& grid, const SolidGeometry& solids,
                                        const CellField& liquid_phi, double min_surface_fraction,
                                        const ActiveRegion* region = nullptr);

// Where the system's unknowns live (cells), for solvers that use the grid (SystemLayout). The
// result views `system` and `solids`: keep both alive while it is used.
SystemLayout pressure_layout(const Grid& grid, const SolidGeometry& solids,
                             const PressureSystem& system);

// Projects the right-hand side of every closed (all-Neumann) component to zero mean and zeroes
// it at the pinned rows, so the singular system is consistent.
void make_rhs_consistent(PressureSystem& system);

// field_f -= scale * (q_+ - q_-) / (theta_f d_f) on every open face next to a fluid unknown
// (q = 0 at the free surface, theta_f of the way to the air cell); marks those faces in
// face_valid (resized to num_faces, others 0; with a region, which must hold the system's
// cells, only its faces are cleared: the rest must be 0 already). q is indexed by unknown
// (row). surface_q (optional): the value of q at the free surface on fluid-air faces instead
// of 0.
void subtract_cell_gradient(const Grid& grid, const SolidGeometry& solids,
                            const CellField& liquid_phi, const PressureSystem& system,
                            double min_surface_fraction, const Eigen::VectorXd& q, double scale,
                            FaceField& field, std::vector<std::uint8_t>& face_valid,
                            const FaceField* surface_q = nullptr,
                            const ActiveRegion* region = nullptr);

// Max over fluid cells of the fractional-weighted divergence [1/s].
double max_fluid_divergence(const Grid& grid, const SolidGeometry& solids,
                            const CellField& liquid_phi, const FaceField& face_velocity);

// Projects face_velocity (in/out). cell_pressure: warm start on entry (values in cells that were
// fluid; ignored unless params.warm_start), the new pressure on exit (0 outside the fluid). face_valid (out): 1 where the velocity
// is known after projection.
ProjectionStats project_pressure(const Grid& grid, const SolidGeometry& solids,
                                 const CellField& liquid_phi, double dt,
                                 const ProjectionParams& params, LinearSolver& solver,
                                 FaceField& face_velocity, CellField& cell_pressure,
                                 std::vector<std::uint8_t>& face_valid);

}  // namespace tide
