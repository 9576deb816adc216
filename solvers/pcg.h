#pragma once
// Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad 2003, Alg. 9.1) over a CSR
// matrix with any SPD preconditioner, deterministic at any thread count: the matrix product and
// the vector updates write disjoint entries, the dot products are parallel_sum's fixed-order
// reductions. Stops when the recurrence residual ||r||_2 <= target or after max_iterations.
//
// Used by mgpcg. mic0 keeps its own copy of this loop for now (its kernels are being optimised
// separately); it can move onto this one unchanged.

#include <cmath>

#include "core/parallel.h"
#include "solvers/linear_solver.h"

namespace tide::pcg {

inline constexpr std::size_t kGrain = 16384;  // entries per task of the vector loops

inline void multiply(const SparseMatrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  parallel_for(static_cast<std::size_t>(a.rows()), [&](std::size_t i) {
    double s = 0.0;
    for (int k = outer[i]; k < outer[i + 1]; ++k) s += value[k] * x[inner[k]];
    y[i] = s;
  }, kGrain);
}

inline double dot(const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
  return parallel_sum(static_cast<std::size_t>(u.size()), [&](std::size_t i) { return u[i] * v[i]; });
}

// Solves a x = b from the guess in x; precondition(r, z) writes z = M r. Fills iterations,
// residual (relative to ||b||, b != 0) and converged of `report`.
template <class Precondition>
void solve(const SparseMatrix& a, const Eigen::VectorXd& b, double target, int max_iterations,
           Precondition&& precondition, Eigen::VectorXd& x, SolveReport& report) {
  const std::size_t n = static_cast<std::size_t>(a.rows());
  Eigen::VectorXd r(n), z(n), p(n), q(n);
  multiply(a, x, q);
  parallel_for(n, [&](std::size_t i) { r[i] = b[i] - q[i]; }, kGrain);
  double r_norm = std::sqrt(dot(r, r));
  if (r_norm > target) {
    precondition(r, z);
    p = z;
    double rz = dot(r, z);
    for (int it = 1; it <= max_iterations; ++it) {
      multiply(a, p, q);
      const double alpha = rz / dot(p, q);
      parallel_for(n, [&](std::size_t i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
      }, kGrain);
      report.iterations = it;
      r_norm = std::sqrt(dot(r, r));
      if (r_norm <= target) break;
      precondition(r, z);
      const double rz_new = dot(r, z);
      const double beta = rz_new / rz;
      parallel_for(n, [&](std::size_t i) { p[i] = z[i] + beta * p[i]; }, kGrain);
      rz = rz_new;
    }
  }
  report.residual = r_norm / std::sqrt(dot(b, b));
  report.converged = r_norm <= target;
}

}  // namespace tide::pcg
