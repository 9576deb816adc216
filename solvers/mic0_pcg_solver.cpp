#include "solvers/mic0_pcg_solver.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/parallel.h"
#include "solvers/pcg.h"

namespace tide {
namespace {

// Below this many rows the sweeps' halves run on one thread when a fork-join is a oneTBB
// task hand-off: a sweep over the seed scenes' ~6,000 unknowns takes ~20 us, and the hand-offs
// cost more than the second core saves (measured on the double dam break with the halves, and
// the PCG passes from 4,096 entries, split: 2.03 ms per solve at 2 threads against 1.92 at 1).
// In a team (core/fork_join_team.h) a hand-off costs ~1-1.5 us (a few cache lines), and the
// halves split from kTeamParallelRows.
// At 1024^2 (the large dam break with mic0) the halves at once take the solve from 490 to
// 346 ms per substep at 2 threads, with the same 193 iterations.
constexpr std::size_t kParallelRows = 16384;
constexpr std::size_t kTeamParallelRows = 2048;

// Grain for a loop over `tasks` sweep tasks of a system with n rows: all on one thread for a
// small system, one task each for a large one.
std::size_t task_grain(std::size_t tasks, std::size_t n) {
  return n < (cheap_fork_join() ? kTeamParallelRows : kParallelRows) ? tasks : 1;
}

// Which rows of `block` come before row i in the elimination order, and which row each sweep
// visits just before i (its chain neighbour).
struct Order {
  int begin, middle, end;
  bool upper(int i) const { return i >= middle; }
  bool in_block(int j) const { return j >= begin && j < end; }
  bool earlier(int i, int j) const {
    return in_block(j) && j != i && (upper(i) ? (j < middle || j > i) : j < i);
  }
  bool later(int i, int j) const { return in_block(j) && j != i && !earlier(i, j); }
  // Forward sweep: the lower half upwards, the upper half downwards.
  int forward_chain(int i) const {
    return upper(i) ? (i + 1 < end ? i + 1 : -1) : (i - 1 >= begin ? i - 1 : -1);
  }
  // Backward sweep: the reverse.
  int backward_chain(int i) const {
    return upper(i) ? (i - 1 >= middle ? i - 1 : -1) : (i + 1 < middle ? i + 1 : -1);
  }
};

// One sweep z_i = scale_i v_i - sum_k c_k z_col(k) - chain_i z_previous over rows first, first
// + step, ... (last excluded); `previous` is the value of the row visited before `first`.
inline void sweep(int first, int last, int step, const double* scale, const double* v,
                  const int* start, const int* column, const double* coefficient,
                  const double* chain, double previous, double* z) {
  for (int i = first; i != last; i += step) {
    double t = scale[i] * v[i];
    for (int k = start[i]; k < start[i + 1]; ++k) t -= coefficient[k] * z[column[k]];
    previous = t - chain[i] * previous;
    z[i] = previous;
  }
}

}  // namespace

Mic0PcgSolver::Mic0PcgSolver(const LinearSolverConfig& config, Mic0Params params)
    : config_(config), params_(params) {
  params_.blocks = std::max(1, params_.blocks);
}

void Mic0PcgSolver::factor_row(const SparseMatrix& a, const Block& block, int i) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  const Order order{block.begin, block.middle, block.end};
  double e = diagonal_[i];
  for (int k = outer[i]; k < outer[i + 1]; ++k) {
    const int j = inner[k];
    if (!order.earlier(i, j)) continue;
    const double aij = value[k];
    const double pj = inv_sqrt_pivot_[j];
    e -= (aij * pj) * (aij * pj);
    e -= params_.tuning * aij * pj * pj * (later_sum_[j] - aij);
  }
  if (e < params_.safety * diagonal_[i]) e = diagonal_[i];
  const double pi = 1.0 / std::sqrt(e);
  inv_sqrt_pivot_[i] = pi;
  // Forward: z_i = p_i r_i - sum_{j earlier} (A_ij p_j p_i) z_j. Backward (L^T): z_i = p_i q_i -
  // sum_{j later} (A_ij p_i^2) z_j. Both coefficients are stored premultiplied.
  const int forward_chain = order.forward_chain(i), backward_chain = order.backward_chain(i);
  int e_pos = earlier_.start[i], l_pos = later_.start[i];
  earlier_.chain_coefficient[i] = 0.0;
  later_.chain_coefficient[i] = 0.0;
  for (int k = outer[i]; k < outer[i + 1]; ++k) {
    const int j = inner[k];
    if (order.earlier(i, j)) {
      const double c = value[k] * inv_sqrt_pivot_[j] * pi;
      if (j == forward_chain) earlier_.chain_coefficient[i] = c;
      else earlier_.coefficient[e_pos++] = c;
    } else if (order.later(i, j)) {
      const double c = value[k] * pi * pi;
      if (j == backward_chain) later_.chain_coefficient[i] = c;
      else later_.coefficient[l_pos++] = c;
    }
  }
}

void Mic0PcgSolver::factor(const SparseMatrix& a) {
  const int n = static_cast<int>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  const int count = std::min(params_.blocks, std::max(n, 1));
  blocks_.resize(count);
  block_of_row_.resize(n);
  for (int b = 0; b < count; ++b) {
    Block& block = blocks_[b];
    block.begin = static_cast<int>(static_cast<long long>(n) * b / count);
    block.end = static_cast<int>(static_cast<long long>(n) * (b + 1) / count);
    block.middle = params_.twisted ? (block.begin + block.end) / 2 : block.end;
    std::fill(block_of_row_.begin() + block.begin, block_of_row_.begin() + block.end, b);
  }
  diagonal_.assign(n, 0.0);
  later_sum_.assign(n, 0.0);
  inv_sqrt_pivot_.resize(n);
  for (Couplings* c : {&earlier_, &later_}) {
    c->start.assign(n + 1, 0);
    c->chain_coefficient.resize(n);
  }
  // Pass 1, any order: the diagonal, the sums of the later couplings, and how many couplings
  // each sweep reads besides the chain neighbour.
  parallel_for(static_cast<std::size_t>(n), [&](std::size_t row) {
    const int i = static_cast<int>(row);
    const Block& block = blocks_[block_of_row_[i]];
    const Order order{block.begin, block.middle, block.end};
    bool has_diagonal = false;
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const int j = inner[k];
      if (j == i) {
        diagonal_[i] = value[k];
        has_diagonal = true;
      } else if (order.earlier(i, j)) {
        if (j != order.forward_chain(i)) ++earlier_.start[i + 1];
      } else if (order.later(i, j)) {
        later_sum_[i] += value[k];
        if (j != order.backward_chain(i)) ++later_.start[i + 1];
      }
    }
    if (!has_diagonal) throw SimulationError("mic0: matrix row without a diagonal");
  }, 2048);
  for (Couplings* c : {&earlier_, &later_}) {
    for (int i = 0; i < n; ++i) c->start[i + 1] += c->start[i];
    c->column.resize(c->start[n]);
    c->coefficient.resize(c->start[n]);
  }
  // Pass 2, any order: the columns, in the CSR order that factor_row fills the coefficients in.
  parallel_for(static_cast<std::size_t>(n), [&](std::size_t row) {
    const int i = static_cast<int>(row);
    const Block& block = blocks_[block_of_row_[i]];
    const Order order{block.begin, block.middle, block.end};
    int e_pos = earlier_.start[i], l_pos = later_.start[i];
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const int j = inner[k];
      if (order.earlier(i, j) && j != order.forward_chain(i)) earlier_.column[e_pos++] = j;
      else if (order.later(i, j) && j != order.backward_chain(i)) later_.column[l_pos++] = j;
    }
  }, 2048);
  // Where each block's upper half stops coupling to its lower half.
  for (Block& block : blocks_) {
    block.interface_end = block.middle;
    for (int i = block.middle; i < block.end; ++i)
      for (int k = outer[i]; k < outer[i + 1]; ++k)
        if (inner[k] >= block.begin && inner[k] < block.middle) block.interface_end = i + 1;
  }
  // Pass 3, in elimination order: the two halves of every block at once, then the interfaces.
  const std::size_t rows = static_cast<std::size_t>(n);
  parallel_for(2 * blocks_.size(), [&](std::size_t task) {
    const Block& block = blocks_[task / 2];
    if (task % 2 == 0)
      for (int i = block.begin; i < block.middle; ++i) factor_row(a, block, i);
    else
      for (int i = block.end - 1; i >= block.interface_end; --i) factor_row(a, block, i);
  }, task_grain(2 * blocks_.size(), rows));
  parallel_for(blocks_.size(), [&](std::size_t b) {
    const Block& block = blocks_[b];
    for (int i = block.interface_end - 1; i >= block.middle; --i) factor_row(a, block, i);
  }, task_grain(blocks_.size(), rows));
}

void Mic0PcgSolver::forward_sweep(int first, int last, int step, double previous,
                                  const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
  sweep(first, last, step, inv_sqrt_pivot_.data(), r.data(), earlier_.start.data(),
        earlier_.column.data(), earlier_.coefficient.data(), earlier_.chain_coefficient.data(),
        previous, z.data());
}

// The backward sweep reads q (the forward result) from z and overwrites it in place.
void Mic0PcgSolver::backward_sweep(int first, int last, int step, double previous,
                                   Eigen::VectorXd& z) const {
  sweep(first, last, step, inv_sqrt_pivot_.data(), z.data(), later_.start.data(),
        later_.column.data(), later_.coefficient.data(), later_.chain_coefficient.data(), previous,
        z.data());
}

void Mic0PcgSolver::apply_preconditioner(const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
  const std::size_t rows = static_cast<std::size_t>(r.size());
  const std::size_t halves = task_grain(2 * blocks_.size(), rows);
  const std::size_t interfaces = task_grain(blocks_.size(), rows);
  // L q = r: both halves of each block at once, then the interface rows of the upper half.
  parallel_for(2 * blocks_.size(), [&](std::size_t task) {
    const Block& b = blocks_[task / 2];
    if (task % 2 == 0) forward_sweep(b.begin, b.middle, 1, 0.0, r, z);
    else forward_sweep(b.end - 1, b.interface_end - 1, -1, 0.0, r, z);
  }, halves);
  parallel_for(blocks_.size(), [&](std::size_t k) {
    const Block& b = blocks_[k];
    forward_sweep(b.interface_end - 1, b.middle - 1, -1,
                  b.interface_end < b.end ? z[b.interface_end] : 0.0, r, z);
  }, interfaces);
  // L^T z = q: the interface rows first, then both halves at once.
  parallel_for(blocks_.size(), [&](std::size_t k) {
    const Block& b = blocks_[k];
    backward_sweep(b.middle, b.interface_end, 1, 0.0, z);
  }, interfaces);
  parallel_for(2 * blocks_.size(), [&](std::size_t task) {
    const Block& b = blocks_[task / 2];
    if (task % 2 == 0)
      backward_sweep(b.middle - 1, b.begin - 1, -1, 0.0, z);
    else
      backward_sweep(b.interface_end, b.end, 1,
                     b.interface_end > b.middle ? z[b.interface_end - 1] : 0.0, z);
  }, halves);
}

bool Mic0PcgSolver::halves_available(std::size_t rows) const {
  return blocks_.size() == 1 && blocks_[0].middle < blocks_[0].end &&
         task_grain(2, rows) == 1;
}

void Mic0PcgSolver::apply_half(int side, const Eigen::VectorXd& r, Eigen::VectorXd& z,
                               ThreadPair::Side& sync) const {
  // apply_preconditioner's sweeps, split where they meet: the lower half's side writes its
  // forward sweep and waits for the interface's backward values; the upper half's side waits
  // for the lower half's forward values before the interface rows (which read them).
  const Block& b = blocks_[0];
  if (side == 0) {
    forward_sweep(b.begin, b.middle, 1, 0.0, r, z);
    sync.signal();
    sync.wait();
    backward_sweep(b.middle - 1, b.begin - 1, -1, 0.0, z);
  } else {
    forward_sweep(b.end - 1, b.interface_end - 1, -1, 0.0, r, z);
    sync.wait();
    forward_sweep(b.interface_end - 1, b.middle - 1, -1,
                  b.interface_end < b.end ? z[b.interface_end] : 0.0, r, z);
    backward_sweep(b.middle, b.interface_end, 1, 0.0, z);
    sync.signal();
    backward_sweep(b.interface_end, b.end, 1,
                   b.interface_end > b.middle ? z[b.interface_end - 1] : 0.0, z);
  }
}

SolveReport Mic0PcgSolver::solve_scaled(const SparseMatrix& a, const SystemLayout& /*layout*/,
                                        const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                        double tolerance_scale) {
  // The twisted order's halves, for a PCG on a pair of threads (solvers/pcg.h).
  struct Halves {
    const Mic0PcgSolver& solver;
    bool available(std::size_t rows) const { return solver.halves_available(rows); }
    std::size_t split_row() const { return static_cast<std::size_t>(solver.blocks_[0].middle); }
    void run(int side, const Eigen::VectorXd& r, Eigen::VectorXd& z, ThreadPair::Side& sync) const {
      solver.apply_half(side, r, z, sync);
    }
  };
  return pcg::solve_timed(
      config_, a, b, x, tolerance_scale, [&] { factor(a); },
      [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) { apply_preconditioner(r, z); },
      Halves{*this});
}

}  // namespace tide
