#include "solvers/pressure_projection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "core/parallel.h"
#include "solvers/csr_builder.h"
#include "grids/grid_dispatch.h"

namespace tide {
namespace {

// theta of [BBB07]/ghost fluid: where between the centres of fluid cell c (phi_c < 0) and air
// cell n (phi_n >= 0) the surface crosses, as a fraction of the distance from c.
double surface_fraction(double phi_c, double phi_n, double min_fraction) {
  return std::max(phi_c / (phi_c - phi_n), min_fraction);
}

// The velocity through face f per unit length, as the variational form sees it: the fluid's
// share w u_f plus the moving solid's (1 - w) u_solid,f ([BBB07] Eq. 9 with solid velocity;
// u_solid = 0 when nothing moves, then this is exactly w u_f).
// Returned as the signed flux out of the cell through `cf` [m^2/s]; the static expression is
// kept term for term, so scenes without moving solids round exactly as before.
template <class G>
inline double face_flux(const G& grid, const SolidGeometry& solids, const CellFace& cf,
                        const FaceField& u) {
  const double w = solids.face_fluid_fraction[cf.face];
  if (!solids.has_moving_solids()) return cf.sign * w * grid.face_area(cf.face) * u[cf.face];
  return cf.sign * grid.face_area(cf.face) *
         (w * u[cf.face] + (1.0 - w) * solids.face_solid_velocity[cf.face]);
}

// The connected components of the unknowns through open faces (sys.row_component) and whether
// each has an open face to air (sys.component_touches_air): a depth-first search from every
// unlabelled row, in increasing row order.
template <class G>
void label_components(const G& grid, const FaceField& w, PressureSystem& sys) {
  const Index n = static_cast<Index>(sys.row_cell.size());
  sys.row_component.assign(n, -1);
  std::vector<Index>& component = sys.row_component;
  std::vector<std::uint8_t>& touches_air = sys.component_touches_air;
  touches_air.clear();
  std::vector<Index> stack;
  for (Index start = 0; start < n; ++start) {
    if (component[start] >= 0) continue;
    const Index id = static_cast<Index>(touches_air.size());
    touches_air.push_back(0);
    component[start] = id;
    stack.assign(1, start);
    while (!stack.empty()) {
      const Index row = stack.back();
      stack.pop_back();
      const CellId c = sys.row_cell[row];
      for (const CellFace& cf : grid.cell_faces(c)) {
        if (w[cf.face] <= 0.0) continue;
        const CellId nb = cf.neighbor;
        if (nb == kNoCell) continue;
        const Index nb_row = sys.cell_row[nb];
        if (nb_row < 0) {
          touches_air[id] = 1;
        } else if (component[nb_row] < 0) {
          component[nb_row] = id;
          stack.push_back(nb_row);
        }
      }
    }
  }
}

// The system's rows, matrix, components and pinned rows (the right-hand side sized, zero);
// beside(sys) runs after the component labelling, on the labelling's thread: work that needs
// only the rows (assemble_pressure_system's right-hand side).
template <class G, class Beside>
PressureSystem fluid_laplacian(const G& grid, const SolidGeometry& solids,
                               const CellField& liquid_phi, double min_surface_fraction,
                               const ActiveRegion* region, Beside&& beside) {
  PressureSystem sys;
  const Index cells = grid.num_cells();
  const FaceField& w = solids.face_fluid_fraction;
  // Unknowns: fluid cells with an open face, in increasing cell id.
  sys.row_cell = collect_cells(grid, region, [&](CellId c) {
    if (liquid_phi[c] >= 0.0) return false;
    for (const CellFace& cf : grid.cell_faces(c))
      if (w[cf.face] > 0.0) return true;
    return false;
  });
  const Index n = static_cast<Index>(sys.row_cell.size());
  sys.cell_row.assign(cells, -1);
  parallel_for(static_cast<std::size_t>(n),
               [&](std::size_t row) { sys.cell_row[sys.row_cell[row]] = static_cast<Index>(row); });
  sys.rhs.setZero(n);

  // The matrix's rows, in increasing cell order. pinned(row): the row of a closed component
  // whose equation is replaced by p = 0 (null: no closed component, then no row is pinned).
  const std::vector<Index>* pin_of_component = nullptr;
  auto build_matrix = [&] {
    auto pinned = [&](Index row) {
      return pin_of_component != nullptr &&
             (*pin_of_component)[sys.row_component[row]] == row;
    };
    build_csr_parallel(n, [&](Index row, CsrBuilder::RowEntries& entries) {
      const CellId c = sys.row_cell[row];
      const bool row_pinned = pinned(row);
      int count = 0;
      double diagonal = 0.0;
      for (const CellFace& cf : grid.cell_faces(c)) {
        const FaceId f = cf.face;
        if (w[f] <= 0.0) continue;
        const CellId nb = cf.neighbor;
        if (nb == kNoCell) continue;  // cannot happen: domain-boundary faces are closed
        const double k = w[f] * grid.face_area(f) / grid.face_cell_distance(f);
        const Index nb_row = sys.cell_row[nb];
        if (nb_row >= 0) {
          diagonal += k;
          if (!row_pinned && !pinned(nb_row)) entries[count++] = {nb_row, -k};
        } else {
          diagonal += k / surface_fraction(liquid_phi[c], liquid_phi[nb], min_surface_fraction);
        }
      }
      if (row_pinned) diagonal = 1.0;
      entries[count++] = {row, diagonal};
      return count;
    }, sys.matrix);
  };

  // Connected components of the fluid through open faces; note which ones touch air. Where
  // the two run side by side (a team of two: the labelling is a serial search), the matrix is
  // built beside the labelling as if no component were closed (almost every liquid touches
  // air, and then no row is pinned), and built again with the pins in the rare case that one
  // is. Otherwise the labelling comes first and the matrix is built once.
  auto set_pins = [&](std::vector<Index>& pins) {
    pins.assign(sys.component_touches_air.size(), -1);
    for (Index row = 0; row < n; ++row) {
      const Index id = sys.row_component[row];
      if (!sys.component_touches_air[id] && pins[id] < 0) {
        pins[id] = row;
        sys.pinned_rows.push_back(row);
      }
    }
  };
  std::vector<Index> pins;
  if (invoke_runs_side_by_side()) {
    parallel_invoke(
        [&] {
          label_components(grid, w, sys);
          beside(sys);
        },
        build_matrix);
    const std::vector<std::uint8_t>& open = sys.component_touches_air;
    if (std::all_of(open.begin(), open.end(), [](std::uint8_t a) { return a != 0; })) return sys;
    set_pins(pins);
    pin_of_component = &pins;
    build_matrix();  // again, with the pins
  } else {
    label_components(grid, w, sys);
    beside(sys);
    set_pins(pins);
    if (!sys.pinned_rows.empty()) pin_of_component = &pins;
    build_matrix();
  }
  return sys;
}

// The free surface's pressure p_I into the right-hand side: each air term of a row,
// (w L / (theta d)) (p_c - p_I), moves (w L / (theta d)) p_I to the right (the matrix is the
// one fluid_laplacian built, theta the same).
template <class G>
void add_surface_pressure(const G& grid, const SolidGeometry& solids, const CellField& liquid_phi,
                          double min_surface_fraction, const FaceField& surface_pressure,
                          PressureSystem& sys) {
  const FaceField& w = solids.face_fluid_fraction;
  parallel_for(sys.row_cell.size(), [&](std::size_t row) {
    const CellId c = sys.row_cell[row];
    double add = 0.0;
    for (const CellFace& cf : grid.cell_faces(c)) {
      const FaceId f = cf.face;
      if (w[f] <= 0.0 || cf.neighbor == kNoCell || sys.cell_row[cf.neighbor] >= 0) continue;
      const double theta =
          surface_fraction(liquid_phi[c], liquid_phi[cf.neighbor], min_surface_fraction);
      add += w[f] * grid.face_area(f) / (grid.face_cell_distance(f) * theta) * surface_pressure[f];
    }
    sys.rhs[static_cast<Index>(row)] += add;
  }, 1024);
}

}  // namespace

PressureSystem assemble_fluid_laplacian(const Grid& grid, const SolidGeometry& solids,
                                        const CellField& liquid_phi,
                                        double min_surface_fraction,
                                        const ActiveRegion* region) {
  return with_concrete_grid(grid, [&](const auto& g) {
    return fluid_laplacian(g, solids, liquid_phi, min_surface_fraction, region,
                           [](PressureSystem&) {});
  });
}

SystemLayout pressure_layout(const Grid& grid, const SolidGeometry& solids,
                             const PressureSystem& sys) {
  return SystemLayout{.location = UnknownLocation::kCells,
                      .grid = &grid,
                      .row_element = sys.row_cell,
                      .face_open_fraction = &solids.face_fluid_fraction,
                      .pinned_rows = sys.pinned_rows};
}

void make_rhs_consistent(PressureSystem& sys) {
  // A closed component's equations sum to zero: make the right-hand side consistent (round-off
  // in the fluxes would otherwise leave it slightly outside the range), then pin.
  if (sys.pinned_rows.empty()) return;
  const std::size_t components = sys.component_touches_air.size();
  std::vector<double> sum(components, 0.0);
  std::vector<Index> size(components, 0);
  const Index n = static_cast<Index>(sys.row_cell.size());
  for (Index row = 0; row < n; ++row) {
    const Index id = sys.row_component[row];
    if (!sys.component_touches_air[id]) {
      sum[id] += sys.rhs[row];
      ++size[id];
    }
  }
  for (Index row = 0; row < n; ++row) {
    const Index id = sys.row_component[row];
    if (!sys.component_touches_air[id]) sys.rhs[row] -= sum[id] / size[id];
  }
  for (Index row : sys.pinned_rows) sys.rhs[row] = 0.0;
}

PressureSystem assemble_pressure_system(const Grid& grid, const SolidGeometry& solids,
                                        const CellField& liquid_phi, const FaceField& u,
                                        double dt, const ProjectionParams& params) {
  // rhs = -(rho/dt) * fractional-weighted flux out of each cell, beside the matrix.
  const double rho_over_dt = params.density / dt;
  PressureSystem sys = with_concrete_grid(grid, [&](const auto& g) {
    return fluid_laplacian(g, solids, liquid_phi, params.min_surface_fraction, params.region,
                           [&](PressureSystem& s) {
      parallel_for(s.row_cell.size(), [&](std::size_t row) {
        double flux = 0.0;
        for (const CellFace& cf : g.cell_faces(s.row_cell[row]))
          flux += face_flux(g, solids, cf, u);
        s.rhs[static_cast<Index>(row)] = -rho_over_dt * flux;
      }, 1024);
      if (params.face_surface_pressure != nullptr)
        add_surface_pressure(g, solids, liquid_phi, params.min_surface_fraction,
                             *params.face_surface_pressure, s);
    });
  });
  make_rhs_consistent(sys);
  return sys;
}

void subtract_cell_gradient(const Grid& any_grid, const SolidGeometry& solids,
                            const CellField& liquid_phi, const PressureSystem& sys,
                            double min_surface_fraction, const Eigen::VectorXd& q, double scale,
                            FaceField& field, std::vector<std::uint8_t>& face_valid,
                            const FaceField* surface_q, const ActiveRegion* region) {
  with_concrete_grid(any_grid, [&](const auto& grid) {
  // Work over the fluid rows only; each face is written by one row: its minus-side cell if
  // that is a row, else its plus-side cell.
  const FaceField& w = solids.face_fluid_fraction;
  fill_faces(any_grid, region, face_valid, std::uint8_t{0});
  auto row_of = [&](CellId c) { return c == kNoCell ? -1 : sys.cell_row[c]; };
  parallel_for(sys.row_cell.size(), [&](std::size_t row) {
    const CellId c = sys.row_cell[row];
    for (const CellFace& cf : grid.cell_faces(c)) {
      const FaceId f = cf.face;
      if (w[f] <= 0.0) continue;
      // c is on the minus side of f when the face normal points out of it.
      const Index row_nb = row_of(cf.neighbor);
      const Index row_minus = cf.sign > 0 ? static_cast<Index>(row) : row_nb;
      const Index row_plus = cf.sign > 0 ? row_nb : static_cast<Index>(row);
      if (cf.sign < 0 && row_minus >= 0) continue;  // the minus-side row writes this face
      double theta = 1.0;
      // The other side's value: its unknown, or at the free surface 0 (or surface_q's).
      double q_surface = 0.0;
      if (row_nb < 0) {
        theta = surface_fraction(liquid_phi[c], liquid_phi[cf.neighbor], min_surface_fraction);
        if (surface_q != nullptr) q_surface = (*surface_q)[f];
      }
      const double q_minus = row_minus >= 0 ? q[row_minus] : q_surface;
      const double q_plus = row_plus >= 0 ? q[row_plus] : q_surface;
      field[f] -= scale * (q_plus - q_minus) / (theta * grid.face_cell_distance(f));
      face_valid[f] = 1;
    }
  }, 1024);
  });
}

double max_fluid_divergence(const Grid& grid, const SolidGeometry& solids,
                            const CellField& liquid_phi, const FaceField& u) {
  return parallel_max(static_cast<std::size_t>(grid.num_cells()), 0.0, [&](std::size_t ci) {
    const CellId c = static_cast<CellId>(ci);
    if (liquid_phi[c] >= 0.0) return 0.0;
    double flux = 0.0;
    for (const CellFace& cf : grid.cell_faces(c))
      flux += face_flux(grid, solids, cf, u);
    return std::abs(flux) / grid.cell_volume(c);
  });
}

ProjectionStats project_pressure(const Grid& grid, const SolidGeometry& solids,
                                 const CellField& liquid_phi, double dt,
                                 const ProjectionParams& params, LinearSolver& solver,
                                 FaceField& u, CellField& cell_pressure,
                                 std::vector<std::uint8_t>& face_valid) {
  ProjectionStats stats;
  const PressureSystem sys = assemble_pressure_system(grid, solids, liquid_phi, u, dt, params);
  const Index n = static_cast<Index>(sys.row_cell.size());
  stats.unknowns = n;

  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  if (params.warm_start)
    for (Index row = 0; row < n; ++row) p[row] = cell_pressure[sys.row_cell[row]];
  for (Index row : sys.pinned_rows) p[row] = 0.0;
  // A pinned row's equation is dropped; its residual is minus the sum of the others', up to
  // sqrt(n) ||r||. Asking for ||r|| <= tol ||b|| / sqrt(n) keeps every cell's divergence within
  // the bound stated in the header, the pinned one included.
  const double scale =
      sys.pinned_rows.empty() ? 1.0 : 1.0 / std::sqrt(static_cast<double>(std::max<Index>(n, 1)));
  if (n > 0)
    stats.solve = solver.solve(sys.matrix, pressure_layout(grid, solids, sys), sys.rhs, p, scale);

  if (params.pressure_cells != nullptr && params.pressure_cells->has_value() &&
      cell_pressure.size() == grid.num_cells()) {
    for (CellId c : **params.pressure_cells) cell_pressure[c] = 0.0;
  } else {
    cell_pressure.setZero(grid.num_cells());
  }
  for (Index row = 0; row < n; ++row) cell_pressure[sys.row_cell[row]] = p[row];
  if (params.pressure_cells != nullptr) *params.pressure_cells = sys.row_cell;

  // u -= dt/rho grad p, the pressure at the surface 0 or face_surface_pressure.
  subtract_cell_gradient(grid, solids, liquid_phi, sys, params.min_surface_fraction, p,
                         dt / params.density, u, face_valid, params.face_surface_pressure,
                         params.region);
  stats.divergence_max = with_concrete_grid(grid, [&](const auto& g) {
    return parallel_max(static_cast<std::size_t>(n), 0.0, [&](std::size_t row) {
      const CellId c = sys.row_cell[row];
      double flux = 0.0;
      for (const CellFace& cf : g.cell_faces(c))
        flux += face_flux(g, solids, cf, u);
      return std::abs(flux) / g.cell_volume(c);
    });
  });
  return stats;
}

}  // namespace tide
