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

void splat_mac_striped(const MacGrid& grid, const Particles& particles, const ParticleBins& bins,
                       FaceField& sum_wu, FaceField& sum_w) {
  // Stripe width depends on the grid only (never on the thread count), so the order in which
  // any face accumulates its contributions is fixed.
  const Index width = std::max<Index>(2, grid.nx() / 32);
  const Index stripes = (grid.nx() + width - 1) / width;
  for (Index parity = 0; parity < 2; ++parity) {
    const Index count = (stripes - parity + 1) / 2;
    parallel_for(
        static_cast<std::size_t>(count),
        [&](std::size_t k) {
          const Index stripe = 2 * static_cast<Index>(k) + parity;
          const Index i_begin = stripe * width;
          const Index i_end = std::min(grid.nx(), i_begin + width);
          for (Index j = 0; j < grid.ny(); ++j)
            for (Index i = i_begin; i < i_end; ++i)
              for (Index p : bins.particles_in(grid.cell(i, j)))
                splat_particle(grid, particles.position[p], particles.velocity[p], sum_wu, sum_w);
        },
        1);
  }
}

}  // namespace

void particles_to_faces(const Grid& grid, const Particles& particles, const ParticleBins& bins,
                        FaceField& face_velocity, FaceField& face_weight) {
  const Index faces = grid.num_faces();
  face_velocity.setZero(faces);
  face_weight.setZero(faces);
  if (const auto* mac = dynamic_cast<const MacGrid*>(&grid)) {
    splat_mac_striped(*mac, particles, bins, face_velocity, face_weight);
  } else {
    for (Index p : bins.order)
      splat_particle(grid, particles.position[p], particles.velocity[p], face_velocity,
                     face_weight);
  }
  // A cheap body: large chunks, or the task overhead outweighs the work.
  parallel_for(static_cast<std::size_t>(faces), [&](std::size_t f) {
    if (face_weight[f] > 0.0) face_velocity[f] /= face_weight[f];
  }, 32768);
}

}  // namespace tide
