#include "solvers/viscosity.h"

#include <algorithm>
#include <array>

#include "grids/grid_dispatch.h"
#include "solvers/csr_builder.h"
#include "grids/mac_grid.h"

namespace tide {
namespace {

// Spacings to the same-axis neighbours a face lacks because a domain wall cuts them off (the
// tangential component next to a wall). Only the MAC grid knows this today.
SmallList<double, 4> missing_wall_spacings(const Grid& grid, FaceId f) {
  SmallList<double, 4> spacing;
  const auto* mac = dynamic_cast<const MacGrid*>(&grid);
  if (mac == nullptr) return spacing;
  const auto [i, j] = mac->face_ij(f);
  const Vec2 h = mac->spacing();
  if (grid.face_axis(f) == Axis::kX) {  // x-faces: walls below and above
    if (j == 0) spacing.push_back(h.y());
    if (j == mac->ny() - 1) spacing.push_back(h.y());
  } else {  // y-faces: walls left and right
    if (i == 0) spacing.push_back(h.x());
    if (i == mac->nx() - 1) spacing.push_back(h.x());
  }
  return spacing;
}

}  // namespace

namespace {

template <class G>
ViscositySystem viscosity_system(const G& grid, const SolidGeometry& solids, const CellField& phi,
                                 const FaceField& u, double dt, const ViscosityParams& params) {
  ViscositySystem sys;
  const FaceField& w = solids.face_fluid_fraction;
  const Index faces = grid.num_faces();
  // Unknowns: open faces of fluid cells, in increasing face id.
  std::vector<Index> face_row(faces, -1);
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    if (phi[c] >= 0.0) continue;
    for (const CellFace& cf : grid.cell_faces(c))
      if (w[cf.face] > 0.0 && face_row[cf.face] < 0) {
        face_row[cf.face] = 0;
        sys.row_face.push_back(cf.face);
      }
  }
  std::sort(sys.row_face.begin(), sys.row_face.end());
  for (std::size_t row = 0; row < sys.row_face.size(); ++row)
    face_row[sys.row_face[row]] = static_cast<Index>(row);
  const Index n = static_cast<Index>(sys.row_face.size());
  const double nu_dt = params.viscosity / params.density * dt;
  sys.rhs.resize(n);
  // Rows in increasing face id.
  CsrBuilder csr(n);
  for (Index row = 0; row < n; ++row) {
    const FaceId f = sys.row_face[row];
    const Vec2 xf = grid.face_center(f);
    std::array<std::pair<Index, double>, CsrBuilder::kMaxRowEntries> entries;
    int count = 0;
    double diagonal = 1.0;
    double rhs = u[f];
    for (FaceId nb : grid.face_neighbors(f)) {
      const double c = nu_dt / (grid.face_center(nb) - xf).squaredNorm();
      if (face_row[nb] >= 0) {
        diagonal += c;
        entries[count++] = {face_row[nb], -c};
      } else if (w[nb] <= 0.0) {
        diagonal += c;  // Dirichlet: static solid, velocity 0 (rhs += c * 0)
      }
    }
    if (params.no_slip_walls)
      for (double spacing : missing_wall_spacings(grid, f)) diagonal += 2.0 * nu_dt / (spacing * spacing);
    entries[count++] = {row, diagonal};
    csr.add_row(entries, count);
    sys.rhs[row] = rhs;
  }
  sys.matrix = csr.finish();
  return sys;
}

}  // namespace

ViscositySystem assemble_viscosity_system(const Grid& grid, const SolidGeometry& solids,
                                          const CellField& phi, const FaceField& u, double dt,
                                          const ViscosityParams& params) {
  return with_concrete_grid(grid, [&](const auto& g) {
    return viscosity_system(g, solids, phi, u, dt, params);
  });
}

SystemLayout viscosity_layout(const Grid& grid, const SolidGeometry& solids,
                              const ViscositySystem& sys) {
  return SystemLayout{.location = UnknownLocation::kFaces,
                      .grid = &grid,
                      .row_element = sys.row_face,
                      .face_open_fraction = &solids.face_fluid_fraction};
}

SolveReport apply_viscosity(const Grid& grid, const SolidGeometry& solids, const CellField& phi,
                            double dt, const ViscosityParams& params, LinearSolver& solver,
                            FaceField& u) {
  if (params.viscosity <= 0.0) return {};
  const ViscositySystem sys = assemble_viscosity_system(grid, solids, phi, u, dt, params);
  if (sys.row_face.empty()) return {};
  // The explicit velocity is a good first guess.
  Eigen::VectorXd x = params.warm_start ? sys.rhs : Eigen::VectorXd::Zero(sys.rhs.size());
  const SolveReport report =
      solver.solve(sys.matrix, viscosity_layout(grid, solids, sys), sys.rhs, x);
  for (std::size_t row = 0; row < sys.row_face.size(); ++row) u[sys.row_face[row]] = x[row];
  return report;
}

}  // namespace tide
