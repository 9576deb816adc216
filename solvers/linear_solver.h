#pragma once
// The linear-solver interface: a symmetric positive (semi-)definite system A x = b, assembled as
// an Eigen sparse matrix over the unknowns of one stage (pressure in fluid cells, or one
// velocity component on fluid faces), plus an optional SystemLayout saying where the unknowns
// live on the grid, for solvers that want the structure (geometric multigrid). Solvers that only
// need the matrix ignore the layout; the layout never changes the system to be solved.

#include <span>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "grids/grid.h"
#include "solvers/step_params.h"

namespace tide {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// Which kind of grid element each unknown (matrix row) lives on.
enum class UnknownLocation : std::uint8_t {
  kNone,   // no grid structure given: the matrix is all there is
  kCells,  // row r is cell row_element[r] (pressure, density correction)
  kFaces,  // row r is face row_element[r] (one velocity component per face: viscosity)
};

// Where a system's unknowns live. Grid-agnostic: flat ids of the Grid interface, so the same
// struct describes a quadtree system; a solver that can only use a particular grid type checks
// for it and says so. Views only: the caller keeps the arrays alive during solve().
//
// What the assemblies guarantee (solvers/pressure_projection.h, solvers/viscosity.h):
// - kCells: A is the fractional-weight Laplacian over the cells in row_element; an open face
//   (face_open_fraction > 0) to a cell that is not a row is a Dirichlet (air) neighbour, folded
//   into the diagonal with the ghost-fluid 1/theta; a closed face (0) is a solid (Neumann);
//   pinned_rows (one per closed, all-Neumann component) are identity rows with no couplings.
// - kFaces: A = I + (couplings to the same-axis neighbour faces); rows only couple faces of the
//   same axis.
struct SystemLayout {
  UnknownLocation location = UnknownLocation::kNone;
  const Grid* grid = nullptr;
  std::span<const Index> row_element{};    // cell or face id of each row
  const FaceField* face_open_fraction = nullptr;  // per face of grid, in [0, 1]; 0 = solid
  std::span<const Index> pinned_rows{};    // kCells: rows pinned to 0 (closed components)
};

struct SolveReport {
  bool converged = true;
  int iterations = 0;     // iterations of an iterative method; solves (1 + refinements) of a direct one
  double residual = 0.0;  // ||b - A x||_2 / ||b||_2 at the end (0 when b = 0)
  double setup_ms = 0.0;  // preconditioner / factorisation / hierarchy
  double solve_ms = 0.0;  // iterations or triangular solves
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Solves A x = b for symmetric positive definite A. `x` holds the initial guess on entry and
  // the solution on exit. Stops at the configured relative residual tolerance, times
  // tolerance_scale (<= 1 asks for more accuracy in one call), or at max_iterations.
  SolveReport solve(const SparseMatrix& a, const SystemLayout& layout, const Eigen::VectorXd& b,
                    Eigen::VectorXd& x, double tolerance_scale = 1.0) {
    return solve_scaled(a, layout, b, x, tolerance_scale);
  }
  // The same without grid structure (a solver that needs it fails with an InputError).
  SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                    double tolerance_scale = 1.0) {
    return solve_scaled(a, SystemLayout{}, b, x, tolerance_scale);
  }
  virtual std::string_view name() const = 0;
  // Throws InputError when this solver cannot solve the systems of a `grid` of this type (a
  // solver built on one grid type's structure); a run calls it for each solver it will use
  // before its first frame. Solvers that only need the matrix accept every grid.
  virtual void require_grid(const Grid& /*grid*/) const {}

 protected:
  virtual SolveReport solve_scaled(const SparseMatrix& a, const SystemLayout& layout,
                                   const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                   double tolerance_scale) = 0;
};

}  // namespace tide
