#pragma once
// The linear-solver interface: a symmetric positive (semi-)definite system A x = b, assembled as
// an Eigen sparse matrix over the unknowns of one stage (pressure in fluid cells, or one
// velocity component on fluid faces).

#include <string_view>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "solvers/step_params.h"

namespace tide {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct SolveReport {
  bool converged = true;
  int iterations = 0;
  double residual = 0.0;  // ||b - A x||_2 / ||b||_2 at the end (0 when b = 0)
  double setup_ms = 0.0;
  double solve_ms = 0.0;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Solves A x = b for symmetric positive definite A. `x` holds the initial guess on entry and
  // the solution on exit. Stops at the configured relative residual tolerance, times
  // tolerance_scale (<= 1 asks for more accuracy in one call), or at max_iterations.
  SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                    double tolerance_scale = 1.0) {
    return solve_scaled(a, b, x, tolerance_scale);
  }
  virtual std::string_view name() const = 0;

 protected:
  virtual SolveReport solve_scaled(const SparseMatrix& a, const Eigen::VectorXd& b,
                                   Eigen::VectorXd& x, double tolerance_scale) = 0;
};

}  // namespace tide
