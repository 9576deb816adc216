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

}  // namespace

void particles_to_faces(const Grid& grid, const Particles& particles, const ParticleBins& bins,
                        FaceField& face_velocity, FaceField& face_weight) {
  const Index faces = grid.num_faces();
  face_velocity.setZero(faces);
  face_weight.setZero(faces);
  if (const auto* mac = dynamic_cast<const MacGrid*>(&grid)) {
    for_each_particle_in_column_stripes(*mac, bins, [&](Index p) {
      splat_particle(*mac, particles.position[p], particles.velocity[p], face_velocity, face_weight);
    });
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
