#pragma once
// What the particles of a picture are coloured by, read from a running Simulation: speed |v_p|,
// the pressure of the particle's cell, or the vorticity of the grid velocity at the particle.

#include <string_view>
#include <vector>

#include "apps/colour_map.h"
#include "apps/frame_render.h"
#include "apps/scene_config.h"
#include "apps/simulation.h"

namespace tide {

std::string_view colour_field_name(ColourField field);

// One value per particle, in the unit of the field: speed [m/s], pressure [Pa] (the last
// substep's, 0 in air), vorticity dv/dx - du/dy [1/s] (central differences of the interpolated
// face velocity, one cell apart).
std::vector<double> particle_values(const Simulation& sim, ColourField field);

// A fixed scale for a whole run, from the state it is given (the initial one):
// speed [0, max_p sqrt(|v_p|^2 + 2 |g| d_p)] (d_p the particle's height above the domain's
// lowest point along g: the fastest it can fall); pressure [0, rho |g| max_p d_p] (hydrostatic
// at that depth); vorticity symmetric, the speed scale per 10 cells. `range` > 0 replaces the
// upper end (and -range the lower end of vorticity).
ColourScale automatic_colour_scale(const Simulation& sim, ColourField field, double range = 0.0);

// The picture of the simulation's current state (spans point into `sim` and `values`).
FrameScene frame_scene(const Simulation& sim, const std::vector<double>& values,
                       const ColourScale& scale);

}  // namespace tide
