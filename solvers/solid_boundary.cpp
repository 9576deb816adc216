#include "solvers/solid_boundary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/parallel.h"
#include "transfer/faces_to_particles.h"

namespace tide {

void apply_friction(const Grid& grid, const SolidGeometry& solids, double friction,
                    FaceField& u) {
  if (friction <= 0.0 || solids.near_solid_faces.empty()) return;
  const auto& near = solids.near_solid_faces;
  std::vector<double> updated(near.size());
  parallel_for(near.size(), [&](std::size_t k) {
    const FaceId f = near[k].face;
    const Vec2& n = near[k].normal;
    const int a = axis_index(grid.face_axis(f));
    Vec2 v = interpolate_velocity(grid, u, grid.face_center(f));
    v[a] = u[f];
    const double vn = v.dot(n);
    const Vec2 vt = v - vn * n;
    const double vt_norm = vt.norm();
    double scale = 1.0;
    if (vn < 0.0 && vt_norm > 0.0)
      scale = std::isinf(friction) ? 0.0 : std::max(1.0 - friction * (-vn) / vt_norm, 0.0);
    updated[k] = vn * n[a] + scale * vt[a];
  }, 256);
  for (std::size_t k = 0; k < near.size(); ++k) u[near[k].face] = updated[k];
}

void constrain_solid_faces(const Grid& grid, const SolidGeometry& solids, FaceField& u) {
  for (FaceId f : solids.wall_faces) u[f] = 0.0;  // no flow through the domain walls
  // Inside colliders: remove the normal component of the extrapolated velocity (computed from
  // the values before this loop, then written).
  const auto& inside = solids.collider_interior_faces;
  std::vector<double> updated(inside.size());
  parallel_for(inside.size(), [&](std::size_t k) {
    const FaceId f = inside[k].face;
    const Vec2& n = inside[k].normal;
    const Vec2 v = interpolate_velocity(grid, u, grid.face_center(f));
    updated[k] = (v - v.dot(n) * n)[axis_index(grid.face_axis(f))];
  }, 256);
  for (std::size_t k = 0; k < inside.size(); ++k) u[inside[k].face] = updated[k];
}

}  // namespace tide
