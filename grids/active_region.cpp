#include "grids/active_region.h"

#include <algorithm>

#include "grids/mac_grid.h"

namespace tide {
namespace {

// runs <- the runs (first[r], count[r]) that are not empty; ids <- their ids, the runs in
// parallel (a large liquid covers most of the grid: a million cells and two million faces on
// the 1024^2 scene).
void write_runs(const std::vector<Index>& first, const std::vector<Index>& count,
                std::vector<IdRun>& runs, std::vector<Index>& ids) {
  runs.clear();
  for (std::size_t r = 0; r < first.size(); ++r)
    if (count[r] > 0) runs.push_back(IdRun{first[r], count[r]});
  std::vector<std::size_t> offset(runs.size() + 1, 0);
  for (std::size_t r = 0; r < runs.size(); ++r)
    offset[r + 1] = offset[r] + static_cast<std::size_t>(runs[r].count);
  ids.resize(offset[runs.size()]);
  Index* const out = ids.data();
  parallel_for(runs.size(), [&](std::size_t r) {
    Index* const run = out + offset[r];
    for (Index k = 0; k < runs[r].count; ++k) run[k] = runs[r].first + k;
  }, 16);
}

}  // namespace

bool build_active_region(const Grid& grid, std::span<const CellId> occupied, int rings,
                         ActiveRegion& region) {
  region.cells.clear();
  region.faces.clear();
  region.cell_runs.clear();
  region.face_runs.clear();
  const auto* mac = dynamic_cast<const MacGrid*>(&grid);
  if (mac == nullptr) return false;
  const Index nx = mac->nx(), ny = mac->ny(), r = std::max(rings, 0);
  // Each row's occupied extent [lo, hi] (empty: hi < lo), then grown by r rows and columns.
  std::vector<Index> lo(ny, nx), hi(ny, -1);
  for (const CellId c : occupied) {
    const Index i = c % nx, j = c / nx;
    lo[j] = std::min(lo[j], i);
    hi[j] = std::max(hi[j], i);
  }
  std::vector<Index> a(ny, nx), b(ny, -1);
  for (Index j = 0; j < ny; ++j) {
    if (hi[j] < lo[j]) continue;
    for (Index jj = std::max<Index>(0, j - r); jj <= std::min(ny - 1, j + r); ++jj) {
      a[jj] = std::min(a[jj], std::max<Index>(0, lo[j] - r));
      b[jj] = std::max(b[jj], std::min(nx - 1, hi[j] + r));
    }
  }
  // Cells: row j's span. x-faces: the span's faces, one more than its cells. y-faces of face
  // row j: those of the cells above (row j) and below (row j - 1).
  std::vector<Index> first(ny), count(ny);
  for (Index j = 0; j < ny; ++j) {
    first[j] = a[j] + nx * j;
    count[j] = std::max<Index>(0, b[j] - a[j] + 1);
  }
  write_runs(first, count, region.cell_runs, region.cells);
  std::vector<Index> face_first, face_count;
  face_first.reserve(3 * ny + 2), face_count.reserve(3 * ny + 2);
  auto add_run = [&](Index from, Index n) {
    if (n > 0) face_first.push_back(from), face_count.push_back(n);
  };
  for (Index j = 0; j < ny; ++j)
    if (b[j] >= a[j]) add_run(a[j] + (nx + 1) * j, b[j] - a[j] + 2);
  const Index y_base = mac->num_x_faces();
  for (Index j = 0; j <= ny; ++j) {
    // The spans of the rows below and above, merged where they overlap or touch.
    Index from[2], to[2];
    int spans = 0;
    for (const Index row : {j - 1, j})
      if (row >= 0 && row < ny && b[row] >= a[row]) from[spans] = a[row], to[spans++] = b[row];
    if (spans == 2 && from[1] < from[0]) std::swap(from[0], from[1]), std::swap(to[0], to[1]);
    if (spans == 2 && from[1] <= to[0] + 1) to[0] = std::max(to[0], to[1]), spans = 1;
    for (int k = 0; k < spans; ++k) add_run(y_base + from[k] + nx * j, to[k] - from[k] + 1);
  }
  write_runs(face_first, face_count, region.face_runs, region.faces);
  return true;
}

namespace {

template <class Field, class T>
void fill(std::size_t size, const std::vector<IdRun>* runs, Field& field, T value) {
  if (runs == nullptr || static_cast<std::size_t>(field.size()) != size) {
    field.resize(size);
    std::fill(field.data(), field.data() + size, value);
    return;
  }
  auto* const out = field.data();
  parallel_for(runs->size(), [&](std::size_t r) {
    std::fill(out + (*runs)[r].first, out + (*runs)[r].first + (*runs)[r].count, value);
  }, 64);
}

}  // namespace

void fill_faces(const Grid& grid, const ActiveRegion* region, FaceField& field, double value) {
  fill(static_cast<std::size_t>(grid.num_faces()), region ? &region->face_runs : nullptr, field,
       value);
}

void fill_faces(const Grid& grid, const ActiveRegion* region, std::vector<std::uint8_t>& field,
                std::uint8_t value) {
  fill(static_cast<std::size_t>(grid.num_faces()), region ? &region->face_runs : nullptr, field,
       value);
}

void fill_cells(const Grid& grid, const ActiveRegion* region, CellField& field, double value) {
  fill(static_cast<std::size_t>(grid.num_cells()), region ? &region->cell_runs : nullptr, field,
       value);
}

}  // namespace tide
