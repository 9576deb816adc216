#include "solvers/viscosity.h"

#include <algorithm>
#include <array>
#include <atomic>

#include "grids/grid_dispatch.h"
#include "core/parallel.h"
#include "solvers/csr_builder.h"
#include "grids/mac_grid.h"

namespace tide {
namespace {

// The same-axis neighbours a face lacks because a domain wall cuts them off (the tangential
// component next to a wall): the wall (kWallLeft .. kWallTop) and the spacing to where the
// neighbour would be. Only the MAC grid knows this today.
struct MissingWallNeighbour {
  int wall;
  double spacing;
};
SmallList<MissingWallNeighbour, 4> missing_wall_neighbours(const Grid& grid, FaceId f) {
  SmallList<MissingWallNeighbour, 4> missing;
  const auto* mac = dynamic_cast<const MacGrid*>(&grid);
  if (mac == nullptr) return missing;
  const auto [i, j] = mac->face_ij(f);
  const Vec2 h = mac->spacing();
  if (grid.face_axis(f) == Axis::kX) {  // x-faces: walls below and above
    if (j == 0) missing.push_back({kWallBottom, h.y()});
    if (j == mac->ny() - 1) missing.push_back({kWallTop, h.y()});
  } else {  // y-faces: walls left and right
    if (i == 0) missing.push_back({kWallLeft, h.x()});
    if (i == mac->nx() - 1) missing.push_back({kWallRight, h.x()});
  }
  return missing;
}

// The no-slip wall between an unknown face at xf and a same-axis neighbour at xn that a solid
// closes: where it lies, as the fraction theta of the way from xf (the zero of the collider's
// signed distance, linear between the two, as the ghost fluid places the free surface; 1 when
// the neighbour is closed by a domain wall, since a closed wall face lies on the wall, or not by
// a collider; clamped below at kMinWallFraction, for a face centre at or inside the collider),
// and the face's velocity component there: the closing collider's rigid velocity at that point
// (0 for a domain wall or a collider at rest).
constexpr double kMinWallFraction = 0.01;
struct SolidWall {
  double theta = 1.0;
  double velocity = 0.0;
};
SolidWall solid_wall(const SolidGeometry& solids, const Vec2& xf, const Vec2& xn, Axis axis) {
  if (!solids.has_colliders()) return {};
  int k = -1;
  const double phi_n = solids.collider_distance(xn, &k);
  if (phi_n >= 0.0) return {};
  const double phi_f = solids.collider_distance(xf);
  const double theta =
      phi_f <= 0.0 ? kMinWallFraction : std::clamp(phi_f / (phi_f - phi_n), kMinWallFraction, 1.0);
  if (k < 0 || solids.collider_velocity.empty()) return {theta, 0.0};
  const Vec2 at = xf + theta * (xn - xf);
  return {theta, solids.collider_velocity[static_cast<std::size_t>(k)].at(at)[axis_index(axis)]};
}

}  // namespace

bool viscous_no_slip_wall(const Grid& grid, const SolidGeometry& solids, int wall) {
  return solids.material(wall).slip == SlipCondition::kNo &&
         dynamic_cast<const MacGrid*>(&grid) != nullptr;
}

namespace {

template <class G>
ViscositySystem viscosity_system(const G& grid, const SolidGeometry& solids, const CellField& phi,
                                 const FaceField& u, double dt, const ViscosityParams& params) {
  ViscositySystem sys;
  const FaceField& w = solids.face_fluid_fraction;
  const Index faces = grid.num_faces();
  // Unknowns: open faces of fluid cells, in increasing face id (marked in parallel: two cells
  // marking their shared face store the same 1, atomically).
  std::vector<std::uint8_t> unknown(faces, 0);
  parallel_for(static_cast<std::size_t>(grid.num_cells()), [&](std::size_t ci) {
    const CellId c = static_cast<CellId>(ci);
    if (phi[c] >= 0.0) return;
    for (const CellFace& cf : grid.cell_faces(c))
      if (w[cf.face] > 0.0)
        std::atomic_ref<std::uint8_t>(unknown[cf.face]).store(1, std::memory_order_relaxed);
  }, 8192);
  sys.row_face = parallel_collect<FaceId>(static_cast<std::size_t>(faces),
                                          [&](std::size_t f) { return unknown[f] != 0; });
  const Index n = static_cast<Index>(sys.row_face.size());
  std::vector<Index> face_row(faces, -1);
  parallel_for(static_cast<std::size_t>(n),
               [&](std::size_t row) { face_row[sys.row_face[row]] = static_cast<Index>(row); });
  const double nu_dt = params.viscosity / params.density * dt;
  std::array<bool, 4> no_slip{};
  for (int wall = kWallLeft; wall <= kWallTop; ++wall)
    no_slip[wall] = params.no_slip_walls || viscous_no_slip_wall(grid, solids, wall);
  sys.rhs.resize(n);
  parallel_for(static_cast<std::size_t>(n), [&](std::size_t row) { sys.rhs[row] = u[sys.row_face[row]]; });
  // Rows in increasing face id.
  build_csr_parallel(n, [&](Index row, CsrBuilder::RowEntries& entries) {
    const FaceId f = sys.row_face[row];
    const Vec2 xf = grid.face_center(f);
    const Axis axis = grid.face_axis(f);
    int count = 0;
    double diagonal = 1.0;
    for (FaceId nb : grid.face_neighbors(f)) {
      const double c = nu_dt / (grid.face_center(nb) - xf).squaredNorm();
      if (face_row[nb] >= 0) {
        diagonal += c;
        entries[count++] = {face_row[nb], -c};
      } else if (w[nb] <= 0.0) {
        // Dirichlet at the solid's velocity u_s, at theta d from the face rather than at the
        // closed face itself: c / theta on the diagonal, (c / theta) u_s on the right (the
        // symmetric ghost-value form, Gibou et al. 2002). With the wall at the closed face a
        // curved no-slip wall sat up to a cell outside the collider (spin-down in a circle
        // decayed as if R were 3% larger, first order).
        const SolidWall wall = solid_wall(solids, xf, grid.face_center(nb), axis);
        diagonal += c / wall.theta;
        sys.rhs[row] += c / wall.theta * wall.velocity;
      }
    }
    for (const MissingWallNeighbour& m : missing_wall_neighbours(grid, f))
      if (no_slip[m.wall]) diagonal += 2.0 * nu_dt / (m.spacing * m.spacing);
    entries[count++] = {row, diagonal};
    return count;
  }, sys.matrix);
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
