#pragma once
// Sparse Cholesky A = L L^T with SuiteSparse CHOLMOD (Chen, Davis, Hager & Rajamanickam 2008,
// "Algorithm 887: CHOLMOD, supernodal sparse Cholesky factorization and update/downdate"):
// fill-reducing ordering and symbolic analysis (cholmod_analyze), numeric factorisation
// (cholmod_factorize, supernodal by default), then two triangular solves.
//
// Symbolic reuse: the analysis depends only on the sparsity pattern, so it is kept and reused
// while the pattern stays the same (compared entry for entry with the last analysed one); only
// the numeric factorisation runs again. A moving free surface changes the set of unknowns, and
// with it the pattern, almost every substep. `fixed_pattern` embeds the system in the pattern
// of every element of its layout (all cells, or all faces; the rows outside the system become
// identity rows), which never changes, at the price of factoring the whole domain; the README
// ("CHOLMOD pattern reuse") has the measurement.
//
// Singular systems: the assemblies pin one row per closed (all-Neumann) component, so every
// system they produce is positive definite. A matrix that is not (an unpinned closed component)
// is a SimulationError naming the failed column.
//
// Accuracy: after the solve, the residual ||b - A x|| / ||b|| is computed; while it is above the
// tolerance, iterative refinement x += A^-1 (b - A x) runs (at most max_iterations solves in all).
// SolveReport.iterations counts the solves.

#include <cstdint>
#include <memory>
#include <vector>

#include "solvers/linear_solver.h"

namespace tide {

struct CholmodParams {
  bool supernodal = true;      // false: CHOLMOD's simplicial (left-looking) factorisation
  bool fixed_pattern = false;  // factor over every element of the layout (see above)
};

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(const LinearSolverConfig& config, CholmodParams params = {});
  ~CholmodSolver() override;
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;
  std::string_view name() const override { return "cholmod"; }

  // Symbolic analyses done so far (for tests and the pattern-reuse measurement).
  int analyses() const { return analyses_; }

 protected:
  SolveReport solve_scaled(const SparseMatrix& a, const SystemLayout& layout,
                           const Eigen::VectorXd& b, Eigen::VectorXd& x,
                           double tolerance_scale) override;

 private:
  struct Cholmod;  // the cholmod_common and factor, kept out of this header
  // Factors `m` (symmetric; its CSR arrays read as CSC), analysing again only when its pattern
  // differs from the last one analysed.
  void factor(const SparseMatrix& m);
  // Embeds a into the fixed pattern of layout's elements (building that pattern on first use).
  const SparseMatrix& embed(const SparseMatrix& a, const SystemLayout& layout);
  void solve_factored(const Eigen::VectorXd& rhs, Eigen::VectorXd& out);

  LinearSolverConfig config_;
  CholmodParams params_;
  std::unique_ptr<Cholmod> cholmod_;
  std::vector<int> pattern_outer_, pattern_inner_;  // of the analysed matrix
  int analyses_ = 0;
  // fixed_pattern: the whole-layout matrix and which grid/location it was built for.
  SparseMatrix full_;
  const Grid* full_grid_ = nullptr;
  UnknownLocation full_location_ = UnknownLocation::kNone;
};

}  // namespace tide
