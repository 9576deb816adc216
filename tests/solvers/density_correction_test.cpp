// correct_particle_density: particles at the rest density stay where they are; an over-dense
// clump is spread back towards the rest density.

#include <gtest/gtest.h>

#include <cmath>

#include "core/particle_seeding.h"
#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/density_correction.h"
#include "solvers/linear_solver_registry.h"
#include "transfer/particle_bins.h"

namespace tide {
namespace {

const Box2 kUnit{Vec2(0.0, 0.0), Vec2(1.0, 1.0)};

// A pool below y = 0.5 on the regular lattice, 4 per cell, in a 32 x 32 closed box.
SimState lattice_pool(const MacGrid& grid) {
  SimState s;
  seed_particles(grid.domain(), grid.spacing(), {{Shape::box(Vec2(-1.0, -1.0), Vec2(2.0, 0.5))}},
                 {}, {.per_cell = 4, .pattern = SeedingPattern::kLattice}, s.particles);
  return s;
}

// The relative density of every cell, by brute force (bilinear cell-centre weights, clamped at
// the walls as the grid's cell stencil is), and the mean |d - 1| over the cells whose 3 x 3
// block lies inside `box` of cell indices.
double mean_density_error(const MacGrid& grid, const Particles& p, Index i0, Index i1, Index j0,
                          Index j1) {
  CellField d = CellField::Zero(grid.num_cells());
  for (const Vec2& x : p.position) {
    const Stencil st = grid.cell_stencil(x);
    for (int k = 0; k < st.count; ++k) d[st.id[k]] += st.weight[k] / 4.0;
  }
  double sum = 0.0;
  int n = 0;
  for (Index j = j0; j <= j1; ++j)
    for (Index i = i0; i <= i1; ++i, ++n) sum += std::abs(d[grid.cell(i, j)] - 1.0);
  return sum / n;
}

DensityCorrectionStats correct(const MacGrid& grid, SimState& s,
                               std::vector<Shape> colliders = {}) {
  const SolidGeometry solids = build_solid_geometry(grid, std::move(colliders));
  auto solver = make_linear_solver(
      LinearSolverConfig{.name = "mic0", .tolerance = 1e-2, .max_iterations = 1000});
  DensityCorrectionParams params;  // strength 1, 4 per cell, the default surface
  return correct_particle_density(grid, solids, params, *solver, s);
}

// A lattice pool is at the rest density everywhere: nothing may move, the top layer included.
// Its cells read d = 1 except the top layer of particles, whose kernels reach the empty band of
// cells that the level set's radius adds above them: d = 0.875 there, which is that layer's
// rest value (7/8 of the kernel's mass lies in cells that hold liquid). (Measured against 1,
// the layer was pulled down once per call, by amounts that the loose solve varied along the
// surface: the resting pool then sloshed at 0.02 m/s.)
TEST(DensityCorrection, LatticePoolAtRestDensityDoesNotMove) {
  const MacGrid grid(kUnit, 32, 32);
  SimState s = lattice_pool(grid);
  const std::vector<Vec2> before = s.particles.position;
  const DensityCorrectionStats stats = correct(grid, s);
  EXPECT_LT(stats.max_displacement, 1e-9 * grid.min_cell_size());
  double moved = 0.0;
  for (std::size_t i = 0; i < before.size(); ++i)
    moved = std::max(moved, (s.particles.position[i] - before[i]).norm());
  EXPECT_LT(moved, 1e-9 * grid.min_cell_size());
}

// A pool whose depth is not a whole number of cells has a half-full top row of cells. That row
// is a surface row, under-dense by its emptiness, not by any drift: nothing may move (the row's
// error must not leak into the block averages of the full layer below it).
TEST(DensityCorrection, HalfFullTopRowOfALatticePoolDoesNotMove) {
  const MacGrid grid(kUnit, 32, 32);
  SimState s;
  const double h = grid.min_cell_size();
  seed_particles(grid.domain(), grid.spacing(), {{Shape::box(Vec2(-1.0, -1.0), Vec2(2.0, 0.5 + h / 3))}},
                 {}, {.per_cell = 4, .pattern = SeedingPattern::kLattice}, s.particles);
  const std::vector<Vec2> before = s.particles.position;
  correct(grid, s);
  double moved = 0.0;
  for (std::size_t i = 0; i < before.size(); ++i)
    moved = std::max(moved, (s.particles.position[i] - before[i]).norm());
  EXPECT_LT(moved, 1e-9 * h);
}

// A collider whose side cuts a column of cells a third of the way across: those cells hold
// liquid in their open two thirds only, which the rest value (counting a cell that holds
// particles as full) cannot know, so they and their neighbours read under-dense at rest. Only
// over-density is corrected where the 3 x 3 block touches a collider, so the pool stays still.
// (Before, particles were packed against the collider, 0.48 of a cell in one call; against a
// piston wave maker that took up a third of the stroke, apps/validation/wave_maker.h.)
TEST(DensityCorrection, LatticePoolBesideACollidersCutCellsDoesNotMove) {
  const MacGrid grid(kUnit, 32, 32);
  const double h = grid.min_cell_size();
  const Shape wall = Shape::box(Vec2(-1.0, -1.0), Vec2(10 * h + h / 3, 2.0));
  SimState s;
  seed_particles(grid.domain(), grid.spacing(), {{Shape::box(Vec2(-1.0, -1.0), Vec2(2.0, 0.5))}},
                 {wall}, {.per_cell = 4, .pattern = SeedingPattern::kLattice}, s.particles);
  const std::vector<Vec2> before = s.particles.position;
  const DensityCorrectionStats stats = correct(grid, s, {wall});
  double moved = 0.0;
  for (std::size_t i = 0; i < before.size(); ++i)
    moved = std::max(moved, (s.particles.position[i] - before[i]).norm());
  EXPECT_LT(moved, 1e-9 * h);
  EXPECT_LT(stats.max_displacement, 1e-9 * h);
}

// A jittered pool is at rest too; its density differs from cell to cell only by the sampling
// (0.12 std in single cells, 0.029 over a block), which the correction must leave alone: no
// particle moves 5% of a cell (0.023 measured), and it is the tolerance that keeps them still
// (0.072 without it).
TEST(DensityCorrection, JitteredPoolAtRestIsNotStirred) {
  const MacGrid grid(kUnit, 64, 64);
  auto largest_move = [&](double noise_tolerance) {
    SimState s;
    seed_particles(grid.domain(), grid.spacing(),
                   {{Shape::box(Vec2(-1.0, -1.0), Vec2(2.0, 0.5))}}, {},
                   {.per_cell = 4, .pattern = SeedingPattern::kJittered, .seed = 3}, s.particles);
    const SolidGeometry solids = build_solid_geometry(grid, {});
    auto solver = make_linear_solver(
        LinearSolverConfig{.name = "mic0", .tolerance = 1e-2, .max_iterations = 1000});
    DensityCorrectionParams params;
    params.noise_tolerance = noise_tolerance;
    return correct_particle_density(grid, solids, params, *solver, s).max_displacement /
           grid.min_cell_size();
  };
  const double with_tolerance = largest_move(DensityCorrectionParams{}.noise_tolerance);
  const double without = largest_move(0.0);
  std::printf("largest move %.4f cells (%.4f with no tolerance)\n", with_tolerance, without);
  EXPECT_LT(with_tolerance, 0.05);
  EXPECT_GT(without, 2.0 * with_tolerance);
}

// The particles of a 4 x 4-cell block in the middle of the pool are pulled 30% of the way
// towards its centre: the block is over-dense, its rim under-dense. The correction works on the
// block-averaged error and leaves its first 5% alone (the header), so one call (strength 1)
// removes a third of the mean density error over the interior, three calls (three frames) at
// least half, and no call moves a particle more than the half cell it allows. (Before the block
// average one call removed half; it also stirred every jittered pool, as the test below shows.)
TEST(DensityCorrection, OverDenseClumpIsSpreadBackTowardsTheRestDensity) {
  const MacGrid grid(kUnit, 32, 32);
  SimState s = lattice_pool(grid);
  const double h = grid.min_cell_size();
  const Vec2 centre(16 * h, 8 * h);
  for (Vec2& x : s.particles.position)
    if (std::abs(x.x() - centre.x()) < 2 * h && std::abs(x.y() - centre.y()) < 2 * h)
      x = centre + 0.7 * (x - centre);
  const double error_before = mean_density_error(grid, s.particles, 4, 27, 2, 12);
  ASSERT_GT(error_before, 0.02);
  double largest_move = 0.0;
  std::vector<double> error_after;
  for (int call = 0; call < 3; ++call) {
    largest_move = std::max(largest_move, correct(grid, s).max_displacement);
    error_after.push_back(mean_density_error(grid, s.particles, 4, 27, 2, 12));
  }
  std::printf("mean |d - 1|: %.4f before, %.4f / %.4f / %.4f after 1 / 2 / 3 calls; largest move "
              "%.3f cells\n",
              error_before, error_after[0], error_after[1], error_after[2], largest_move / h);
  EXPECT_LT(error_after[0], (2.0 / 3.0) * error_before);
  EXPECT_LT(error_after[2], 0.5 * error_before);
  EXPECT_LE(largest_move, 0.5 * h + 1e-12);
  EXPECT_GT(largest_move, 0.0);
}

}  // namespace
}  // namespace tide
