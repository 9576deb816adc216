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
  // The last serial binning's first and last occupied cell and particle count: the next one
  // rewrites only the starts between them and its own (before every start is 0, after it the
  // count). range_first < 0: unknown, all starts are rewritten.
  CellId range_first = -1, range_last = -1;
  Index range_count = 0;

  std::span<const Index> particles_in(CellId c) const {
    return {order.data() + cell_start[c], order.data() + cell_start[c + 1]};
  }
};

void bin_particles(const Grid& grid, const Particles& particles, ParticleBins& bins);

// Reorders every particle array in use by cell (a stable sort: within a cell, by index) and
// leaves `bins` binning the reordered particles. Run once a frame: the particles then sit in
// memory in the order the bins walk them, so the scatters and the level set read them as
// streams rather than scattered through the arrays, and the particles that a thread's chunk of
// indices holds stay near each other on the grid. The particles' indices change (their files
// list them in this order).
void sort_particles_by_cell(const Grid& grid, Particles& particles, ParticleBins& bins);

// Visits every particle once, for scatters that write grid values within one column of the
// particle's cell: the cells are cut into vertical stripes of at least 2 columns (a width that
// depends on the grid only), even stripes run in parallel, then odd ones, so two stripes
// running at once never write the same value; inside a stripe particles come in bin order.
// The order in which any grid value receives its contributions is therefore fixed, whatever
// the thread count. visit(p) is called with the particle index. Only the occupied cells are
// walked (bucketed by stripe with a counting sort over bins.occupied, which keeps their
// row-major order): on the water drop at frame 90, 6,378 of 40,000 cells; a walk that only
// visits went from 125 to 95 us (one thread, the two walks alternated in one process).
template <class Visit>
void for_each_particle_in_column_stripes(const MacGrid& grid, const ParticleBins& bins,
                                         Visit&& visit) {
  const Index nx = grid.nx();
  const Index width = std::max<Index>(2, nx / 32);
  const Index stripes = (nx + width - 1) / width;
  // Counting sort of the occupied cells by stripe, stable (row-major inside each stripe).
  std::vector<Index> stripe_of_column(static_cast<std::size_t>(nx));
  for (Index i = 0; i < nx; ++i) stripe_of_column[i] = i / width;
  std::vector<Index> stripe_start(static_cast<std::size_t>(stripes) + 1, 0);
  std::vector<Index> cell_stripe(bins.occupied.size());
  Index row_begin = 0;  // first cell id of the current row
  for (std::size_t k = 0; k < bins.occupied.size(); ++k) {
    const CellId c = bins.occupied[k];
    while (c >= row_begin + nx) row_begin += nx;
    cell_stripe[k] = stripe_of_column[c - row_begin];
    ++stripe_start[cell_stripe[k] + 1];
  }
  for (Index s = 0; s < stripes; ++s) stripe_start[s + 1] += stripe_start[s];
  std::vector<CellId> stripe_cells(bins.occupied.size());
  {
    std::vector<Index> next(stripe_start.begin(), stripe_start.end() - 1);
    for (std::size_t k = 0; k < bins.occupied.size(); ++k)
      stripe_cells[next[cell_stripe[k]]++] = bins.occupied[k];
  }
  for (Index parity = 0; parity < 2; ++parity) {
    const Index count = (stripes - parity + 1) / 2;
    parallel_for(static_cast<std::size_t>(count), [&](std::size_t k) {
      const Index stripe = 2 * static_cast<Index>(k) + parity;
      for (Index q = stripe_start[stripe]; q < stripe_start[stripe + 1]; ++q)
        for (Index p : bins.particles_in(stripe_cells[q])) visit(p);
    }, 1);
  }
}

}  // namespace tide
