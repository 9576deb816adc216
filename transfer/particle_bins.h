#pragma once
// Particles counting-sorted by the grid cell that contains them (stable: within a cell, by
// particle index). Built once per substep; the transfers and the level set walk particles cell
// by cell through it, which makes race-free parallel loops possible and keeps their order (and so
// their floating-point sums) independent of the thread count.

#include <algorithm>
#include <span>
#include <vector>

#include "core/parallel.h"
#include "core/particles.h"
#include "grids/grid.h"
#include "grids/mac_grid.h"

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

// Visits every particle once, for scatters that write grid values within one column of the
// particle's cell: the cells are cut into vertical stripes of at least 2 columns (a width that
// depends on the grid only), even stripes run in parallel, then odd ones, so two stripes
// running at once never write the same value; inside a stripe particles come in bin order.
// The order in which any grid value receives its contributions is therefore fixed, whatever
// the thread count. visit(p) is called with the particle index.
template <class Visit>
void for_each_particle_in_column_stripes(const MacGrid& grid, const ParticleBins& bins,
                                         Visit&& visit) {
  const Index width = std::max<Index>(2, grid.nx() / 32);
  const Index stripes = (grid.nx() + width - 1) / width;
  for (Index parity = 0; parity < 2; ++parity) {
    const Index count = (stripes - parity + 1) / 2;
    parallel_for(static_cast<std::size_t>(count), [&](std::size_t k) {
      const Index stripe = 2 * static_cast<Index>(k) + parity;
      const Index i_begin = stripe * width;
      const Index i_end = std::min(grid.nx(), i_begin + width);
      for (Index j = 0; j < grid.ny(); ++j)
        for (Index i = i_begin; i < i_end; ++i)
          for (Index p : bins.particles_in(grid.cell(i, j))) visit(p);
    }, 1);
  }
}

}  // namespace tide
