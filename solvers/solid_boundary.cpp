#include "solvers/solid_boundary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <array>
#include <vector>

#include "core/parallel.h"
#include "solvers/viscosity.h"
#include "transfer/faces_to_particles.h"

namespace tide {

void apply_friction(const Grid& grid, const SolidGeometry& solids, double friction, bool viscous,
                    FaceField& u) {
  const auto& near = solids.near_solid_faces;
  if (near.empty()) return;
  // Nothing to do when every surface is frictionless and free-slip (the common static case).
  bool any = false;
  const int surfaces = std::max<int>(kFirstCollider + static_cast<int>(solids.colliders.size()),
                                     static_cast<int>(solids.materials.size()));
  for (int k = 0; k < surfaces && !any; ++k) {
    const BoundaryMaterial m = solids.material(k);
    any = m.slip == SlipCondition::kNo ||
          (m.slip == SlipCondition::kFree && m.friction.value_or(friction) > 0.0);
  }
  if (!any) return;
  // A viscous fluid's no-slip walls, once per call (not per face).
  std::array<bool, kFirstCollider> viscous_wall{};
  for (int wall = kWallLeft; wall <= kWallTop; ++wall)
    viscous_wall[wall] = viscous && viscous_no_slip_wall(grid, solids, wall);
  std::vector<double> updated(near.size());
  parallel_for(near.size(), [&](std::size_t k) {
    const FaceId f = near[k].face;
    const BoundaryMaterial m = solids.material(near[k].surface);
    const double lambda = m.friction.value_or(friction);
    // Wall-law walls get their stress from apply_wall_law (solvers/wall_law.h) instead, and a
    // viscous fluid's no-slip walls from the viscosity stage.
    const bool left_to_viscosity = near[k].surface < kFirstCollider && viscous_wall[near[k].surface];
    if (m.slip == SlipCondition::kWallLaw || left_to_viscosity ||
        (m.slip == SlipCondition::kFree && !(lambda > 0.0))) {
      updated[k] = u[f];
      return;
    }
    const Vec2& n = near[k].normal;
    const Vec2& us = near[k].solid_velocity;
    const int a = axis_index(grid.face_axis(f));
    Vec2 v = interpolate_velocity(grid, u, grid.face_center(f));
    v[a] = u[f];
    v -= us;  // relative to the solid
    const double vn = v.dot(n);
    const Vec2 vt = v - vn * n;
    const double vt_norm = vt.norm();
    double scale = 1.0;
    if (m.slip == SlipCondition::kNo)
      scale = 0.0;
    else if (vn < 0.0 && vt_norm > 0.0)  // Eq. (10) of the seed
      scale = std::isinf(lambda) ? 0.0 : std::max(1.0 - lambda * (-vn) / vt_norm, 0.0);
    updated[k] = us[a] + vn * n[a] + scale * vt[a];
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
    const Vec2& us = inside[k].solid_velocity;
    updated[k] = (v - (v - us).dot(n) * n)[axis_index(grid.face_axis(f))];
  }, 256);
  for (std::size_t k = 0; k < inside.size(); ++k) u[inside[k].face] = updated[k];
}

}  // namespace tide
