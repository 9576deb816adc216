// The resting pool (configs/hydrostatic.yaml: 200 x 200, depth 0.5 m, 4 s) must stay at rest.

#include <gtest/gtest.h>

#include <cmath>

#include "record_number.h"
#include "scenes/scene_test_util.h"

namespace tide {
namespace {

struct SpeedHistory {
  double first_half_max = 0.0;
  double second_half_max = 0.0;
  double second_half_first_quarter_max = 0.0;  // frames 50%..75%
  double second_half_last_quarter_max = 0.0;   // frames 75%..100%
  long substeps = 0;
};

SpeedHistory run_scene(const SceneConfig& config) {
  Simulation sim(config);
  const int frames = sim.config().time.frames;
  EXPECT_EQ(frames, 240);  // 4 s at 60 fps
  SpeedHistory h;
  for (int f = 1; f <= frames; ++f) {
    h.substeps += sim.advance_frame().substeps;
    const double v = sim.measure().max_speed;
    EXPECT_TRUE(std::isfinite(v));
    if (f <= frames / 2) {
      h.first_half_max = std::max(h.first_half_max, v);
    } else {
      h.second_half_max = std::max(h.second_half_max, v);
      (f <= 3 * frames / 4 ? h.second_half_first_quarter_max : h.second_half_last_quarter_max) =
          std::max(f <= 3 * frames / 4 ? h.second_half_first_quarter_max
                                       : h.second_half_last_quarter_max,
                   v);
    }
  }
  return h;
}

SpeedHistory run_pool(const std::vector<std::string>& overrides) {
  return run_scene(testing::bundled_scene("hydrostatic", overrides));
}

// The pool with three submerged static colliders whose outlines cut cells (none lies on the
// grid's lines): a circle, a step from the floor and a wedge in the corner.
SceneConfig pool_around_colliders(const std::vector<std::string>& overrides) {
  SceneConfig config = testing::bundled_scene("hydrostatic", overrides);
  for (Shape shape :
       {Shape::circle(Vec2(1.0, 0.2), 0.1033), Shape::box(Vec2(0.3033, 0.0), Vec2(0.5, 0.3)),
        Shape::polygon({Vec2(1.5, 0.0), Vec2(1.9, 0.0), Vec2(1.9, 0.35)})}) {
    config.colliders.push_back(Collider{std::move(shape), ColliderMotion{}, BoundaryMaterial{}});
  }
  return config;
}

TEST(HydrostaticPool, LatticeSeededPoolStaysAtRestBelow1e4MetresPerSecond) {
  const SpeedHistory h = run_pool({"particles.seeding=lattice"});
  EXPECT_LT(h.first_half_max, 1e-4);
  EXPECT_LT(h.second_half_max, 1e-4);
  // At rest the CFL step, sqrt(cfl h / g) = 0.032 s (h = 10 mm), is longer than a frame: one
  // substep a frame. (Two half steps in some frames before the frame's remainder was compared
  // with the CFL step up to round-off: 292 for the 240 frames.)
  EXPECT_EQ(h.substeps, 240);
}

// Measured: 0.0061 m/s in the first 2 s, 0.0019 in the last 2 (0.0069 / 0.0023 and 0.0057 /
// 0.0018 with seeds 2 and 3). It failed at 0.028 m/s while the seeding jittered across the
// pool's surface (the reconstructed surface was rough by 8.7% of a cell, and gravity on every
// liquid face drove a grid-scale wave from it) and kept growing while the density correction
// corrected the particles' sampling noise (README, "Hard cases": the resting pools).
TEST(HydrostaticPool, JitteredPoolStaysBelowFivePercentOfTheGravityWaveSpeedAndDoesNotGrow) {
  const SceneConfig config = testing::bundled_scene("hydrostatic");
  ASSERT_EQ(config.particles.pattern, SeedingPattern::kJittered);  // the default seeding
  const double bound = testing::resting_pool_speed_bound(config);  // 0.0157 m/s
  const SpeedHistory h = run_pool({});
  EXPECT_LT(h.first_half_max, bound);
  EXPECT_LT(h.second_half_max, bound);
  // Not growing over the second half: its last quarter is no faster than its first.
  EXPECT_LE(h.second_half_last_quarter_max, h.second_half_first_quarter_max);
  testing::record_number("first_half_max_speed", h.first_half_max);
  testing::record_number("second_half_max_speed", h.second_half_max);
}

// Static solids at rest in water at rest change nothing: the lattice pool around them stays at
// round-off (measured 1.2e-8 m/s). It moved at 0.0146 m/s while the density correction read the
// cells the colliders cut as under-dense and packed particles into them
// (solvers/density_correction.cpp).
TEST(HydrostaticPool, LatticePoolAroundSubmergedCollidersStaysAtRest) {
  const SpeedHistory h = run_scene(pool_around_colliders({"particles.seeding=lattice"}));
  EXPECT_LT(h.first_half_max, 1e-4);
  EXPECT_LT(h.second_half_max, 1e-4);
}

// Jittered, the colliders add little to the open pool's spurious motion: its largest speed is
// within half again the open pool's, below the open pool's bound, and does not grow. Measured:
// 0.0062 m/s at the most, the open pool's 0.0061; 0.0140 before the density correction's change.
TEST(HydrostaticPool, JitteredPoolAroundSubmergedCollidersMovesAboutAsMuchAsTheOpenPool) {
  const SceneConfig config = pool_around_colliders({});
  const double bound = testing::resting_pool_speed_bound(config);  // 0.0157 m/s
  const SpeedHistory h = run_scene(config), open = run_pool({});
  EXPECT_LT(std::max(h.first_half_max, h.second_half_max),
            1.5 * std::max(open.first_half_max, open.second_half_max));
  EXPECT_LT(h.first_half_max, bound);
  EXPECT_LT(h.second_half_max, bound);
  EXPECT_LE(h.second_half_last_quarter_max, h.second_half_first_quarter_max);
  testing::record_number("first_half_max_speed", h.first_half_max);
  testing::record_number("second_half_max_speed", h.second_half_max);
}

}  // namespace
}  // namespace tide
