#pragma once
// Velocity extrapolation from the faces known after projection into the faces around them
// (air and solid), layer by layer: each face of the next layer takes the mean of its valid
// same-axis neighbours (Bridson, "Fluid Simulation for Computer Graphics", 2nd ed., Sec. 4.4;
// Batty's extrapolate()). Only `layers` rings around the fluid are touched, so the work is
// proportional to the fluid's surface, not to the grid.

#include <cstdint>
#include <vector>

#include "grids/active_region.h"
#include "grids/grid.h"

namespace tide {

// face_valid: in, 1 where face_velocity is known and 0 elsewhere (no other value); out, also 1
// on the faces filled. Returns the number of faces filled. With a region (grids/active_region.h)
// the first front (the invalid faces next to a valid one) is looked for among its faces, so it
// must hold them; the layers beyond are written wherever they reach (the caller's region must
// hold them for its fields to stay at their background outside it).
std::size_t extrapolate_velocity(const Grid& grid, int layers, std::vector<std::uint8_t>& face_valid,
                                 FaceField& face_velocity, const ActiveRegion* region = nullptr);

}  // namespace tide
