// The liquid signed distance from particles (solvers/liquid_level_set.h), against a brute-force
// min over all particles, and the hashed (generic-grid) variant against the MAC one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/particle_seeding.h"
#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/liquid_level_set.h"
#include "transfer/particle_bins.h"

namespace tide {
namespace {

const Box2 kUnit{Vec2(0.0, 0.0), Vec2(1.0, 1.0)};

// A pool, a drop, and a sprinkle of isolated particles (thin features and lone droplets, where
// the distance field is far from the deep-interior case).
Particles test_particles(const MacGrid& grid, const std::vector<Shape>& colliders = {}) {
  Particles p;
  seed_particles(grid.domain(), grid.spacing(),
                 {{Shape::box(Vec2(0.0, 0.0), Vec2(1.0, 0.27))},
                  {Shape::circle(Vec2(0.4, 0.62), 0.17)}},
                 colliders, {.per_cell = 4, .pattern = SeedingPattern::kJittered, .seed = 5}, p);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(0.02, 0.98);
  for (int k = 0; k < 40; ++k) {
    const Vec2 x(u(rng), u(rng));
    bool inside = false;
    for (const Shape& s : colliders) inside = inside || s.signed_distance(x) <= 0.0;
    if (!inside) p.push_back(x, Vec2::Zero());
  }
  return p;
}

// Radii in cells, given explicitly: the seed's 1.2 / sqrt(2) for the nearest-particle rule and
// the documented 1.2 for Zhu & Bridson's averaged reconstruction (the default method).
constexpr double kSeedNearestRadius = 1.2 / 1.4142135623730951;
const LiquidSurfaceParams kNearest{.method = SurfaceMethod::kNearest,
                                   .radius = kSeedNearestRadius};
const LiquidSurfaceParams kAveraged{.method = SurfaceMethod::kAveraged, .radius = 1.2};

// min_p |x_c - x_p| for every cell, by brute force.
std::vector<double> brute_force_distance(const Grid& grid, const Particles& p) {
  std::vector<double> d(grid.num_cells(), 1e30);
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    const Vec2 xc = grid.cell_center(c);
    for (const Vec2& x : p.position) d[c] = std::min(d[c], (x - xc).norm());
  }
  return d;
}

// Zhu & Bridson's phi for every cell, by brute force over all particles:
// |x_c - xbar| - r, xbar the k = (1 - d^2/R^2)^3 weighted mean of particles within R = 2 h,
// and 2.5 h - r where no particle is within R.
// The kernel mean over every particle and its mirror images across the four walls and the
// four corners of the domain (the header: walls are not air).
std::vector<double> brute_force_averaged(const Grid& grid, const Particles& p, double radius) {
  const double h = grid.min_cell_size(), R = 2.0 * h;
  const Box2 b = grid.domain();
  std::vector<double> phi(grid.num_cells());
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    const Vec2 xc = grid.cell_center(c);
    Vec2 sum = Vec2::Zero();
    double total = 0.0;
    for (const Vec2& particle : p.position) {
      for (double ix : {particle.x(), 2 * b.min.x() - particle.x(), 2 * b.max.x() - particle.x()})
        for (double iy : {particle.y(), 2 * b.min.y() - particle.y(), 2 * b.max.y() - particle.y()}) {
          const Vec2 x(ix, iy);
          const double s2 = (x - xc).squaredNorm() / (R * R);
          if (s2 >= 1.0) continue;
          const double k = std::pow(1.0 - s2, 3);
          sum += k * x;
          total += k;
        }
    }
    phi[c] = total > 0.0 ? (xc - sum / total).norm() - radius * h : 2.5 * h - radius * h;
  }
  return phi;
}

// Distance from cell c's centre to the nearest particle inside c.
double own_nearest_distance(const MacGrid& grid, const Particles& p, const ParticleBins& bins,
                            CellId c) {
  double own = 1e30;
  for (Index k : bins.particles_in(c)) own = std::min(own, (p.position[k] - grid.cell_center(c)).norm());
  return own;
}

// The header's "deep" cells: the cell and its 8 neighbours hold particles (outside the domain
// counts as occupied).
std::vector<bool> deep_cells(const MacGrid& grid, const ParticleBins& bins) {
  auto occupied = [&](Index i, Index j) {
    if (i < 0 || j < 0 || i >= grid.nx() || j >= grid.ny()) return true;
    return !bins.particles_in(grid.cell(i, j)).empty();
  };
  std::vector<bool> deep(grid.num_cells(), false);
  for (Index j = 0; j < grid.ny(); ++j)
    for (Index i = 0; i < grid.nx(); ++i) {
      bool all = true;
      for (Index dj = -1; dj <= 1; ++dj)
        for (Index di = -1; di <= 1; ++di) all = all && occupied(i + di, j + dj);
      deep[grid.cell(i, j)] = all;
    }
  return deep;
}

TEST(LiquidLevelSet, NearestMatchesTheBruteForceDistanceOutsideTheDeepInterior) {
  // Contract (kNearest): phi = min(d, 2.5 h) - r, d the distance to the nearest particle, for
  // every cell that is not deep; in particular exact (1e-12) within 1.5 cells of a particle.
  const MacGrid grid(kUnit, 32, 32);
  const Particles p = test_particles(grid);
  ParticleBins bins;
  bin_particles(grid, p, bins);
  CellField phi;
  liquid_level_set(grid, p, bins, build_solid_geometry(grid, {}), kNearest, phi);
  ASSERT_EQ(phi.size(), grid.num_cells());
  const double h = grid.min_cell_size();
  const double r = kSeedNearestRadius * h;
  EXPECT_NEAR(r, 1.2 * h / std::sqrt(2.0), 1e-15);
  const std::vector<double> d = brute_force_distance(grid, p);
  const std::vector<bool> deep = deep_cells(grid, bins);
  int near = 0, deep_count = 0;
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    if (deep[c]) {
      ++deep_count;
      continue;
    }
    EXPECT_NEAR(phi[c], std::min(d[c], 2.5 * h) - r, 1e-12) << c;
    if (d[c] < 1.5 * h) ++near;
  }
  EXPECT_GT(near, 200);
  EXPECT_GT(deep_count, 200);
}

TEST(LiquidLevelSet, NearestSignIsNegativeExactlyWhereAParticleIsWithinTheRadius) {
  // For every cell, deep ones included; deep cells hold the distance to the cell's own nearest
  // particle minus r (documented), which is negative and never below the true value.
  const MacGrid grid(kUnit, 32, 32);
  const Particles p = test_particles(grid);
  ParticleBins bins;
  bin_particles(grid, p, bins);
  CellField phi;
  liquid_level_set(grid, p, bins, build_solid_geometry(grid, {}), kNearest, phi);
  const double r = kSeedNearestRadius * grid.min_cell_size();
  const std::vector<double> d = brute_force_distance(grid, p);
  const std::vector<bool> deep = deep_cells(grid, bins);
  int liquid = 0;
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    EXPECT_EQ(phi[c] < 0.0, d[c] < r) << c;
    liquid += phi[c] < 0.0;
    if (deep[c]) {
      const double own = own_nearest_distance(grid, p, bins, c);
      EXPECT_NEAR(phi[c], own - r, 1e-12) << c;
      EXPECT_GE(phi[c], d[c] - r - 1e-15) << c;
    }
  }
  EXPECT_GT(liquid, 300);
}

// Cells three times as wide as tall, each holding one particle near a corner, 1.42 h_y from
// its centre (h_y the smaller side): every cell is surrounded by liquid and must be liquid. The
// deep-interior shortcut assumed a particle of the cell within 0.71 h of the centre; here it
// is not, and the cells came out as air with either method.
TEST(LiquidLevelSet, DeepCellsAreLiquidOnCellsOfAnyAspect) {
  const MacGrid grid(kUnit, 12, 36);
  const Vec2 h = grid.spacing();
  Particles p;
  for (CellId c = 0; c < grid.num_cells(); ++c)
    p.push_back(grid.cell_center(c) + 0.45 * h, Vec2::Zero());
  ParticleBins bins;
  bin_particles(grid, p, bins);
  const std::vector<bool> deep = deep_cells(grid, bins);
  ASSERT_EQ(std::count(deep.begin(), deep.end(), true), grid.num_cells());
  for (const LiquidSurfaceParams& method : {kNearest, kAveraged}) {
    CellField phi;
    liquid_level_set(grid, p, bins, build_solid_geometry(grid, {}), method, phi);
    int air = 0;
    for (CellId c = 0; c < grid.num_cells(); ++c) air += !(phi[c] < 0.0);
    EXPECT_EQ(air, 0) << (method.method == SurfaceMethod::kNearest ? "nearest" : "averaged");
  }
}

TEST(LiquidLevelSet, AveragedMatchesTheBruteForceKernelMeanOutsideTheDeepInterior) {
  // Contract (kAveraged, the default): exact (1e-12) on every non-deep cell; deep cells are
  // negative and hold the distance to the cell's own nearest particle minus r.
  const MacGrid grid(kUnit, 32, 32);
  const Particles p = test_particles(grid);
  ParticleBins bins;
  bin_particles(grid, p, bins);
  CellField phi;
  liquid_level_set(grid, p, bins, build_solid_geometry(grid, {}), kAveraged, phi);
  const double h = grid.min_cell_size();
  const double r = kAveraged.radius * h;
  const std::vector<double> want = brute_force_averaged(grid, p, kAveraged.radius);
  const std::vector<double> d = brute_force_distance(grid, p);
  const std::vector<bool> deep = deep_cells(grid, bins);
  int near = 0, liquid = 0;
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    if (deep[c]) {
      const double own = own_nearest_distance(grid, p, bins, c);
      EXPECT_LT(phi[c], 0.0) << c;
      EXPECT_NEAR(phi[c], own - r, 1e-12) << c;
      continue;
    }
    EXPECT_NEAR(phi[c], want[c], 1e-12) << c;
    near += d[c] < 1.5 * h;
    liquid += phi[c] < 0.0;
  }
  EXPECT_GT(near, 200);
  EXPECT_GT(liquid, 100);  // non-deep liquid cells: the surface layer and thin features
}

TEST(LiquidLevelSetHashed, AgreesWithTheMacFieldNearTheFluid) {
  // For both reconstructions, compared on the cells the projection reads: non-deep cells
  // within 1.5 cells of a particle, and cells sharing a face with a liquid cell (the ghost-
  // fluid neighbours). Both are exact there, so they agree to 1e-12; on deep cells the MAC
  // variant only guarantees the sign (checked everywhere).
  const MacGrid grid(kUnit, 32, 32);
  const Particles p = test_particles(grid);
  ParticleBins bins;
  bin_particles(grid, p, bins);
  const double h = grid.min_cell_size();
  const std::vector<double> d = brute_force_distance(grid, p);
  const std::vector<bool> deep = deep_cells(grid, bins);
  for (const LiquidSurfaceParams& params : {kNearest, kAveraged}) {
    SCOPED_TRACE(params.method == SurfaceMethod::kNearest ? "nearest" : "averaged");
    CellField phi_mac, phi_hash;
    liquid_level_set(grid, p, bins, build_solid_geometry(grid, {}), params, phi_mac);
    liquid_level_set_hashed(grid, p, bins, params, phi_hash);
    ASSERT_EQ(phi_hash.size(), grid.num_cells());
    std::vector<bool> compare(grid.num_cells(), false);
    for (CellId c = 0; c < grid.num_cells(); ++c) {
      if (d[c] < 1.5 * h) compare[c] = true;
      if (phi_mac[c] < 0.0)
        for (const CellFace& cf : grid.cell_faces(c)) {
          const CellId n = cf.neighbor;
          if (n != kNoCell) compare[n] = true;
        }
    }
    int compared = 0;
    for (CellId c = 0; c < grid.num_cells(); ++c) {
      EXPECT_EQ(phi_hash[c] < 0.0, phi_mac[c] < 0.0) << c;
      if (!compare[c] || deep[c]) continue;
      EXPECT_NEAR(phi_hash[c], phi_mac[c], 1e-12) << c;
      ++compared;
    }
    EXPECT_GT(compared, 250);
  }
}

TEST(LiquidLevelSet, ExtendsTheLiquidIntoOpenColliderCells) {
  // A circle collider standing out of the pool (top 0.27 m, collider to 0.33 m), where liquid
  // meets it at the surface. Cells whose centre is inside the collider, that have an open
  // face to a liquid cell and are not liquid themselves get phi = -h/2; every other cell keeps
  // the value of the solid-free computation (same particles, same bins) bitwise.
  const MacGrid grid(kUnit, 32, 32);
  const std::vector<Shape> colliders = {Shape::circle(Vec2(0.63, 0.22), 0.11)};
  const SolidGeometry solids = build_solid_geometry(grid, colliders);
  ASSERT_FALSE(solids.cut_solid_cells.empty());
  const Particles p = test_particles(grid, colliders);
  ParticleBins bins;
  bin_particles(grid, p, bins);
  for (const LiquidSurfaceParams& params : {kNearest, kAveraged}) {
    SCOPED_TRACE(params.method == SurfaceMethod::kNearest ? "nearest" : "averaged");
    CellField plain, extended;
    liquid_level_set(grid, p, bins, build_solid_geometry(grid, {}), params, plain);
    liquid_level_set(grid, p, bins, solids, params, extended);
    std::vector<bool> expect_extended(grid.num_cells(), false);
    int count = 0;
    for (CellId c : solids.cut_solid_cells) {
      if (plain[c] < 0.0) continue;
      for (const CellFace& cf : grid.cell_faces(c)) {
        const CellId n = cf.neighbor;
        if (n != kNoCell && solids.face_fluid_fraction[cf.face] > 0.0 && plain[n] < 0.0) {
          expect_extended[c] = true;
          ++count;
          break;
        }
      }
    }
    EXPECT_GE(count, 2);  // the check below is not vacuous
    for (CellId c = 0; c < grid.num_cells(); ++c) {
      if (expect_extended[c])
        EXPECT_EQ(extended[c], -0.5 * grid.min_cell_size()) << c;
      else
        EXPECT_EQ(extended[c], plain[c]) << c;
    }
  }
}

// Regression (fixed: the hashed band now grows 4 face rings): liquid_level_set_hashed is documented
// as "the same field" as the MAC path, which is exact wherever the nearest particle is closer
// than 2.5 h. The hashed path only visits cells within 3 *face* rings (Manhattan distance <= 3)
// of an occupied cell, so a cell at diagonal offset (2, 2) from the only nearby particle's cell
// (Manhattan 4) keeps the clamped 2.5 h - r although the particle can be as close as
// sqrt(2) * 1.5 h = 2.12 h. Minimal case: one particle at (2.95, 2.95) h on an 8 x 8 grid; cell
// (4, 4) is 2.19 h away: MAC 2.19 h - r = 1.343 h, hashed 2.5 h - r = 1.651 h. Only kNearest is
// affected (the averaged kernel has radius 2 h < 2.12 h). The projection never reads such a cell
// (face neighbours of liquid cells are within Manhattan 3), so the ghost-fluid fractions are
// unaffected, but the documented field is not.
TEST(LiquidLevelSetHashed, NearestIsTheSameFieldAsTheMacPathWithinTwoAndAHalfCells) {
  const MacGrid grid(Box2{Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, 8, 8);
  const double h = grid.min_cell_size();
  Particles p;
  p.push_back(Vec2(2.95 * h, 2.95 * h), Vec2::Zero());
  ParticleBins bins;
  bin_particles(grid, p, bins);
  CellField phi_mac, phi_hash;
  liquid_level_set(grid, p, bins, build_solid_geometry(grid, {}), kNearest, phi_mac);
  liquid_level_set_hashed(grid, p, bins, kNearest, phi_hash);
  const double r = kSeedNearestRadius * h;
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    const double d = (grid.cell_center(c) - p.position[0]).norm();
    const double want = std::min(d, 2.5 * h) - r;
    EXPECT_NEAR(phi_mac[c], want, 1e-12) << c;
    EXPECT_NEAR(phi_hash[c], want, 1e-12)
        << "hashed level set misses diagonal cells; cell (" << c % 8 << ", " << c / 8
        << "), d = " << d / h << " h";
  }
}

// A flat pool seeded with the default (jittered) pattern must reconstruct flat: the surface
// height (the zero crossing between cell centres, as the ghost fluid places it) varies between
// columns by less than 2% of a cell (std; 1.0% measured at 200 x 200, against 8.7% when the
// jitter also ran across the boundary) and by at most 5% anywhere, and its mean is the lattice
// pool's (0.87 h above the particles' top, the kernel mean's offset).
TEST(LiquidLevelSet, JitteredFlatPoolReconstructsAFlatSurface) {
  const MacGrid grid(Box2{Vec2(0.0, 0.0), Vec2(2.0, 2.0)}, 200, 200);
  const double h = grid.min_cell_size();
  Particles p;
  seed_particles(grid.domain(), grid.spacing(), {{Shape::box(Vec2(0.0, 0.0), Vec2(2.0, 0.5))}},
                 {}, {.per_cell = 4, .pattern = SeedingPattern::kJittered, .seed = 1}, p);
  ParticleBins bins;
  bin_particles(grid, p, bins);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  CellField phi;
  liquid_level_set(grid, p, bins, solids, kAveraged, phi);
  std::vector<double> height;
  for (Index i = 10; i < 190; ++i)  // away from the side walls
    for (Index j = 40; j < 60; ++j) {
      const double below = phi[grid.cell(i, j)], above = phi[grid.cell(i, j + 1)];
      if (below < 0.0 && above >= 0.0) {
        height.push_back(grid.cell_center(grid.cell(i, j)).y() + h * below / (below - above));
        break;
      }
    }
  ASSERT_EQ(height.size(), 180u);
  double mean = 0.0;
  for (double y : height) mean += y / height.size();
  double var = 0.0, worst = 0.0;
  for (double y : height) {
    var += (y - mean) * (y - mean) / height.size();
    worst = std::max(worst, std::abs(y - mean));
  }
  // The known answer for the mean: the same pool seeded on the lattice (the strata centres the
  // jitter is centred on), its phi by brute force, on a strip 12 cells wide with the same cells
  // (the side walls' mirror images make its sheet of particles infinite).
  const MacGrid strip(Box2{Vec2(0.0, 0.0), Vec2(0.12, 1.0)}, 12, 100);
  Particles lattice;
  seed_particles(strip.domain(), strip.spacing(), {{Shape::box(Vec2(0.0, 0.0), Vec2(0.12, 0.5))}},
                 {}, {.per_cell = 4, .pattern = SeedingPattern::kLattice, .seed = 1}, lattice);
  const std::vector<double> exact = brute_force_averaged(strip, lattice, kAveraged.radius);
  double lattice_height = 0.0;
  for (Index j = 40; j < 60; ++j) {
    const double below = exact[strip.cell(6, j)], above = exact[strip.cell(6, j + 1)];
    if (below < 0.0 && above >= 0.0) {
      lattice_height = strip.cell_center(strip.cell(6, j)).y() + h * below / (below - above);
      break;
    }
  }
  std::printf("surface height: mean %.4f m (lattice %.4f m), std %.4f h, largest deviation %.4f h\n",
              mean, lattice_height, std::sqrt(var) / h, worst / h);
  ASSERT_GT(lattice_height, 0.5);
  // The jitter is centred on the lattice points, so the mean height is the lattice's to first
  // order in the jitter. The kernel mean is not linear in the positions: the second order is
  // about the jitter's variance over the kernel radius, (h^2 / 48) / (2 h) = 0.01 h (measured
  // 0.0055 h; the columns' scatter of the mean, std / sqrt(180), is under 0.001 h).
  EXPECT_NEAR(mean, lattice_height, 0.02 * h);
  EXPECT_LT(std::sqrt(var), 0.02 * h);
  EXPECT_LT(worst, 0.05 * h);
}

}  // namespace
}  // namespace tide
