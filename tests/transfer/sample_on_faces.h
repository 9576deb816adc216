#pragma once
// Samples a vector field on a grid's faces: each face holds its normal component.

#include "grids/grid.h"

namespace tide::testing {

template <class Field>
FaceField sample_on_faces(const Grid& grid, Field&& field) {
  FaceField u(grid.num_faces());
  for (FaceId f = 0; f < grid.num_faces(); ++f)
    u[f] = field(grid.face_center(f))[axis_index(grid.face_axis(f))];
  return u;
}

}  // namespace tide::testing
