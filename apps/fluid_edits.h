#pragma once
// Edits of a running simulation from outside its step (the viewer's mouse): add liquid, push
// liquid. They change only the particles, as a scene's initial seeding does, and raise the CFL
// speed the next substep sees so a push cannot outrun the substep rule.

#include <cstddef>
#include <cstdint>

#include "apps/simulation.h"

namespace tide {

// Seeds a disc of liquid (the scene's particles per cell and pattern, outside colliders and
// inside the domain) moving at `velocity` [m/s]. Returns the number of particles added.
std::size_t add_fluid_disc(Simulation& sim, const Vec2& center, double radius,
                           const Vec2& velocity, std::uint64_t seed);

// Blends the velocity of the particles within `radius` of `center` towards `velocity` [m/s]
// with weight (1 - d / radius)^2 (1 at the centre, 0 at the rim). Returns the number moved.
std::size_t push_fluid(Simulation& sim, const Vec2& center, double radius, const Vec2& velocity);

}  // namespace tide
