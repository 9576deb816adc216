#pragma once
// Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad 2003, Alg. 9.1) over a CSR
// matrix with any SPD preconditioner, deterministic at any thread count: the matrix product and
// the vector updates write disjoint entries, the dot products are parallel_sum's fixed-order
// reductions. Stops when the recurrence residual ||r||_2 <= target or after max_iterations.
//
// Used by mic0 and mgpcg.

#include <cmath>

#include "core/parallel.h"
#include "core/timer.h"
#include "solvers/linear_solver.h"
#include "solvers/padded_rows.h"

namespace tide::pcg {

// The vector loops and dot products work in fixed blocks of kBlock entries (the dot products'
// summation order) and, with oneTBB tasks, use every thread from kParallelFrom entries. Below
// that a pass takes ~10 us, and handing half of it to another thread costs more than it saves
// (measured: with these passes split from 4,096 entries, and MIC(0)'s sweep halves, the double
// dam break's ~6,000-unknown solves took 2.03 ms at 2 threads against 1.92 at 1). In a team
// (core/fork_join_team.h) every pass of two blocks or more is split; blocks of 1,024 share the
// seed scenes' 3,000-7,000 rows evenly between two threads.
inline constexpr std::size_t kBlock = 1024;
inline constexpr std::size_t kParallelFrom = 16384;

// In a team (core/fork_join_team.h) a split pass pays from two blocks.
inline std::size_t grain(std::size_t n) {
  return n < kParallelFrom && !cheap_fork_join() ? n : kBlock;
}

inline double dot(const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
  return parallel_sum(static_cast<std::size_t>(u.size()),
                      [&](std::size_t i) { return u[i] * v[i]; }, kBlock, kParallelFrom);
}

// Sum over fixed blocks of rows of what row_pass(begin, end) returns: one memory pass that
// updates vectors and returns its block's share of a dot product. The blocks and their order
// are fixed, so the sum does not depend on the thread count.
template <class RowPass>
double fused_pass(std::size_t n, RowPass&& row_pass) {
  return reduce_blocks_ordered(n, 0.0, row_pass, [](double u, double v) { return u + v; }, kBlock,
                               kParallelFrom);
}

// PCG over the matrix's rows read as padded rows of width W (W = 0: its CSR rows); see solve.
template <int W, class Precondition>
void solve_rows(const SparseMatrix& a, const PaddedRows& rows, const Eigen::VectorXd& b,
                double target, int max_iterations, Precondition&& precondition,
                Eigen::VectorXd& x, SolveReport& report) {
  const std::size_t n = static_cast<std::size_t>(a.rows());
  Eigen::VectorXd r(n), z(n), p(n), q(n);
  parallel_for(n, [&](std::size_t i) { r[i] = b[i] - row_times<W>(a, rows, i, x.data()); },
               grain(n));
  double r_norm = std::sqrt(dot(r, r));
  if (r_norm > target) {
    precondition(r, z);
    p = z;
    parallel_for(n, [&](std::size_t i) { q[i] = row_times<W>(a, rows, i, p.data()); },
                 grain(n));
    double rz = dot(r, z);
    double p_dot_q = dot(p, q);
    for (int it = 1; it <= max_iterations; ++it) {
      const double alpha = rz / p_dot_q;
      const double r_dot_r = fused_pass(n, [&](std::size_t begin, std::size_t end) {
        double sum = 0.0;
        for (std::size_t i = begin; i < end; ++i) {
          x[i] += alpha * p[i];
          r[i] -= alpha * q[i];
          sum += r[i] * r[i];
        }
        return sum;
      });
      report.iterations = it;
      r_norm = std::sqrt(r_dot_r);
      if (r_norm <= target) break;
      precondition(r, z);
      const double rz_new = dot(r, z);
      const double beta = rz_new / rz;
      p_dot_q = fused_pass(n, [&](std::size_t begin, std::size_t end) {
        double sum = 0.0;
        for (std::size_t i = begin; i < end; ++i) {
          q[i] = row_times<W>(a, rows, i, z.data()) + beta * q[i];
          p[i] = z[i] + beta * p[i];
          sum += p[i] * q[i];
        }
        return sum;
      });
      rz = rz_new;
    }
  }
  report.residual = r_norm / std::sqrt(dot(b, b));
  report.converged = r_norm <= target;
}

// Solves a x = b from the guess in x; precondition(r, z) writes z = M r. Fills iterations,
// residual (relative to ||b||, b != 0) and converged of `report`.
//
// The vector updates are fused into three passes per iteration besides the preconditioner:
// q = A p is carried as A z + beta q (A p_new = A z + beta A p_old), so the new direction, its
// product and p.q come out of one pass over the matrix, and r.r comes with the x, r update.
// The matrix is read as rows padded to one width (solvers/padded_rows.h: the same products bit
// for bit, without the mispredicted loop exits of its CSR rows).
template <class Precondition>
void solve(const SparseMatrix& a, const Eigen::VectorXd& b, double target, int max_iterations,
           Precondition&& precondition, Eigen::VectorXd& x, SolveReport& report) {
  const PaddedRows rows = pad_rows(a);
  with_row_width(rows, [&](auto width) {
    solve_rows<decltype(width)::value>(a, rows, b, target, max_iterations, precondition, x,
                                       report);
  });
}

// A whole preconditioned solve as a LinearSolver reports it: x = 0 for b = 0; otherwise
// setup() (timed as setup_ms, e.g. a factorisation or a multigrid hierarchy), then PCG to
// ||r|| <= tolerance * tolerance_scale * ||b|| (timed as solve_ms).
template <class Setup, class Precondition>
SolveReport solve_timed(const LinearSolverConfig& config, const SparseMatrix& a,
                        const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance_scale,
                        Setup&& setup, Precondition&& precondition) {
  SolveReport report;
  const double b_norm = std::sqrt(dot(b, b));
  if (b_norm == 0.0) {
    x.setZero();
    return report;
  }
  Stopwatch setup_clock;
  setup();
  report.setup_ms = setup_clock.elapsed_ms();
  Stopwatch solve_clock;
  solve(a, b, config.tolerance * tolerance_scale * b_norm, config.max_iterations, precondition, x,
        report);
  report.solve_ms = solve_clock.elapsed_ms();
  return report;
}

}  // namespace tide::pcg
