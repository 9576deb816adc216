#pragma once
// Static solids on a grid: the domain walls plus collider shapes, sampled the way the
// fractional boundary method of Batty, Bertails & Bridson 2007 needs them.
//
// - collider_phi_nodes: signed distance to the nearest collider at every node [m] (negative
//   inside a collider; kFarAway when there are no colliders).
// - face_fluid_fraction: the fraction of each face's length outside every solid, in [0, 1]
//   (the "u_weights" of [BBB07] Sec. 4). Faces on the domain boundary are walls: 0.
// - near_solid_faces: faces whose centre is within one cell of a wall or collider, with the
//   outward solid normal there (for the friction law of the boundary stage).
// - cut_solid_cells: cells whose centre is inside a collider yet open to the fluid through a
//   face (the liquid level set is extended into them).

#include <vector>

#include "core/shapes.h"
#include "grids/grid.h"

namespace tide {

inline constexpr double kFarAway = 1e30;

struct NearSolidFace {
  FaceId face;
  Vec2 normal;  // unit, pointing out of the solid into the fluid
};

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

  bool has_colliders() const { return !colliders.empty(); }
  // Exact signed distance to the nearest collider at x (kFarAway without colliders).
  double collider_distance(const Vec2& x) const;
};

// Fraction of the segment between two samples of a signed distance that lies where phi > 0
// (outside the solid), assuming phi linear along it ([BBB07]; Batty's fraction_inside).
double fraction_outside(double phi_a, double phi_b);

SolidGeometry build_solid_geometry(const Grid& grid, std::vector<Shape> colliders);

}  // namespace tide
