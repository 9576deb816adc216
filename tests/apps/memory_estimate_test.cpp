// The start-of-run memory estimate (apps/memory_estimate.h): its particle count against the
// particles the seeder actually makes, and its bytes as the documented figures per cell and
// per particle. (The figures themselves are measurements of tide run; they are not re-measured
// here.)

#include "apps/memory_estimate.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "apps/scene_config.h"
#include "core/particles.h"

namespace tide {
namespace {

SceneConfig scene(const std::string& text) { return parse_scene_config(text, "memory.yaml"); }

double seeded(const SceneConfig& c) {
  std::vector<Shape> solids;
  for (const Collider& k : c.colliders) solids.push_back(collider_shape_at(k, 0.0));
  const Vec2 h = c.grid.domain.size().cwiseQuotient(
      Vec2(static_cast<double>(c.grid.resolution[0]), static_cast<double>(c.grid.resolution[1])));
  Particles p;
  seed_particles(c.grid.domain, h, c.fluid_regions, solids, c.particles, p);
  return static_cast<double>(p.size());
}

TEST(MemoryEstimate, ABoxOnTheCellLinesGivesTheSeededCountExactly) {
  const SceneConfig c = scene(
      "domain: {size: [1, 1], resolution: [64, 64]}\n"
      "particles: {per_cell: 4}\n"
      "fluid_regions:\n  - box: {min: [0, 0], max: [0.5, 0.25]}\n");
  const MemoryEstimate e = estimate_memory(c);
  EXPECT_EQ(e.cells, 4096.0);
  EXPECT_EQ(e.particles, 32.0 * 16.0 * 4.0);
  EXPECT_EQ(e.particles, seeded(c));
  EXPECT_EQ(e.bytes, 4096.0 * kBytesPerCell + e.particles * kBytesPerParticle);
  const MemoryEstimate bound = estimate_memory(c, /*cheap_bound=*/true);
  EXPECT_EQ(bound.particles, 4096.0 * 4.0) << "the whole domain full";
  EXPECT_GE(bound.bytes, e.bytes);
}

TEST(MemoryEstimate, CurvedRegionsCollidersAndFineGridsAreSampledWithinAPercent) {
  // 2000^2 cells: the lattice (512^2 points) is coarser than the grid.
  const SceneConfig c = scene(
      "domain: {size: [2, 2], resolution: [2000, 2000]}\n"
      "particles: {per_cell: 1}\n"
      "fluid_regions:\n  - circle: {center: [1.03, 0.97], radius: 0.61}\n"
      "colliders:\n  - box: {min: [0.2, 0.9], max: [1.1, 1.2]}\n");
  const MemoryEstimate e = estimate_memory(c);
  EXPECT_NEAR(e.particles / seeded(c), 1.0, 0.01);
}

TEST(MemoryEstimate, AnApicParticleCountsItsAffineMatrix) {
  const std::string text =
      "domain: {size: [1, 1], resolution: [10, 10]}\n"
      "fluid_regions:\n  - box: {min: [0, 0], max: [1, 1]}\n";
  const MemoryEstimate flip = estimate_memory(scene(text));
  const MemoryEstimate apic = estimate_memory(scene(text + "method: {transfer: apic}\n"));
  EXPECT_EQ(flip.particles, 400.0);
  EXPECT_EQ(apic.bytes - flip.bytes, 400.0 * (kBytesPerApicParticle - kBytesPerParticle));
}

TEST(MemoryEstimate, BytesArePrintedInBinaryUnits) {
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(1536), "1.5 KiB");
  EXPECT_EQ(format_bytes(580.0 * 1024 * 1024), "580 MiB");
  EXPECT_EQ(format_bytes(23.5 * 1024 * 1024 * 1024), "23.5 GiB");
  EXPECT_EQ(format_bytes(130e12), "118 TiB");
  EXPECT_GT(physical_memory_bytes(), 0.0);
}

}  // namespace
}  // namespace tide
