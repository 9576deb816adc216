#include "solvers/body_force.h"

#include <type_traits>

#include "core/parallel.h"
#include "grids/grid_dispatch.h"

namespace tide {

void add_body_force(const Grid& grid, const Vec2& gravity, double dt, const CellField& liquid_phi,
                    FaceField& u, const ActiveRegion* region) {
  const double du[2] = {dt * gravity.x(), dt * gravity.y()};
  auto liquid = [&](CellId c) { return c != kNoCell && liquid_phi[c] < 0.0; };
  with_concrete_grid(grid, [&](const auto& g) {
    using G = std::decay_t<decltype(g)>;
    auto face_by_face = [&](auto&& for_each_face) {
      for_each_face([&](FaceId f) {
        const Axis axis = g.face_axis(f);
        // As the rows below: x-faces are left alone when gravity has no x component (the
        // common case); y-faces always get their du (+0 turns a -0 into +0).
        if (axis == Axis::kX && du[0] == 0.0) return;
        const auto cells = g.face_cells(f);
        if (liquid(cells[0]) || liquid(cells[1])) u[f] += du[axis_index(axis)];
      });
    };
    if (region != nullptr) {
      face_by_face([&](auto&& body) { parallel_for_faces(g, region, body); });
    } else if constexpr (std::is_same_v<G, MacGrid>) {
      // Row by row, the two cells of each face by offset (no division per face).
      const Index nx = g.nx(), ny = g.ny();
      parallel_for(static_cast<std::size_t>(ny + 1), [&](std::size_t row) {
        const Index j = static_cast<Index>(row);
        if (j < ny && du[0] != 0.0)  // (gravity along y alone: no x-face changes)
          for (Index i = 0; i <= nx; ++i)
            if ((i > 0 && liquid(g.cell(i - 1, j))) || (i < nx && liquid(g.cell(i, j))))
              u[g.x_face(i, j)] += du[0];
        for (Index i = 0; i < nx; ++i)
          if ((j > 0 && liquid(g.cell(i, j - 1))) || (j < ny && liquid(g.cell(i, j))))
            u[g.y_face(i, j)] += du[1];
      }, 64);
    } else {
      face_by_face([&](auto&& body) { parallel_for_faces(g, nullptr, body); });
    }
  });
}

}  // namespace tide
