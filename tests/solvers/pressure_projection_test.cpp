// The pressure projection ([BBB07] fractional weights, ghost-fluid free surface) and the linear
// solvers behind it (every name in linear_solver_names()).
//
// Known answers used here: exact symmetry and the documented stencil entries; the divergence
// bound stated in pressure_projection.h, max|div| <= tol * ||b||_2 * dt / (rho * min V); a
// linear pressure under a planar (tilted) free surface, which the ghost-fluid discretisation
// reproduces exactly; a particle-seeded hydrostatic pool; a direct sparse solve.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include "core/fork_join_team.h"
#include "core/parallel.h"
#include "core/particle_seeding.h"
#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/body_force.h"
#include "solvers/linear_solver_registry.h"
#include "solvers/liquid_level_set.h"
#include "solvers/pressure_projection.h"
#include "transfer/particle_bins.h"
#include "transfer/particles_to_faces.h"
#include "solvers/solver_test_util.h"

namespace tide {
namespace {

using testing::phi_of;
using testing::pool_and_drop;
using testing::random_face_field;

const Box2 kUnit{Vec2(0.0, 0.0), Vec2(1.0, 1.0)};
constexpr double kDt = 0.01;
constexpr double kRho = 1000.0;

std::unique_ptr<LinearSolver> solver(std::string_view name, double tolerance,
                                     int max_iterations = 5000) {
  return make_linear_solver(LinearSolverConfig{.name = std::string(name),
                                               .tolerance = tolerance,
                                               .max_iterations = max_iterations});
}




double min_cell_volume(const Grid& grid) {
  double v = 1e300;
  for (CellId c = 0; c < grid.num_cells(); ++c) v = std::min(v, grid.cell_volume(c));
  return v;
}

// The header's divergence bound for a solve at relative tolerance tol.
double divergence_bound(const Grid& grid, const PressureSystem& sys, double tol) {
  return tol * sys.rhs.norm() * kDt / (kRho * min_cell_volume(grid));
}

// ---------------------------------------------------------------------------------------------
// Assembly

TEST(AssemblePressureSystem, MatrixIsExactlySymmetricWithTheDocumentedEntries) {
  // Pool + drop + a circle collider in the pool (fractional face weights). Checked:
  // - A(i, j) == A(j, i) bitwise, A(i, i) > 0;
  // - every entry and the right-hand side against [BBB07] Eq. 9 recomputed cell by cell:
  //   off-diagonal -w L / d to each fluid neighbour; diagonal sum of w L / d over fluid
  //   neighbours plus w L / (d theta) over air neighbours, theta = max(phi_c / (phi_c - phi_n),
  //   0.01); rhs -(rho / dt) sum s w L u;
  // - by hand: a bulk cell has diagonal 4 and four -1 entries.
  const MacGrid grid(kUnit, 32, 32);
  const SolidGeometry solids = build_solid_geometry(grid, {Shape::circle(Vec2(0.7, 0.2), 0.1)});
  const CellField phi = phi_of(grid, pool_and_drop());
  const FaceField u = random_face_field(grid, 1);
  const ProjectionParams params{.density = kRho, .min_surface_fraction = 0.01};
  const PressureSystem sys = assemble_pressure_system(grid, solids, phi, u, kDt, params);
  const SparseMatrix& a = sys.matrix;
  const Index n = static_cast<Index>(sys.row_cell.size());
  ASSERT_GT(n, 400);
  ASSERT_EQ(a.rows(), n);
  ASSERT_EQ(a.cols(), n);
  EXPECT_TRUE(sys.pinned_rows.empty());  // every component touches air
  const FaceField& w = solids.face_fluid_fraction;

  // Unknowns: exactly the fluid cells with an open face.
  Index expected_rows = 0;
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    bool open = false;
    for (const CellFace& cf : grid.cell_faces(c)) open = open || w[cf.face] > 0.0;
    const bool unknown = phi[c] < 0.0 && open;
    expected_rows += unknown;
    if (unknown) {
      ASSERT_GE(sys.cell_row[c], 0);
      EXPECT_EQ(sys.row_cell[sys.cell_row[c]], c);
    } else {
      EXPECT_EQ(sys.cell_row[c], -1) << c;
    }
  }
  EXPECT_EQ(expected_rows, n);

  int fractional = 0, bulk = 0;
  for (Index row = 0; row < n; ++row) {
    const CellId c = sys.row_cell[row];
    Eigen::VectorXd want = Eigen::VectorXd::Zero(n);
    double flux = 0.0;
    for (const CellFace& cf : grid.cell_faces(c)) {
      const FaceId f = cf.face;
      if (w[f] <= 0.0) continue;
      if (w[f] < 1.0) ++fractional;
      flux += cf.sign * w[f] * grid.face_area(f) * u[f];
      const CellId nb = across(grid, f, c);
      ASSERT_NE(nb, kNoCell);
      const double k = w[f] * grid.face_area(f) / grid.face_cell_distance(f);
      if (sys.cell_row[nb] >= 0) {
        want[row] += k;
        want[sys.cell_row[nb]] -= k;
      } else {
        want[row] += k / std::max(phi[c] / (phi[c] - phi[nb]), 0.01);
      }
    }
    EXPECT_NEAR(sys.rhs[row], -kRho / kDt * flux, 1e-9 * (1.0 + std::abs(sys.rhs[row])));
    Eigen::VectorXd got = Eigen::VectorXd::Zero(n);
    for (SparseMatrix::InnerIterator it(a, row); it; ++it) {
      got[it.col()] = it.value();
      EXPECT_EQ(it.value(), a.coeff(it.col(), row)) << row << " " << it.col();
    }
    EXPECT_GT(got[row], 0.0) << row;
    EXPECT_LE((got - want).lpNorm<Eigen::Infinity>(), 1e-12 * want.lpNorm<Eigen::Infinity>()) << row;

    const Index i = c % grid.nx(), j = c / grid.nx();
    if (i == 10 && j == 5) {  // bulk: far from walls, collider and surface
      ++bulk;
      EXPECT_EQ(got[row], 4.0);
      EXPECT_EQ(got.sum(), 0.0);
      EXPECT_EQ(a.row(row).nonZeros(), 5);
    }
  }
  EXPECT_GT(fractional, 8);  // the collider really cuts faces
  EXPECT_EQ(bulk, 1);
}

// ---------------------------------------------------------------------------------------------
// Divergence after projection

// Divergence of one cell after projection [1/s].
double cell_divergence(const Grid& grid, const SolidGeometry& solids, const FaceField& u, CellId c) {
  double flux = 0.0;
  for (const CellFace& cf : grid.cell_faces(c))
    flux += cf.sign * solids.face_fluid_fraction[cf.face] * grid.face_area(cf.face) * u[cf.face];
  return flux / grid.cell_volume(c);
}

// The fluid's connected components (through open faces) and which touch air decide the pinned
// rows. Against a breadth-first search on random fluid sets with random closed faces (many
// small regions, some sealed off from the air, some not): the same components, numbered by
// their first rows, the same air flags, and each sealed component pinned at its first row.
TEST(AssemblePressureSystem, ComponentsAndPinnedRowsMatchABreadthFirstSearch) {
  const MacGrid grid(kUnit, 23, 17);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    SolidGeometry solids = build_solid_geometry(grid, {});
    std::bernoulli_distribution closed(0.1 + 0.03 * trial), fluid(0.85);
    for (FaceId f = 0; f < grid.num_faces(); ++f)
      if (closed(rng)) solids.face_fluid_fraction[f] = 0.0;
    CellField phi(grid.num_cells());
    for (CellId c = 0; c < grid.num_cells(); ++c) phi[c] = fluid(rng) ? -0.5 : 0.5;
    const PressureSystem sys =
        assemble_pressure_system(grid, solids, phi, FaceField::Zero(grid.num_faces()), kDt,
                                 ProjectionParams{.density = kRho});
    const Index n = static_cast<Index>(sys.row_cell.size());
    std::vector<Index> want(n, -1), want_pinned;
    std::vector<std::uint8_t> want_air;
    for (Index start = 0; start < n; ++start) {
      if (want[start] >= 0) continue;
      const Index id = static_cast<Index>(want_air.size());
      want_air.push_back(0);
      std::vector<Index> queue = {start};
      want[start] = id;
      for (std::size_t k = 0; k < queue.size(); ++k)
        for (const CellFace& cf : grid.cell_faces(sys.row_cell[queue[k]])) {
          if (solids.face_fluid_fraction[cf.face] <= 0.0 || cf.neighbor == kNoCell) continue;
          const Index nb = sys.cell_row[cf.neighbor];
          if (nb < 0) {
            want_air[id] = 1;
          } else if (want[nb] < 0) {
            want[nb] = id;
            queue.push_back(nb);
          }
        }
      if (!want_air[id]) want_pinned.push_back(start);
    }
    EXPECT_EQ(sys.row_component, want);
    EXPECT_EQ(sys.component_touches_air, want_air);
    EXPECT_EQ(sys.pinned_rows, want_pinned);
    if (trial == 19) {
      EXPECT_GT(want_pinned.size(), 3u);  // sealed regions were there to find
    }
  }
}

// In a team of two the matrix is built beside the component search, as if no component were
// closed, and built again when one is (pressure_projection.cpp). The system must be the one
// the plain order builds, bit for bit: random fluid sets with random closed faces, from none
// (every component touches air) to many sealed regions, the right-hand side from a random
// velocity field.
TEST(AssemblePressureSystem, ATeamOfTwoBuildsTheSameSystemBitForBit) {
  const MacGrid grid(kUnit, 41, 29);
  std::mt19937 rng(5);
  int sealed_trials = 0, open_trials = 0;
  for (int trial = 0; trial < 12; ++trial) {
    SCOPED_TRACE(trial);
    SolidGeometry solids = build_solid_geometry(grid, {});
    std::bernoulli_distribution closed(0.04 * trial), fluid(0.8);
    for (FaceId f = 0; f < grid.num_faces(); ++f)
      if (closed(rng)) solids.face_fluid_fraction[f] = 0.0;
    CellField phi(grid.num_cells());
    for (CellId c = 0; c < grid.num_cells(); ++c) phi[c] = fluid(rng) ? -0.3 : 0.4;
    const FaceField u = random_face_field(grid, 100 + trial);
    const ProjectionParams params{.density = kRho};
    PressureSystem plain;
    {
      ThreadLimit limit(1);
      EXPECT_FALSE(invoke_runs_side_by_side());
      plain = assemble_pressure_system(grid, solids, phi, u, kDt, params);
    }
    ThreadLimit limit(2);
    const TeamRegion team(2);
    ASSERT_TRUE(invoke_runs_side_by_side());
    const PressureSystem pair = assemble_pressure_system(grid, solids, phi, u, kDt, params);
    ++(plain.pinned_rows.empty() ? open_trials : sealed_trials);
    EXPECT_EQ(pair.row_cell, plain.row_cell);
    EXPECT_EQ(pair.row_component, plain.row_component);
    EXPECT_EQ(pair.component_touches_air, plain.component_touches_air);
    EXPECT_EQ(pair.pinned_rows, plain.pinned_rows);
    const SparseMatrix& a = pair.matrix;
    const SparseMatrix& b = plain.matrix;
    ASSERT_EQ(a.rows(), b.rows());
    ASSERT_EQ(a.nonZeros(), b.nonZeros());
    EXPECT_TRUE(std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.rows() + 1, b.outerIndexPtr()));
    EXPECT_TRUE(std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr()));
    EXPECT_EQ(std::memcmp(a.valuePtr(), b.valuePtr(), sizeof(double) * a.nonZeros()), 0);
    ASSERT_EQ(pair.rhs.size(), plain.rhs.size());
    EXPECT_EQ(std::memcmp(pair.rhs.data(), plain.rhs.data(), sizeof(double) * pair.rhs.size()), 0);
  }
  EXPECT_GE(open_trials, 1);  // both paths were taken
  EXPECT_GE(sealed_trials, 1);
}

TEST(ProjectPressure, ClosedBoxFullOfFluidConvergesToAFinitePressure) {
  // All-Neumann (singular) system: one pinned row with rhs 0, the other rows' rhs the raw
  // -(rho/dt) flux minus its (round-off) mean. Every solver converges to a finite pressure.
  // Every cell except the pinned one meets the bound tol ||b|| dt / (rho min V). The pinned
  // cell's equation was replaced by p = 0, so its divergence is whatever the others leave:
  // exactly (dt / (rho V)) |sum of the other rows' residuals| (checked to 1e-6 relative).
  const MacGrid grid(kUnit, 24, 24);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  const CellField phi = CellField::Constant(grid.num_cells(), -1.0);
  const ProjectionParams params{.density = kRho};
  const double tol = 1e-6;
  for (std::uint32_t seed : {2u, 4u}) {
    SCOPED_TRACE(seed);
    const FaceField u0 = random_face_field(grid, seed);
    const PressureSystem sys = assemble_pressure_system(grid, solids, phi, u0, kDt, params);
    ASSERT_EQ(sys.pinned_rows.size(), 1u);
    const Index pinned = sys.pinned_rows[0];
    EXPECT_EQ(sys.rhs[pinned], 0.0);
    // Closed box: the fluxes of all cells cancel (wall faces are closed), so the raw
    // right-hand side sums to zero up to round-off.
    Eigen::VectorXd raw(grid.num_cells());
    for (CellId c = 0; c < grid.num_cells(); ++c)
      raw[sys.cell_row[c]] = -kRho * cell_divergence(grid, solids, u0, c) * grid.cell_volume(c) / kDt;
    EXPECT_NEAR(raw.sum(), 0.0, 1e-12 * raw.norm());
    for (Index row = 0; row < raw.size(); ++row)
      if (row != pinned) {
        EXPECT_NEAR(sys.rhs[row], raw[row], 1e-12 * raw.norm()) << row;
      }
    const double bound = divergence_bound(grid, sys, tol);
    for (std::string_view name : linear_solver_names()) {
      SCOPED_TRACE(std::string(name));
      FaceField u = u0;
      CellField pressure = CellField::Zero(grid.num_cells());
      std::vector<std::uint8_t> valid;
      auto s = solver(name, tol);
      const ProjectionStats stats = project_pressure(grid, solids, phi, kDt, params, *s, u, pressure, valid);
      EXPECT_TRUE(stats.solve.converged);
      EXPECT_LE(stats.solve.residual, tol);
      EXPECT_EQ(stats.unknowns, grid.num_cells());
      EXPECT_TRUE(pressure.allFinite());
      EXPECT_TRUE(u.allFinite());
      EXPECT_EQ(pressure[sys.row_cell[pinned]], 0.0);
      Eigen::VectorXd x(raw.size());
      for (Index row = 0; row < x.size(); ++row) x[row] = pressure[sys.row_cell[row]];
      const Eigen::VectorXd residual = sys.rhs - sys.matrix * x;
      for (CellId c = 0; c < grid.num_cells(); ++c)
        if (sys.cell_row[c] != pinned) {
          EXPECT_LE(std::abs(cell_divergence(grid, solids, u, c)), bound) << c;
        }
      const double others = residual.sum() - residual[pinned];
      const double pinned_div = std::abs(cell_divergence(grid, solids, u, sys.row_cell[pinned]));
      EXPECT_NEAR(pinned_div, kDt / (kRho * grid.cell_volume(0)) * std::abs(others), 1e-6 * bound);
      // The divergence really dropped (the random field's was O(1 / h)).
      EXPECT_GT(max_fluid_divergence(grid, solids, phi, u0), 1e4 * bound);
    }
  }
}

// Regression (fixed by solving closed components to tol / sqrt(n)): pressure_projection.h promises
// max_c |div_c| <= tol ||b||_2 dt / (rho min V) after projection, also for an all-Neumann
// component (closed box). The pinned cell's divergence is (dt / (rho V)) |sum_{r != pinned} r_r|
// (see the test above), which Cauchy-Schwarz bounds only by sqrt(n - 1) ||r||, not by ||r||:
// with `cg` at tol 1e-6 on a 24 x 24 box (seed 4) the pinned cell reaches 2.55x the bound.
TEST(ProjectPressure, ClosedBoxFullOfFluidMeetsTheHeaderDivergenceBoundInEveryCell) {
  const MacGrid grid(kUnit, 24, 24);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  const CellField phi = CellField::Constant(grid.num_cells(), -1.0);
  const ProjectionParams params{.density = kRho};
  const double tol = 1e-6;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE(seed);
    const FaceField u0 = random_face_field(grid, seed);
    const PressureSystem sys = assemble_pressure_system(grid, solids, phi, u0, kDt, params);
    const double bound = divergence_bound(grid, sys, tol);
    for (std::string_view name : linear_solver_names()) {
      SCOPED_TRACE(std::string(name));
      FaceField u = u0;
      CellField pressure = CellField::Zero(grid.num_cells());
      std::vector<std::uint8_t> valid;
      auto s = solver(name, tol);
      const ProjectionStats stats = project_pressure(grid, solids, phi, kDt, params, *s, u, pressure, valid);
      ASSERT_TRUE(stats.solve.converged);
      EXPECT_LE(stats.divergence_max, bound)
          << "the pinned cell of an all-Neumann component exceeds the header's bound ("
          << stats.divergence_max / bound << "x)";
      EXPECT_LE(max_fluid_divergence(grid, solids, phi, u), bound);
    }
  }
}

TEST(ProjectPressure, FreeSurfacePoolMeetsTheDivergenceBoundForEverySolver) {
  // Pool + drop + a circle collider, random velocities (8 seeds), every registered solver at
  // tol 1e-6: max|div| <= tol ||b||_2 dt / (rho min V) (SPD: every component touches air). Also
  // the bookkeeping: valid faces are exactly the open faces next to an unknown; the others are
  // untouched; the pressure is 0 outside the unknowns.
  const MacGrid grid(kUnit, 32, 32);
  const SolidGeometry solids = build_solid_geometry(grid, {Shape::circle(Vec2(0.7, 0.2), 0.1)});
  const CellField phi = phi_of(grid, pool_and_drop());
  const ProjectionParams params{.density = kRho};
  const double tol = 1e-6;
  const auto names = linear_solver_names();
  ASSERT_GE(names.size(), 3u);
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    const FaceField u0 = random_face_field(grid, seed);
    const PressureSystem sys = assemble_pressure_system(grid, solids, phi, u0, kDt, params);
    ASSERT_TRUE(sys.pinned_rows.empty());
    const double bound = divergence_bound(grid, sys, tol);
    for (std::string_view name : names) {
      SCOPED_TRACE(std::string(name) + " seed " + std::to_string(seed));
      FaceField u = u0;
      CellField pressure = CellField::Zero(grid.num_cells());
      std::vector<std::uint8_t> valid;
      auto s = solver(name, tol);
      const ProjectionStats stats =
          project_pressure(grid, solids, phi, kDt, params, *s, u, pressure, valid);
      EXPECT_TRUE(stats.solve.converged);
      EXPECT_LE(stats.divergence_max, bound);
      EXPECT_LE(max_fluid_divergence(grid, solids, phi, u), bound);
      for (FaceId f = 0; f < grid.num_faces(); ++f) {
        bool next_to_fluid = false;
        for (CellId c : grid.face_cells(f))
          next_to_fluid = next_to_fluid || (c != kNoCell && sys.cell_row[c] >= 0);
        EXPECT_EQ(valid[f] == 1, next_to_fluid && solids.face_fluid_fraction[f] > 0.0) << f;
        if (!valid[f]) {
          EXPECT_EQ(u[f], u0[f]) << f;
        }
      }
      for (CellId c = 0; c < grid.num_cells(); ++c)
        if (sys.cell_row[c] < 0) {
          EXPECT_EQ(pressure[c], 0.0) << c;
        }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Known pressures

TEST(ProjectPressure, LinearPressureUnderATiltedPlanarSurfaceIsReproducedExactly) {
  // Manufactured solution: p(x) = P0 * n.(x0 - x) in the liquid {n.(x - x0) < 0}, phi the exact
  // signed distance to the plane, and u = (dt / rho) grad p on every face. The ghost-fluid
  // fraction theta is then the exact zero crossing of the linear p, every face's term of Eq. 9
  // balances on its own, so the discrete pressure is p at the cell centres (to the solver
  // tolerance) and the projected velocity is 0 on every valid face.
  const MacGrid grid(kUnit, 32, 32);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  const Vec2 normal = Vec2(0.3, 1.0).normalized();
  const Vec2 x0(0.5, 0.47);
  const double p0 = 9810.0;
  auto exact_p = [&](const Vec2& x) { return p0 * normal.dot(x0 - x); };
  CellField phi(grid.num_cells());
  for (CellId c = 0; c < grid.num_cells(); ++c) phi[c] = normal.dot(grid.cell_center(c) - x0);
  // theta must stay above the 0.01 clamp for the solution to be exact.
  double min_theta = 1.0;
  for (FaceId f = 0; f < grid.num_faces(); ++f) {
    const auto cells = grid.face_cells(f);
    if (cells[0] == kNoCell || cells[1] == kNoCell) continue;
    const double a = phi[cells[0]], b = phi[cells[1]];
    if ((a < 0.0) != (b < 0.0)) min_theta = std::min(min_theta, a < 0.0 ? a / (a - b) : b / (b - a));
  }
  ASSERT_GT(min_theta, 0.02);
  FaceField u(grid.num_faces());
  for (FaceId f = 0; f < grid.num_faces(); ++f)
    u[f] = -kDt / kRho * p0 * normal[axis_index(grid.face_axis(f))];
  const ProjectionParams params{.density = kRho};
  const FaceField u0 = u;
  CellField pressure = CellField::Zero(grid.num_cells());
  std::vector<std::uint8_t> valid;
  auto s = solver("mic0", 1e-12);
  const ProjectionStats stats = project_pressure(grid, solids, phi, kDt, params, *s, u, pressure, valid);
  ASSERT_TRUE(stats.solve.converged);
  int fluid = 0;
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    if (phi[c] >= 0.0) continue;
    ++fluid;
    EXPECT_NEAR(pressure[c], exact_p(grid.cell_center(c)), 1e-7 * p0) << c;
  }
  EXPECT_GT(fluid, 400);
  const double u_scale = kDt / kRho * p0;
  for (FaceId f = 0; f < grid.num_faces(); ++f)
    if (valid[f]) { EXPECT_NEAR(u[f], 0.0, 1e-7 * u_scale) << f; }
    else { EXPECT_EQ(u[f], u0[f]) << f; }
}

TEST(ProjectPressure, APistonPushesTheLiquidAboveItUpAtItsOwnSpeed) {
  // A solid floor across the box, its top off the grid lines (y = 0.2 + 0.3 h), rising at U
  // under liquid at rest up to y = 0.6. The exact answer after one projection: everything moves
  // up at U, with the linear pressure p = (rho U / dt) (0.6 - y) that accelerates it. The moving
  // solid's share (1 - w) U of the closed faces under the lowest unknowns (w = 0, y = 0.1875) is
  // all that drives it: the rows balance for that p only if the right-hand side holds it. The
  // faces the piston's top cuts (w = 0.3) are vertical, where its normal velocity is 0.
  const MacGrid grid(kUnit, 32, 32);
  const double h = 1.0 / 32.0, U = 0.7;
  Collider piston{Shape::box(Vec2(-1.0, -1.0), Vec2(2.0, 0.2 + 0.3 * h)), {}, {}};
  piston.motion.velocity = Vec2(0.0, U);
  const SolidGeometry solids = build_solid_geometry(grid, {piston}, WallMaterials{}, 0.0);
  ASSERT_TRUE(solids.has_moving_solids());
  CellField phi(grid.num_cells());
  for (CellId c = 0; c < grid.num_cells(); ++c) phi[c] = grid.cell_center(c).y() - 0.6;
  FaceField u = FaceField::Zero(grid.num_faces());
  CellField pressure = CellField::Zero(grid.num_cells());
  std::vector<std::uint8_t> valid;
  auto s = solver("mic0", 1e-12);
  const ProjectionStats stats = project_pressure(grid, solids, phi, kDt, ProjectionParams{.density = kRho},
                                                 *s, u, pressure, valid);
  ASSERT_TRUE(stats.solve.converged);
  int checked = 0;
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    const double y = grid.cell_center(c).y();
    if (phi[c] >= 0.0 || y < 0.2) continue;  // air, or in the piston with every face closed
    EXPECT_NEAR(pressure[c], kRho * U / kDt * (0.6 - y), 1e-7 * kRho * U / kDt) << "y = " << y;
    ++checked;
  }
  EXPECT_EQ(checked, 32 * 13) << "the cut row (centres inside the piston) and the 12 above";
  int moving = 0;
  for (FaceId f = 0; f < grid.num_faces(); ++f) {
    if (!valid[f]) continue;
    const bool vertical_flow = grid.face_axis(f) == Axis::kY;
    moving += vertical_flow;
    EXPECT_NEAR(u[f], vertical_flow ? U : 0.0, 1e-9) << "face at " << grid.face_center(f).transpose();
  }
  EXPECT_EQ(moving, 32 * 13) << "the y-faces above the closed row, up to the surface's";
  EXPECT_LT(stats.divergence_max, 1e-8);
}

TEST(ProjectPressure, HydrostaticPoolFromParticlesIsAtRestWithHydrostaticPressure) {
  // Fluid below y = 0.5 seeded on the regular lattice, zero velocity, one gravity step dt g on
  // every face next to a liquid cell, for both level-set reconstructions. After projection:
  // - the velocity next to the fluid is 0 (|u| < 1e-6);
  // - the pressure gradient is exactly hydrostatic: p(j) - p(j+1) = rho g h (1e-6 relative);
  // - p = rho g (y_s - y) with y_s the level set's zero crossing above the column, to 1e-6 of the
  //   bottom pressure: the top face of the top liquid cell gets gravity too (it holds no particle
  //   weight, the level set's radius puts that cell beyond the particles), so the ghost-fluid
  //   condition p = 0 holds at the crossing itself, not at a cell centre;
  // - p = rho g (0.5 - y) (the seeded surface) to one cell of head, rho g h: the level set's
  //   radius (1.2 h) puts its crossing 0.87 h above the top of the particles (averaged; the
  //   crossing itself is asserted within a cell of 0.5 above). While the face above the top
  //   liquid cell got no gravity, the pressure happened to match the seeded surface to 4%.
  const MacGrid grid(kUnit, 32, 32);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  Particles p;
  seed_particles(grid.domain(), grid.spacing(), {{Shape::box(Vec2(-1.0, -1.0), Vec2(2.0, 0.5))}}, {},
                 {.per_cell = 4, .pattern = SeedingPattern::kLattice}, p);
  ParticleBins bins;
  bin_particles(grid, p, bins);
  const double g = 9.81, h = grid.min_cell_size();
  for (SurfaceMethod method : {SurfaceMethod::kAveraged, SurfaceMethod::kNearest}) {
    SCOPED_TRACE(method == SurfaceMethod::kNearest ? "nearest" : "averaged");
    FaceField u, weight;
    particles_to_faces(grid, p, bins, u, weight);
    ASSERT_EQ(u.cwiseAbs().maxCoeff(), 0.0);
    CellField phi;
    liquid_level_set(grid, p, bins, solids, LiquidSurfaceParams{.method = method}, phi);
    add_body_force(grid, Vec2(0.0, -g), kDt, phi, u);
    CellField pressure = CellField::Zero(grid.num_cells());
    std::vector<std::uint8_t> valid;
    auto s = solver("mic0", 1e-10);
    const ProjectionStats stats = project_pressure(grid, solids, phi, kDt,
                                                   ProjectionParams{.density = kRho}, *s, u,
                                                   pressure, valid);
    ASSERT_TRUE(stats.solve.converged);
    int valid_faces = 0;
    for (FaceId f = 0; f < grid.num_faces(); ++f)
      if (valid[f]) {
        ++valid_faces;
        EXPECT_LT(std::abs(u[f]), 1e-6) << f;
      }
    EXPECT_GT(valid_faces, 1000);
    int fluid = 0;
    for (Index i = 0; i < grid.nx(); ++i) {
      Index top = -1;
      for (Index j = 0; j < grid.ny(); ++j)
        if (phi[grid.cell(i, j)] < 0.0) top = j;
      ASSERT_GE(top, 0);
      ASSERT_LT(top + 1, grid.ny());
      const double pc = phi[grid.cell(i, top)], pn = phi[grid.cell(i, top + 1)];
      const double surface = grid.cell_center(grid.cell(i, top)).y() + pc / (pc - pn) * h;
      EXPECT_NEAR(surface, 0.5, 1.0 * h);
      for (Index j = 0; j <= top; ++j) {
        const CellId c = grid.cell(i, j);
        ASSERT_LT(phi[c], 0.0);
        ++fluid;
        const double y = grid.cell_center(c).y();
        EXPECT_NEAR(pressure[c], kRho * g * (surface - y), 1e-6 * kRho * g * 0.5) << i << " " << j;
        EXPECT_NEAR(pressure[c], kRho * g * (0.5 - y), kRho * g * h) << i << " " << j;
        if (j < top) {
          EXPECT_NEAR(pressure[c] - pressure[grid.cell(i, j + 1)], kRho * g * h, 1e-6 * kRho * g * h)
              << i << " " << j;
        }
      }
    }
    EXPECT_GT(fluid, 500);
  }
}

// ---------------------------------------------------------------------------------------------
// Linear solvers

TEST(LinearSolvers, EverySolverSolvesARealPressureMatrixToItsToleranceAndAllAgree) {
  // The matrix of the pool + drop + collider system, a random right-hand side. For each solver:
  // converged, true relative residual <= tol (the convergence test uses the recurrence
  // residual; allow 1% for its drift), and |x - x*| <= tol ||b|| / lambda_min against a direct
  // LDL^T solve (the bound any x with that residual satisfies). Pairwise the solutions agree to
  // twice that.
  const MacGrid grid(kUnit, 32, 32);
  const SolidGeometry solids = build_solid_geometry(grid, {Shape::circle(Vec2(0.7, 0.2), 0.1)});
  const CellField phi = phi_of(grid, pool_and_drop());
  const PressureSystem sys = assemble_pressure_system(grid, solids, phi, random_face_field(grid, 4),
                                                      kDt, ProjectionParams{.density = kRho});
  const Index n = static_cast<Index>(sys.row_cell.size());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  Eigen::VectorXd b(n);
  for (Index k = 0; k < n; ++k) b[k] = v(rng);

  const Eigen::SparseMatrix<double> a_col = sys.matrix;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> direct(a_col);
  ASSERT_EQ(direct.info(), Eigen::Success);
  const Eigen::VectorXd exact = direct.solve(b);
  ASSERT_LE((b - sys.matrix * exact).norm(), 1e-12 * b.norm());
  const Eigen::MatrixXd dense = Eigen::MatrixXd(a_col);
  const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense).eigenvalues().minCoeff();
  ASSERT_GT(lambda_min, 0.0);

  const double tol = 1e-8;
  const double error_bound = 1.01 * tol * b.norm() / lambda_min;
  std::vector<Eigen::VectorXd> solutions;
  for (std::string_view name : linear_solver_names()) {
    SCOPED_TRACE(std::string(name));
    auto s = solver(name, tol);
    EXPECT_EQ(s->name(), name);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const SolveReport report = s->solve(sys.matrix, pressure_layout(grid, solids, sys), b, x);
    EXPECT_TRUE(report.converged);
    EXPECT_GT(report.iterations, 0);
    EXPECT_LE(report.residual, tol);
    const double true_residual = (b - sys.matrix * x).norm() / b.norm();
    EXPECT_LE(true_residual, 1.01 * tol);
    EXPECT_NEAR(report.residual, true_residual, 0.01 * tol);
    EXPECT_LE((x - exact).norm(), error_bound);
    for (const Eigen::VectorXd& other : solutions) EXPECT_LE((x - other).norm(), 2.0 * error_bound);
    solutions.push_back(x);
    // A zero right-hand side gives exactly zero, whatever the guess.
    Eigen::VectorXd z = Eigen::VectorXd::Ones(n);
    const SolveReport zr =
        s->solve(sys.matrix, pressure_layout(grid, solids, sys), Eigen::VectorXd::Zero(n), z);
    EXPECT_TRUE(zr.converged);
    EXPECT_EQ(z.cwiseAbs().maxCoeff(), 0.0);
  }
}

}  // namespace
}  // namespace tide
