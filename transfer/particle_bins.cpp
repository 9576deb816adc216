#include "transfer/particle_bins.h"

#include <algorithm>
#include <atomic>

#include "core/parallel.h"
#include "grids/grid_dispatch.h"

namespace tide {
namespace {

// Below this many particles the serial counting sort is faster than spreading it over threads.
constexpr std::size_t kParallelBinning = 65536;

}  // namespace

void bin_particles(const Grid& grid, const Particles& particles, ParticleBins& bins) {
  const std::size_t n = particles.size();
  const Index cells = grid.num_cells();
  bins.particle_cell.resize(n);
  with_concrete_grid(grid, [&](const auto& g) {
    parallel_for(n, [&](std::size_t p) { bins.particle_cell[p] = g.locate(particles.position[p]); });
  });
  bins.cell_start.assign(cells + 1, 0);
  bins.order.resize(n);
  if (n < kParallelBinning) {
    // Counting sort: count, exclusive prefix sum, stable placement.
    for (std::size_t p = 0; p < n; ++p) ++bins.cell_start[bins.particle_cell[p] + 1];
    for (Index c = 0; c < cells; ++c) bins.cell_start[c + 1] += bins.cell_start[c];
    std::vector<Index> next(bins.cell_start.begin(), bins.cell_start.end() - 1);
    for (std::size_t p = 0; p < n; ++p)
      bins.order[next[bins.particle_cell[p]]++] = static_cast<Index>(p);
  } else {
    // The same result in parallel: integer counts by atomic increments (exact in any order),
    // placement by atomic cursors, then each cell's few particles sorted by index, which
    // restores the stable order whatever the placement order was.
    parallel_for(n, [&](std::size_t p) {
      std::atomic_ref<Index>(bins.cell_start[bins.particle_cell[p] + 1])
          .fetch_add(1, std::memory_order_relaxed);
    }, 8192);
    for (Index c = 0; c < cells; ++c) bins.cell_start[c + 1] += bins.cell_start[c];
    std::vector<Index> next(bins.cell_start.begin(), bins.cell_start.end() - 1);
    parallel_for(n, [&](std::size_t p) {
      const Index slot = std::atomic_ref<Index>(next[bins.particle_cell[p]])
                             .fetch_add(1, std::memory_order_relaxed);
      bins.order[slot] = static_cast<Index>(p);
    }, 8192);
  }
  bins.occupied = parallel_collect<CellId>(static_cast<std::size_t>(cells), [&](std::size_t c) {
    return bins.cell_start[c + 1] > bins.cell_start[c];
  });
  if (n >= kParallelBinning) {
    parallel_for(bins.occupied.size(), [&](std::size_t k) {
      const CellId c = bins.occupied[k];
      std::sort(bins.order.begin() + bins.cell_start[c], bins.order.begin() + bins.cell_start[c + 1]);
    }, 4096);
  }
}

}  // namespace tide
