#include "solvers/liquid_level_set.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/parallel.h"
#include "core/point_hash_grid.h"
#include "grids/mac_grid.h"

namespace tide {
namespace {

constexpr double kExactRangeCells = 2.5;  // phi is exact up to this distance (in cells)
constexpr double kKernelRadiusCells = 2.0;  // R of the averaged reconstruction

// phi at x from the particles that for_each_candidate visits (a superset of those within
// 2.5 h of x). far: the value where no particle is in range. The averaged kernel also counts
// the mirror images of the particles across the domain walls: a wall is not air, and without
// them the kernel, cut off by the wall, would pull xbar away from it and lower the surface
// next to every wall (a resting pool would then slosh).
template <class ForEachCandidate>
double surface_distance(const Vec2& x, const Particles& particles, const LiquidSurfaceParams& sp,
                        const Box2& walls, double h, ForEachCandidate&& for_each_candidate) {
  const double r = sp.radius_cells() * h;
  const double far = kExactRangeCells * h;
  if (sp.method == SurfaceMethod::kNearest) {
    // Mirror images never come closer than the particle itself (both sit inside the walls).
    double best2 = far * far;
    for_each_candidate([&](Index p) {
      best2 = std::min(best2, (particles.position[p] - x).squaredNorm());
    });
    return std::sqrt(best2) - r;
  }
  const double radius = kKernelRadiusCells * h;
  const double inv_r2 = 1.0 / (radius * radius);
  Vec2 weighted = Vec2::Zero();
  double total = 0.0;
  auto add = [&](const Vec2& y) {
    const double s2 = (y - x).squaredNorm() * inv_r2;
    if (s2 >= 1.0) return;
    const double k = (1.0 - s2) * (1.0 - s2) * (1.0 - s2);
    weighted += k * y;
    total += k;
  };
  // Which walls are within the kernel radius of x (images across the others cannot reach x).
  const bool near_x[2] = {x.x() - walls.min.x() < radius, walls.max.x() - x.x() < radius};
  const bool near_y[2] = {x.y() - walls.min.y() < radius, walls.max.y() - x.y() < radius};
  const bool any_wall = near_x[0] || near_x[1] || near_y[0] || near_y[1];
  for_each_candidate([&](Index p) {
    const Vec2& y = particles.position[p];
    add(y);
    if (!any_wall) return;
    double mx[3] = {y.x(), 0.0, 0.0}, my[3] = {y.y(), 0.0, 0.0};
    int nxs = 1, nys = 1;
    if (near_x[0]) mx[nxs++] = 2.0 * walls.min.x() - y.x();
    if (near_x[1]) mx[nxs++] = 2.0 * walls.max.x() - y.x();
    if (near_y[0]) my[nys++] = 2.0 * walls.min.y() - y.y();
    if (near_y[1]) my[nys++] = 2.0 * walls.max.y() - y.y();
    for (int a = 0; a < nxs; ++a)
      for (int b = 0; b < nys; ++b)
        if (a > 0 || b > 0) add(Vec2(mx[a], my[b]));
  });
  return total > 0.0 ? (x - weighted / total).norm() - r : far - r;
}

void level_set_mac(const MacGrid& grid, const Particles& particles, const ParticleBins& bins,
                   const LiquidSurfaceParams& sp, const ActiveRegion* region, CellField& phi) {
  const double h = grid.min_cell_size();
  const double r = sp.radius_cells() * h;
  const Index nx = grid.nx(), ny = grid.ny();
  // The farthest a point of a cell is from its centre: 0.71 h on square cells, more on cells of
  // another aspect (h is the smaller side).
  const double corner = 0.5 * grid.spacing().norm();
  // The band: the cells within kLiquidBandCells (2) of an occupied cell, each listed once, in
  // increasing id. With a region (which holds the band) its cells are tested: a cell is in the
  // band when a particle is in its 5 x 5 block, each of whose rows is one run of the bins'
  // order. Without one, every occupied cell marks its block, in parallel (a cell marked twice
  // gets the same 1: atomic stores, no race), and the marks are collected in order; the loops
  // read the bins and the marks through local pointers: a byte store may alias anything, so
  // through the containers every store reloaded their sizes and data (the level set took 22%
  // longer on the water drop).
  constexpr Index kBand = kLiquidBandCells;
  const Index* const start = bins.cell_start.data();
  std::vector<CellId> band;
  if (region != nullptr) {
    band = collect_cells(grid, region, [&](CellId c) {
      const Index i = c % nx, j = c / nx;
      const Index i0 = std::max<Index>(0, i - kBand), i1 = std::min(nx - 1, i + kBand);
      for (Index jj = std::max<Index>(0, j - kBand); jj <= std::min(ny - 1, j + kBand); ++jj)
        if (start[nx * jj + i1 + 1] > start[nx * jj + i0]) return true;
      return false;
    });
  } else {
    std::vector<std::uint8_t> mark(grid.num_cells(), 0);
    std::uint8_t* const marks = mark.data();
    const CellId* const occupied_cells = bins.occupied.data();
    parallel_for(bins.occupied.size(), [=](std::size_t k) {
      const CellId c = occupied_cells[k];
      const Index i = c % nx, j = c / nx;
      const Index i0 = std::max<Index>(0, i - kBand), i1 = std::min(nx - 1, i + kBand);
      for (Index jj = std::max<Index>(0, j - kBand); jj <= std::min(ny - 1, j + kBand); ++jj)
        for (Index ii = i0; ii <= i1; ++ii)
          std::atomic_ref<std::uint8_t>(marks[ii + nx * jj]).store(1, std::memory_order_relaxed);
    }, 4096);
    band = parallel_collect_marked<CellId>(marks, static_cast<std::size_t>(grid.num_cells()));
  }
  const Index* const order = bins.order.data();
  const Vec2* const position = particles.position.data();
  auto occupied = [=](Index i, Index j) {
    // Outside the domain counts as occupied: a wall is not air.
    if (i < 0 || j < 0 || i >= nx || j >= ny) return true;
    const CellId c = i + nx * j;
    return start[c + 1] > start[c];
  };
  const Box2 walls = grid.domain();
  double* const out = phi.data();
  parallel_for(band.size(), [&](std::size_t k) {
    const CellId c = band[k];
    const Index i = c % nx, j = c / nx;
    const Vec2 xc = grid.cell_center(c);
    bool deep = occupied(i, j);
    for (Index dj = -1; dj <= 1 && deep; ++dj)
      for (Index di = -1; di <= 1 && deep; ++di) deep = occupied(i + di, j + dj);
    if (deep) {  // only the sign matters here: a particle of the cell is within `corner`
      double best2 = std::max(h * h, corner * corner);
      for (Index q = start[c]; q < start[c + 1]; ++q)
        best2 = std::min(best2, (position[order[q]] - xc).squaredNorm());
      out[c] = std::sqrt(best2) - std::max({r, 0.75 * h, 1.01 * corner});
      return;
    }
    // The 5 x 5 block of cells around c holds every particle within 2.5 h of its centre.
    const Index i0 = std::max<Index>(0, i - 2), i1 = std::min(nx - 1, i + 2);
    out[c] = surface_distance(xc, particles, sp, walls, h, [&](auto&& visit) {
      for (Index jj = std::max<Index>(0, j - 2); jj <= std::min(ny - 1, j + 2); ++jj) {
        // The block's row of cells is one run of the bins' order.
        const Index row = nx * jj;
        for (Index q = start[row + i0]; q < start[row + i1 + 1]; ++q) visit(order[q]);
      }
    });
  });
}

void extend_into_colliders(const Grid& grid, const SolidGeometry& solids, CellField& phi) {
  const double h = grid.min_cell_size();
  std::vector<CellId> liquid_in_solid;
  for (CellId c : solids.cut_solid_cells) {
    if (phi[c] < 0.0) continue;
    for (const CellFace& cf : grid.cell_faces(c)) {
      const CellId n = cf.neighbor;
      if (n != kNoCell && solids.face_fluid_fraction[cf.face] > 0.0 && phi[n] < 0.0) {
        liquid_in_solid.push_back(c);
        break;
      }
    }
  }
  for (CellId c : liquid_in_solid) phi[c] = -0.5 * h;
}

}  // namespace

void liquid_level_set_hashed(const Grid& grid, const Particles& particles,
                             const ParticleBins& bins, const LiquidSurfaceParams& sp,
                             CellField& phi) {
  const double h = grid.min_cell_size();
  const double far = kExactRangeCells * h;
  phi.setConstant(grid.num_cells(), far - sp.radius_cells() * h);
  // The seed's rule: bucket size at least twice the search radius.
  PointHashGrid hash(2.0 * far, std::max<Index>(1, static_cast<Index>(particles.size())));
  hash.build(particles.position);
  // Cells within `far` of some particle: grow the occupied set ring by ring through faces. Four
  // face-rings reach every cell of the 5 x 5 block around an occupied cell (a diagonal neighbour
  // two cells away is four face steps away).
  std::vector<std::uint8_t> mark(grid.num_cells(), 0);
  std::vector<CellId> band(bins.occupied.begin(), bins.occupied.end());
  for (CellId c : band) mark[c] = 1;
  std::size_t ring_begin = 0;
  for (int ring = 0; ring < 4; ++ring) {
    const std::size_t ring_end = band.size();
    for (std::size_t k = ring_begin; k < ring_end; ++k)
      for (const CellFace& cf : grid.cell_faces(band[k])) {
        const CellId n = cf.neighbor;
        if (n != kNoCell && !mark[n]) {
          mark[n] = 1;
          band.push_back(n);
        }
      }
    ring_begin = ring_end;
  }
  for (CellId c : band) {
    const Vec2 xc = grid.cell_center(c);
    phi[c] = surface_distance(xc, particles, sp, grid.domain(), h, [&](auto&& visit) {
      hash.for_each_within(xc, far, visit);
    });
  }
}

double liquid_phi_far(const Grid& grid, const LiquidSurfaceParams& params) {
  return (kExactRangeCells - params.radius_cells()) * grid.min_cell_size();
}

void liquid_level_set(const Grid& grid, const Particles& particles, const ParticleBins& bins,
                      const SolidGeometry& solids, const LiquidSurfaceParams& params,
                      CellField& phi, const ActiveRegion* region) {
  fill_cells(grid, region, phi, liquid_phi_far(grid, params));
  if (const auto* mac = dynamic_cast<const MacGrid*>(&grid))
    level_set_mac(*mac, particles, bins, params, region, phi);
  else
    liquid_level_set_hashed(grid, particles, bins, params, phi);
  if (solids.has_colliders()) extend_into_colliders(grid, solids, phi);
}

}  // namespace tide
