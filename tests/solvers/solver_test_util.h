#pragma once
// Fields and shapes shared by the solver tests (and the transfer tests' random face field).

#include <cstdint>
#include <random>

#include "core/shapes.h"
#include "grids/grid.h"

namespace tide::testing {

// The signed distance of `liquid` at every cell centre.
inline CellField phi_of(const Grid& grid, const Shape& liquid) {
  CellField phi(grid.num_cells());
  for (CellId c = 0; c < grid.num_cells(); ++c) phi[c] = liquid.signed_distance(grid.cell_center(c));
  return phi;
}

// A pool whose surface is not grid-aligned plus a drop above it (unit box).
inline Shape pool_and_drop() {
  return Shape::union_of({Shape::box(Vec2(-1.0, -1.0), Vec2(2.0, 0.41)),
                          Shape::circle(Vec2(0.35, 0.72), 0.14)});
}

// Uniform random values in [-scale, scale] on every face.
inline FaceField random_face_field(const Grid& grid, std::uint32_t seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> v(-scale, scale);
  FaceField u(grid.num_faces());
  for (FaceId f = 0; f < grid.num_faces(); ++f) u[f] = v(rng);
  return u;
}

}  // namespace tide::testing
