#include "solvers/density_correction.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/parallel.h"
#include "grids/grid_dispatch.h"
#include "solvers/active_fields.h"
#include "solvers/extrapolation.h"
#include "solvers/liquid_level_set.h"
#include "solvers/pressure_projection.h"
#include "transfer/advect_particles.h"

namespace tide {
namespace {

// Runs `back` when the call ends, by a return or an exception.
struct BackToBackground {
  std::function<void()> back;
  ~BackToBackground() { back(); }
};

}  // namespace

DensityCorrectionStats correct_particle_density(const Grid& grid, const SolidGeometry& solids,
                                                const DensityCorrectionParams& params,
                                                LinearSolver& solver, SimState& s) {
  DensityCorrectionStats stats;
  if (params.strength <= 0.0 || s.particles.empty()) return stats;
  bin_particles(grid, s.particles, s.bins);
  // The region: within reach of the level set, the system and the displacement's
  // extrapolation (solvers/active_fields.h).
  const ActiveRegion* region = nullptr;
  if (params.whole_grid)
    forget_active_region(s);
  else
    region = enter_active_region(grid, solids, params.surface,
                                 active_region_rings(params.extrapolation_layers),
                                 RegionFields::kLevelSetAndValid, s);
  liquid_level_set(grid, s.particles, s.bins, solids, params.surface, s.liquid_phi, region);
  PressureSystem sys =
      assemble_fluid_laplacian(grid, solids, s.liquid_phi, params.min_surface_fraction, region);
  const Index n = static_cast<Index>(sys.row_cell.size());
  if (n == 0) return stats;

  // Relative particle density at cell centres: a scatter in a fixed order (column stripes on
  // the MAC grid, bin order otherwise), so the sums do not depend on the thread count.
  // The scratch fields are at their background between calls (0, void 1, 0): a call works on
  // its region and puts them back there at its end.
  CellField& density = s.cell_density;
  fill_cells(grid, region, density, 0.0);
  auto splat = [&](const auto& g, Index p) {
    const Stencil st = g.cell_stencil(s.particles.position[p]);
    for (int k = 0; k < st.count; ++k) density[st.id[k]] += st.weight[k];
  };
  if (const auto* mac = dynamic_cast<const MacGrid*>(&grid))
    for_each_particle_in_column_stripes(*mac, s.bins, [&](Index p) { splat(*mac, p); });
  else
    for (Index p : s.bins.order) splat(grid, p);
  parallel_for_cells(grid, region, [&](CellId c) { density[c] /= params.rest_per_cell; });

  // The rest density a cell should read is 1 only where the kernel's support, the 3 x 3 block of
  // cells around it, is all liquid. The level set's radius makes the cells just beyond the
  // particles liquid too, but nothing fills them: that band is a void, and a cell whose block
  // reaches into it reads less than 1 at rest (the top layer of a resting pool, 0.875). Such a
  // cell's rest value is the kernel's mass over the non-void cells of its block. A void cell is
  // a fluid cell without particles next to a non-fluid cell (the band); an empty fluid cell
  // surrounded by fluid cells is a hole, which must be filled, and counts as liquid. (Measuring
  // the top layer against 1 pulled it down once per frame, by amounts the loose solve made vary
  // along the surface: a lattice pool then sloshed at 0.02 m/s.)
  auto holds_particles = [&](CellId c) { return s.bins.cell_start[c + 1] > s.bins.cell_start[c]; };
  std::vector<std::uint8_t>& is_void = s.cell_void;
  if (is_void.size() != static_cast<std::size_t>(grid.num_cells()) || region == nullptr)
    is_void.assign(static_cast<std::size_t>(grid.num_cells()), 1);
  FaceField& displacement = s.face_displacement;
  fill_faces(grid, region, displacement, 0.0);
  const BackToBackground restore{[&] {
    fill_cells(grid, region, density, 0.0);
    parallel_for(static_cast<std::size_t>(n),
                 [&](std::size_t row) { is_void[sys.row_cell[row]] = 1; });
    fill_faces(grid, region, displacement, 0.0);
  }};
  parallel_for(static_cast<std::size_t>(n), [&](std::size_t row) {
    const CellId c = sys.row_cell[row];
    bool next_to_non_fluid = false;
    for (const CellFace& cf : grid.cell_faces(c))
      next_to_non_fluid =
          next_to_non_fluid || (cf.neighbor != kNoCell && sys.cell_row[cf.neighbor] < 0);
    is_void[c] = !holds_particles(c) && next_to_non_fluid;
  });
  // The bilinear hat's mass in each cell of the block: 3/4 in the own cell, 1/8 on each side
  // (per axis). Beyond a domain wall the clamped kernel puts the weight on the wall's own row or
  // column, as if the particles were mirrored: an outside cell counts as its mirror image.
  const auto* mac = dynamic_cast<const MacGrid*>(&grid);
  auto rest_density = [&](CellId c) {
    if (mac == nullptr) return 1.0;  // other grids: the plain rest density
    constexpr double kHat[3] = {1.0 / 8.0, 3.0 / 4.0, 1.0 / 8.0};
    const Index i = c % mac->nx(), j = c / mac->nx();
    auto mirror = [](Index k, Index n) { return k < 0 ? 0 : (k >= n ? n - 1 : k); };
    double rest = 0.0;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const CellId b = mac->cell(mirror(i + di, mac->nx()), mirror(j + dj, mac->ny()));
        if (!is_void[b]) rest += kHat[di + 1] * kHat[dj + 1];
      }
    return rest;
  };
  const FaceField& w = solids.face_fluid_fraction;
  std::vector<std::uint8_t> interior(n, 0);
  std::vector<double> error(n, 0.0);
  parallel_for(static_cast<std::size_t>(n), [&](std::size_t row) {
    const CellId c = sys.row_cell[row];
    bool surface = false;
    for (const CellFace& cf : grid.cell_faces(c)) {
      if (w[cf.face] <= 0.0) continue;
      const CellId nb = cf.neighbor;
      surface = surface || (nb != kNoCell && sys.cell_row[nb] < 0);
    }
    error[row] = density[c] - rest_density(c);
    interior[row] = surface ? 0 : 1;
  });
  // What is corrected is the error FLIP accumulates, not the particles' sampling noise. A
  // jittered sample at rest reads d - rest with a standard deviation of 0.12 in single cells
  // (4 particles per cell). Correcting that raw error moved the particles by the noise every
  // frame, and the free surface with them: a resting pool gained kinetic energy without bound
  // (6.5-fold in 8 s; at a third of the strength it reached 0.07 m/s). So the error is averaged
  // over the 3 x 3 block with 1-2-1 weights (a sample at rest: 0.029 std), and its first
  // noise_tolerance (1.7 of those deviations) is left alone. The average takes the cell and the
  // interior fluid cells of its block: a surface cell's error says how full it is, not how
  // dense (a pool whose depth is not a whole number of cells has a half-empty top row), and
  // averaged into the layer below it, it kept a resting pool stirred. Other grids use the
  // cell's own error.
  auto block_error = [&](Index row) {
    if (mac == nullptr) return error[row];
    constexpr double kBlock[3] = {0.25, 0.5, 0.25};
    const CellId c = sys.row_cell[row];
    const Index i = c % mac->nx(), j = c / mac->nx();
    double sum = 0.0, weight = 0.0;
    for (Index dj = -1; dj <= 1; ++dj)
      for (Index di = -1; di <= 1; ++di) {
        const Index ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= mac->nx() || jj >= mac->ny()) continue;
        const Index r = sys.cell_row[mac->cell(ii, jj)];
        if (r < 0 || (r != row && !interior[r])) continue;
        sum += kBlock[di + 1] * kBlock[dj + 1] * error[r];
        weight += kBlock[di + 1] * kBlock[dj + 1];
      }
    return sum / weight;  // weight > 0: the cell itself is a fluid cell
  };
  // Nor is under-density read where the kernel's support, the 3 x 3 block, touches a collider
  // (a node of the block inside one, on the MAC grid). A cell the collider cuts holds liquid in
  // its open part only, but the rest value counts it as a whole cell, so it and its neighbours
  // read low at rest. Correcting that packed particles against the collider, and against a
  // moving one it took up what the solid displaced: a piston wave maker's waves came out a
  // third too low (apps/validation/wave_maker.h). Domain walls lie on cell faces and cut
  // nothing. What it costs: under-density within about a cell and a half of a collider is never
  // corrected (the spin-down's error grew from 2.5% to 3.6%); weighting the rest value by each
  // cell's open area would correct both signs there. A collider thinner than a cell that covers
  // no node is not seen. Other grids are not checked yet (their rest value is the plain 1).
  auto block_touches_collider = [&](Index row) {
    if (mac == nullptr || !solids.has_colliders()) return false;
    const CellId c = sys.row_cell[row];
    const Index i = c % mac->nx(), j = c / mac->nx();
    for (Index nj = std::max<Index>(j - 1, 0); nj <= std::min<Index>(j + 2, mac->ny()); ++nj)
      for (Index ni = std::max<Index>(i - 1, 0); ni <= std::min<Index>(i + 2, mac->nx()); ++ni)
        if (solids.collider_phi_nodes[mac->node(ni, nj)] < 0.0) return true;
    return false;
  };
  const double tolerance = params.noise_tolerance;
  parallel_for(static_cast<std::size_t>(n), [&](std::size_t row) {
    const double e = block_error(static_cast<Index>(row));
    double corrected = e > tolerance ? e - tolerance : (e < -tolerance ? e + tolerance : 0.0);
    if (corrected < 0.0 && (!interior[row] || block_touches_collider(static_cast<Index>(row))))
      corrected = 0.0;
    sys.rhs[static_cast<Index>(row)] =
        params.strength * grid.cell_volume(sys.row_cell[row]) * corrected;
  });
  const double interior_sum = parallel_sum(static_cast<std::size_t>(n), [&](std::size_t row) {
    return interior[row] ? density[sys.row_cell[row]] : 0.0;
  });
  const double interior_count = parallel_sum(
      static_cast<std::size_t>(n), [&](std::size_t row) { return interior[row] ? 1.0 : 0.0; });
  stats.mean_interior_density = interior_count > 0 ? interior_sum / interior_count : 0.0;
  make_rhs_consistent(sys);

  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  stats.solve = solver.solve(sys.matrix, pressure_layout(grid, solids, sys), sys.rhs, q);

  // Displacement -grad q on faces, extended a little into air, then interpolated at particles.
  subtract_cell_gradient(grid, solids, s.liquid_phi, sys, params.min_surface_fraction, q, 1.0,
                         displacement, s.face_valid, nullptr, region);
  extrapolate_velocity(grid, params.extrapolation_layers, s.face_valid, displacement, region);
  for (FaceId f : solids.wall_faces) displacement[f] = 0.0;
  const double h = grid.min_cell_size();
  // Paths swept against the colliders (as after advection): half a cell is enough to carry a
  // particle at a one-cell wall's face to its middle, from where a plain push-out may pick
  // either side.
  if (solids.has_colliders()) s.start_positions = s.particles.position;
  with_concrete_grid(grid, [&](const auto& g) {
    stats.max_displacement = parallel_max(s.particles.size(), 0.0, [&](std::size_t p) {
      Vec2& x = s.particles.position[p];
      Vec2 dx(g.face_stencil(Axis::kX, x).apply(displacement),
              g.face_stencil(Axis::kY, x).apply(displacement));
      // A displacement is a correction, never a jump: at most half a cell per call.
      const double len = dx.norm();
      if (len > 0.5 * h) dx *= 0.5 * h / len;
      x += dx;
      return dx.norm();
    });
  });
  if (solids.has_colliders())
    keep_particles_in_fluid_domain(grid, solids, 1e-3 * h, s.start_positions, s.particles);
  else
    keep_particles_in_fluid_domain(grid, solids, 1e-3 * h, s.particles);
  return stats;
}

}  // namespace tide
