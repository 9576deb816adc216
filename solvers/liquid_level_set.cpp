#include "solvers/liquid_level_set.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"
#include "core/point_hash_grid.h"
#include "grids/mac_grid.h"

namespace tide {
namespace {

constexpr double kExactRangeCells = 2.5;  // phi is exact up to this distance (in cells)

void level_set_mac(const MacGrid& grid, const Particles& particles, const ParticleBins& bins,
                   CellField& phi) {
  const double h = grid.min_cell_size();
  const double r = kLiquidRadiusFactor * h;
  const double far = kExactRangeCells * h;
  const Index nx = grid.nx(), ny = grid.ny();
  // Cells within 2 rings of an occupied cell, each listed once, in increasing id.
  std::vector<std::uint8_t> mark(grid.num_cells(), 0);
  for (CellId c : bins.occupied) {
    const Index i = c % nx, j = c / nx;
    for (Index jj = std::max<Index>(0, j - 2); jj <= std::min(ny - 1, j + 2); ++jj)
      for (Index ii = std::max<Index>(0, i - 2); ii <= std::min(nx - 1, i + 2); ++ii)
        mark[grid.cell(ii, jj)] = 1;
  }
  std::vector<CellId> band;
  for (CellId c = 0; c < grid.num_cells(); ++c)
    if (mark[c]) band.push_back(c);
  auto occupied = [&](Index i, Index j) {
    // Outside the domain counts as occupied: a wall is not air.
    if (i < 0 || j < 0 || i >= nx || j >= ny) return true;
    const CellId c = grid.cell(i, j);
    return bins.cell_start[c + 1] > bins.cell_start[c];
  };
  parallel_for(band.size(), [&](std::size_t k) {
    const CellId c = band[k];
    const Index i = c % nx, j = c / nx;
    const Vec2 xc = grid.cell_center(c);
    double best2 = far * far;
    // Deep inside the liquid (the cell and its 8 neighbours hold particles) only the sign
    // matters: the nearest particle of the cell itself is closer than r, so phi < 0.
    bool deep = occupied(i, j);
    for (Index dj = -1; dj <= 1 && deep; ++dj)
      for (Index di = -1; di <= 1 && deep; ++di) deep = occupied(i + di, j + dj);
    const Index reach = deep ? 0 : 2;
    for (Index jj = std::max<Index>(0, j - reach); jj <= std::min(ny - 1, j + reach); ++jj)
      for (Index ii = std::max<Index>(0, i - reach); ii <= std::min(nx - 1, i + reach); ++ii)
        for (Index p : bins.particles_in(grid.cell(ii, jj)))
          best2 = std::min(best2, (particles.position[p] - xc).squaredNorm());
    phi[c] = std::sqrt(best2) - r;
  });
}

void extend_into_colliders(const Grid& grid, const SolidGeometry& solids, CellField& phi) {
  const double h = grid.min_cell_size();
  std::vector<CellId> liquid_in_solid;
  for (CellId c : solids.cut_solid_cells) {
    if (phi[c] < 0.0) continue;
    for (const CellFace& cf : grid.cell_faces(c)) {
      const CellId n = across(grid, cf.face, c);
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
                             const ParticleBins& bins, CellField& phi) {
  const double h = grid.min_cell_size();
  const double r = kLiquidRadiusFactor * h;
  const double far = kExactRangeCells * h;
  phi.setConstant(grid.num_cells(), far - r);
  // The seed's rule: bucket size at least twice the search radius.
  PointHashGrid hash(2.0 * far, std::max<Index>(1, static_cast<Index>(particles.size())));
  hash.build(particles.position);
  // Cells within `far` of some particle: grow the occupied set ring by ring through faces.
  std::vector<std::uint8_t> mark(grid.num_cells(), 0);
  std::vector<CellId> band(bins.occupied.begin(), bins.occupied.end());
  for (CellId c : band) mark[c] = 1;
  std::size_t ring_begin = 0;
  for (int ring = 0; ring < 3; ++ring) {
    const std::size_t ring_end = band.size();
    for (std::size_t k = ring_begin; k < ring_end; ++k)
      for (const CellFace& cf : grid.cell_faces(band[k])) {
        const CellId n = across(grid, cf.face, band[k]);
        if (n != kNoCell && !mark[n]) {
          mark[n] = 1;
          band.push_back(n);
        }
      }
    ring_begin = ring_end;
  }
  for (CellId c : band) {
    const Vec2 xc = grid.cell_center(c);
    double best2 = far * far;
    hash.for_each_within(xc, far, [&](Index p) {
      best2 = std::min(best2, (particles.position[p] - xc).squaredNorm());
    });
    phi[c] = std::sqrt(best2) - r;
  }
}

void liquid_level_set(const Grid& grid, const Particles& particles, const ParticleBins& bins,
                      const SolidGeometry& solids, CellField& phi) {
  const double h = grid.min_cell_size();
  phi.setConstant(grid.num_cells(), (kExactRangeCells - kLiquidRadiusFactor) * h);
  if (const auto* mac = dynamic_cast<const MacGrid*>(&grid))
    level_set_mac(*mac, particles, bins, phi);
  else
    liquid_level_set_hashed(grid, particles, bins, phi);
  if (solids.has_colliders()) extend_into_colliders(grid, solids, phi);
}

}  // namespace tide
