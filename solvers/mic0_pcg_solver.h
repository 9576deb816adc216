#pragma once
// Conjugate gradients preconditioned with modified incomplete Cholesky, MIC(0) (Bridson,
// "Fluid Simulation for Computer Graphics", 2nd ed., Sec. 5.4; Gustafsson 1978).
//
// The factor L has the sparsity of A's couplings to earlier rows (no fill). "Modified": the
// fill-in that IC(0) would drop is added back to the diagonal (a fraction `tuning` of it), so
// that L L^T has A's row sums, which is what makes the preconditioner effective on Poisson
// problems. With "earlier" and "later" taken in the elimination order:
//   e_i = A_ii - sum_{j earlier} (A_ij p_j)^2 + tuning * A_ij p_j^2 (sum_{k later than j, k!=i} A_jk),
//   p_i = 1 / sqrt(e_i).
// Safety: where e_i < safety * A_ii (a nearly singular pivot), e_i = A_ii is used instead.
//
// Elimination order. Natural: the rows in increasing index. Twisted (the default; the "twisted"
// or two-way factorisation of van der Vorst 1987, Meurant 1999 Sec. 8.5): each block's rows are
// cut at the middle, the lower half is eliminated in increasing index, the upper half in
// decreasing index, and the two halves meet at the rows of the upper half that couple to the
// lower half (about one grid row). The forward sweep then runs both halves at once and only
// the interface after them; the backward sweep the interface first and the halves at once.
// Unlike cutting the rows into independent blocks, no coupling is dropped, so the iteration
// count stays that of the natural order (measured below), and two cores share the sweeps. In a
// team of two threads the whole iteration runs that way: each thread sweeps its half and does
// the vector passes over about its half of the rows, the two meeting only where one reads the
// other's values (solvers/pcg.h, iterate_on_thread_pair).
//
// `blocks` cuts the rows further into independent ranges whose couplings the factor drops
// (block Jacobi); measured: 2 natural-order blocks raise the seed scenes' iterations from 34 to
// 59 per solve, so the default is 1.
//
// Deterministic: the order of the arithmetic is fixed by the rows and the parameters, never by
// the thread count, so the result is the same bit for bit at any number of threads.
//
// Written over the assembled CSR matrix, so it serves any grid (the quadtree too).
// Convergence test: ||b - A x||_2 <= tolerance * ||b||_2 (the recurrence residual).

#include <vector>

#include "core/thread_pair.h"
#include "solvers/linear_solver.h"

namespace tide {

struct Mic0Params {
  double tuning = 0.97;  // Bridson's tau: 0 gives IC(0), 1 full MIC
  double safety = 0.25;  // Bridson's sigma
  int blocks = 1;        // independent row ranges (>= 1), see above
  bool twisted = true;   // two-way elimination order within each block, see above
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
  // One block of rows [begin, end): the lower half [begin, middle) is eliminated upwards, the
  // upper half [middle, end) downwards; rows [middle, interface_end) of the upper half couple
  // to the lower half (middle == end in the natural order).
  struct Block {
    int begin, middle, interface_end, end;
  };
  // The couplings of each row that one sweep reads, besides the chain neighbour (the row the
  // sweep visits just before it), whose coefficient is kept apart so the sweep's latency chain
  // is one multiply-add per row.
  struct Couplings {
    std::vector<int> start;  // rows + 1
    std::vector<int> column;
    std::vector<double> coefficient;
    std::vector<double> chain_coefficient;  // 0 where the chain neighbour is not coupled
  };

  void factor(const SparseMatrix& a);
  void factor_row(const SparseMatrix& a, const Block& block, int i);
  void apply_preconditioner(const Eigen::VectorXd& r, Eigen::VectorXd& z) const;
  void forward_sweep(int first, int last, int step, double previous, const Eigen::VectorXd& r,
                     Eigen::VectorXd& z) const;
  void backward_sweep(int first, int last, int step, double previous, Eigen::VectorXd& z) const;
  // The preconditioner as two halves on a pair of threads (solvers/pcg.h): whether it splits
  // for this many rows (one twisted block, large enough), and one side's share.
  bool halves_available(std::size_t rows) const;
  void apply_half(int side, const Eigen::VectorXd& r, Eigen::VectorXd& z,
                  ThreadPair::Side& sync) const;

  LinearSolverConfig config_;
  Mic0Params params_;
  std::vector<Block> blocks_;
  std::vector<int> block_of_row_;
  Eigen::VectorXd inv_sqrt_pivot_;  // p_i
  std::vector<double> diagonal_;    // A_ii
  std::vector<double> later_sum_;   // sum_{k later than i, same block} A_ik
  // Forward sweep (L q = r): the earlier rows, coefficient A_ij p_j p_i.
  // Backward sweep (L^T z = q): the later rows, coefficient A_ij p_i^2.
  Couplings earlier_, later_;
};

}  // namespace tide
