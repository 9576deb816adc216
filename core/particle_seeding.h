#pragma once
// Filling shapes with marker particles (the seed's particle emitter, volume mode).

#include <cstdint>
#include <vector>

#include "core/particles.h"
#include "core/shapes.h"

namespace tide {

enum class SeedingPattern {
  // One particle per stratum at a uniformly random place in it, except along an axis on which
  // open air (inside the domain, outside the region) is within a cell of the stratum's centre:
  // there the particle keeps the centre's coordinate. A jitter across a free surface makes the
  // seeded surface rough: the liquid level set of a jittered 0.5 m pool (200 x 200, 4 per cell)
  // then varies by 0.087 h (std) between columns, against 0.01 h without it, and gravity turns
  // that roughness into a 0.028 m/s grid-scale wave in the first 0.1 s (README, "Hard cases",
  // the resting pools). A domain wall is not air (the level set mirrors particles across it).
  kJittered,
  kLattice,  // one particle at each stratum's centre
};

struct SeedingParams {
  int per_cell = 4;  // particles per grid cell; a perfect square (1, 4, 9, 16, ...)
  SeedingPattern pattern = SeedingPattern::kJittered;
  std::uint64_t seed = 1;  // random seed of the jitter; the same seed gives the same particles
};

struct FluidRegion {
  Shape shape;
  Vec2 velocity = Vec2::Zero();  // initial velocity [m/s]
};

// Seeds particles in every cell of the regular lattice (cell_size, over `domain`) whose strata
// centres (lattice) or jittered points fall inside a region and outside every collider
// (collider signed distance > 0). A cell of side h is split into s x s strata, s = sqrt(per_cell).
// Regions are processed in order; a point inside several regions is seeded once, taking the
// velocity of the first. Deterministic for a given seed. Throws InputError for a per_cell that is
// not a positive perfect square.
void seed_particles(const Box2& domain, const Vec2& cell_size,
                    const std::vector<FluidRegion>& regions, const std::vector<Shape>& colliders,
                    const SeedingParams& params, Particles& particles);

// Whether `region` alone would seed a particle (walking the same candidate points as
// seed_particles, stopping at the first one that lies outside every collider), and if not,
// why: no candidate point lies inside the region and the domain (a region thinner than the
// particle spacing, or outside the domain), or every candidate lies inside a collider.
// Overlap with other regions is not considered. Throws as seed_particles does.
enum class RegionSeeding { kSeeds, kNoCandidate, kAllInColliders };
RegionSeeding probe_region_seeding(const Box2& domain, const Vec2& cell_size,
                                   const FluidRegion& region, const std::vector<Shape>& colliders,
                                   const SeedingParams& params);

}  // namespace tide
