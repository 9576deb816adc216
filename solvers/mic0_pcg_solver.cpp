#include "solvers/mic0_pcg_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/parallel.h"
#include "core/timer.h"
#include "solvers/pcg.h"

namespace tide {

Mic0PcgSolver::Mic0PcgSolver(const LinearSolverConfig& config, Mic0Params params)
    : config_(config), params_(params) {
  params_.blocks = std::max(1, params_.blocks);
}

void Mic0PcgSolver::factor(const SparseMatrix& a) {
  const int n = static_cast<int>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  const int blocks = std::min(params_.blocks, std::max(n, 1));
  block_start_.resize(blocks + 1);
  for (int b = 0; b <= blocks; ++b)
    block_start_[b] = static_cast<int>(static_cast<long long>(n) * b / blocks);
  diagonal_pos_.assign(n, -1);
  lower_begin_.resize(n);
  lower_end_.resize(n);
  upper_begin_.resize(n);
  upper_end_.resize(n);
  scaled_value_.assign(a.nonZeros(), 0.0);
  inv_sqrt_pivot_.resize(n);
  left_coefficient_.assign(n, 0.0);
  right_coefficient_.assign(n, 0.0);
  // Columns within each row are sorted, so the in-block lower part of row i is a contiguous
  // run ending at the diagonal and the in-block upper part one starting after it. The entry on
  // the previous (next) row, if any, is the last (first) of that run and is kept apart.
  parallel_for(static_cast<std::size_t>(blocks), [&](std::size_t bi) {
    const int begin = block_start_[bi], end = block_start_[bi + 1];
    std::vector<double> upper_sum(end - begin, 0.0);  // sum_{k>j, same block} A_jk
    for (int i = begin; i < end; ++i) {
      int lo = outer[i];
      while (lo < outer[i + 1] && inner[lo] < begin) ++lo;
      int hi = outer[i + 1];
      while (hi > outer[i] && inner[hi - 1] >= end) --hi;
      lower_begin_[i] = lo;
      upper_end_[i] = hi;
      for (int k = lo; k < hi; ++k) {
        if (inner[k] == i) diagonal_pos_[i] = k;
        if (inner[k] > i) upper_sum[i - begin] += value[k];
      }
      if (diagonal_pos_[i] < 0) throw SimulationError("mic0: matrix row without a diagonal");
      const int d = diagonal_pos_[i];
      lower_end_[i] = (d > lo && inner[d - 1] == i - 1) ? d - 1 : d;
      upper_begin_[i] = (d + 1 < hi && inner[d + 1] == i + 1) ? d + 2 : d + 1;
    }
    for (int i = begin; i < end; ++i) {
      const int d = diagonal_pos_[i];
      const double diag = value[d];
      double e = diag;
      for (int k = lower_begin_[i]; k < d; ++k) {
        const int j = inner[k];
        const double aij = value[k];
        const double pj = inv_sqrt_pivot_[j];
        e -= (aij * pj) * (aij * pj);
        e -= params_.tuning * aij * pj * pj * (upper_sum[j - begin] - aij);
      }
      if (e < params_.safety * diag) e = diag;
      const double pi = 1.0 / std::sqrt(e);
      inv_sqrt_pivot_[i] = pi;
      // Forward: z_i = p_i r_i - sum_{j<i} (A_ij p_j p_i) z_j. Backward (L^T): z_i = p_i q_i -
      // sum_{j>i} (A_ij p_i^2) z_j. Both coefficients are stored premultiplied.
      for (int k = lower_begin_[i]; k < d; ++k) scaled_value_[k] = value[k] * inv_sqrt_pivot_[inner[k]] * pi;
      for (int k = d + 1; k < upper_end_[i]; ++k) scaled_value_[k] = value[k] * pi * pi;
      if (lower_end_[i] != d) left_coefficient_[i] = scaled_value_[d - 1];
      if (upper_begin_[i] != d + 1) right_coefficient_[i] = scaled_value_[d + 1];
    }
  }, 1);
}

void Mic0PcgSolver::apply_preconditioner(const SparseMatrix& a, const Eigen::VectorXd& r,
                                         Eigen::VectorXd& z) const {
  const int* inner = a.innerIndexPtr();
  const double* c = scaled_value_.data();
  const double* p = inv_sqrt_pivot_.data();
  const int blocks = static_cast<int>(block_start_.size()) - 1;
  parallel_for(static_cast<std::size_t>(blocks), [&](std::size_t bi) {
    const int begin = block_start_[bi], end = block_start_[bi + 1];
    // L q = r, then L^T z = q in place. Both sweeps are latency-bound chains through the
    // neighbouring row; with the coefficients premultiplied and that row's value carried in a
    // register, the chain is one multiply-add per row. The other couplings (rows further away,
    // already final) are summed off the chain.
    double previous = 0.0;
    for (int i = begin; i < end; ++i) {
      double t = p[i] * r[i];
      for (int k = lower_begin_[i]; k < lower_end_[i]; ++k) t -= c[k] * z[inner[k]];
      previous = t - left_coefficient_[i] * previous;
      z[i] = previous;
    }
    double next = 0.0;
    for (int i = end - 1; i >= begin; --i) {
      double t = p[i] * z[i];
      for (int k = upper_begin_[i]; k < upper_end_[i]; ++k) t -= c[k] * z[inner[k]];
      next = t - right_coefficient_[i] * next;
      z[i] = next;
    }
  }, 1);
}

SolveReport Mic0PcgSolver::solve_scaled(const SparseMatrix& a, const SystemLayout& /*layout*/,
                                        const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                        double tolerance_scale) {
  return pcg::solve_timed(
      config_, a, b, x, tolerance_scale, [&] { factor(a); },
      [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) { apply_preconditioner(a, r, z); });
}

}  // namespace tide
