#pragma once
// Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad 2003, Alg. 9.1) over a CSR
// matrix with any SPD preconditioner, deterministic at any thread count: the matrix product and
// the vector updates write disjoint entries, the dot products are parallel_sum's fixed-order
// reductions. Stops when the recurrence residual ||r||_2 <= target or after max_iterations.
//
// Used by mic0 and mgpcg.

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/parallel.h"
#include "core/thread_pair.h"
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

// A preconditioner that can also run as two halves at once, one per thread of a pair (mic0's
// twisted sweeps): available(n) says whether it can for n rows, split_row() where the first
// half's rows end, and run(side, r, z, sync) writes that side's share of z = M r, meeting the
// other side through sync where it reads the other's rows; every entry of z comes out as
// precondition(r, z) computes it. NoHalves: none.
struct NoHalves {
  bool available(std::size_t) const { return false; }
  std::size_t split_row() const { return 0; }
  void run(int, const Eigen::VectorXd&, Eigen::VectorXd&, ThreadPair::Side&) const {}
};

// The iterations of solve_rows on the two threads of a team (parallel.h, run_on_thread_pair),
// each over its own blocks of kBlock rows, from the iteration state given. A fork-join per
// pass hands out chunks and counts them done, several cache lines that on the 2-core VM cost
// ~520 ns each, five times an iteration; here the threads meet four times an iteration (after
// the preconditioner, and for r.r, r.z and p.q, where each publishes its blocks' partial sums
// and both add all of them in block order, so the sums are the one-thread sums bit for bit)
// plus twice inside the preconditioner, one cache line each way a meeting. Returns false,
// doing nothing, where no such pair is open.
template <class Halves, class UpdateXR, class UpdatePQ>
bool iterate_on_thread_pair(std::size_t n, double target, int max_iterations, const Halves& halves,
                            const Eigen::VectorXd& r, Eigen::VectorXd& z, UpdateXR&& update_x_r,
                            UpdatePQ&& update_p_q, double& rz, double& p_dot_q, double& r_norm,
                            int& iterations) {
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  if (!halves.available(n) || blocks < 2) return false;
  const std::size_t split = std::clamp<std::size_t>(
      (halves.split_row() + kBlock / 2) / kBlock, 1, blocks - 1);
  std::vector<double> rr_part(blocks), rz_part(blocks), pq_part(blocks);
  auto total = [&](const std::vector<double>& part) {  // as reduce_blocks_ordered adds them
    double sum = 0.0;
    for (double v : part) sum = sum + v;
    return sum;
  };
  ThreadPair pair;
  return run_on_thread_pair([&](int side) {
    ThreadPair::Side sync(pair, side);
    const std::size_t first = side == 0 ? 0 : split, last = side == 0 ? split : blocks;
    auto for_my_blocks = [&](std::vector<double>& part, auto&& block_value) {
      for (std::size_t k = first; k < last; ++k)
        part[k] = block_value(k * kBlock, std::min(n, (k + 1) * kBlock));
    };
    double my_rz = rz, my_pq = p_dot_q, my_norm = r_norm;
    int my_iterations = iterations;
    for (int it = 1; it <= max_iterations; ++it) {
      const double alpha = my_rz / my_pq;
      for_my_blocks(rr_part, [&](std::size_t begin, std::size_t end) {
        return update_x_r(alpha, begin, end);
      });
      sync.barrier();
      my_iterations = it;
      my_norm = std::sqrt(total(rr_part));
      if (my_norm <= target) break;
      halves.run(side, r, z, sync);
      sync.barrier();  // a block may hold rows of both halves
      for_my_blocks(rz_part, [&](std::size_t begin, std::size_t end) {
        return block_sum(begin, end, [&](std::size_t i) { return r[i] * z[i]; });
      });
      sync.barrier();
      const double rz_new = total(rz_part);
      const double beta = rz_new / my_rz;
      for_my_blocks(pq_part, [&](std::size_t begin, std::size_t end) {
        return update_p_q(beta, begin, end);
      });
      sync.barrier();
      my_pq = total(pq_part);
      my_rz = rz_new;
    }
    if (side == 0) {  // both sides hold the same values
      rz = my_rz, p_dot_q = my_pq, r_norm = my_norm, iterations = my_iterations;
    }
  });
}

// PCG over the matrix's rows read as padded rows of width W (W = 0: its CSR rows); see solve.
template <int W, class Precondition, class Halves>
void solve_rows(const SparseMatrix& a, const PaddedRows& rows, const Eigen::VectorXd& b,
                double target, int max_iterations, Precondition&& precondition,
                const Halves& halves, Eigen::VectorXd& x, SolveReport& report) {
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
    // An iteration's two passes over rows [begin, end), returning their shares of r.r and p.q.
    auto update_x_r = [&](double alpha, std::size_t begin, std::size_t end) {
      double sum = 0.0;
      for (std::size_t i = begin; i < end; ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        sum += r[i] * r[i];
      }
      return sum;
    };
    auto update_p_q = [&](double beta, std::size_t begin, std::size_t end) {
      double sum = 0.0;
      for (std::size_t i = begin; i < end; ++i) {
        q[i] = row_times<W>(a, rows, i, z.data()) + beta * q[i];
        p[i] = z[i] + beta * p[i];
        sum += p[i] * q[i];
      }
      return sum;
    };
    if (!iterate_on_thread_pair(n, target, max_iterations, halves, r, z, update_x_r, update_p_q,
                                rz, p_dot_q, r_norm, report.iterations)) {
      for (int it = 1; it <= max_iterations; ++it) {
        const double alpha = rz / p_dot_q;
        const double r_dot_r = fused_pass(n, [&](std::size_t begin, std::size_t end) {
          return update_x_r(alpha, begin, end);
        });
        report.iterations = it;
        r_norm = std::sqrt(r_dot_r);
        if (r_norm <= target) break;
        precondition(r, z);
        const double rz_new = dot(r, z);
        const double beta = rz_new / rz;
        p_dot_q = fused_pass(n, [&](std::size_t begin, std::size_t end) {
          return update_p_q(beta, begin, end);
        });
        rz = rz_new;
      }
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
// for bit, without the mispredicted loop exits of its CSR rows). With `halves` available and a
// team of two open, the iterations run on both threads as iterate_on_thread_pair says, with the
// same results bit for bit.
template <class Precondition, class Halves = NoHalves>
void solve(const SparseMatrix& a, const Eigen::VectorXd& b, double target, int max_iterations,
           Precondition&& precondition, Eigen::VectorXd& x, SolveReport& report,
           const Halves& halves = {}) {
  const PaddedRows rows = pad_rows(a);
  with_row_width(rows, [&](auto width) {
    solve_rows<decltype(width)::value>(a, rows, b, target, max_iterations, precondition, halves,
                                       x, report);
  });
}

// A whole preconditioned solve as a LinearSolver reports it: x = 0 for b = 0; otherwise
// setup() (timed as setup_ms, e.g. a factorisation or a multigrid hierarchy), then PCG to
// ||r|| <= tolerance * tolerance_scale * ||b|| (timed as solve_ms).
template <class Setup, class Precondition, class Halves = NoHalves>
SolveReport solve_timed(const LinearSolverConfig& config, const SparseMatrix& a,
                        const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance_scale,
                        Setup&& setup, Precondition&& precondition, const Halves& halves = {}) {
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
        report, halves);
  report.solve_ms = solve_clock.elapsed_ms();
  return report;
}

}  // namespace tide::pcg
