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
  upper_end_.resize(n);
  lower_value_.assign(a.nonZeros(), 0.0);
  inv_sqrt_pivot_.resize(n);
  // Columns within each row are sorted, so the in-block lower part of row i is a contiguous
  // run ending at the diagonal and the in-block upper part one starting after it.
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
    }
    for (int i = begin; i < end; ++i) {
      if (diagonal_pos_[i] < 0) throw SimulationError("mic0: matrix row without a diagonal");
      const double diag = value[diagonal_pos_[i]];
      double e = diag;
      for (int k = lower_begin_[i]; k < diagonal_pos_[i]; ++k) {
        const int j = inner[k];
        const double aij = value[k];
        const double pj = inv_sqrt_pivot_[j];
        e -= (aij * pj) * (aij * pj);
        e -= params_.tuning * aij * pj * pj * (upper_sum[j - begin] - aij);
      }
      if (e < params_.safety * diag) e = diag;
      inv_sqrt_pivot_[i] = 1.0 / std::sqrt(e);
      for (int k = lower_begin_[i]; k < diagonal_pos_[i]; ++k)
        lower_value_[k] = value[k] * inv_sqrt_pivot_[inner[k]];
    }
  }, 1);
}

void Mic0PcgSolver::apply_preconditioner(const SparseMatrix& a, const Eigen::VectorXd& r,
                                         Eigen::VectorXd& z) const {
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  const double* p = inv_sqrt_pivot_.data();
  const int blocks = static_cast<int>(block_start_.size()) - 1;
  parallel_for(static_cast<std::size_t>(blocks), [&](std::size_t bi) {
    const int begin = block_start_[bi], end = block_start_[bi + 1];
    // L q = r, L_ij = A_ij p_j (j < i), L_ii = 1 / p_i. Both sweeps are latency-bound chains
    // through the previous row; carrying that row's value in a register (instead of reloading
    // what was just stored) shortens the chain by the store-to-load forwarding delay.
    double previous = 0.0;
    for (int i = begin; i < end; ++i) {
      double t = r[i];
      for (int k = lower_begin_[i]; k < diagonal_pos_[i]; ++k) {
        const int j = inner[k];
        t -= lower_value_[k] * (j == i - 1 ? previous : z[j]);
      }
      previous = t * p[i];
      z[i] = previous;
    }
    // L^T z = q, in place.
    double next = 0.0;
    for (int i = end - 1; i >= begin; --i) {
      double t = 0.0;
      for (int k = diagonal_pos_[i] + 1; k < upper_end_[i]; ++k) {
        const int j = inner[k];
        t += value[k] * (j == i + 1 ? next : z[j]);
      }
      next = (z[i] - p[i] * t) * p[i];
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
  Eigen::VectorXd r(n), z(n), s(n), q(n);
  multiply(a, x, q);
  parallel_for(n, [&](std::size_t i) { r[i] = b[i] - q[i]; }, kParallelGrain);
  const double target = config_.tolerance * tolerance_scale * b_norm;
  double r_norm = std::sqrt(dot(r, r));
  if (r_norm > target) {
    apply_preconditioner(a, r, z);
    s = z;
    double rho = dot(r, z);
    for (int it = 1; it <= config_.max_iterations; ++it) {
      multiply(a, s, q);
      const double alpha = rho / dot(s, q);
      parallel_for(n, [&](std::size_t i) {
        x[i] += alpha * s[i];
        r[i] -= alpha * q[i];
      }, kParallelGrain);
      report.iterations = it;
      r_norm = std::sqrt(dot(r, r));
      if (r_norm <= target) break;
      apply_preconditioner(a, r, z);
      const double rho_new = dot(r, z);
      const double beta = rho_new / rho;
      parallel_for(n, [&](std::size_t i) { s[i] = z[i] + beta * s[i]; }, kParallelGrain);
      rho = rho_new;
    }
  }
  report.residual = r_norm / b_norm;
  report.converged = r_norm <= target;
  report.solve_ms = solve.elapsed_ms();
  return report;
}

}  // namespace tide
