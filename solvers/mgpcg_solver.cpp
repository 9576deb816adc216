#include "solvers/mgpcg_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>

#include <Eigen/SparseCholesky>

#include "core/error.h"
#include "core/parallel.h"
#include "core/timer.h"
#include "grids/mac_grid.h"
#include "solvers/pcg.h"

namespace tide {
namespace {

// Coarsening labels of [MST10] Sec. 4.1.
enum Label : std::uint8_t { kExterior = 0, kInterior = 1, kDirichlet = 2 };

// Cells per task of the lattice loops (whole rows of the lattice per task).
constexpr std::size_t kCellsPerTask = 16384;
constexpr std::size_t kZeroChunk = 65536;  // entries zeroed per task

// One level of one lattice. Arrays are padded: one halo cell before and two after each axis
// (site (i, j) at (i + 1) + (j + 1) * stride), so stencils, restriction and prolongation never
// test bounds; halo sites are inactive with zero coefficients.
struct Level {
  Index nx = 0, ny = 0, stride = 0;
  // Operator: (A x)_k = diag_k x_k - east_k x_{k+1} - east_{k-1} x_{k-1} - north_k x_{k+s} -
  // north_{k-s} x_{k-s}; east/north are the couplings' magnitudes (0 to non-unknowns).
  std::vector<double> diag, inv_diag, east, north;
  std::vector<std::uint8_t> active;  // an unknown of this level
  // Coarsening inputs: labels, face coefficients towards +x / +y, unbalanced diagonal part.
  std::vector<std::uint8_t> label;
  std::vector<double> edge_x, edge_y, excess;
  std::vector<double> parent_extra;  // see set_parent_extra()
  std::vector<Index> band;  // active sites near a non-interior one, in lexicographic order
  std::vector<double> x, b, r;
  std::vector<std::uint8_t> near_row, near;  // scratch of find_band

  Index at(Index i, Index j) const { return (i + 1) + (j + 1) * stride; }
  // Sizes the arrays for cells_x x cells_y and zeroes them; the storage of the last solve is
  // kept when the size is the same (a simulation's every substep), so no pages are touched anew.
  void resize(Index cells_x, Index cells_y) {
    nx = cells_x;
    ny = cells_y;
    stride = nx + 3;
    const std::size_t n = static_cast<std::size_t>(stride) * (ny + 3);
    // Zeroed in parallel chunks: on a 1024^2 lattice these are 15 arrays of a million entries.
    auto zero = [n](auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      if (v.size() != n) v.resize(n);
      parallel_for((n + kZeroChunk - 1) / kZeroChunk, [&](std::size_t c) {
        std::fill(v.begin() + c * kZeroChunk, v.begin() + std::min(n, (c + 1) * kZeroChunk), T{0});
      }, 1);
    };
    for (auto* v : {&diag, &inv_diag, &east, &north, &edge_x, &edge_y, &excess, &parent_extra, &x,
                    &b, &r})
      zero(*v);
    for (auto* v : {&active, &label, &near_row, &near}) zero(*v);
    band.clear();
  }
  std::size_t rows_per_task() const {
    return std::max<std::size_t>(1, kCellsPerTask / static_cast<std::size_t>(std::max<Index>(nx, 1)));
  }
  // fn(i, j, k) for every site of the lattice, rows in parallel.
  template <class Fn>
  void for_each_site(Fn&& fn) const {
    parallel_for(static_cast<std::size_t>(ny), [&](std::size_t jj) {
      const Index j = static_cast<Index>(jj);
      for (Index i = 0; i < nx; ++i) fn(i, j, at(i, j));
    }, rows_per_task());
  }
  // The Gauss-Seidel update of site k (active) from its neighbours' current values.
  void relax(Index k) {
    const Index s = stride;
    x[k] = (b[k] + east[k] * x[k + 1] + east[k - 1] * x[k - 1] + north[k] * x[k + s] +
            north[k - s] * x[k - s]) *
           inv_diag[k];
  }
  // One colour of a red-black sweep: sites with (i + j) % 2 == colour (independent updates).
  void sweep_colour(int colour) {
    parallel_for(static_cast<std::size_t>(ny), [&](std::size_t jj) {
      const Index j = static_cast<Index>(jj);
      for (Index i = (colour + j) & 1; i < nx; i += 2) {
        const Index k = at(i, j);
        if (active[k]) relax(k);
      }
    }, rows_per_task());
  }
  void residual() {
    const Index s = stride;
    for_each_site([&](Index, Index, Index k) {
      r[k] = active[k] ? b[k] - (diag[k] * x[k] - east[k] * x[k + 1] - east[k - 1] * x[k - 1] -
                                 north[k] * x[k + s] - north[k - s] * x[k - s])
                       : 0.0;
    });
  }
  // The operator from the coarsening inputs: interior sites are the unknowns, each face
  // coefficient couples two of them or, towards a Dirichlet site, adds to the diagonal.
  void operator_from_labels() {
    const Index s = stride;
    for_each_site([&](Index, Index, Index k) {
      active[k] = 0;
      diag[k] = inv_diag[k] = east[k] = north[k] = 0.0;
      if (label[k] != kInterior) return;
      double d = excess[k];
      const std::array<std::pair<Index, double>, 4> faces{
          {{k + 1, edge_x[k]}, {k - 1, edge_x[k - 1]}, {k + s, edge_y[k]}, {k - s, edge_y[k - s]}}};
      for (const auto& [nb, w] : faces)
        if (label[nb] != kExterior) d += w;
      if (label[k + 1] == kInterior) east[k] = edge_x[k];
      if (label[k + s] == kInterior) north[k] = edge_y[k];
      if (d > 0.0) {
        active[k] = 1;
        diag[k] = d;
        inv_diag[k] = 1.0 / d;
      }
    });
    // A coupling needs both ends active (an interior site with no coefficient at all is dropped).
    for_each_site([&](Index, Index, Index k) {
      if (!active[k] || !active[k + 1]) east[k] = 0.0;
      if (!active[k] || !active[k + s]) north[k] = 0.0;
    });
  }
  // Boundary band of [MST10] Sec. 4.3: active sites within `width` (Chebyshev distance) of a
  // non-interior site or the lattice edge; a separable dilation (rows, then columns).
  void find_band(int width) {
    band.clear();
    if (width <= 0) return;
    auto non_interior = [&](Index i, Index j) {
      return i < 0 || j < 0 || i >= nx || j >= ny || label[at(i, j)] != kInterior;
    };
    for_each_site([&](Index i, Index j, Index k) {
      for (Index d = -width; d <= width && !near_row[k]; ++d) near_row[k] = non_interior(i + d, j);
    });
    for_each_site([&](Index i, Index j, Index k) {
      for (Index d = -width; d <= width && !near[k]; ++d) {
        const Index jj = j + d;
        near[k] = jj < 0 || jj >= ny || near_row[at(i, jj)];
      }
    });
    // Halo sites are inactive, so the active sites in increasing padded index are the
    // lexicographic order.
    band = parallel_collect<Index>(active.size(), [&](std::size_t k) { return active[k] && near[k]; });
  }
};

}  // namespace

struct MgpcgSolver::Lattice {
  std::vector<Level> levels;  // storage; the hierarchy is levels[0 .. used)
  std::size_t used = 0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarse;
  std::vector<Index> coarse_sites;  // active sites of the coarsest level, in order

  void coarsen(const MgpcgParams& params);
  void factor_coarsest();
  void vcycle(std::size_t l, const MgpcgParams& params);
};

namespace {

// Prolongation P: bilinear, cell-centred: fine cell (i, j) takes 9/16 of its parent (i/2, j/2),
// 3/16 of each of the two coarse cells beside the parent towards it and 1/16 of the diagonal
// one. A coarse neighbour that is exterior (solid or outside the domain: Neumann) contributes
// the parent's value instead, so the correction is extended constantly across a Neumann wall
// rather than pulled to 0 there (which would be a Dirichlet condition); Dirichlet neighbours
// contribute their 0. The weights moved to the parent are fine.parent_extra (set by coarsen()
// once the coarse labels are known); non-interior coarse values are 0, so the fixed weights
// serve everywhere else. Restriction R is exactly P^T.
constexpr double kW[4] = {0.25, 0.75, 0.75, 0.25};  // 1D weights of the coarse cell's footprint

// fine.parent_extra: the prolongation weight of exterior coarse neighbours, moved to the parent.
void set_parent_extra(const Level& coarse, Level& fine) {
  fine.for_each_site([&](Index i, Index j, Index k) {
    fine.parent_extra[k] = 0.0;
    if (!fine.active[k]) return;
    const Index ci = i >> 1, cj = j >> 1;
    const Index oi = (i & 1) ? ci + 1 : ci - 1;  // the other coarse neighbour along x
    const Index oj = (j & 1) ? cj + 1 : cj - 1;
    double extra = 0.0;
    if (coarse.label[coarse.at(oi, cj)] == kExterior) extra += 0.1875;
    if (coarse.label[coarse.at(ci, oj)] == kExterior) extra += 0.1875;
    if (coarse.label[coarse.at(oi, oj)] == kExterior) extra += 0.0625;
    fine.parent_extra[k] = extra;
  });
}

// coarse b = R fine r = P^T r: the 4 x 4 footprint with weights kW x kW, plus the children's
// moved weights.
void restrict_residual(const Level& fine, Level& coarse) {
  coarse.for_each_site([&](Index i, Index j, Index k) {
    if (!coarse.active[k]) {
      coarse.b[k] = 0.0;
      return;
    }
    double sum = 0.0;
    for (int dj = 0; dj < 4; ++dj) {
      const Index row = fine.at(2 * i - 1, 2 * j - 1 + dj);
      sum += kW[dj] * (kW[0] * fine.r[row] + kW[1] * fine.r[row + 1] + kW[2] * fine.r[row + 2] +
                       kW[3] * fine.r[row + 3]);
    }
    for (Index dj = 0; dj < 2; ++dj)
      for (Index di = 0; di < 2; ++di) {
        const Index f = fine.at(2 * i + di, 2 * j + dj);
        sum += fine.parent_extra[f] * fine.r[f];
      }
    coarse.b[k] = sum;
  });
}

// fine x += P coarse x (on the fine unknowns).
void prolong_add(const Level& coarse, Level& fine) {
  fine.for_each_site([&](Index i, Index j, Index k) {
    if (!fine.active[k]) return;
    const Index ci = i >> 1, cj = j >> 1;
    const Index oi = (i & 1) ? ci + 1 : ci - 1;
    const Index oj = (j & 1) ? cj + 1 : cj - 1;
    const double parent = coarse.x[coarse.at(ci, cj)];
    fine.x[k] += (0.5625 + fine.parent_extra[k]) * parent + 0.1875 * coarse.x[coarse.at(oi, cj)] +
                 0.1875 * coarse.x[coarse.at(ci, oj)] + 0.0625 * coarse.x[coarse.at(oi, oj)];
  });
}

}  // namespace

void MgpcgSolver::Lattice::coarsen(const MgpcgParams& params) {
  levels.front().find_band(params.boundary_width);
  while (std::max(levels[used - 1].nx, levels[used - 1].ny) > params.coarsest_size) {
    if (levels.size() == used) levels.emplace_back();
    const Level& fine = levels[used - 1];
    Level& coarse = levels[used];
    coarse.resize((fine.nx + 1) / 2, (fine.ny + 1) / 2);
    coarse.for_each_site([&](Index i, Index j, Index k) {
      std::uint8_t label = kExterior;
      double excess = 0.0;
      for (Index dj = 0; dj < 2; ++dj)
        for (Index di = 0; di < 2; ++di) {
          const Index f = fine.at(2 * i + di, 2 * j + dj);
          if (fine.label[f] == kDirichlet) label = kDirichlet;
          else if (fine.label[f] == kInterior && label == kExterior) label = kInterior;
          excess += fine.excess[f];
        }
      coarse.label[k] = label;
      coarse.excess[k] = excess;
      // The coarse face towards +x covers the fine faces between columns 2i+1 and 2i+2.
      coarse.edge_x[k] = 0.5 * (fine.edge_x[fine.at(2 * i + 1, 2 * j)] +
                                fine.edge_x[fine.at(2 * i + 1, 2 * j + 1)]);
      coarse.edge_y[k] = 0.5 * (fine.edge_y[fine.at(2 * i, 2 * j + 1)] +
                                fine.edge_y[fine.at(2 * i + 1, 2 * j + 1)]);
    });
    coarse.operator_from_labels();
    coarse.find_band(params.boundary_width);
    set_parent_extra(coarse, levels[used - 1]);
    ++used;
  }
  factor_coarsest();
}

void MgpcgSolver::Lattice::factor_coarsest() {
  const Level& c = levels[used - 1];
  coarse_sites.clear();
  std::vector<Index> index(c.active.size(), -1);
  for (Index j = 0; j < c.ny; ++j)
    for (Index i = 0; i < c.nx; ++i)
      if (c.active[c.at(i, j)]) {
        index[c.at(i, j)] = static_cast<Index>(coarse_sites.size());
        coarse_sites.push_back(c.at(i, j));
      }
  if (coarse_sites.empty()) return;
  std::vector<Eigen::Triplet<double>> t;
  for (Index k : coarse_sites) {
    const Index row = index[k];
    t.emplace_back(row, row, c.diag[k]);
    for (const auto& [nb, w] : {std::pair{k + 1, c.east[k]}, std::pair{k + c.stride, c.north[k]}})
      if (w != 0.0) {
        t.emplace_back(row, index[nb], -w);
        t.emplace_back(index[nb], row, -w);
      }
  }
  const Index n = static_cast<Index>(coarse_sites.size());
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  coarse.compute(m);
  if (coarse.info() != Eigen::Success || (coarse.vectorD().array() <= 0.0).any())
    throw SimulationError("mgpcg: the coarsest multigrid level is not positive definite");
}

void MgpcgSolver::Lattice::vcycle(std::size_t l, const MgpcgParams& params) {
  Level& level = levels[l];
  if (l + 1 == used) {  // coarsest: exact
    std::fill(level.x.begin(), level.x.end(), 0.0);
    if (coarse_sites.empty()) return;
    Eigen::VectorXd rhs(coarse_sites.size());
    for (std::size_t q = 0; q < coarse_sites.size(); ++q) rhs[q] = level.b[coarse_sites[q]];
    const Eigen::VectorXd sol = coarse.solve(rhs);
    for (std::size_t q = 0; q < coarse_sites.size(); ++q) level.x[coarse_sites[q]] = sol[q];
    return;
  }
  std::fill(level.x.begin(), level.x.end(), 0.0);
  // Pre-smoothing: boundary band first, then the interior (red, black).
  for (int s = 0; s < params.boundary_sweeps; ++s)
    for (Index k : level.band) level.relax(k);
  for (int s = 0; s < params.smoothing_sweeps; ++s) {
    level.sweep_colour(0);
    level.sweep_colour(1);
  }
  level.residual();
  restrict_residual(level, levels[l + 1]);
  vcycle(l + 1, params);
  prolong_add(levels[l + 1], level);
  // Post-smoothing: the adjoint of the pre-smoother (black, red; then the band backwards).
  for (int s = 0; s < params.smoothing_sweeps; ++s) {
    level.sweep_colour(1);
    level.sweep_colour(0);
  }
  for (int s = 0; s < params.boundary_sweeps; ++s)
    for (auto it = level.band.rbegin(); it != level.band.rend(); ++it) level.relax(*it);
}

MgpcgSolver::MgpcgSolver(const LinearSolverConfig& config, MgpcgParams params)
    : config_(config), params_(params) {
  params_.coarsest_size = std::max(params_.coarsest_size, 2);
}

MgpcgSolver::~MgpcgSolver() = default;

int MgpcgSolver::levels() const {
  int most = 0;
  for (const auto& lattice : lattices_) most = std::max(most, static_cast<int>(lattice->used));
  return most;
}

void MgpcgSolver::build(const SparseMatrix& a, const SystemLayout& layout) {
  const auto* mac = dynamic_cast<const MacGrid*>(layout.grid);
  if (mac == nullptr || (layout.location != UnknownLocation::kCells &&
                         layout.location != UnknownLocation::kFaces))
    throw InputError(
        "mgpcg: needs a system on the cells or faces of a MAC grid (a regular lattice to "
        "coarsen); this one has " +
        std::string(layout.grid == nullptr ? "no grid layout" : "no regular lattice") +
        "; use mic0, cholmod, iccg or cg for it");
  const bool cells = layout.location == UnknownLocation::kCells;
  const Index nx = mac->nx(), ny = mac->ny();
  const Index n = static_cast<Index>(a.rows());
  if (static_cast<Index>(layout.row_element.size()) != n)
    throw InputError("mgpcg: the layout has " + std::to_string(layout.row_element.size()) +
                     " rows for a matrix of " + std::to_string(n));

  // The lattices: all cells, or the x-faces ((nx+1) x ny) and the y-faces (nx x (ny+1)).
  const int count = cells ? 1 : 2;
  lattices_.resize(count);
  for (int q = 0; q < count; ++q) {
    if (!lattices_[q]) lattices_[q] = std::make_unique<Lattice>();
    if (lattices_[q]->levels.empty()) lattices_[q]->levels.emplace_back();
    lattices_[q]->used = 1;
    Level& fine = lattices_[q]->levels[0];
    if (cells) fine.resize(nx, ny);
    else if (q == 0) fine.resize(nx + 1, ny);
    else fine.resize(nx, ny + 1);
  }
  // Where an element sits: (lattice, padded site).
  auto locate = [&](Index e) -> std::pair<int, Index> {
    if (cells) return {0, lattices_[0]->levels[0].at(e % nx, e / nx)};
    if (e < mac->num_x_faces()) return {0, lattices_[0]->levels[0].at(e % (nx + 1), e / (nx + 1))};
    const Index g = e - mac->num_x_faces();
    return {1, lattices_[1]->levels[0].at(g % nx, g / nx)};
  };
  row_lattice_.resize(n);
  row_site_.resize(n);
  parallel_for(static_cast<std::size_t>(n), [&](std::size_t row) {
    const auto [q, k] = locate(layout.row_element[row]);
    row_lattice_[row] = q;
    row_site_[row] = k;
  }, 8192);
  // The finest operator is A, read onto its lattice.
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  // Each row writes only its own site (rows in parallel).
  parallel_for(static_cast<std::size_t>(n), [&](std::size_t row_index) {
    const Index row = static_cast<Index>(row_index);
    Level& fine = lattices_[row_lattice_[row]]->levels[0];
    const Index k = row_site_[row];
    fine.active[k] = 1;
    fine.label[k] = kInterior;
    for (int e = outer[row]; e < outer[row + 1]; ++e) {
      const Index col = inner[e];
      const Index d = row_site_[col] - k;
      if (col == row) fine.diag[k] = value[e];
      else if (row_lattice_[col] == row_lattice_[row] && d == 1) fine.east[k] = -value[e];
      else if (row_lattice_[col] == row_lattice_[row] && d == fine.stride) fine.north[k] = -value[e];
      else if (row_lattice_[col] != row_lattice_[row] || (d != -1 && d != -fine.stride))
        throw InputError("mgpcg: the matrix couples rows " + std::to_string(row) + " and " +
                         std::to_string(col) + ", which are not lattice neighbours (mgpcg needs "
                         "a 5-point stencil on the layout's lattice)");
    }
    if (!(fine.diag[k] > 0.0))
      throw SimulationError("mgpcg: row " + std::to_string(row) + " has no positive diagonal");
    fine.inv_diag[k] = 1.0 / fine.diag[k];
  }, 8192);
  for (Index row : layout.pinned_rows)
    lattices_[row_lattice_[row]]->levels[0].label[row_site_[row]] = kDirichlet;

  // Coarsening inputs of the finest level.
  if (cells) {
    // Face coefficients w L / d from the geometry (for every face, so that the coarse faces
    // between Dirichlet cells are right too); a non-row cell with an open face is air.
    Level& fine = lattices_[0]->levels[0];
    const FaceField* w = layout.face_open_fraction;
    if (w == nullptr || w->size() != mac->num_faces())
      throw InputError("mgpcg: a cell system needs the face open fractions in its layout");
    const Vec2 h = mac->spacing();
    fine.for_each_site([&](Index i, Index j, Index k) {
        if (i + 1 < nx) fine.edge_x[k] = (*w)[mac->x_face(i + 1, j)] * h.y() / h.x();
        if (j + 1 < ny) fine.edge_y[k] = (*w)[mac->y_face(i, j + 1)] * h.x() / h.y();
        if (fine.label[k] == kExterior) {
          const CellId c = mac->cell(i, j);
          for (const CellFace& cf : mac->cell_faces(c))
            if ((*w)[cf.face] > 0.0) fine.label[k] = kDirichlet;
        }
    });
  } else {
    // Face systems: the couplings of A, and the part of the diagonal they do not balance (the
    // identity and the Dirichlet terms of solid neighbours).
    for (const auto& lattice : lattices_) {
      Level& fine = lattice->levels[0];
      const Index s = fine.stride;
      fine.for_each_site([&](Index, Index, Index k) {
        fine.edge_x[k] = fine.east[k];
        fine.edge_y[k] = fine.north[k];
        if (fine.active[k])
          fine.excess[k] = std::max(
              0.0, fine.diag[k] - fine.east[k] - fine.east[k - 1] - fine.north[k] - fine.north[k - s]);
      });
    }
  }
  for (const auto& lattice : lattices_) lattice->coarsen(params_);
}

void MgpcgSolver::precondition(const SparseMatrix& a, const SystemLayout& layout,
                               const Eigen::VectorXd& r, Eigen::VectorXd& z) {
  build(a, layout);
  z.resize(r.size());
  apply_preconditioner(r, z);
}

void MgpcgSolver::apply_preconditioner(const Eigen::VectorXd& r, Eigen::VectorXd& z) {
  const std::size_t n = static_cast<std::size_t>(r.size());
  parallel_for(n, [&](std::size_t row) {
    lattices_[row_lattice_[row]]->levels[0].b[row_site_[row]] = r[row];
  }, kCellsPerTask);
  for (const auto& lattice : lattices_) lattice->vcycle(0, params_);
  parallel_for(n, [&](std::size_t row) {
    z[row] = lattices_[row_lattice_[row]]->levels[0].x[row_site_[row]];
  }, kCellsPerTask);
}

SolveReport MgpcgSolver::solve_scaled(const SparseMatrix& a, const SystemLayout& layout,
                                      const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                      double tolerance_scale) {
  return pcg::solve_timed(
      config_, a, b, x, tolerance_scale, [&] { build(a, layout); },
      [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) { apply_preconditioner(r, z); });
}

}  // namespace tide
