#include "solvers/extrapolation.h"

#include <array>
#include <atomic>
#include <type_traits>

#include "core/parallel.h"
#include "grids/grid_dispatch.h"

namespace tide {
namespace {

// visit(nb) for every face of grid.face_neighbors(f): on a MAC grid through its face lattice
// (no list built, the sizes held by value), otherwise through the list.
template <class G>
struct ListedNeighbors {
  const G& grid;
  template <class Visit>
  void for_each_face_neighbor(FaceId f, Visit&& visit) const {
    for (FaceId nb : grid.face_neighbors(f)) visit(nb);
  }
};

template <class G>
auto neighbor_walker(const G& grid) {
  if constexpr (std::is_same_v<G, MacGrid>)
    return grid.face_lattice();
  else
    return ListedNeighbors<G>{grid};
}

// Faces [i0, i1) of one row of a face lattice (sx faces): q[i] = 1 where v[i] is invalid and a
// neighbour in the row, or the face below or above it, is valid (below/above: the adjacent
// rows, or zeros at the lattice's edge). Restrict: the rows never overlap q, which lets the
// compiler vectorise the inner loop; the row's ends, which lack a neighbour, are done apart.
inline void mark_run(const std::uint8_t* __restrict v, const std::uint8_t* __restrict below,
                     const std::uint8_t* __restrict above, std::uint8_t* __restrict q, Index i0,
                     Index i1, Index sx) {
  auto at_end = [&](Index i) {
    const std::uint8_t left = i > 0 ? v[i - 1] : 0, right = i + 1 < sx ? v[i + 1] : 0;
    q[i] = static_cast<std::uint8_t>((v[i] ^ 1) & (left | right | below[i] | above[i]));
  };
  Index i = i0;
  if (i < i1 && i == 0) at_end(i++);
  const Index inner_end = std::min(i1, sx - 1);
  for (; i < inner_end; ++i)
    q[i] = static_cast<std::uint8_t>((v[i] ^ 1) & (v[i - 1] | v[i + 1] | below[i] | above[i]));
  for (; i < i1; ++i) at_end(i);
}

// queued[f] = 1 for every invalid face f with a valid neighbour (valid holds 0 or 1). The
// neighbour relation is symmetric, so this is what marking every valid face's invalid
// neighbours gives. On a MAC grid it is mark_run over each face lattice's rows (on the water
// drop's 80,400 faces: 10 us, against 83 us marking from each valid face); elsewhere the marks
// come from the valid faces' neighbour lists.
template <class G>
void mark_first_front(const G& grid, const std::uint8_t* valid, std::uint8_t* queued) {
  if constexpr (std::is_same_v<G, MacGrid>) {
    const Index nx = grid.nx(), ny = grid.ny();
    const std::vector<std::uint8_t> zeros(static_cast<std::size_t>(nx) + 1, 0);
    for (const auto [base, sx, sy] : {std::array<Index, 3>{0, nx + 1, ny},
                                      std::array<Index, 3>{(nx + 1) * ny, nx, ny + 1}}) {
      auto row = [&, base = base, sx = sx, sy = sy](std::size_t r) {
        const Index j = static_cast<Index>(r);
        const std::uint8_t* const v = valid + base + j * sx;
        mark_run(v, j > 0 ? v - sx : zeros.data(), j + 1 < sy ? v + sx : zeros.data(),
                 queued + base + j * sx, 0, sx, sx);
      };
      parallel_for(static_cast<std::size_t>(sy), row, 16);
    }
  } else {
    parallel_for(static_cast<std::size_t>(grid.num_faces()), [&](std::size_t f) {
      if (!valid[f]) return;
      for (FaceId nb : grid.face_neighbors(static_cast<FaceId>(f)))
        if (!valid[nb])
          std::atomic_ref<std::uint8_t>(queued[nb]).store(1, std::memory_order_relaxed);
    }, 8192);
  }
}

// The first front: the invalid faces with a valid neighbour, in increasing id. With a region
// (which holds them) its faces are tested: on a MAC grid run by run along the lattice rows (a
// run lies in one row; its neighbours are the faces beside it and those of the rows below and
// above), elsewhere one by one through the neighbour lists; without a region, marked lattice
// row by row.
template <class G, class Walker>
std::vector<FaceId> first_front(const G& grid, const ActiveRegion* region, const Walker& walker,
                                const std::uint8_t* valid) {
  if constexpr (std::is_same_v<G, MacGrid>) {
    if (region != nullptr) {
      // Marks in a byte per face kept at 0 between calls (the runs' marks are cleared after
      // their collection), so that nothing here is a pass over the whole grid.
      thread_local std::vector<std::uint8_t> marks;
      if (marks.size() != static_cast<std::size_t>(grid.num_faces()))
        marks.assign(static_cast<std::size_t>(grid.num_faces()), 0);
      const Index nx = grid.nx(), ny = grid.ny(), x_faces = grid.num_x_faces();
      const std::vector<std::uint8_t> zeros(static_cast<std::size_t>(nx) + 1, 0);
      const std::vector<IdRun>& runs = region->face_runs;
      std::uint8_t* const q = marks.data();
      parallel_for(runs.size(), [&](std::size_t r) {
        // A run lies in one row of its lattice (x-faces: ny rows of nx + 1; y-faces: ny + 1 rows
        // of nx).
        const bool x = runs[r].first < x_faces;
        const Index base = x ? 0 : x_faces, sx = x ? nx + 1 : nx, sy = x ? ny : ny + 1;
        const Index j = (runs[r].first - base) / sx, i0 = (runs[r].first - base) % sx;
        const std::uint8_t* const v = valid + base + j * sx;
        mark_run(v, j > 0 ? v - sx : zeros.data(), j + 1 < sy ? v + sx : zeros.data(),
                 q + base + j * sx, i0, i0 + runs[r].count, sx);
      }, 16);
      std::vector<FaceId> front = collect_ids(region->faces.size(), &region->faces,
                                              [&](FaceId f) { return q[f] != 0; });
      parallel_for(runs.size(), [&](std::size_t r) {
        std::fill(q + runs[r].first, q + runs[r].first + runs[r].count, std::uint8_t{0});
      }, 64);
      return front;
    }
  }
  if (region == nullptr) {
    std::vector<std::uint8_t> queued(static_cast<std::size_t>(grid.num_faces()), 0);
    mark_first_front(grid, valid, queued.data());
    return parallel_collect_marked<FaceId>(queued.data(), queued.size());
  }
  return collect_faces(grid, region, [&](FaceId f) {
    if (valid[f]) return false;
    bool next_to_valid = false;
    walker.for_each_face_neighbor(f, [&](FaceId nb) {
      next_to_valid = next_to_valid || valid[nb];
    });
    return next_to_valid;
  });
}

template <class G>
std::size_t extrapolate(const G& grid, int layers, const ActiveRegion* region,
                        std::vector<std::uint8_t>& face_valid, FaceField& u) {
  const auto walker = neighbor_walker(grid);
  // The loops store bytes (the marks), so they read and write through local pointers: through
  // the containers every byte store would reload their data pointers.
  std::uint8_t* const valid = face_valid.data();
  double* const velocity = u.data();
  // A layer's values depend only on which faces were valid before it, never on the order within
  // the front. A face waiting in a front is marked kQueued in face_valid (not valid yet), so no
  // face joins a front twice; the faces still queued when the layers run out go back to 0.
  constexpr std::uint8_t kValid = 1, kQueued = 2;
  std::vector<FaceId> front = first_front(grid, region, walker, valid);
  for (FaceId f : front) valid[f] = kQueued;
  std::size_t filled = 0;
  std::vector<double> value;
  std::vector<FaceId> next;
  for (int layer = 0; layer < layers && !front.empty(); ++layer) {
    // Means over neighbours valid before this layer (computed first, written after), so the
    // result does not depend on the order within the layer.
    value.assign(front.size(), 0.0);
    const FaceId* const members = front.data();
    double* const values = value.data();
    parallel_for(front.size(), [=](std::size_t k) {
      double sum = 0.0;
      int count = 0;
      walker.for_each_face_neighbor(members[k], [&](FaceId nb) {
        if (valid[nb] == kValid) {
          sum += velocity[nb];
          ++count;
        }
      });
      values[k] = count > 0 ? sum / count : 0.0;
    }, 256);
    for (std::size_t k = 0; k < front.size(); ++k) {
      velocity[members[k]] = values[k];
      valid[members[k]] = kValid;
    }
    filled += front.size();
    next.clear();
    for (std::size_t k = 0; k < front.size(); ++k)
      walker.for_each_face_neighbor(members[k], [&](FaceId nb) {
        if (valid[nb] == 0) {
          valid[nb] = kQueued;
          next.push_back(nb);
        }
      });
    front.swap(next);
  }
  for (FaceId f : front) valid[f] = 0;
  return filled;
}

}  // namespace

std::size_t extrapolate_velocity(const Grid& grid, int layers,
                                 std::vector<std::uint8_t>& face_valid, FaceField& u,
                                 const ActiveRegion* region) {
  return with_concrete_grid(grid, [&](const auto& g) {
    return extrapolate(g, layers, region, face_valid, u);
  });
}

}  // namespace tide
