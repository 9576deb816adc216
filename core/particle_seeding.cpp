#include "core/particle_seeding.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "core/error.h"

namespace tide {
namespace {

// SplitMix64's output function (Steele et al. 2014): a bijective 64-bit mixer. Hand-written
// rather than <random> distributions so the jitter is bit-identical across standard libraries.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The top 53 bits as a double in [0, 1): exact, so the same on every platform.
double to_unit(std::uint64_t z) { return static_cast<double>(z >> 11) * 0x1.0p-53; }

// Jitter of one stratum as a pure function of (seed, cell, stratum) instead of a running
// stream: every region then proposes the very same candidate point for a stratum, which is what
// makes "seeded once, by the first region containing it" well defined, and the result does not
// depend on which cells a region's bounding box happens to visit.
Vec2 stratum_jitter(std::uint64_t seed, long long i, long long j, int stratum) {
  std::uint64_t h = mix64(seed);
  h = mix64(h ^ static_cast<std::uint64_t>(i));
  h = mix64(h ^ static_cast<std::uint64_t>(j));
  h = mix64(h ^ static_cast<std::uint64_t>(stratum));
  return {to_unit(h), to_unit(mix64(h))};
}

bool strictly_inside(const Box2& box, const Vec2& x) {
  return x.x() > box.min.x() && x.x() < box.max.x() && x.y() > box.min.y() && x.y() < box.max.y();
}

// A jittered point's offset from its stratum's centre, from the stratum's two uniform numbers
// u: uniform over the stratum (half sizes half_stratum) along each axis, except along an axis
// on which open air (inside the domain, outside the region) lies within a cell of the centre,
// where the offset is 0 (the header says why). A domain wall is not air: the liquid's level set
// mirrors the particles across it, so jitter towards a wall leaves the surface flat.
Vec2 jitter_offset(const Shape& region, const Box2& domain, const Vec2& centre,
                   const Vec2& cell_size, const Vec2& half_stratum, const Vec2& u) {
  Vec2 offset((2.0 * u.x() - 1.0) * half_stratum.x(), (2.0 * u.y() - 1.0) * half_stratum.y());
  auto open_air = [&](const Vec2& x) { return strictly_inside(domain, x) && !region.contains(x); };
  for (int axis = 0; axis < 2; ++axis) {
    Vec2 step = Vec2::Zero();
    step[axis] = cell_size[axis];
    if (open_air(centre + step) || open_air(centre - step)) offset[axis] = 0.0;
  }
  return offset;
}

int strata_per_axis(int per_cell) {
  const long long s = per_cell > 0 ? std::llround(std::sqrt(static_cast<double>(per_cell))) : 0;
  if (per_cell <= 0 || s * s != per_cell) {
    throw InputError(
        "particles.per_cell: must be a positive perfect square (1, 4, 9, 16, ...), got " +
        std::to_string(per_cell));
  }
  return static_cast<int>(s);
}

struct CellRange {
  long long i0, i1, j0, j1;  // inclusive; empty when i0 > i1 or j0 > j1
};

// Lattice cells (of the lattice anchored at domain.min) that can hold a point of `box`. Padded
// by one cell on each side so that rounding in the cell arithmetic can never drop a cell; the
// padding only costs the perimeter, and its points are rejected by the inside tests.
CellRange cells_over(const Box2& domain, const Vec2& h, const Vec2& cells, const Box2& box) {
  const Vec2 lo = box.min.cwiseMax(domain.min);
  const Vec2 hi = box.max.cwiseMin(domain.max);
  if (!(lo.x() <= hi.x() && lo.y() <= hi.y())) return {0, -1, 0, -1};
  const double i0 = std::max(0.0, std::floor((lo.x() - domain.min.x()) / h.x()) - 1.0);
  const double j0 = std::max(0.0, std::floor((lo.y() - domain.min.y()) / h.y()) - 1.0);
  const double i1 = std::min(cells.x() - 1.0, std::floor((hi.x() - domain.min.x()) / h.x()) + 1.0);
  const double j1 = std::min(cells.y() - 1.0, std::floor((hi.y() - domain.min.y()) / h.y()) + 1.0);
  return {static_cast<long long>(i0), static_cast<long long>(i1), static_cast<long long>(j0),
          static_cast<long long>(j1)};
}

// Checks the arguments and returns the number of lattice cells per axis.
Vec2 checked_lattice(const Box2& domain, const Vec2& cell_size) {
  if (!(cell_size.x() > 0.0 && cell_size.y() > 0.0) || !std::isfinite(cell_size.x()) ||
      !std::isfinite(cell_size.y())) {
    throw InputError("seeding: cell size must be positive and finite");
  }
  if (!(domain.min.x() < domain.max.x() && domain.min.y() < domain.max.y()) ||
      !std::isfinite(domain.min.x()) || !std::isfinite(domain.min.y()) ||
      !std::isfinite(domain.max.x()) || !std::isfinite(domain.max.y())) {
    throw InputError("seeding: domain must be finite with min < max on both axes");
  }
  // Cells of the lattice covering the domain; a partial last cell is kept, its points outside
  // the domain are rejected by the callers.
  const Vec2 cells(std::ceil(domain.size().x() / cell_size.x()),
                   std::ceil(domain.size().y() / cell_size.y()));
  constexpr double kMaxCellsPerAxis = 0x1.0p52;  // keeps the cell indices exact in a double
  if (cells.x() > kMaxCellsPerAxis || cells.y() > kMaxCellsPerAxis) {
    throw InputError("seeding: domain has too many cells per axis for the cell size");
  }
  return cells;
}

// Calls visit(x) for every candidate point of `region` (inside the region and strictly inside
// the domain), in the seeding order, until visit returns false. Both the seeder and the probe
// walk the candidates through this one function, so they agree point for point.
template <class Visit>
void for_each_candidate(const Box2& domain, const Vec2& cell_size, const Vec2& cells,
                        const FluidRegion& region, const SeedingParams& params, int s,
                        Visit&& visit) {
  const bool jittered = params.pattern == SeedingPattern::kJittered;
  const std::optional<Box2> bounds = region.shape.bounds();
  const CellRange range = cells_over(domain, cell_size, cells, bounds.value_or(domain));
  const Vec2 half_stratum = cell_size / (2.0 * s);
  for (long long j = range.j0; j <= range.j1; ++j) {
    for (long long i = range.i0; i <= range.i1; ++i) {
      for (int b = 0; b < s; ++b) {
        for (int a = 0; a < s; ++a) {
          const Vec2 centre(
              domain.min.x() + (static_cast<double>(i) + (a + 0.5) / s) * cell_size.x(),
              domain.min.y() + (static_cast<double>(j) + (b + 0.5) / s) * cell_size.y());
          Vec2 x = centre;
          if (jittered)
            x += jitter_offset(region.shape, domain, centre, cell_size, half_stratum,
                               stratum_jitter(params.seed, i, j, b * s + a));
          if (!region.shape.contains(x) || !strictly_inside(domain, x)) continue;
          if (!visit(x)) return;
        }
      }
    }
  }
}

bool inside_a_collider(const std::vector<Shape>& colliders, const Vec2& x) {
  return std::any_of(colliders.begin(), colliders.end(),
                     [&](const Shape& c) { return !(c.signed_distance(x) > 0.0); });
}

}  // namespace

void seed_particles(const Box2& domain, const Vec2& cell_size,
                    const std::vector<FluidRegion>& regions, const std::vector<Shape>& colliders,
                    const SeedingParams& params, Particles& particles) {
  const int s = strata_per_axis(params.per_cell);
  const Vec2 cells = checked_lattice(domain, cell_size);
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const FluidRegion& region = regions[r];
    for_each_candidate(domain, cell_size, cells, region, params, s, [&](const Vec2& x) {
      // An earlier region containing x has seeded it already (the candidate point of a
      // stratum is the same for every region), with its own velocity.
      const bool seeded_before =
          std::any_of(regions.begin(), regions.begin() + static_cast<std::ptrdiff_t>(r),
                      [&](const FluidRegion& earlier) { return earlier.shape.contains(x); });
      if (!seeded_before && !inside_a_collider(colliders, x))
        particles.push_back(x, region.velocity);
      return true;
    });
  }
}

RegionSeeding probe_region_seeding(const Box2& domain, const Vec2& cell_size,
                                   const FluidRegion& region, const std::vector<Shape>& colliders,
                                   const SeedingParams& params) {
  const int s = strata_per_axis(params.per_cell);
  const Vec2 cells = checked_lattice(domain, cell_size);
  RegionSeeding result = RegionSeeding::kNoCandidate;
  for_each_candidate(domain, cell_size, cells, region, params, s, [&](const Vec2& x) {
    if (inside_a_collider(colliders, x)) {
      result = RegionSeeding::kAllInColliders;
      return true;
    }
    result = RegionSeeding::kSeeds;
    return false;
  });
  return result;
}

}  // namespace tide
