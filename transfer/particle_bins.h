#pragma once
// Particles counting-sorted by the grid cell that contains them (stable: within a cell, by
// particle index). Built once per substep; the transfers and the level set walk particles cell
// by cell through it, which makes race-free parallel loops possible and keeps their order (and so
// their floating-point sums) independent of the thread count.

#include <span>
#include <vector>

#include "core/particles.h"
#include "grids/grid.h"

namespace tide {

struct ParticleBins {
  std::vector<CellId> particle_cell;  // cell of each particle
  std::vector<Index> cell_start;      // size num_cells + 1; particles of c: order[start[c]..start[c+1])
  std::vector<Index> order;           // particle indices sorted by cell
  std::vector<CellId> occupied;       // cells holding at least one particle, increasing

  std::span<const Index> particles_in(CellId c) const {
    return {order.data() + cell_start[c], order.data() + cell_start[c + 1]};
  }
};

void bin_particles(const Grid& grid, const Particles& particles, ParticleBins& bins);

}  // namespace tide
