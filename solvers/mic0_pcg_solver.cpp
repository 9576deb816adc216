#include "solvers/mic0_pcg_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/parallel.h"
#include "core/timer.h"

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

namespace {

// Vectors below this length are cheaper in one thread than split into tasks (measured on the
// seed scenes, ~6,000 unknowns: TBB's per-call cost exceeds a whole serial pass).
constexpr std::size_t kParallelGrain = 16384;

void multiply(const SparseMatrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  parallel_for(static_cast<std::size_t>(a.rows()), [&](std::size_t i) {
    double s = 0.0;
    for (int k = outer[i]; k < outer[i + 1]; ++k) s += value[k] * x[inner[k]];
    y[i] = s;
  }, kParallelGrain);
}

// Sum over i in [0, n) of what row_pass(begin, end) returns for fixed blocks of rows: one
// memory pass that updates vectors and returns its block's share of a dot product. The blocks
// and their order are fixed, so the sum does not depend on the thread count.
template <class RowPass>
double fused_pass(std::size_t n, RowPass&& row_pass) {
  return reduce_blocks_ordered(n, 0.0, row_pass, [](double u, double v) { return u + v; },
                               kParallelGrain);
}

// Fixed-order sums (parallel_sum's blocks), so results do not depend on the thread count.
double dot(const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
  return parallel_sum(static_cast<std::size_t>(u.size()), [&](std::size_t i) { return u[i] * v[i]; });
}

}  // namespace

SolveReport Mic0PcgSolver::solve_scaled(const SparseMatrix& a, const SystemLayout& /*layout*/,
                                        const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                        double tolerance_scale) {
  SolveReport report;
  const double b_norm = std::sqrt(dot(b, b));
  if (b_norm == 0.0) {
    x.setZero();
    return report;
  }
  Stopwatch setup;
  factor(a);
  report.setup_ms = setup.elapsed_ms();
  Stopwatch solve;
  const std::size_t n = static_cast<std::size_t>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  Eigen::VectorXd r(n), z(n), s(n), q(n);
  multiply(a, x, q);
  parallel_for(n, [&](std::size_t i) { r[i] = b[i] - q[i]; }, kParallelGrain);
  const double target = config_.tolerance * tolerance_scale * b_norm;
  double r_norm = std::sqrt(dot(r, r));
  if (r_norm > target) {
    // Standard PCG (Bridson's Fig. 5.2), with the vector updates fused into three passes per
    // iteration. q = A s is updated as A z + beta q (A s_new = A z + beta A s_old), so the new
    // direction, its product and s.q come out of one pass over the matrix.
    apply_preconditioner(a, r, z);
    s = z;
    multiply(a, s, q);
    double rho = dot(r, z);
    double s_dot_q = dot(s, q);
    for (int it = 1; it <= config_.max_iterations; ++it) {
      const double alpha = rho / s_dot_q;
      const double r_dot_r = fused_pass(n, [&](std::size_t begin, std::size_t end) {
        double sum = 0.0;
        for (std::size_t i = begin; i < end; ++i) {
          x[i] += alpha * s[i];
          r[i] -= alpha * q[i];
          sum += r[i] * r[i];
        }
        return sum;
      });
      report.iterations = it;
      r_norm = std::sqrt(r_dot_r);
      if (r_norm <= target) break;
      apply_preconditioner(a, r, z);
      const double rho_new = dot(r, z);
      const double beta = rho_new / rho;
      s_dot_q = fused_pass(n, [&](std::size_t begin, std::size_t end) {
        double sum = 0.0;
        for (std::size_t i = begin; i < end; ++i) {
          double az = 0.0;
          for (int k = outer[i]; k < outer[i + 1]; ++k) az += value[k] * z[inner[k]];
          q[i] = az + beta * q[i];
          s[i] = z[i] + beta * s[i];
          sum += s[i] * q[i];
        }
        return sum;
      });
      rho = rho_new;
    }
  }
  report.residual = r_norm / b_norm;
  report.converged = r_norm <= target;
  report.solve_ms = solve.elapsed_ms();
  return report;
}

}  // namespace tide
