#include "solvers/body_force.h"

#include "core/parallel.h"
#include "grids/grid_dispatch.h"

namespace tide {

void add_body_force(const Grid& grid, const Vec2& gravity, double dt, const FaceField& face_weight,
                    FaceField& u) {
  with_concrete_grid(grid, [&](const auto& g) {
    parallel_for(static_cast<std::size_t>(g.num_faces()), [&](std::size_t f) {
      if (face_weight[f] > 0.0)
        u[f] += dt * gravity[axis_index(g.face_axis(static_cast<FaceId>(f)))];
    }, 32768);
  });
}

}  // namespace tide
