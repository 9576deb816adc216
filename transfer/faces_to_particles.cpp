#include "transfer/faces_to_particles.h"

#include <stdexcept>

#include "core/parallel.h"
#include "grids/grid_dispatch.h"

namespace tide {

Vec2 interpolate_velocity(const Grid& grid, const FaceField& u, const Vec2& x) {
  return Vec2(grid.face_stencil(Axis::kX, x).apply(u), grid.face_stencil(Axis::kY, x).apply(u));
}

namespace {
// One velocity component at a particle: its interpolated value and change (PIC/FLIP), or its
// value and gradient (APIC).
struct ComponentSums {
  double pic = 0.0, delta = 0.0;
};
struct ComponentGradient {
  double value = 0.0, dx = 0.0, dy = 0.0;
};
}  // namespace

void faces_to_particles(const Grid& grid, const FaceField& u_new, const FaceField& u_old,
                        double flip_ratio, Particles& particles, std::vector<Vec2>* grid_velocity) {
  if (grid_velocity) grid_velocity->resize(particles.size());
  with_concrete_grid(grid, [&](const auto& g) {
    parallel_for(particles.size(), [&](std::size_t p) {
      const Vec2& x = particles.position[p];
      // One component's interpolated velocity and change, as two scalars: gathered into a
      // Vec2 inside a loop over the axes, the halves went through the stack and came back as
      // one 16-byte load that two 8-byte stores cannot forward (a stall every particle).
      auto component = [&](Axis axis) {
        const Stencil s = g.face_stencil(axis, x);
        ComponentSums sums;
        for (int k = 0; k < s.count; ++k) {
          sums.pic += s.weight[k] * u_new[s.id[k]];
          sums.delta += s.weight[k] * (u_new[s.id[k]] - u_old[s.id[k]]);
        }
        return sums;
      };
      const ComponentSums cx = component(Axis::kX), cy = component(Axis::kY);
      Vec2& v = particles.velocity[p];
      const double keep = 1.0 - flip_ratio;
      v = Vec2(keep * cx.pic + flip_ratio * (v.x() + cx.delta),
               keep * cy.pic + flip_ratio * (v.y() + cy.delta));
      if (grid_velocity) (*grid_velocity)[p] = Vec2(cx.pic, cy.pic);
    });
  });
}

void faces_to_particles_apic(const Grid& grid, const FaceField& u, Particles& particles,
                             std::vector<Vec2>* grid_velocity) {
  if (particles.affine.size() != particles.size())
    throw std::logic_error("faces_to_particles_apic: particles carry no affine matrices");
  if (grid_velocity) grid_velocity->resize(particles.size());
  with_concrete_grid(grid, [&](const auto& g) {
    parallel_for(particles.size(), [&](std::size_t p) {
      const Vec2& x = particles.position[p];
      // Per component, in scalars, for the reason faces_to_particles gives.
      auto component = [&](Axis axis) {
        const GradientStencil s = g.face_gradient_stencil(axis, x);
        ComponentGradient sums;
        for (int k = 0; k < s.stencil.count; ++k) {
          const double u_f = u[s.stencil.id[k]];
          sums.value += s.stencil.weight[k] * u_f;
          sums.dx += s.gradient[k].x() * u_f;
          sums.dy += s.gradient[k].y() * u_f;
        }
        return sums;
      };
      const ComponentGradient cx = component(Axis::kX), cy = component(Axis::kY);
      particles.velocity[p] = Vec2(cx.value, cy.value);
      Mat2& c = particles.affine[p];  // row a: the gradient of component a
      c(0, 0) = cx.dx;
      c(0, 1) = cx.dy;
      c(1, 0) = cy.dx;
      c(1, 1) = cy.dy;
      if (grid_velocity) (*grid_velocity)[p] = Vec2(cx.value, cy.value);
    });
  });
}

}  // namespace tide
