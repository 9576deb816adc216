// CHOLMOD's own promises beyond the contract suite (solvers/cholmod_solver.h): the symbolic
// analysis is reused exactly while the sparsity pattern is unchanged, `fixed_pattern` gives the
// same solution with one analysis for every pattern, and a singular matrix is a clear error.

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/cholmod_solver.h"
#include "solvers/pressure_projection.h"

namespace tide {
namespace {

const Box2 kUnit{Vec2(0.0, 0.0), Vec2(1.0, 1.0)};

// A pool whose level is `level` [m], plus a random right-hand side.
PressureSystem pool_system(const Grid& grid, const SolidGeometry& solids, double level,
                           std::uint32_t seed) {
  CellField phi(grid.num_cells());
  for (CellId c = 0; c < grid.num_cells(); ++c) phi[c] = grid.cell_center(c).y() - level;
  PressureSystem sys = assemble_fluid_laplacian(grid, solids, phi, 0.01);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  for (Index k = 0; k < sys.rhs.size(); ++k) sys.rhs[k] = v(rng);
  return sys;
}

TEST(CholmodSolver, ReusesTheSymbolicAnalysisWhileThePatternIsUnchanged) {
  const MacGrid grid(kUnit, 32, 32);
  const SolidGeometry solids = build_solid_geometry(grid, {Shape::circle(Vec2(0.5, 0.2), 0.1)});
  CholmodSolver solver(LinearSolverConfig{.name = "cholmod", .tolerance = 1e-10});
  // The same unknowns with other values (theta changes with the level inside a cell): reused.
  for (double level : {0.601, 0.605, 0.609}) {
    const PressureSystem sys = pool_system(grid, solids, level, 1);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.rhs.size());
    const SolveReport r = solver.solve(sys.matrix, pressure_layout(grid, solids, sys), sys.rhs, x);
    EXPECT_TRUE(r.converged);
    EXPECT_LE((sys.rhs - sys.matrix * x).norm(), 1e-10 * sys.rhs.norm());
  }
  EXPECT_EQ(solver.analyses(), 1);
  // The surface moves into the next row of cells: a new pattern, a new analysis.
  const PressureSystem moved = pool_system(grid, solids, 0.64, 1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(moved.rhs.size());
  EXPECT_TRUE(solver.solve(moved.matrix, pressure_layout(grid, solids, moved), moved.rhs, x).converged);
  EXPECT_EQ(solver.analyses(), 2);
}

TEST(CholmodSolver, FixedPatternAnalysesOnceAndGivesTheSameSolution) {
  const MacGrid grid(kUnit, 32, 32);
  const SolidGeometry solids = build_solid_geometry(grid, {Shape::circle(Vec2(0.5, 0.2), 0.1)});
  CholmodSolver fixed(LinearSolverConfig{.name = "cholmod", .tolerance = 1e-10},
                      CholmodParams{.fixed_pattern = true});
  CholmodSolver own(LinearSolverConfig{.name = "cholmod", .tolerance = 1e-10});
  for (double level : {0.3, 0.5, 0.7}) {
    const PressureSystem sys = pool_system(grid, solids, level, 2);
    const SystemLayout layout = pressure_layout(grid, solids, sys);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.rhs.size()), y = x;
    ASSERT_TRUE(fixed.solve(sys.matrix, layout, sys.rhs, x).converged);
    ASSERT_TRUE(own.solve(sys.matrix, layout, sys.rhs, y).converged);
    EXPECT_LE((x - y).norm(), 1e-9 * y.norm());
  }
  EXPECT_EQ(fixed.analyses(), 1);
  EXPECT_EQ(own.analyses(), 3);
}

TEST(CholmodSolver, AnUnpinnedSingularMatrixIsASimulationErrorNamingTheCause) {
  // The closed-box Laplacian without its pinned row: positive semi-definite only.
  const MacGrid grid(kUnit, 8, 8);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  const PressureSystem sys =
      assemble_fluid_laplacian(grid, solids, CellField::Constant(grid.num_cells(), -1.0), 0.01);
  ASSERT_EQ(sys.pinned_rows.size(), 1u);
  SparseMatrix a(64, 64);
  std::vector<Eigen::Triplet<double>> t;
  for (Index c = 0; c < 64; ++c) {
    const Index i = c % 8, j = c / 8;
    double diag = 0.0;
    for (auto [di, dj] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      if (i + di < 0 || i + di >= 8 || j + dj < 0 || j + dj >= 8) continue;
      t.emplace_back(c, c + di + 8 * dj, -1.0);
      diag += 1.0;
    }
    t.emplace_back(c, c, diag);
  }
  a.setFromTriplets(t.begin(), t.end());
  CholmodSolver solver(LinearSolverConfig{.name = "cholmod"});
  Eigen::VectorXd b = Eigen::VectorXd::Zero(64), x = b;
  b[0] = 1.0;
  b[63] = -1.0;
  try {
    solver.solve(a, b, x);
    ADD_FAILURE() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("needs one pinned row"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tide
