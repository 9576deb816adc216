#include "grids/solid_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/parallel.h"

namespace tide {

double SolidGeometry::collider_distance(const Vec2& x, int* nearest) const {
  double d = kFarAway;
  int k_min = -1;
  for (std::size_t k = 0; k < colliders.size(); ++k) {
    const double dk = colliders[k].signed_distance(x);
    if (dk < d) {
      d = dk;
      k_min = static_cast<int>(k);
    }
  }
  if (nearest) *nearest = k_min;
  return d;
}

double SolidGeometry::max_solid_speed(const Grid& grid) const {
  std::vector<RigidSpeedBound> now;
  for (const RigidVelocity& v : collider_velocity)
    now.push_back({v.velocity.norm(), std::abs(v.angular)});
  return max_solid_speed(grid, now);
}

double SolidGeometry::max_solid_speed(const Grid& grid,
                                      const std::vector<RigidSpeedBound>& bounds) const {
  double speed = 0.0;
  for (std::size_t k = 0; k < collider_velocity.size() && k < bounds.size(); ++k) {
    // The distance from the rotation centre to the collider's points does not change as both
    // move rigidly: the corners of its bounds now bound it.
    const Vec2 center = collider_velocity[k].center;
    const Box2 b = colliders[k].bounds().value_or(grid.domain());
    double reach = 0.0;
    for (const Vec2& corner : {b.min, b.max, Vec2(b.min.x(), b.max.y()), Vec2(b.max.x(), b.min.y())})
      reach = std::max(reach, (corner - center).norm());
    speed = std::max(speed, bounds[k].linear + bounds[k].angular * reach);
  }
  return speed;
}

bool any_collider_moves(const std::vector<Collider>& colliders) {
  for (const Collider& c : colliders)
    if (!c.motion.is_static()) return true;
  return false;
}

double fraction_outside(double phi_a, double phi_b) {
  // A segment with both ends on the surface (phi = 0) lies on it: a face of a grid-aligned
  // solid's side, which must be closed (open, it would let the liquid through a solid one
  // cell thick whose sides lie on grid lines). Every other case is as in [BBB07].
  if (phi_a <= 0.0 && phi_b <= 0.0) return 0.0;
  if (phi_a >= 0.0 && phi_b >= 0.0) return 1.0;
  // One end inside: the zero crossing splits the segment linearly.
  const double outside = phi_a >= 0.0 ? phi_a : phi_b;
  const double inside = phi_a >= 0.0 ? phi_b : phi_a;
  return outside / (outside - inside);
}

namespace {

// Distance from x to the nearest domain wall, with the wall's inward normal. Nearest in cells:
// each distance over the cell spacing along that wall's normal (`spacing`, along x and y), so
// that a face half a cell above the floor belongs to the floor even when the side wall is
// nearer in metres (a corner of cells taller than wide).
double wall_distance(const Box2& box, const Vec2& x, const Vec2& spacing, Vec2& normal,
                     int& wall) {
  const double d[4] = {x.x() - box.min.x(), box.max.x() - x.x(), x.y() - box.min.y(),
                       box.max.y() - x.y()};
  const Vec2 n[4] = {Vec2(1, 0), Vec2(-1, 0), Vec2(0, 1), Vec2(0, -1)};
  int k = 0;
  for (int q = 1; q < 4; ++q)
    if (d[q] * spacing[k / 2] < d[k] * spacing[q / 2]) k = q;  // d_q / s_q < d_k / s_k
  normal = n[k];
  wall = k;  // kWallLeft, kWallRight, kWallBottom, kWallTop
  return d[k];
}

}  // namespace

namespace {

// The shared builder: s.colliders (placed), s.collider_velocity and s.materials are set.
void sample_solids(const Grid& grid, SolidGeometry& s) {
  const Index nodes = grid.num_nodes();
  const Index faces = grid.num_faces();
  s.collider_phi_nodes.setConstant(nodes, kFarAway);
  if (s.has_colliders())
    parallel_for(nodes, [&](std::size_t n) {
      s.collider_phi_nodes[n] = s.collider_distance(grid.node_position(static_cast<NodeId>(n)));
    });

  s.face_fluid_fraction.resize(faces);
  const double h = grid.min_cell_size();
  std::vector<std::uint8_t> near(faces, 0);
  std::vector<Vec2> normal(faces, Vec2::Zero());
  std::vector<int> surface(faces, 0);
  parallel_for(faces, [&](std::size_t fi) {
    const FaceId f = static_cast<FaceId>(fi);
    const auto cells = grid.face_cells(f);
    if (cells[0] == kNoCell || cells[1] == kNoCell) {
      s.face_fluid_fraction[f] = 0.0;  // a domain wall
      near[f] = 2;
      return;
    }
    const auto ends = grid.face_nodes(f);
    s.face_fluid_fraction[f] =
        fraction_outside(s.collider_phi_nodes[ends[0]], s.collider_phi_nodes[ends[1]]);
    const Vec2 x = grid.face_center(f);
    // The cell spacing at the face along x and y (along its axis, and across).
    const int a = axis_index(grid.face_axis(f));
    Vec2 spacing;
    spacing[a] = grid.face_cell_distance(f);
    spacing[1 - a] = grid.face_area(f);
    Vec2 n;
    int wall = 0;
    double d = wall_distance(grid.domain(), x, spacing, n, wall);
    surface[f] = wall;
    if (s.has_colliders()) {
      int k = -1;
      const double dc = s.collider_distance(x, &k);
      if (dc < d) {
        d = dc;
        surface[f] = kFirstCollider + k;
        n = Vec2::Zero();
        // Normal of the nearest collider (finite differences of the union's distance).
        const double e = 1e-3 * h;
        n = Vec2(s.collider_distance(x + Vec2(e, 0)) - s.collider_distance(x - Vec2(e, 0)),
                 s.collider_distance(x + Vec2(0, e)) - s.collider_distance(x - Vec2(0, e)));
        const double len = n.norm();
        n = len > 0.0 ? Vec2(n / len) : Vec2::Zero();
      }
    }
    // "One cell" along the normal: the face's cell spacing there (h_y from the floor, h_x from a
    // side wall), so that the first row of faces beside a wall, half a cell from it, is near on
    // cells of any aspect (with h the smaller side, a floor under cells twice as tall as wide
    // had none).
    const double reach = std::hypot(n.x() * spacing.x(), n.y() * spacing.y());
    if (s.face_fluid_fraction[f] > 0.0 && d < reach && n.squaredNorm() > 0.0) {
      near[f] = 1;
      normal[f] = n;
    } else if (s.face_fluid_fraction[f] == 0.0 && d > -2.0 * reach && n.squaredNorm() > 0.0) {
      near[f] = 3;
      normal[f] = n;
    }
  });
  // The velocity of the solid a face belongs to (walls are at rest).
  auto solid_velocity = [&](int surf, const Vec2& x) {
    const int k = surf - kFirstCollider;
    if (k < 0 || s.collider_velocity.empty()) return Vec2(Vec2::Zero());
    return s.collider_velocity[static_cast<std::size_t>(k)].at(x);
  };
  for (FaceId f = 0; f < faces; ++f) {
    if (near[f] == 1)
      s.near_solid_faces.push_back(
          {f, normal[f], surface[f], solid_velocity(surface[f], grid.face_center(f))});
    if (near[f] == 2) s.wall_faces.push_back(f);
    if (near[f] == 3)
      s.collider_interior_faces.push_back(
          {f, normal[f], surface[f], solid_velocity(surface[f], grid.face_center(f))});
  }
  if (!s.collider_velocity.empty()) {
    // Every face partly covered by a collider gets the normal velocity of the collider nearest
    // its centre; fully open faces and the domain walls keep 0.
    s.face_solid_velocity.setZero(faces);
    parallel_for(faces, [&](std::size_t fi) {
      const FaceId f = static_cast<FaceId>(fi);
      if (s.face_fluid_fraction[f] >= 1.0 || near[f] == 2) return;
      const Vec2 x = grid.face_center(f);
      int k = -1;
      s.collider_distance(x, &k);
      if (k < 0) return;
      s.face_solid_velocity[f] =
          s.collider_velocity[static_cast<std::size_t>(k)].at(x)[axis_index(grid.face_axis(f))];
    });
  }
  if (s.has_colliders())
    for (CellId c = 0; c < grid.num_cells(); ++c) {
      if (s.collider_distance(grid.cell_center(c)) >= 0.0) continue;
      for (const CellFace& cf : grid.cell_faces(c))
        if (s.face_fluid_fraction[cf.face] > 0.0) {
          s.cut_solid_cells.push_back(c);
          break;
        }
    }
}

}  // namespace

SolidGeometry build_solid_geometry(const Grid& grid, std::vector<Shape> colliders) {
  SolidGeometry s;
  s.colliders = std::move(colliders);
  sample_solids(grid, s);
  return s;
}

SolidGeometry build_solid_geometry(const Grid& grid, const std::vector<Collider>& colliders,
                                   const WallMaterials& walls, double time) {
  SolidGeometry s;
  s.time = time;
  const bool moving = any_collider_moves(colliders);
  bool custom_material = false;
  for (const BoundaryMaterial& m : walls)
    custom_material = custom_material || m.friction || m.slip != SlipCondition::kFree;
  s.materials.assign(walls.begin(), walls.end());
  for (const Collider& c : colliders) {
    // The law of the wall measures the distance to a domain wall (solvers/wall_law.h); the
    // scene loader rejects it on colliders, and so does this.
    if (c.material.slip == SlipCondition::kWallLaw)
      throw std::invalid_argument("build_solid_geometry: slip wall_law is for domain walls only");
    s.colliders.push_back(collider_shape_at(c, time));
    s.materials.push_back(c.material);
    custom_material = custom_material || c.material.friction || c.material.slip != SlipCondition::kFree;
    if (moving) s.collider_velocity.push_back(collider_pose(c.motion, time).velocity);
  }
  if (!custom_material) s.materials.clear();
  sample_solids(grid, s);
  return s;
}

}  // namespace tide
