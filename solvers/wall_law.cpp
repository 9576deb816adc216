#include "solvers/wall_law.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/parallel.h"

namespace tide {

double spalding_u_plus(double re_y) {
  if (std::isnan(re_y)) return re_y;  // passed on, for the stage's finite check to report
  if (!(re_y > 0.0)) return 0.0;
  const double c = std::exp(-kWallLawKappa * kWallLawB);
  const double k4 = std::pow(kWallLawKappa, 4);
  // g(u+) = u+ f(u+) - re_y with f(u+) = y+ of [S61]. f >= u+ and f >= c (kappa u+)^4 / 24, so
  // the root lies at or below sqrt(re_y) and (24 re_y / (c kappa^4))^(1/5) (the second is the
  // tighter in the log region, where Newton's steps are short). g is increasing and convex for
  // u+ > 0, so Newton's iterates from the right decrease monotonically to the root. The cap of
  // 200 keeps e^(kappa u+) far from overflow; it lies above the root for re_y below 9.7e36
  // (beyond, the first step overshoots to the right and the iterates then decrease as before).
  double up = std::min({std::sqrt(re_y), std::pow(24.0 * re_y / (c * k4), 0.2), 200.0});
  for (int it = 0; it < 100; ++it) {
    const double k = kWallLawKappa * up;
    const double f = up + c * (std::expm1(k) - k - k * k / 2.0 - k * k * k / 6.0);
    const double df = 1.0 + c * kWallLawKappa * (std::expm1(k) - k - k * k / 2.0);
    const double g = up * f - re_y, dg = f + up * df;
    const double step = g / dg;
    up -= step;
    if (std::abs(step) <= 1e-14 * up) break;
  }
  return up;
}

double wall_friction_velocity(double speed, double y, double nu) {
  const double u = std::abs(speed);
  if (!(u > 0.0)) return 0.0;
  return u / spalding_u_plus(y * u / nu);
}

namespace {

// The domain wall's distance from x [m] and the axis of the faces tangential to it.
struct WallSide {
  double distance;
  Axis tangential;
};

WallSide wall_side(const Box2& domain, int wall, const Vec2& x) {
  switch (wall) {
    case kWallLeft: return {x.x() - domain.min.x(), Axis::kY};
    case kWallRight: return {domain.max.x() - x.x(), Axis::kY};
    case kWallBottom: return {x.y() - domain.min.y(), Axis::kX};
    default: return {domain.max.y() - x.y(), Axis::kX};
  }
}

}  // namespace

bool apply_wall_law(const Grid& grid, const SolidGeometry& solids, double nu, double dt,
                    const CellField& liquid_phi, FaceField& u) {
  bool any = false;
  for (int w = kWallLeft; w <= kWallTop; ++w)
    any = any || solids.material(w).slip == SlipCondition::kWallLaw;
  if (!any) return false;
  const auto& near = solids.near_solid_faces;
  const Box2 domain = grid.domain();
  // Each listed face is written from its own value only, so the loop updates in place.
  parallel_for(near.size(), [&](std::size_t k) {
    const NearSolidFace& n = near[k];
    if (n.surface > kWallTop || solids.material(n.surface).slip != SlipCondition::kWallLaw) return;
    const FaceId f = n.face;
    const WallSide side = wall_side(domain, n.surface, grid.face_center(f));
    // The first row: within one cell spacing along the wall's normal (a tangential face's
    // length), on cells of any aspect.
    if (grid.face_axis(f) != side.tangential || !(side.distance > 0.0) ||
        side.distance >= grid.face_area(f))
      return;
    bool wet = false;
    for (CellId c : grid.face_cells(f)) wet = wet || (c != kNoCell && liquid_phi[c] < 0.0);
    const double speed = std::abs(u[f]);
    if (!wet || !(speed > 0.0)) return;
    const double u_tau = wall_friction_velocity(speed, side.distance, nu);
    u[f] /= 1.0 + dt * u_tau * u_tau / (speed * 2.0 * side.distance);
  }, 256);
  return true;
}

}  // namespace tide
