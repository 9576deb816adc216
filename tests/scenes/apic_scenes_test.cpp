// APIC on the bundled scenes, against PIC and FLIP: the resting pool stays at rest and the dam
// break runs its 480 frames stably, with far less velocity noise than FLIP.
//
// The issue asks for "no more spurious velocity than PIC"; measured, APIC has more than PIC on
// both scenes (PIC damps everything, the fluid's real motion included). Those two comparisons
// are the `slow` tests below, asserting the claim, and fail; README, "Transfer schemes".

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "record_number.h"
#include "scenes/scene_test_util.h"
#include "scenes/velocity_noise.h"

namespace tide {
namespace {

// ---------------------------------------------------------------------------------------------
// Resting pool (configs/hydrostatic.yaml, jittered): the largest particle speed over each half.

struct PoolSpeeds {
  double first_half = 0.0, second_half = 0.0;
  double max() const { return std::max(first_half, second_half); }
};

PoolSpeeds run_pool(const std::string& scheme, std::vector<std::string> overrides = {}) {
  overrides.push_back("method.transfer=" + scheme);
  Simulation sim(testing::bundled_scene("hydrostatic", overrides));
  const int frames = sim.config().time.frames;
  PoolSpeeds s;
  for (int f = 1; f <= frames; ++f) {
    sim.advance_frame();
    const double v = sim.measure().max_speed;
    EXPECT_TRUE(std::isfinite(v));
    double& half = f <= frames / 2 ? s.first_half : s.second_half;
    half = std::max(half, v);
  }
  std::printf("resting pool, %s%s: max speed %.3g m/s in the first half, %.3g in the second\n",
              scheme.c_str(), overrides.size() > 1 ? " (overrides)" : "", s.first_half,
              s.second_half);
  return s;
}

double pool_bound() {  // 0.0157 m/s
  return testing::resting_pool_speed_bound(testing::bundled_scene("hydrostatic"));
}

// Measured: 0.0044 m/s in the first 2 s, 0.0016 in the last 2 (PIC 0.0039 / 0.0013, FLIP
// 0.0061 / 0.0019). It failed at 0.024 m/s while the seeding jittered across the pool's surface
// (tests/scenes/hydrostatic_test.cpp).
TEST(ApicScenes, JitteredPoolStaysBelowFivePercentOfTheGravityWaveSpeedAndDoesNotGrow) {
  const PoolSpeeds apic = run_pool("apic");
  testing::record_number("apic_max_speed", apic.max());
  EXPECT_LT(apic.first_half, pool_bound());
  EXPECT_LT(apic.second_half, pool_bound());
  EXPECT_LE(apic.second_half, apic.first_half);
}

// Where the pool's motion comes from. Without the density correction what moves it is the
// seeding: the interior jitter and the 1% of a cell the surface is rough by; that start-up motion
// decays with either scheme, to less than a third of its first-half peak in the second half
// (measured: PIC 0.0019 then 0.0003 m/s, APIC 0.0027 then 0.0003). With the correction the
// peaks are 0.0039 (PIC) and 0.0044 (APIC): the correction, which leaves the sampling noise
// alone but not all of it, adds a little.
TEST(ApicScenes, JitteredPoolWithoutTheDensityCorrectionSettlesWithPicAndApic) {
  for (const std::string scheme : {"pic", "apic"}) {
    const PoolSpeeds s = run_pool(scheme, {"solver.density_correction.strength=0"});
    EXPECT_LT(s.second_half, s.first_half / 3.0) << scheme;
    EXPECT_LT(s.first_half, pool_bound() / 3.0) << scheme;
  }
}

TEST(ApicScenesSlow, JitteredPoolIsNoFasterThanWithPic) {
  const PoolSpeeds pic = run_pool("pic"), apic = run_pool("apic");
  testing::record_number("pic_max_speed", pic.max());
  testing::record_number("apic_max_speed", apic.max());
  EXPECT_LE(apic.max(), pic.max());
}

// ---------------------------------------------------------------------------------------------
// Dam break (configs/dam_break.yaml, 480 frames)

struct DamBreakRun {
  double mean_noise = 0.0;  // velocity_noise at 2, 4, 6, 8 s, averaged
  double mean_residual_4 = 0.0;  // the same residual over 4 x 4-cell blocks
  // How the residual shrinks with the block: mean_noise / mean_residual_4. Particle-scale noise
  // is the same in any block (ratio near 1); a velocity field that is smooth on the grid
  // (bilinearly interpolated, so affine up to kinks at the lattice lines and curvature) leaves
  // a residual that shrinks at least in proportion to the block (ratio <= 0.5; 0.25 for
  // curvature alone).
  double scale_ratio() const { return mean_noise / mean_residual_4; }
};

// Runs the 480 frames, asserting at every frame what the seed scenes assert (finite, inside the
// domain, constant count) and that the mechanical energy never exceeds its start; the volume
// within 3% at the end.
DamBreakRun run_dam_break(const std::string& scheme) {
  Simulation sim(testing::bundled_scene(
      "dam_break", {"method.transfer=" + scheme, "output.particle_format=none"}));
  const std::size_t count = sim.state().particles.size();
  const StateMeasures m0 = sim.measure();
  const double energy0 = m0.kinetic_energy + m0.potential_energy;
  const Box2 box = sim.grid().domain();
  double worst_energy = 0.0, noise_sum = 0.0, residual_4_sum = 0.0;
  int noise_samples = 0;
  for (int f = 1; f <= 480; ++f) {
    sim.advance_frame();
    const Particles& p = sim.state().particles;
    EXPECT_EQ(p.size(), count);
    std::size_t bad = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2& x = p.position[i];
      bad += !(std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(p.velocity[i].x()) &&
               std::isfinite(p.velocity[i].y()) && box.contains(x));
    }
    EXPECT_EQ(bad, 0u) << scheme << " frame " << f;
    if (bad) break;
    const StateMeasures m = sim.measure();
    worst_energy = std::max(worst_energy, (m.kinetic_energy + m.potential_energy) / energy0);
    if (f % 120 == 0) {
      noise_sum += testing::velocity_noise(p, sim.grid());
      residual_4_sum += testing::velocity_noise(p, sim.grid(), 4);
      ++noise_samples;
    }
  }
  const double volume_drift = sim.measure().fluid_volume / m0.fluid_volume - 1.0;
  EXPECT_LT(std::abs(volume_drift), 0.03) << scheme;
  EXPECT_LE(worst_energy, 1.0 + 1e-3) << scheme;
  DamBreakRun run{noise_sum / noise_samples, residual_4_sum / noise_samples};
  std::printf("dam break, %s: velocity noise %.4f m/s (mean of 2, 4, 6, 8 s; over 4 x 4 cells "
              "%.4f, ratio %.2f), largest energy %.4f of the start, volume drift %.2f%%\n",
              scheme.c_str(), run.mean_noise, run.mean_residual_4, run.scale_ratio(),
              worst_energy, 100 * volume_drift);
  return run;
}

// Measured (2026-12-22): noise 0.0109 m/s (APIC) against 0.0563 (FLIP) and 0.0020 (PIC); the
// largest mechanical energy 0.9974 of the start.
TEST(ApicScenes, DamBreakRunsStablyWithLessThanHalfOfFlipsVelocityNoise) {
  const DamBreakRun apic = run_dam_break("apic"), flip = run_dam_break("flip");
  testing::record_number("apic_velocity_noise", apic.mean_noise);
  testing::record_number("flip_velocity_noise", flip.mean_noise);
  EXPECT_LT(apic.mean_noise, 0.5 * flip.mean_noise);
  // What the noise measure sees (README, "Resting pool and dam break"): FLIP's residual hardly
  // shrinks with the block (a particle-scale floor, noise); APIC's shrinks like a smooth field's
  // (structure of the resolved flow, which PIC has less of because it damps it). Measured: FLIP
  // 0.80, APIC 0.32 (PIC 0.29 on 2026-12-14).
  testing::record_number("flip_scale_ratio", flip.scale_ratio());
  testing::record_number("apic_scale_ratio", apic.scale_ratio());
  EXPECT_GT(flip.scale_ratio(), 0.6);
  EXPECT_LT(apic.scale_ratio(), 0.5);
}

TEST(ApicScenesSlow, DamBreakHasNoMoreVelocityNoiseThanPic) {
  const DamBreakRun apic = run_dam_break("apic"), pic = run_dam_break("pic");
  testing::record_number("apic_velocity_noise", apic.mean_noise);
  testing::record_number("pic_velocity_noise", pic.mean_noise);
  EXPECT_LE(apic.mean_noise, pic.mean_noise);
}

}  // namespace
}  // namespace tide
