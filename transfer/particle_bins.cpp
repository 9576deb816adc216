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
  bins.order.resize(n);
  if (n < kParallelBinning) {
    // Counting sort in three passes: count into start[c], an inclusive prefix sum that also
    // lists the occupied cells (start[c] is then the end of c), and a placement from the last
    // particle to the first that moves each start[c] back to the start of c. Stable: a cell's
    // particles land in increasing index.
    // The sum runs over the cells from the first occupied to the last: before them every
    // start is 0, after them n. Only the starts that differ from the last binning's are
    // written (a small liquid on a large grid costs its own cells, not the grid's).
    const CellId* const cell_of = bins.particle_cell.data();
    CellId first = cells, last = -1;
    for (std::size_t p = 0; p < n; ++p) {
      first = std::min(first, cell_of[p]);
      last = std::max(last, cell_of[p]);
    }
    const Index count = static_cast<Index>(n);
    const bool known = bins.range_first >= 0 &&
                       bins.cell_start.size() == static_cast<std::size_t>(cells) + 1;
    if (!known) bins.cell_start.assign(static_cast<std::size_t>(cells) + 1, 0);
    Index* const start = bins.cell_start.data();
    // [lo, hi]: the cells whose start is not 0 (before) or the old count (after) now.
    const CellId lo = known ? std::min(first, bins.range_first) : 0;
    const CellId hi = known ? std::max(last, bins.range_last) : cells - 1;
    if (known) std::fill(start + std::min(lo, cells), start + hi + 1, 0);
    for (std::size_t p = 0; p < n; ++p) ++start[cell_of[p]];
    bins.occupied.clear();
    Index end = 0;
    for (Index c = first; c <= last; ++c) {
      if (start[c] > 0) bins.occupied.push_back(c);
      end += start[c];
      start[c] = end;
    }
    std::fill(start + last + 1, start + hi + 1, count);
    if (!known || count != bins.range_count) std::fill(start + hi + 1, start + cells + 1, count);
    bins.range_first = n > 0 ? first : 0;
    bins.range_last = n > 0 ? last : -1;
    bins.range_count = count;
    Index* const order = bins.order.data();
    for (std::size_t p = n; p-- > 0;) order[--start[cell_of[p]]] = static_cast<Index>(p);
  } else {
    // The same result in parallel: integer counts by atomic increments (exact in any order),
    // placement by atomic cursors, then each cell's few particles sorted by index, which
    // restores the stable order whatever the placement order was.
    bins.cell_start.assign(static_cast<std::size_t>(cells) + 1, 0);
    bins.range_first = -1;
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
    bins.occupied = parallel_collect<CellId>(static_cast<std::size_t>(cells), [&](std::size_t c) {
      return bins.cell_start[c + 1] > bins.cell_start[c];
    });
  }
  if (n >= kParallelBinning) {
    parallel_for(bins.occupied.size(), [&](std::size_t k) {
      const CellId c = bins.occupied[k];
      std::sort(bins.order.begin() + bins.cell_start[c], bins.order.begin() + bins.cell_start[c + 1]);
    }, 4096);
  }
}

void sort_particles_by_cell(const Grid& grid, Particles& particles, ParticleBins& bins) {
  bin_particles(grid, particles, bins);
  const std::size_t n = particles.size();
  const Index* const order = bins.order.data();
  particles.for_each_array_in_use([&](auto& array) {
    auto sorted = array;
    auto* out = sorted.data();
    const auto* in = array.data();
    parallel_for(n, [=](std::size_t k) { out[k] = in[order[k]]; }, 4096);
    array.swap(sorted);
  });
  // The bins of the sorted particles: the same cells and starts, particle k in the k-th slot.
  std::vector<CellId> cell(n);
  parallel_for(n, [&](std::size_t k) { cell[k] = bins.particle_cell[order[k]]; }, 4096);
  bins.particle_cell.swap(cell);
  for (std::size_t k = 0; k < n; ++k) bins.order[k] = static_cast<Index>(k);
}

}  // namespace tide
