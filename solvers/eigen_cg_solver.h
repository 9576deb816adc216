#pragma once
// Conjugate gradients from Eigen: `cg` (Jacobi / diagonal preconditioner) and `iccg` (Eigen's
// IncompleteCholesky with diagonal shift, Lin & More 1999). Convergence test: relative residual
// ||b - A x||_2 <= tolerance * ||b||_2.

#include <string_view>

#include "solvers/linear_solver.h"

namespace tide {

enum class EigenCgPreconditioner { kDiagonal, kIncompleteCholesky };

class EigenCgSolver final : public LinearSolver {
 public:
  // ic_initial_shift: Eigen's IncompleteCholesky initial diagonal shift (Lin & More 1999), used
  // by iccg only.
  EigenCgSolver(const LinearSolverConfig& config, EigenCgPreconditioner preconditioner,
                double ic_initial_shift = 1e-3);
  std::string_view name() const override;

 protected:
  SolveReport solve_scaled(const SparseMatrix& a, const SystemLayout& layout,
                           const Eigen::VectorXd& b, Eigen::VectorXd& x,
                           double tolerance_scale) override;

 private:
  LinearSolverConfig config_;
  EigenCgPreconditioner preconditioner_;
  double ic_initial_shift_;
};

}  // namespace tide
