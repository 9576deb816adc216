#include "solvers/cholmod_solver.h"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/error.h"
#include "core/timer.h"
#include "solvers/csr_builder.h"

namespace tide {

struct CholmodSolver::Cholmod {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  Cholmod() {
    cholmod_start(&common);
    common.print = 0;  // failures are reported through SimulationError, not stdout
  }
  ~Cholmod() {
    if (factor != nullptr) cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
};

CholmodSolver::CholmodSolver(const LinearSolverConfig& config, CholmodParams params)
    : config_(config), params_(params), cholmod_(std::make_unique<Cholmod>()) {
  cholmod_->common.supernodal = params_.supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
}

CholmodSolver::~CholmodSolver() = default;

namespace {

constexpr double kMinRcond = 1e-12;

// A view of a symmetric row-major matrix as CHOLMOD's compressed-column form: for a symmetric
// matrix the CSR arrays are also its CSC arrays. stype 1: CHOLMOD reads the upper triangle of
// the columns, i.e. the lower triangle of our rows, and ignores the rest.
cholmod_sparse view_of(const SparseMatrix& m) {
  cholmod_sparse s{};
  s.nrow = s.ncol = static_cast<std::size_t>(m.rows());
  s.nzmax = static_cast<std::size_t>(m.nonZeros());
  s.p = const_cast<int*>(m.outerIndexPtr());
  s.i = const_cast<int*>(m.innerIndexPtr());
  s.x = const_cast<double*>(m.valuePtr());
  s.stype = 1;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

bool same_pattern(const SparseMatrix& m, const std::vector<int>& outer,
                  const std::vector<int>& inner) {
  const std::size_t n = static_cast<std::size_t>(m.rows());
  const std::size_t nnz = static_cast<std::size_t>(m.nonZeros());
  return outer.size() == n + 1 && inner.size() == nnz &&
         std::memcmp(outer.data(), m.outerIndexPtr(), (n + 1) * sizeof(int)) == 0 &&
         std::memcmp(inner.data(), m.innerIndexPtr(), nnz * sizeof(int)) == 0;
}

// Every element of the layout's kind with its grid neighbours (the couplings any assembly of
// that kind can produce), as a CSR pattern with zero values.
SparseMatrix full_layout_pattern(const SystemLayout& layout) {
  const Grid& grid = *layout.grid;
  const bool cells = layout.location == UnknownLocation::kCells;
  const Index n = cells ? grid.num_cells() : grid.num_faces();
  CsrBuilder csr(n);
  std::array<std::pair<Index, double>, CsrBuilder::kMaxRowEntries> entries;
  for (Index e = 0; e < n; ++e) {
    int count = 0;
    entries[count++] = {e, 0.0};
    if (cells) {
      for (const CellFace& cf : grid.cell_faces(e)) {
        const CellId nb = across(grid, cf.face, e);
        if (nb != kNoCell) entries[count++] = {nb, 0.0};
      }
    } else {
      for (FaceId nb : grid.face_neighbors(e)) entries[count++] = {nb, 0.0};
    }
    csr.add_row(entries, count);
  }
  return csr.finish();
}

}  // namespace

void CholmodSolver::factor(const SparseMatrix& m) {
  cholmod_sparse view = view_of(m);
  cholmod_common* c = &cholmod_->common;
  if (cholmod_->factor == nullptr || !same_pattern(m, pattern_outer_, pattern_inner_)) {
    if (cholmod_->factor != nullptr) cholmod_free_factor(&cholmod_->factor, c);
    cholmod_->factor = cholmod_analyze(&view, c);
    if (cholmod_->factor == nullptr)
      throw SimulationError("cholmod: symbolic analysis failed (status " +
                            std::to_string(c->status) + ")");
    pattern_outer_.assign(m.outerIndexPtr(), m.outerIndexPtr() + m.rows() + 1);
    pattern_inner_.assign(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
    ++analyses_;
  }
  // Numeric factorisation on the kept symbolic analysis.
  if (!cholmod_factorize(&view, cholmod_->factor, c) || c->status == CHOLMOD_NOT_POSDEF) {
    const std::size_t column = cholmod_->factor->minor;
    pattern_outer_.clear();  // the next call analyses afresh
    throw SimulationError(
        "cholmod: the matrix is not positive definite (factorisation stopped at column " +
        std::to_string(column) +
        "); a closed all-Neumann component needs one pinned row, as the assemblies do");
  }
  // A semi-definite matrix often factors without a negative pivot: round-off leaves a tiny
  // positive one instead. CHOLMOD's estimate (min L_ii / max L_ii)^2 exposes it; genuine pressure
  // systems stay far above the threshold (closed 1024^2 box, pinned: about 1e-7).
  const double rcond = cholmod_rcond(cholmod_->factor, c);
  if (!(rcond > kMinRcond)) {
    pattern_outer_.clear();
    char estimate[32];
    std::snprintf(estimate, sizeof(estimate), "%.3g", rcond);
    throw SimulationError(std::string("cholmod: the matrix is singular to working precision ") +
                          "(reciprocal condition estimate " + estimate +
                          "); a closed all-Neumann component needs one pinned row, as the "
                          "assemblies do");
  }
}

const SparseMatrix& CholmodSolver::embed(const SparseMatrix& a, const SystemLayout& layout) {
  if (full_grid_ != layout.grid || full_location_ != layout.location) {
    full_ = full_layout_pattern(layout);
    full_grid_ = layout.grid;
    full_location_ = layout.location;
  }
  const int* outer = full_.outerIndexPtr();
  const int* inner = full_.innerIndexPtr();
  double* value = full_.valuePtr();
  // Identity outside the system, zero couplings; then A's rows scattered in.
  for (Index e = 0; e < full_.rows(); ++e)
    for (int k = outer[e]; k < outer[e + 1]; ++k) value[k] = inner[k] == e ? 1.0 : 0.0;
  for (Index row = 0; row < a.rows(); ++row) {
    const Index e = layout.row_element[row];
    for (SparseMatrix::InnerIterator it(a, row); it; ++it) {
      const Index target = layout.row_element[it.col()];
      const int* begin = inner + outer[e];
      const int* end = inner + outer[e + 1];
      const int* pos = std::lower_bound(begin, end, target);
      if (pos == end || *pos != target)
        throw SimulationError("cholmod: fixed_pattern: the matrix couples elements " +
                              std::to_string(e) + " and " + std::to_string(target) +
                              ", which are not grid neighbours");
      value[pos - inner] = it.value();
    }
  }
  return full_;
}

void CholmodSolver::solve_factored(const Eigen::VectorXd& rhs, Eigen::VectorXd& out) {
  cholmod_dense b{};
  b.nrow = b.nzmax = b.d = static_cast<std::size_t>(rhs.size());
  b.ncol = 1;
  b.x = const_cast<double*>(rhs.data());
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  cholmod_common* c = &cholmod_->common;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, cholmod_->factor, &b, c);
  if (x == nullptr) throw SimulationError("cholmod: solve failed (status " + std::to_string(c->status) + ")");
  out = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x), rhs.size());
  cholmod_free_dense(&x, c);
}

SolveReport CholmodSolver::solve_scaled(const SparseMatrix& a, const SystemLayout& layout,
                                        const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                        double tolerance_scale) {
  SolveReport report;
  const double b_norm = b.norm();
  if (b_norm == 0.0) {
    x.setZero();
    return report;
  }
  // Without a grid layout there is no fixed pattern to embed in: the system's own is used.
  const bool embedded = params_.fixed_pattern && layout.grid != nullptr &&
                        layout.location != UnknownLocation::kNone;
  Stopwatch setup;
  factor(embedded ? embed(a, layout) : a);
  report.setup_ms = setup.elapsed_ms();

  Stopwatch solve;
  const Index n = static_cast<Index>(a.rows());
  auto solve_system = [&](const Eigen::VectorXd& rhs, Eigen::VectorXd& out) {
    if (!embedded) return solve_factored(rhs, out);
    Eigen::VectorXd full_rhs = Eigen::VectorXd::Zero(full_.rows()), full_out;
    for (Index row = 0; row < n; ++row) full_rhs[layout.row_element[row]] = rhs[row];
    solve_factored(full_rhs, full_out);
    out.resize(n);
    for (Index row = 0; row < n; ++row) out[row] = full_out[layout.row_element[row]];
  };
  const double target = config_.tolerance * tolerance_scale * b_norm;
  solve_system(b, x);
  report.iterations = 1;
  Eigen::VectorXd r = b - a * x;
  double r_norm = r.norm();
  // Iterative refinement, only when round-off left the residual above the tolerance.
  while (r_norm > target && report.iterations < config_.max_iterations) {
    Eigen::VectorXd dx;
    solve_system(r, dx);
    x += dx;
    ++report.iterations;
    r = b - a * x;
    const double previous = r_norm;
    r_norm = r.norm();
    if (!(r_norm < 0.5 * previous)) break;  // refinement stalled: more would not help
  }
  report.residual = r_norm / b_norm;
  report.converged = r_norm <= target;
  report.solve_ms = solve.elapsed_ms();
  return report;
}

}  // namespace tide
