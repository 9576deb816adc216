#pragma once
// The part of the grid a substep works on: the cells near the liquid and their faces. Work in
// proportion to the liquid, not to the grid: a stage given a region writes its fields only
// there (what it reads beyond holds the background), and everywhere else the fields hold their
// background values (velocity and weight 0, faces not valid, the level set's far value). The
// step keeps that true by resetting the previous region before it works on the new one
// (solvers/active_fields.h).
//
// A stage given no region (nullptr, the default of every stage function) works on the whole
// grid, as the tests of single stages call them; grids without a lattice (the quadtree slot)
// always do.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/parallel.h"
#include "grids/grid.h"

namespace tide {

// Ids first, first + 1, ..., first + count - 1.
struct IdRun {
  Index first = 0, count = 0;
};

struct ActiveRegion {
  std::vector<CellId> cells;  // increasing id
  std::vector<FaceId> faces;  // increasing id: every face of those cells
  // The same ids as runs, in increasing id (on the MAC grid each within one row of its lattice)
  std::vector<IdRun> cell_runs, face_runs;
};

// The cells within `rings` cells (along each axis) of an occupied cell, and their faces, into
// `region`. On a MAC grid each cell row holds one span, from the leftmost to the rightmost such
// cell (a gap between two blobs in one row is included). Returns false, leaving `region` empty,
// on grids without that lattice: their stages work on the whole grid.
bool build_active_region(const Grid& grid, std::span<const CellId> occupied, int rings,
                         ActiveRegion& region);

// How many cells (faces) a stage visits: the region's, or the grid's without one; and the k-th.
inline std::size_t cell_count(const Grid& grid, const ActiveRegion* region) {
  return region ? region->cells.size() : static_cast<std::size_t>(grid.num_cells());
}
inline std::size_t face_count(const Grid& grid, const ActiveRegion* region) {
  return region ? region->faces.size() : static_cast<std::size_t>(grid.num_faces());
}
inline CellId cell_at(const ActiveRegion* region, std::size_t k) {
  return region ? region->cells[k] : static_cast<CellId>(k);
}
inline FaceId face_at(const ActiveRegion* region, std::size_t k) {
  return region ? region->faces[k] : static_cast<FaceId>(k);
}

// body(c) for every cell (face) of the region, or of the grid, in parallel chunks of `grain`.
template <class Body>
void parallel_for_cells(const Grid& grid, const ActiveRegion* region, Body&& body,
                        std::size_t grain = 4096) {
  parallel_for(cell_count(grid, region), [&](std::size_t k) { body(cell_at(region, k)); }, grain);
}
template <class Body>
void parallel_for_faces(const Grid& grid, const ActiveRegion* region, Body&& body,
                        std::size_t grain = 32768) {
  parallel_for(face_count(grid, region), [&](std::size_t k) { body(face_at(region, k)); }, grain);
}

// The ids in [0, n), or (given ids) in ids, with keep(id), in increasing id.
template <class Keep>
std::vector<Index> collect_ids(std::size_t n, const std::vector<Index>* ids, Keep&& keep) {
  if (ids == nullptr)
    return parallel_collect<Index>(n, [&](std::size_t k) { return keep(static_cast<Index>(k)); });
  std::vector<Index> out =
      parallel_collect<Index>(ids->size(), [&](std::size_t k) { return keep((*ids)[k]); });
  for (Index& k : out) k = (*ids)[static_cast<std::size_t>(k)];
  return out;
}

// The cells (faces) c of the region, or of the grid, with keep(c), in increasing id.
template <class Keep>
std::vector<CellId> collect_cells(const Grid& grid, const ActiveRegion* region, Keep&& keep) {
  return collect_ids(cell_count(grid, region), region ? &region->cells : nullptr, keep);
}
template <class Keep>
std::vector<FaceId> collect_faces(const Grid& grid, const ActiveRegion* region, Keep&& keep) {
  return collect_ids(face_count(grid, region), region ? &region->faces : nullptr, keep);
}

// Every entry of the region's faces (cells), or of the whole field without a region, set to
// `value`. A field not sized to the grid is sized and filled whole.
void fill_faces(const Grid& grid, const ActiveRegion* region, FaceField& field, double value);
void fill_faces(const Grid& grid, const ActiveRegion* region, std::vector<std::uint8_t>& field,
                std::uint8_t value);
void fill_cells(const Grid& grid, const ActiveRegion* region, CellField& field, double value);

}  // namespace tide
