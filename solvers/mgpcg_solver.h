#pragma once
// Multigrid-preconditioned conjugate gradients after McAdams, Sifakis & Teran 2010, "A parallel
// multigrid Poisson solver for fluids simulation on large grids" (SCA 2010), [MST10].
//
// CG on A x = b, preconditioned by one multigrid V-cycle with zero initial guess on the regular
// lattice the unknowns live on (the cells of a MAC grid, or each face component: x-faces and
// y-faces are two regular lattices of their own). Needs a SystemLayout with kCells or kFaces on a
// MacGrid; any other system is an InputError naming the solvers that take it (the quadtree has
// no lattice to coarsen; use mic0, cholmod, iccg or cg there).
//
// Finest level: A itself, read onto the lattice (a 5-point stencil: diagonal plus couplings to
// the four lattice neighbours; a coupling to anything else is an error). The ghost-fluid 1/theta
// of the free surface and the fractional solid weights are in it exactly.
// Coarser levels, 2x2 cells to one, re-discretised rather than Galerkin ([MST10] Sec. 4):
// - labels ([MST10] Sec. 4.1): a coarse cell is Dirichlet (air) if any child is, else interior
//   if any child is, else exterior (solid, Neumann). So the coarse free surface never reaches
//   further into the liquid than the fine one is shallow, and every coarse component keeps a
//   Dirichlet cell when its fine component had one (the pinned cell of a closed component is
//   Dirichlet for coarsening), which keeps every coarse operator definite.
// - coefficients: a coarse face's coefficient is the mean of the two fine faces it covers
//   (fractional open areas coarsen as area; in 2D w L / d is scale-free, so this is the
//   re-discretised operator), theta = 1 at coarse Dirichlet neighbours. For face systems
//   (viscosity: I + couplings, no air labels) the diagonal part that no coupling balances (the
//   identity and the solid Dirichlet terms) is summed over the children, which is the Galerkin
//   value of the identity under this scaling.
//   Why not Galerkin R A P: with bilinear transfers it widens the stencil to 5 x 5 on every
//   coarse level (25 points instead of 5, and no red-black ordering), and with piecewise-
//   constant transfers it doubles the Laplacian (the known factor 2 of aggregation). The
//   fractional weights need neither: they coarsen as areas.
// Transfers: prolongation P is cell-centred bilinear interpolation (weights 9/16, 3/16, 3/16,
// 1/16 from the four nearest coarse cells), restriction R = P^T exactly (the full-weighting
// stencil [1 3 3 1] / 4 per axis); values at coarse non-interior cells are 0.
// Smoothing: red-black Gauss-Seidel, `smoothing_sweeps` before (red then black) and after (black
// then red); boundary smoothing ([MST10] Sec. 4.3): `boundary_sweeps` extra lexicographic
// Gauss-Seidel sweeps over the cells within `boundary_width` cells of a non-interior cell,
// before the interior sweeps going down and after them (in reverse order) coming up. The post-
// smoother is the adjoint of the pre-smoother and R = P^T, so the V-cycle is a symmetric
// positive definite operator and CG stays valid ([MST10] Sec. 5). Coarsest level (both sides <=
// coarsest_size): a sparse Cholesky solve.
//
// Work in proportion to the liquid: the levels' arrays span the whole lattice, but every loop
// runs only over each lattice row's span from its first unknown to its last (and a few sites
// beyond, whose labels and coefficients those read); a coarse site's label and coefficients come
// straight from the finest cells it covers (the two rules above, applied once to the block),
// through summed-area tables of one pass over the finest lattice. A dam break's system at
// 1024^2 (73k unknowns on a million cells) sets up and solves 2.9x faster than on the whole
// lattice. Against the whole-lattice version it replaced, the output was the same bit for bit
// in every comparison made (thousands of random systems); a coarse face beyond the finer
// levels' spans takes its mean over the finest faces in one sum, which can differ from the
// level-by-level means in the last bit.
// Deterministic at any thread count: every parallel loop writes disjoint values (red-black
// colours, rows of the lattice), boundary smoothing runs in one fixed order, and the CG dot
// products are parallel_sum's fixed-order reductions.
// Convergence test: ||b - A x||_2 <= tolerance * ||b||_2 (the recurrence residual).

#include <memory>
#include <vector>

#include "solvers/linear_solver.h"

namespace tide {

struct MgpcgParams {
  int smoothing_sweeps = 2;  // red-black Gauss-Seidel sweeps per level, before and after
  int boundary_sweeps = 2;   // extra Gauss-Seidel sweeps over the boundary band, before and after
  int boundary_width = 2;    // cells: the band around every non-interior cell
  int coarsest_size = 8;     // coarsen until both lattice sides are at most this
};

class MgpcgSolver final : public LinearSolver {
 public:
  explicit MgpcgSolver(const LinearSolverConfig& config, MgpcgParams params = {});
  ~MgpcgSolver() override;
  std::string_view name() const override { return "mgpcg"; }
  // Only the MAC grid has the regular lattice the hierarchy coarsens.
  void require_grid(const Grid& grid) const override;

  // Levels of the last hierarchy built (per lattice, the largest), for tests.
  int levels() const;
  // z = M r, the preconditioner (one V-cycle) for the system (a, layout): for tests of its
  // symmetry and definiteness.
  void precondition(const SparseMatrix& a, const SystemLayout& layout, const Eigen::VectorXd& r,
                    Eigen::VectorXd& z);

 protected:
  SolveReport solve_scaled(const SparseMatrix& a, const SystemLayout& layout,
                           const Eigen::VectorXd& b, Eigen::VectorXd& x,
                           double tolerance_scale) override;

 private:
  struct Lattice;  // one regular lattice and its hierarchy (mgpcg_solver.cpp)
  void build(const SparseMatrix& a, const SystemLayout& layout);
  void apply_preconditioner(const Eigen::VectorXd& r, Eigen::VectorXd& z);

  LinearSolverConfig config_;
  MgpcgParams params_;
  std::vector<std::unique_ptr<Lattice>> lattices_;
  std::vector<int> row_lattice_;  // which lattice each row is on
  std::vector<Index> row_site_;   // its padded site index there
};

}  // namespace tide
