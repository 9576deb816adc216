#include "apps/particle_colouring.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"
#include "transfer/faces_to_particles.h"

namespace tide {

std::string_view colour_field_name(ColourField field) {
  switch (field) {
    case ColourField::kSpeed:
      return "speed";
    case ColourField::kPressure:
      return "pressure";
    case ColourField::kVorticity:
      return "vorticity";
  }
  return "speed";
}

std::vector<double> particle_values(const Simulation& sim, ColourField field) {
  const Particles& p = sim.state().particles;
  const Grid& grid = sim.grid();
  std::vector<double> values(p.size(), 0.0);
  switch (field) {
    case ColourField::kSpeed:
      parallel_for(p.size(), [&](std::size_t i) { values[i] = p.velocity[i].norm(); });
      break;
    case ColourField::kPressure: {
      const CellField& pressure = sim.state().cell_pressure;
      if (pressure.size() != grid.num_cells()) break;
      parallel_for(p.size(), [&](std::size_t i) { values[i] = pressure[grid.locate(p.position[i])]; });
      break;
    }
    case ColourField::kVorticity: {
      const FaceField& u = sim.state().face_velocity;
      if (u.size() != grid.num_faces()) break;
      const double h = grid.min_cell_size();
      const Vec2 dx(h, 0.0), dy(0.0, h);
      parallel_for(p.size(), [&](std::size_t i) {
        const Vec2& x = p.position[i];
        const double dv_dx = (interpolate_velocity(grid, u, x + dx).y() -
                              interpolate_velocity(grid, u, x - dx).y()) / (2.0 * h);
        const double du_dy = (interpolate_velocity(grid, u, x + dy).x() -
                              interpolate_velocity(grid, u, x - dy).x()) / (2.0 * h);
        values[i] = dv_dx - du_dy;
      });
      break;
    }
  }
  return values;
}

ColourScale automatic_colour_scale(const Simulation& sim, ColourField field, double range) {
  const Particles& p = sim.state().particles;
  const Vec2 g = sim.config().step.gravity;
  const double g_norm = g.norm();
  const Box2 d = sim.grid().domain();
  // The domain corner furthest along g: the lowest point a particle can fall to.
  double lowest = -1e300;
  if (g_norm > 0.0)
    for (const Vec2& c : {d.min, d.max, Vec2(d.min.x(), d.max.y()), Vec2(d.max.x(), d.min.y())})
      lowest = std::max(lowest, c.dot(g) / g_norm);
  double speed = 0.0, depth = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double drop = g_norm > 0.0 ? std::max(0.0, lowest - p.position[i].dot(g) / g_norm) : 0.0;
    depth = std::max(depth, drop);
    speed = std::max(speed, std::sqrt(p.velocity[i].squaredNorm() + 2.0 * g_norm * drop));
  }
  if (!(speed > 0.0)) speed = 1.0;
  ColourScale scale;
  switch (field) {
    case ColourField::kSpeed:
      scale = {ColourMap::kViridis, 0.0, range > 0.0 ? range : speed, "speed [m/s]"};
      break;
    case ColourField::kPressure: {
      double pmax = sim.config().step.density * g_norm * depth;
      if (!(pmax > 0.0)) pmax = 1.0;
      scale = {ColourMap::kViridis, 0.0, range > 0.0 ? range : pmax, "pressure [Pa]"};
      break;
    }
    case ColourField::kVorticity: {
      const double w = range > 0.0 ? range : speed / (10.0 * sim.grid().min_cell_size());
      scale = {ColourMap::kCoolWarm, -w, w, "vorticity [1/s]"};
      break;
    }
  }
  return scale;
}

FrameScene frame_scene(const Simulation& sim, const std::vector<double>& values,
                       const ColourScale& scale) {
  const SceneConfig& c = sim.config();
  const Particles& p = sim.state().particles;
  // Disc radius 0.75 of the particle spacing h / sqrt(per cell): past the half-diagonal
  // (0.71), so a full region reads as a continuous body of liquid.
  const double spacing = sim.grid().min_cell_size() / std::sqrt(double(c.particles.per_cell));
  return FrameScene{.domain = sim.grid().domain(),
                    .solids = &sim.solids(),
                    .positions = p.position,
                    .values = values,
                    .particle_radius = 0.75 * spacing,
                    .scale = scale,
                    .time = sim.state().time,
                    .frame = sim.frame()};
}

}  // namespace tide
