#include "transfer/particles_to_faces.h"

#include <algorithm>

#include "core/parallel.h"
#include "grids/grid_dispatch.h"

namespace tide {
namespace {

template <class G>
void splat_particle(const G& grid, const Vec2& x, const Vec2& v, FaceField& sum_wu,
                    FaceField& sum_w) {
  for (int a = 0; a < 2; ++a) {
    const Stencil s = grid.face_stencil(static_cast<Axis>(a), x);
    for (int k = 0; k < s.count; ++k) {
      sum_wu[s.id[k]] += s.weight[k] * v[a];
      sum_w[s.id[k]] += s.weight[k];
    }
  }
}

// APIC (Jiang et al. 2015): the particle brings its affine field v_p + C_p (x_f - x_p) to face f,
// component a = axis(f) (row a of C_p is c_a), instead of the constant v_p.
template <class G>
void splat_affine_particle(const G& grid, const Vec2& x, const Vec2& v, const Mat2& c,
                           FaceField& sum_wu, FaceField& sum_w) {
  for (int a = 0; a < 2; ++a) {
    const GradientStencil g = grid.face_gradient_stencil(static_cast<Axis>(a), x);
    // c_a . offset in scalars. As an Eigen dot of c.row(a) with the inlined stencil's offsets,
    // while GradientStencil left its entries past `count` uninitialised, g++ 12.2 at -O2
    // -DNDEBUG addressed the offsets from a null base (ivopts), judged the function pure for
    // that "null access" and deleted its call: P2G splatted nothing (the APIC round-trip tests
    // caught it). The entries are zero-filled now (grids/grid.h); the scalars stay a guard.
    const double cx = c(a, 0), cy = c(a, 1);
    for (int k = 0; k < g.stencil.count; ++k) {
      const Vec2& o = g.offset[k];
      sum_wu[g.stencil.id[k]] += g.stencil.weight[k] * (v[a] + (cx * o.x() + cy * o.y()));
      sum_w[g.stencil.id[k]] += g.stencil.weight[k];
    }
  }
}

template <class G>
void splat(const G& grid, const Particles& particles, Index p, FaceField& sum_wu,
           FaceField& sum_w) {
  if (particles.has_affine())
    splat_affine_particle(grid, particles.position[p], particles.velocity[p],
                          particles.affine[p], sum_wu, sum_w);
  else
    splat_particle(grid, particles.position[p], particles.velocity[p], sum_wu, sum_w);
}

}  // namespace

void particles_to_faces(const Grid& grid, const Particles& particles, const ParticleBins& bins,
                        FaceField& face_velocity, FaceField& face_weight,
                        const ActiveRegion* region) {
  fill_faces(grid, region, face_velocity, 0.0);
  fill_faces(grid, region, face_weight, 0.0);
  if (const auto* mac = dynamic_cast<const MacGrid*>(&grid)) {
    for_each_particle_in_column_stripes(*mac, bins, [&](Index p) {
      splat(*mac, particles, p, face_velocity, face_weight);
    });
  } else {
    for (Index p : bins.order) splat(grid, particles, p, face_velocity, face_weight);
  }
  // A cheap body: large chunks, or the task overhead outweighs the work.
  parallel_for_faces(grid, region, [&](FaceId f) {
    if (face_weight[f] > 0.0) face_velocity[f] /= face_weight[f];
  });
}

}  // namespace tide
