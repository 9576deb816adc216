#include "grids/solid_geometry.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"

namespace tide {

double SolidGeometry::collider_distance(const Vec2& x) const {
  double d = kFarAway;
  for (const Shape& s : colliders) d = std::min(d, s.signed_distance(x));
  return d;
}

double fraction_outside(double phi_a, double phi_b) {
  if (phi_a >= 0.0 && phi_b >= 0.0) return 1.0;
  if (phi_a < 0.0 && phi_b < 0.0) return 0.0;
  // One end inside: the zero crossing splits the segment linearly.
  const double outside = phi_a >= 0.0 ? phi_a : phi_b;
  const double inside = phi_a >= 0.0 ? phi_b : phi_a;
  return outside / (outside - inside);
}

namespace {

// Distance from x to the nearest domain wall, with the wall's inward normal.
double wall_distance(const Box2& box, const Vec2& x, Vec2& normal) {
  const double d[4] = {x.x() - box.min.x(), box.max.x() - x.x(), x.y() - box.min.y(),
                       box.max.y() - x.y()};
  const Vec2 n[4] = {Vec2(1, 0), Vec2(-1, 0), Vec2(0, 1), Vec2(0, -1)};
  int k = static_cast<int>(std::min_element(d, d + 4) - d);
  normal = n[k];
  return d[k];
}

}  // namespace

SolidGeometry build_solid_geometry(const Grid& grid, std::vector<Shape> colliders) {
  SolidGeometry s;
  s.colliders = std::move(colliders);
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
    Vec2 n;
    double d = wall_distance(grid.domain(), x, n);
    if (s.has_colliders()) {
      const double dc = s.collider_distance(x);
      if (dc < d) {
        d = dc;
        n = Vec2::Zero();
        // Normal of the nearest collider (finite differences of the union's distance).
        const double e = 1e-3 * h;
        n = Vec2(s.collider_distance(x + Vec2(e, 0)) - s.collider_distance(x - Vec2(e, 0)),
                 s.collider_distance(x + Vec2(0, e)) - s.collider_distance(x - Vec2(0, e)));
        const double len = n.norm();
        n = len > 0.0 ? Vec2(n / len) : Vec2::Zero();
      }
    }
    if (s.face_fluid_fraction[f] > 0.0 && d < h && n.squaredNorm() > 0.0) {
      near[f] = 1;
      normal[f] = n;
    } else if (s.face_fluid_fraction[f] == 0.0 && d > -2.0 * h && n.squaredNorm() > 0.0) {
      near[f] = 3;
      normal[f] = n;
    }
  });
  for (FaceId f = 0; f < faces; ++f) {
    if (near[f] == 1) s.near_solid_faces.push_back({f, normal[f]});
    if (near[f] == 2) s.wall_faces.push_back(f);
    if (near[f] == 3) s.collider_interior_faces.push_back({f, normal[f]});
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
  return s;
}

}  // namespace tide
