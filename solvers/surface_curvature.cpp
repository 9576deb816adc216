#include "solvers/surface_curvature.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/parallel.h"
#include "grids/mac_grid.h"

namespace tide {
namespace {

constexpr double kFitRadiusCells = 3.0;  // crossings within this distance enter a fit
// Crossings whose normal makes a larger angle with the fitted point's (cos below this) belong to
// another side of the liquid (a thin sheet's far face) and are left out.
constexpr double kSameSideCosine = -0.25;

// Where the surface crosses the segment between the centres of a face's two cells (their signs
// differ), and the normal there, for the faces where it does (increasing face id).
struct Crossings {
  std::vector<FaceId> faces;
  std::vector<Vec2> point, normal;

  // The crossing on face f, or -1.
  Index find(FaceId f) const {
    const auto it = std::lower_bound(faces.begin(), faces.end(), f);
    return it != faces.end() && *it == f ? static_cast<Index>(it - faces.begin()) : -1;
  }
};

// The cells (i, j) on the minus and plus side of face f, or false for a domain-boundary face.
bool face_sides(const MacGrid& g, FaceId f, std::array<Index, 4>& ij) {
  const auto [i, j] = g.face_ij(f);
  if (f < g.num_x_faces()) {
    if (i == 0 || i == g.nx()) return false;
    ij = {i - 1, j, i, j};
  } else {
    if (j == 0 || j == g.ny()) return false;
    ij = {i, j - 1, i, j};
  }
  return true;
}

Crossings find_crossings(const MacGrid& g, const CellField& phi) {
  const Index nx = g.nx(), ny = g.ny();
  const Vec2 h = g.spacing();
  Crossings cr;
  cr.faces = parallel_collect<FaceId>(static_cast<std::size_t>(g.num_faces()), [&](std::size_t f) {
    std::array<Index, 4> ij{};
    if (!face_sides(g, static_cast<FaceId>(f), ij)) return false;
    return (phi[g.cell(ij[0], ij[1])] < 0.0) != (phi[g.cell(ij[2], ij[3])] < 0.0);
  });
  cr.point.resize(cr.faces.size());
  cr.normal.resize(cr.faces.size());
  // phi at (i, j) with indices clamped into the grid (a wall mirrors the level set).
  auto at = [&](Index i, Index j) {
    return phi[g.cell(std::clamp<Index>(i, 0, nx - 1), std::clamp<Index>(j, 0, ny - 1))];
  };
  auto dx = [&](Index i, Index j) { return (at(i + 1, j) - at(i - 1, j)) / (2.0 * h.x()); };
  auto dy = [&](Index i, Index j) { return (at(i, j + 1) - at(i, j - 1)) / (2.0 * h.y()); };
  parallel_for(cr.faces.size(), [&](std::size_t k) {
    const FaceId f = cr.faces[k];
    std::array<Index, 4> ij{};
    face_sides(g, f, ij);
    const auto [ia, ja, ib, jb] = ij;
    const double pa = at(ia, ja), pb = at(ib, jb);
    const double frac = pa / (pa - pb);  // of the way from a's centre to b's
    const Vec2 xa = g.cell_center(g.cell(ia, ja));
    Vec2 grad;
    if (f < g.num_x_faces()) {
      cr.point[k] = xa + Vec2(frac * h.x(), 0.0);
      grad = Vec2((pb - pa) / h.x(), 0.5 * (dy(ia, ja) + dy(ib, jb)));
    } else {
      cr.point[k] = xa + Vec2(0.0, frac * h.y());
      grad = Vec2(0.5 * (dx(ia, ja) + dx(ib, jb)), (pb - pa) / h.y());
    }
    // The difference across the face is nonzero (the signs differ), so the gradient is too.
    cr.normal[k] = grad.normalized();
  }, 256);
  return cr;
}

// kappa of the circle fitted around crossing k (see the header).
double fitted_curvature(const MacGrid& g, const Crossings& cr, Index k) {
  const Vec2 h = g.spacing();
  const double hmin = std::min(h.x(), h.y());
  const double radius = kFitRadiusCells * hmin;
  const Box2 walls = g.domain();
  const Vec2 xi = cr.point[k], ni = cr.normal[k];
  const Vec2 ti(-ni.y(), ni.x());
  // Walls near enough to x_I for an image to fall within the radius.
  const bool near_x[2] = {xi.x() - walls.min.x() < radius, walls.max.x() - xi.x() < radius};
  const bool near_y[2] = {xi.y() - walls.min.y() < radius, walls.max.y() - xi.y() < radius};
  const bool any_wall = near_x[0] || near_x[1] || near_y[0] || near_y[1];

  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  int count = 0;
  auto add = [&](const Vec2& x, const Vec2& n) {
    if (n.dot(ni) < kSameSideCosine) return;
    const Vec2 d = x - xi;
    const double d2 = d.squaredNorm() / (radius * radius);
    if (d2 >= 1.0) return;
    const double w = (1.0 - d2) * (1.0 - d2);
    const double t = d.dot(ti) / hmin, s = d.dot(ni) / hmin;  // in cells
    const Eigen::Vector3d row(1.0, t, t * t + s * s);
    m += w * row * row.transpose();
    r += w * s * row;
    ++count;
  };
  // Faces whose crossing can lie within the radius: those of the cells in a window around x_I.
  const Index reach_i = static_cast<Index>(std::ceil(radius / h.x())) + 1;
  const Index reach_j = static_cast<Index>(std::ceil(radius / h.y())) + 1;
  const Index ci = static_cast<Index>((xi.x() - walls.min.x()) / h.x());
  const Index cj = static_cast<Index>((xi.y() - walls.min.y()) / h.y());
  const Index nx = g.nx(), ny = g.ny();
  for (Index j = std::max<Index>(0, cj - reach_j); j <= std::min(ny - 1, cj + reach_j); ++j)
    for (Index i = std::max<Index>(0, ci - reach_i); i <= std::min(nx - 1, ci + reach_i); ++i)
      for (const FaceId fj : {g.x_face(i + 1, j), g.y_face(i, j + 1)}) {
        if (fj >= g.num_faces()) continue;
        const Index kj = cr.find(fj);
        if (kj < 0) continue;
        const Vec2& x = cr.point[kj];
        const Vec2& n = cr.normal[kj];
        add(x, n);
        if (!any_wall) continue;
        // Mirror images across the walls near x_I (and across both at a corner).
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) {
            if (a == 0 && b == 0) continue;
            if ((a > 0 && !near_x[a - 1]) || (b > 0 && !near_y[b - 1])) continue;
            Vec2 y = x, m_n = n;
            if (a > 0) {
              y.x() = 2.0 * (a == 1 ? walls.min.x() : walls.max.x()) - x.x();
              m_n.x() = -n.x();
            }
            if (b > 0) {
              y.y() = 2.0 * (b == 1 ? walls.min.y() : walls.max.y()) - x.y();
              m_n.y() = -n.y();
            }
            add(y, m_n);
          }
      }
  if (count < 3) return 0.0;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
  if (lu.rank() < 3) return 0.0;
  const Eigen::Vector3d c = lu.solve(r);  // F, D, A in cells
  const double F = c[0], D = c[1], A = c[2];
  const double radicand = 1.0 + D * D - 4.0 * A * F;
  if (!(radicand > 0.0)) return 0.0;
  const double kappa = -2.0 * A / std::sqrt(radicand) / hmin;
  return std::clamp(kappa, -1.0 / hmin, 1.0 / hmin);
}

}  // namespace

void require_surface_curvature_grid(const Grid& grid) {
  if (dynamic_cast<const MacGrid*>(&grid) == nullptr)
    throw NotImplementedError("the free surface's curvature is not implemented yet on '" +
                              std::string(grid.type_name()) + "' grids, only on the MAC grid");
}

void free_surface_curvature(const Grid& grid, const CellField& liquid_phi,
                            FaceField& face_curvature) {
  require_surface_curvature_grid(grid);
  const auto* mac = static_cast<const MacGrid*>(&grid);
  face_curvature.setZero(grid.num_faces());
  const Crossings cr = find_crossings(*mac, liquid_phi);
  parallel_for(cr.faces.size(), [&](std::size_t k) {
    face_curvature[cr.faces[k]] = fitted_curvature(*mac, cr, static_cast<Index>(k));
  }, 64);
}

void laplace_pressure_on_faces(const Grid& grid, const CellField& liquid_phi,
                               double surface_tension, FaceField& face_surface_pressure) {
  free_surface_curvature(grid, liquid_phi, face_surface_pressure);
  face_surface_pressure *= surface_tension;  // p_liquid - p_air = sigma kappa
}

}  // namespace tide
