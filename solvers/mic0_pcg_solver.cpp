#include "solvers/mic0_pcg_solver.h"

#include <cmath>

#include "core/error.h"
#include "core/timer.h"

namespace tide {

Mic0PcgSolver::Mic0PcgSolver(const LinearSolverConfig& config, Mic0Params params)
    : config_(config), params_(params) {}

void Mic0PcgSolver::factor(const SparseMatrix& a) {
  const int n = static_cast<int>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  diagonal_pos_.assign(n, -1);
  Eigen::VectorXd upper_sum = Eigen::VectorXd::Zero(n);  // sum_{k>j} A_jk
  for (int i = 0; i < n; ++i)
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      if (inner[k] == i) diagonal_pos_[i] = k;
      if (inner[k] > i) upper_sum[i] += value[k];
    }
  inv_sqrt_pivot_.resize(n);
  for (int i = 0; i < n; ++i) {
    if (diagonal_pos_[i] < 0) throw SimulationError("mic0: matrix row without a diagonal");
    const double diag = value[diagonal_pos_[i]];
    double e = diag;
    for (int k = outer[i]; k < diagonal_pos_[i]; ++k) {  // lower part: j < i (sorted columns)
      const int j = inner[k];
      const double aij = value[k];
      const double pj = inv_sqrt_pivot_[j];
      e -= (aij * pj) * (aij * pj);
      e -= params_.tuning * aij * pj * pj * (upper_sum[j] - aij);
    }
    if (e < params_.safety * diag) e = diag;
    inv_sqrt_pivot_[i] = 1.0 / std::sqrt(e);
  }
}

void Mic0PcgSolver::apply_preconditioner(const SparseMatrix& a, const Eigen::VectorXd& r,
                                         Eigen::VectorXd& z) const {
  const int n = static_cast<int>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  const double* p = inv_sqrt_pivot_.data();
  // L q = r, L_ij = A_ij p_j (j < i), L_ii = 1 / p_i.
  for (int i = 0; i < n; ++i) {
    double t = r[i];
    for (int k = outer[i]; k < diagonal_pos_[i]; ++k) t -= value[k] * p[inner[k]] * z[inner[k]];
    z[i] = t * p[i];
  }
  // L^T z = q, in place.
  for (int i = n - 1; i >= 0; --i) {
    double t = 0.0;
    for (int k = diagonal_pos_[i] + 1; k < outer[i + 1]; ++k) t += value[k] * z[inner[k]];
    z[i] = (z[i] - p[i] * t) * p[i];
  }
}

namespace {

void multiply(const SparseMatrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  const int n = static_cast<int>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int k = outer[i]; k < outer[i + 1]; ++k) s += value[k] * x[inner[k]];
    y[i] = s;
  }
}

}  // namespace

SolveReport Mic0PcgSolver::solve_scaled(const SparseMatrix& a, const Eigen::VectorXd& b,
                                        Eigen::VectorXd& x, double tolerance_scale) {
  SolveReport report;
  const double b_norm = b.norm();
  if (b_norm == 0.0) {
    x.setZero();
    return report;
  }
  Stopwatch setup;
  factor(a);
  report.setup_ms = setup.elapsed_ms();
  Stopwatch solve;
  const int n = static_cast<int>(a.rows());
  Eigen::VectorXd r(n), z(n), s(n), q(n);
  multiply(a, x, q);
  r = b - q;
  const double target = config_.tolerance * tolerance_scale * b_norm;
  double r_norm = r.norm();
  if (r_norm > target) {
    apply_preconditioner(a, r, z);
    s = z;
    double rho = r.dot(z);
    for (int it = 1; it <= config_.max_iterations; ++it) {
      multiply(a, s, q);
      const double alpha = rho / s.dot(q);
      x += alpha * s;
      r -= alpha * q;
      report.iterations = it;
      r_norm = r.norm();
      if (r_norm <= target) break;
      apply_preconditioner(a, r, z);
      const double rho_new = r.dot(z);
      s = z + (rho_new / rho) * s;
      rho = rho_new;
    }
  }
  report.residual = r_norm / b_norm;
  report.converged = r_norm <= target;
  report.solve_ms = solve.elapsed_ms();
  return report;
}

}  // namespace tide
