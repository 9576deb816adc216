#pragma once
// Conjugate gradients preconditioned with modified incomplete Cholesky, MIC(0) (Bridson,
// "Fluid Simulation for Computer Graphics", 2nd ed., Sec. 5.4; Gustafsson 1978).
//
// The factor L has the sparsity of the lower triangle of A (no fill). "Modified": the fill-in
// that IC(0) would drop is added back to the diagonal (a fraction `tuning` of it), so that L L^T
// has A's row sums, which is what makes the preconditioner effective on Poisson problems:
//   e_i = A_ii - sum_{j<i} (A_ij p_j)^2 - tuning * sum_{j<i} A_ij p_j^2 (sum_{k>j, k!=i} A_jk),
//   p_i = 1 / sqrt(e_i).
// Safety: where e_i < safety * A_ii (a nearly singular pivot), e_i = A_ii is used instead.
//
// Parallel and deterministic: the unknowns are cut into `blocks` contiguous row ranges (a fixed
// number, never the thread count) and the factor drops the couplings between ranges (block
// Jacobi over MIC(0) blocks), so the two triangular solves run one block per thread; the matrix
// product and the dot products run in parallel with a fixed reduction order. The result is the
// same bit for bit at any thread count.
//
// Written over the assembled CSR matrix, so it serves any grid (the quadtree too).
// Convergence test: ||b - A x||_2 <= tolerance * ||b||_2 (the recurrence residual).

#include <vector>

#include "solvers/linear_solver.h"

namespace tide {

struct Mic0Params {
  double tuning = 0.97;  // Bridson's tau: 0 gives IC(0), 1 full MIC
  double safety = 0.25;  // Bridson's sigma
  // Independent row ranges of the preconditioner (>= 1). Measured: 2 blocks raise the
  // iterations of the seed scenes from 34 to 59 per solve (the split cuts the slow vertical
  // mode), which costs more than the second thread gains, so the default is 1.
  int blocks = 1;
};

class Mic0PcgSolver final : public LinearSolver {
 public:
  explicit Mic0PcgSolver(const LinearSolverConfig& config, Mic0Params params = {});
  std::string_view name() const override { return "mic0"; }

 protected:
  SolveReport solve_scaled(const SparseMatrix& a, const SystemLayout& layout,
                           const Eigen::VectorXd& b, Eigen::VectorXd& x,
                           double tolerance_scale) override;

 private:
  void factor(const SparseMatrix& a);
  void apply_preconditioner(const SparseMatrix& a, const Eigen::VectorXd& r,
                            Eigen::VectorXd& z) const;

  LinearSolverConfig config_;
  Mic0Params params_;
  std::vector<int> block_start_;    // size blocks + 1
  Eigen::VectorXd inv_sqrt_pivot_;  // p_i
  std::vector<int> diagonal_pos_;   // index of A_ii in each CSR row
  // CSR ranges of row i inside i's block: [lower_begin, lower_end) the lower couplings other
  // than to row i-1, [upper_begin, upper_end) the upper ones other than to row i+1.
  std::vector<int> lower_begin_, lower_end_, upper_begin_, upper_end_;
  std::vector<double> scaled_value_;  // A_ij p_j p_i (j < i), A_ij p_i^2 (j > i), by CSR position
  std::vector<double> left_coefficient_;   // A_i,i-1 p_i-1 p_i, or 0
  std::vector<double> right_coefficient_;  // A_i,i+1 p_i^2, or 0
};

}  // namespace tide
