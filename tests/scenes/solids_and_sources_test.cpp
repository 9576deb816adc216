// Scenes with moving solids, sources and drains (issue 9): particles never inside a solid, no
// leak through a thin wall, the inflow rate, drains, and a piston raising a free surface.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/parallel.h"
#include "record_number.h"
#include "scenes/scene_test_util.h"

namespace tide {
namespace {

// The largest depth of a particle inside any solid (0 when none is inside) and its count.
struct Inside {
  std::size_t count = 0;
  double depth = 0.0;
};
Inside particles_inside_solids(const Simulation& sim) {
  Inside in;
  const Particles& p = sim.state().particles;
  const Box2 d = sim.grid().domain();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& x = p.position[i];
    double depth = -sim.solids().collider_distance(x);
    depth = std::max({depth, d.min.x() - x.x(), x.x() - d.max.x(), d.min.y() - x.y(),
                      x.y() - d.max.y()});
    if (depth > 0.0) {
      ++in.count;
      in.depth = std::max(in.depth, depth);
    }
  }
  return in;
}

void expect_no_particle_inside_solids(const std::string& scene, int frames,
                                      const std::vector<std::string>& overrides = {}) {
  Simulation sim(testing::bundled_scene(scene, overrides));
  if (frames <= 0) frames = sim.config().time.frames;
  std::size_t most = 0;
  for (int f = 0; f < frames; ++f) {
    sim.advance_frame();
    const Inside in = particles_inside_solids(sim);
    EXPECT_EQ(in.count, 0u) << scene << " frame " << sim.frame() << ": deepest " << in.depth << " m";
    most = std::max(most, sim.state().particles.size());
    if (in.count > 0) break;
  }
  EXPECT_GT(most, 1000u) << "the scene has liquid";
}

class SolidScenes : public ::testing::TestWithParam<const char*> {};

// One second of each scene (the default suite); the whole scene in the slow label.
TEST_P(SolidScenes, NoParticleInsideAnySolidInTheFirstSecond) {
  ThreadLimit threads(2);
  const std::string scene = GetParam();
  const std::vector<std::string> short_run = {"time.fps=30"};
  expect_no_particle_inside_solids(scene, 30, short_run);
}

TEST_P(SolidScenes, SlowNoParticleInsideAnySolidOverTheWholeScene) {
  ThreadLimit threads(2);
  expect_no_particle_inside_solids(GetParam(), 0);
}

INSTANTIATE_TEST_SUITE_P(SourceScenes, SolidScenes,
                         ::testing::Values("channel_cylinder", "jet_fill", "paddle_tank",
                                           "wave_maker", "water_wheel"),
                         [](const auto& info) { return std::string(info.param); });

// A 1 m box, 50 x 50 cells (h = 0.02 m); a wall one cell thick from the floor to the top;
// liquid piled 0.8 m high on its left. 10 s at CFL 5 (up to five cells a substep): at every
// frame no particle right of the wall's left face, none inside the wall. Two placements: the
// wall centred on a grid line, x in [0.49, 0.51], and the wall filling one column of cells,
// x in [0.48, 0.50] (its sides on grid lines: the faces there must be closed).
class ThinWall : public ::testing::TestWithParam<double> {};

TEST_P(ThinWall, NoLeakThroughAOneCellThickWallInTenSecondsAtCfl5) {
  ThreadLimit threads(2);
  const double left = GetParam(), right = left + 0.02;
  const std::string box = "{min: [" + std::to_string(left) + ", 0.0], max: [" +
                          std::to_string(right) + ", 1.0]}";
  SceneConfig c = testing::bundled_scene(
      "dam_break",
      {"domain.size=[1.0, 1.0]", "domain.resolution=[50, 50]", "time.cfl=5", "time.fps=30",
       "time.frames=300", "fluid.density=1000.0",
       "fluid_regions=[{box: {min: [0.0, 0.0], max: [" + std::to_string(left) + ", 0.8]}}]",
       "colliders=[{box: " + box + "}]"});
  Simulation sim(c);
  const std::size_t n = sim.state().particles.size();
  double furthest = 0.0;
  for (int f = 0; f < c.time.frames; ++f) {
    sim.advance_frame();
    for (const Vec2& x : sim.state().particles.position) furthest = std::max(furthest, x.x());
    ASSERT_LE(furthest, left) << "frame " << sim.frame();
  }
  EXPECT_EQ(sim.state().particles.size(), n);
  EXPECT_NEAR(sim.state().time, 10.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Placements, ThinWall, ::testing::Values(0.49, 0.48),
                         [](const auto& info) {
                           return std::string(info.param == 0.49 ? "CentredOnAGridLine"
                                                                 : "FillingACellColumn");
                         });

// The channel: after the stream has settled (2 s), the source's emitted volume rate is the
// configured one within 2%, every particle that reaches the drain is gone at the end of each
// frame, and the particle count is the initial count plus emitted minus drained, exactly.
TEST(ChannelInflow, VolumeRateIsTheConfiguredRateAndTheDrainRemovesWhatReachesIt) {
  ThreadLimit threads(2);
  Simulation sim(testing::bundled_scene("channel_cylinder", {"time.frames=120"}));
  const FluidSource& src = sim.config().step.sources.sources.at(0);
  const Shape& drain = sim.config().step.sources.drains.at(0);
  std::size_t count = sim.state().particles.size();
  double emitted_at_2s = 0.0;
  long drained_particles = 0;
  for (int f = 0; f < 120; ++f) {
    const FrameReport r = sim.advance_frame();
    count = count + r.particles_emitted - r.particles_drained;
    ASSERT_EQ(sim.state().particles.size(), count) << "frame " << r.frame;
    drained_particles += static_cast<long>(r.particles_drained);
    for (const Vec2& x : sim.state().particles.position) ASSERT_FALSE(drain.contains(x));
    if (r.frame == 60) emitted_at_2s = sim.state().sources.emitted_volume[0];
  }
  const double rate = (sim.state().sources.emitted_volume[0] - emitted_at_2s) / 2.0;
  EXPECT_NEAR(rate, src.rate, 0.02 * src.rate);
  EXPECT_GT(drained_particles, 1000);  // the stream reaches the drain
}

// A piston that oscillates from a turning point (phase pi/2: at rest at t = 0, A omega = 6.3 m/s
// at its peak) in a still tank without gravity, cells of 0.02 m, CFL 1: every frame must take
// at least the substeps that keep the peak speed within a cell per substep. Paced by its speed
// at the substep's start alone, the first frame was one substep, in which it moved 1.3 cells.
TEST(OscillatingCollider, EveryFrameTakesTheSubstepsItsPeakSpeedNeeds) {
  ThreadLimit threads(2);
  const double h = 0.02, amplitude = 0.2, period = 0.2, frame_dt = 1.0 / 60.0;
  SceneConfig c = testing::bundled_scene(
      "dam_break",
      {"domain.size=[1.0, 1.0]", "domain.resolution=[50, 50]", "gravity=[0.0, 0.0]",
       "time.fps=60", "fluid_regions=[{box: {min: [0.3, 0.0], max: [1.0, 0.6]}}]",
       "colliders=[{box: {min: [-0.5, 0.0], max: [0.3, 1.5]}, oscillation: {amplitude: [0.2, 0.0], "
       "period: 0.2, phase: 1.5707963267948966}}]"});
  Simulation sim(c);
  const double peak = amplitude * 2.0 * M_PI / period;
  const int needed = static_cast<int>(std::ceil(frame_dt * peak / h - 1e-9));
  ASSERT_EQ(needed, 6);
  for (int frame = 1; frame <= 12; ++frame) {
    const FrameReport report = sim.advance_frame();
    EXPECT_GE(report.substeps, needed) << "frame " << frame;
  }
}

// A piston (a wall from the floor to above the top) advancing at U = 0.2 m/s into a tank
// 1 m wide with 0.4 m of water, open at the top: the mean surface height is A / (L - x_p(t))
// (volume conserved). Its rise over 0.25 .. 1.25 s must match that within 5%.
TEST(Piston, RaisesTheFreeSurfaceAtTheVolumeConservingRate) {
  ThreadLimit threads(2);
  const double U = 0.2, x0 = 0.1, depth = 0.4;
  SceneConfig c = testing::bundled_scene(
      "dam_break",
      {"domain.size=[1.0, 1.0]", "domain.resolution=[100, 100]", "time.fps=20",
       "fluid.density=1000.0",
       "fluid_regions=[{box: {min: [0.1, 0.0], max: [1.0, 0.4]}}]",
       "colliders=[{box: {min: [-0.5, 0.0], max: [0.1, 1.5]}, velocity: [0.2, 0.0]}]"});
  Simulation sim(c);
  // Mean surface height over the liquid's width: the top particle of each column of cells,
  // plus half a stratum, averaged over the columns right of the piston.
  auto mean_height = [&](double t) {
    const double xp = x0 + U * t;
    const double h = 0.01;
    std::vector<double> top(100, -1.0);
    for (const Vec2& x : sim.state().particles.position) {
      const int i = std::min(99, static_cast<int>(x.x() / h));
      top[i] = std::max(top[i], x.y());
    }
    double sum = 0.0;
    int n = 0;
    for (int i = 0; i < 100; ++i)
      if ((i + 0.5) * h > xp + 2 * h && (i + 0.5) * h < 1.0 - 2 * h && top[i] > 0) {
        sum += top[i] + 0.25 * h;
        ++n;
      }
    return sum / n;
  };
  const double area = depth * (1.0 - x0);
  auto exact = [&](double t) { return area / (1.0 - x0 - U * t); };
  double h_start = 0.0, t_start = 0.0;
  for (int f = 0; f < 25; ++f) {
    sim.advance_frame();
    if (sim.frame() == 5) {
      h_start = mean_height(sim.state().time);
      t_start = sim.state().time;
    }
  }
  const double t_end = sim.state().time;
  const double rise = mean_height(t_end) - h_start;
  const double expected = exact(t_end) - exact(t_start);
  std::printf("piston: surface rise %.5f m over %.2f .. %.2f s, volume-conserving %.5f m\n", rise,
              t_start, t_end, expected);
  EXPECT_NEAR(rise, expected, 0.05 * expected)
      << "rise " << rise << " m, volume-conserving " << expected << " m";
}

TEST(SourcesAndMovingSolids, BitwiseIdenticalAtOneAndTwoThreads) {
  auto run = [](int threads) {
    ThreadLimit limit(threads);
    Simulation sim(testing::bundled_scene("water_wheel"));
    for (int f = 0; f < 40; ++f) sim.advance_frame();
    return sim.state().particles;
  };
  const Particles one = run(1);
  const Particles two = run(2);
  ASSERT_EQ(one.size(), two.size());
  ASSERT_GT(one.size(), 1000u);
  EXPECT_EQ(one.position, two.position);
  EXPECT_EQ(one.velocity, two.velocity);
}

}  // namespace
}  // namespace tide

namespace tide {
namespace {

// Steady state of the channel: over 8 .. 12 s the drain removes liquid at the inflow's rate
// (within 2%): what the source adds flows the length of the channel and leaves. The scene's own
// 8 s are extended to 12. Over 6 .. 8 s (the window until the eleventh session) the channel is
// still filling: the outflow there averaged 0.1982 m^2/s over particles.seed 1-6 (0.1952 for
// seed 1 since the once-a-frame particle sort changed the run in its last bits, 2.4% low),
// against 0.1998-0.2019 over 8 .. 12 s.
TEST(ChannelInflow, SlowOnceSteadyTheDrainRemovesLiquidAtTheInflowRate) {
  ThreadLimit threads(2);
  Simulation sim(testing::bundled_scene("channel_cylinder", {"time.frames=360"}));
  const double rate = sim.config().step.sources.sources.at(0).rate;
  const double fps = sim.config().time.fps;
  double emitted_8 = 0.0, drained_8 = 0.0;
  for (int f = 0; f < sim.config().time.frames; ++f) {
    sim.advance_frame();
    if (sim.frame() == static_cast<int>(8 * fps)) {
      emitted_8 = sim.state().sources.emitted_volume[0];
      drained_8 = sim.state().sources.drained_volume[0];
    }
  }
  const double inflow = (sim.state().sources.emitted_volume[0] - emitted_8) / 4.0;
  const double outflow = (sim.state().sources.drained_volume[0] - drained_8) / 4.0;
  testing::record_number("outflow_m2_per_s", outflow);
  EXPECT_NEAR(inflow, rate, 0.02 * rate);
  EXPECT_NEAR(outflow, rate, 0.02 * rate);
}

}  // namespace
}  // namespace tide
