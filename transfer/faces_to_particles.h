#pragma once
// Grid-to-particle transfer (G2P), PIC/FLIP blend (Zhu & Bridson 2005):
//   v_pic  = I(u_new)(x_p)
//   v_flip = v_p + I(u_new - u_old)(x_p)
//   v_p   <- (1 - flip_ratio) * v_pic + flip_ratio * v_flip
// with I the face-stencil (bilinear) interpolation. flip_ratio = 0 is PIC (Harlow 1964),
// 1 is pure FLIP (Brackbill & Ruppel 1986). Parallel over particles (disjoint writes).

#include "core/particles.h"
#include "grids/grid.h"

namespace tide {

// Interpolated velocity of a face field at x.
Vec2 interpolate_velocity(const Grid& grid, const FaceField& face_velocity, const Vec2& x);

void faces_to_particles(const Grid& grid, const FaceField& face_velocity_new,
                        const FaceField& face_velocity_old, double flip_ratio,
                        Particles& particles);

}  // namespace tide
