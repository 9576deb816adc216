#include "transfer/particle_bins.h"

#include "core/parallel.h"
#include "grids/grid_dispatch.h"

namespace tide {

void bin_particles(const Grid& grid, const Particles& particles, ParticleBins& bins) {
  const std::size_t n = particles.size();
  const Index cells = grid.num_cells();
  bins.particle_cell.resize(n);
  with_concrete_grid(grid, [&](const auto& g) {
    parallel_for(n, [&](std::size_t p) { bins.particle_cell[p] = g.locate(particles.position[p]); });
  });
  // Counting sort: count, exclusive prefix sum, stable placement.
  bins.cell_start.assign(cells + 1, 0);
  for (std::size_t p = 0; p < n; ++p) ++bins.cell_start[bins.particle_cell[p] + 1];
  bins.occupied.clear();
  for (Index c = 0; c < cells; ++c) {
    if (bins.cell_start[c + 1] > 0) bins.occupied.push_back(c);
    bins.cell_start[c + 1] += bins.cell_start[c];
  }
  bins.order.resize(n);
  std::vector<Index> next(bins.cell_start.begin(), bins.cell_start.end() - 1);
  for (std::size_t p = 0; p < n; ++p)
    bins.order[next[bins.particle_cell[p]]++] = static_cast<Index>(p);
}

}  // namespace tide
