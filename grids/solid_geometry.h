#pragma once
// Static solids on a grid: the domain walls plus collider shapes, sampled the way the
// fractional boundary method of Batty, Bertails & Bridson 2007 needs them.
//
// - collider_phi_nodes: signed distance to the nearest collider at every node [m] (negative
//   inside a collider; kFarAway when there are no colliders).
// - face_fluid_fraction: the fraction of each face's length outside every solid, in [0, 1]
//   (the "u_weights" of [BBB07] Sec. 4). Faces on the domain boundary are walls: 0.
// - near_solid_faces: faces whose centre is within one cell of a wall or collider (h_x from a
//   side wall, h_y from the floor or ceiling; for a collider's oblique normal n,
//   hypot(n_x h_x, n_y h_y), h on square cells), with the
//   outward solid normal there (for the friction law of the boundary stage).
// - cut_solid_cells: cells whose centre is inside a collider yet open to the fluid through a
//   face (the liquid level set is extended into them).
// - Moving colliders (core/collider.h): the geometry is that of one instant. The velocity of the
//   nearest solid is kept at every near and interior face, and face_solid_velocity holds the
//   normal component of the solid velocity on every face (for the pressure right-hand side of
//   [BBB07] with moving solids); it is empty when nothing moves, and every solid is at rest.
// - Materials: each near or interior face names the surface it belongs to: the domain walls
//   (kWallLeft .. kWallTop) or collider k (kFirstCollider + k), whose friction and slip
//   condition are in `materials` (empty: every surface has the default material).

#include <array>
#include <vector>

#include "core/collider.h"
#include "core/shapes.h"
#include "grids/grid.h"

namespace tide {

inline constexpr double kFarAway = 1e30;

inline constexpr int kWallLeft = 0, kWallRight = 1, kWallBottom = 2, kWallTop = 3;
inline constexpr int kFirstCollider = 4;

struct NearSolidFace {
  FaceId face;
  Vec2 normal;  // unit, pointing out of the solid into the fluid
  int surface = 0;                     // kWallLeft .. kWallTop, or kFirstCollider + collider
  Vec2 solid_velocity = Vec2::Zero();  // velocity of that solid at the face centre [m/s]
};

// Domain walls in the order kWallLeft, kWallRight, kWallBottom, kWallTop.
using WallMaterials = std::array<BoundaryMaterial, 4>;

struct SolidGeometry {
  std::vector<Shape> colliders;
  NodeField collider_phi_nodes;
  FaceField face_fluid_fraction;
  std::vector<NearSolidFace> near_solid_faces;
  // Domain-boundary faces (closed walls).
  std::vector<FaceId> wall_faces;
  // Closed faces inside colliders within two cells of the surface, with the collider normal.
  std::vector<NearSolidFace> collider_interior_faces;
  // Cells whose centre lies inside a collider but that have an open face (fraction > 0).
  std::vector<CellId> cut_solid_cells;
  // Surface materials by surface index (walls, then colliders); empty = all default.
  std::vector<BoundaryMaterial> materials;
  // Rigid velocity of each collider (empty: all at rest).
  std::vector<RigidVelocity> collider_velocity;
  // Normal component of the solid velocity on each face [m/s]; empty when nothing moves.
  FaceField face_solid_velocity;
  double time = 0.0;  // the instant the moving colliders were placed at [s]

  bool has_colliders() const { return !colliders.empty(); }
  bool has_moving_solids() const { return face_solid_velocity.size() > 0; }
  // Exact signed distance to the nearest collider at x (kFarAway without colliders); `nearest`
  // (if given) receives that collider's index, or -1.
  double collider_distance(const Vec2& x, int* nearest = nullptr) const;
  // Material of a surface index (the default material when materials is empty).
  BoundaryMaterial material(int surface) const {
    return surface < static_cast<int>(materials.size()) ? materials[surface] : BoundaryMaterial{};
  }
  // Largest speed of a moving solid over the domain's corners and its colliders' bounds [m/s],
  // at `time`, or (second form) with each collider's speeds bounded by bounds[k] (one per
  // collider, as collider_speed_bound gives them over an interval).
  double max_solid_speed(const Grid& grid) const;
  double max_solid_speed(const Grid& grid, const std::vector<RigidSpeedBound>& bounds) const;
};

// Fraction of the segment between two samples of a signed distance that lies where phi > 0
// (outside the solid), assuming phi linear along it ([BBB07]; Batty's fraction_inside). Both
// ends at phi = 0 (a segment on the surface) count as closed: 0.
double fraction_outside(double phi_a, double phi_b);

// Static colliders, default materials.
SolidGeometry build_solid_geometry(const Grid& grid, std::vector<Shape> colliders);

// The colliders where they are at `time` [s], with their velocities and materials and the
// walls' materials. Called again whenever a collider moves (only then).
SolidGeometry build_solid_geometry(const Grid& grid, const std::vector<Collider>& colliders,
                                   const WallMaterials& walls, double time);

// True when some collider moves (the geometry must then be rebuilt as time advances).
bool any_collider_moves(const std::vector<Collider>& colliders);

}  // namespace tide
