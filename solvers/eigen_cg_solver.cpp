#include "solvers/eigen_cg_solver.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include "core/timer.h"

namespace tide {

EigenCgSolver::EigenCgSolver(const LinearSolverConfig& config,
                             EigenCgPreconditioner preconditioner, double ic_initial_shift)
    : config_(config), preconditioner_(preconditioner), ic_initial_shift_(ic_initial_shift) {}

std::string_view EigenCgSolver::name() const {
  return preconditioner_ == EigenCgPreconditioner::kDiagonal ? "cg" : "iccg";
}

namespace {

template <class Cg>
SolveReport run_cg(Cg& cg, const LinearSolverConfig& config, double tolerance,
                   const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  SolveReport report;
  if (b.squaredNorm() == 0.0) {  // the exact answer; Eigen would divide by ||b|| = 0
    x.setZero();
    return report;
  }
  Stopwatch setup;
  cg.setTolerance(tolerance);
  cg.setMaxIterations(config.max_iterations);
  cg.compute(a);
  report.setup_ms = setup.elapsed_ms();
  Stopwatch solve;
  x = cg.solveWithGuess(b, x);
  report.solve_ms = solve.elapsed_ms();
  report.iterations = static_cast<int>(cg.iterations());
  report.residual = cg.error();
  report.converged = cg.info() == Eigen::Success && report.residual <= tolerance;
  return report;
}

}  // namespace

SolveReport EigenCgSolver::solve_scaled(const SparseMatrix& a, const SystemLayout& /*layout*/,
                                        const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                        double tolerance_scale) {
  const double tolerance = config_.tolerance * tolerance_scale;
  // Eigen's CG reads only one triangle when told the matrix is symmetric (Lower|Upper reads the
  // full row-major matrix, which is the fastest product for RowMajor storage).
  if (preconditioner_ == EigenCgPreconditioner::kDiagonal) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                             Eigen::DiagonalPreconditioner<double>>
        cg;
    return run_cg(cg, config_, tolerance, a, b, x);
  }
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>
      cg;
  cg.preconditioner().setInitialShift(ic_initial_shift_);
  return run_cg(cg, config_, tolerance, a, b, x);
}

}  // namespace tide
