#pragma once
// Linear systems captured from a running scene: the exact matrix, right-hand side and layout that
// the pressure and viscosity stages hand their solver in one substep. For the solver contract
// tests and `tide bench-solvers`.

#include <optional>
#include <vector>

#include "apps/simulation.h"
#include "solvers/linear_solver.h"

namespace tide {

struct CapturedSystem {
  UnknownLocation location = UnknownLocation::kNone;
  SparseMatrix matrix;
  Eigen::VectorXd rhs;
  std::vector<Index> row_element;
  std::vector<Index> pinned_rows;
  double tolerance_scale = 1.0;  // what the stage asked of the solver
  // The layout on `grid` / `solids` (those of the simulation it came from; keep them alive).
  SystemLayout layout(const Grid& grid, const SolidGeometry& solids) const;
};

struct CapturedStep {
  std::optional<CapturedSystem> pressure;
  std::optional<CapturedSystem> viscosity;  // only in a viscous scene
};

// Runs one substep of `sim`'s next frame (on a copy of its state: `sim` is unchanged) with solvers
// that record the systems they are given and solve them with the scene's configured solvers.
CapturedStep capture_next_substep(const Simulation& sim);

}  // namespace tide
