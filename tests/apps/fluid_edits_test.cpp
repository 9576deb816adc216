// The viewer's hooks into a running simulation: dropping a disc of liquid, pushing liquid, and
// changing step parameters live (apps/fluid_edits.h, Simulation::set_parameters).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "apps/fluid_edits.h"
#include "apps/scene_config.h"
#include "apps/simulation.h"
#include "core/error.h"

namespace tide {
namespace {

SceneConfig small_dam_break() {
  return load_scene_config(std::string(TIDE_SOURCE_DIR) + "/configs/dam_break.yaml",
                           {"domain.resolution=[40,40]", "threads=1"});
}

TEST(FluidEdits, DropAddsADiscAtTheSeedingDensity) {
  Simulation sim(small_dam_break());
  const std::size_t before = sim.state().particles.size();
  // Radius 0.2 m in 0.05 m cells at 4 per cell: pi 0.2^2 / 0.05^2 * 4 = 201 particles.
  const std::size_t added = add_fluid_disc(sim, Vec2(1.2, 1.2), 0.2, Vec2(0.5, -1.0), 7);
  EXPECT_NEAR(static_cast<double>(added), 201.0, 20.0);
  EXPECT_EQ(sim.state().particles.size(), before + added);
  for (std::size_t i = before; i < sim.state().particles.size(); ++i) {
    EXPECT_LE((sim.state().particles.position[i] - Vec2(1.2, 1.2)).norm(), 0.2 + 1e-12);
    EXPECT_EQ(sim.state().particles.velocity[i], Vec2(0.5, -1.0));
  }
  // The next substep's CFL rule sees the new particles' speed.
  EXPECT_GE(sim.state().cfl_speed, 1.0);
  // A disc outside the domain adds nothing; the run goes on with the new particles.
  EXPECT_EQ(add_fluid_disc(sim, Vec2(5.0, 5.0), 0.2, Vec2::Zero(), 8), 0u);
  sim.advance_frame();
  EXPECT_EQ(sim.state().particles.size(), before + added);
}

TEST(FluidEdits, PushBlendsVelocitiesTowardsTheMouseWithinTheRadius) {
  Simulation sim(small_dam_break());
  const Vec2 center(0.25, 0.25);
  const std::size_t moved = push_fluid(sim, center, 0.1, Vec2(3.0, 0.0));
  EXPECT_NEAR(static_cast<double>(moved), 50.0, 10.0);  // pi 0.1^2 / 0.05^2 * 4 per cell
  const Particles& p = sim.state().particles;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = (p.position[i] - center).norm();
    const double w = d < 0.1 ? (1.0 - d / 0.1) * (1.0 - d / 0.1) : 0.0;
    EXPECT_NEAR(p.velocity[i].x(), 3.0 * w, 1e-12);  // from rest
    EXPECT_EQ(p.velocity[i].y(), 0.0);
    checked += w > 0.0;
  }
  EXPECT_EQ(checked, moved);
  EXPECT_GE(sim.state().cfl_speed, 2.0);
}

// Under APIC the particle's affine part is pulled towards the uniform field by the same share.
TEST(FluidEdits, PushUnderApicScalesTheAffinePartByTheShareItKeeps) {
  const SceneConfig config = load_scene_config(std::string(TIDE_SOURCE_DIR) + "/configs/dam_break.yaml",
                             {"domain.resolution=[40,40]", "threads=1", "method.transfer=apic"});
  Simulation sim(config);
  sim.advance_frame();
  const Particles& p = sim.state().particles;
  ASSERT_TRUE(p.has_affine());
  const std::vector<Mat2> before = p.affine;
  const Vec2 center = p.position[p.size() / 2];
  push_fluid(sim, center, 0.1, Vec2(3.0, 0.0));
  double largest = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = (p.position[i] - center).norm();
    const double keep = d < 0.1 ? 1.0 - (1.0 - d / 0.1) * (1.0 - d / 0.1) : 1.0;
    EXPECT_LE((p.affine[i] - keep * before[i]).norm(), 1e-12 * (1.0 + before[i].norm()));
    if (d < 0.1) largest = std::max(largest, before[i].norm());
  }
  EXPECT_GT(largest, 0.1);  // the frame left affine parts to scale
}

// Settings the simulation refuses (here a solver name no registry entry has; in the viewer, a
// solver the grid type cannot use) leave it with the settings it had, and it runs on.
TEST(FluidEdits, RefusedParametersLeaveTheSimulationAsItWas) {
  Simulation sim(small_dam_break());
  const std::string solver = sim.config().step.pressure_solver.name;
  const double cfl = sim.config().time.cfl;
  StepParams step = sim.config().step;
  TimeParams time = sim.config().time;
  step.pressure_solver.name = "no_such_solver";
  time.cfl = 3.0;
  EXPECT_THROW(sim.set_parameters(step, time), InputError);
  EXPECT_EQ(sim.config().step.pressure_solver.name, solver);
  EXPECT_EQ(sim.config().time.cfl, cfl);
  const FrameReport r = sim.advance_frame();
  EXPECT_GT(r.pressure_iterations, 0);
}

TEST(FluidEdits, SetParametersTakesEffectOnTheNextFrame) {
  Simulation sim(small_dam_break());
  StepParams step = sim.config().step;
  TimeParams time = sim.config().time;
  step.gravity = Vec2::Zero();
  step.pressure_solver.name = "cg";
  time.cfl = 2.0;
  sim.set_parameters(step, time);
  EXPECT_EQ(sim.config().step.pressure_solver.name, "cg");
  EXPECT_EQ(sim.config().time.cfl, 2.0);
  // Without gravity the resting column stays at rest.
  sim.advance_frame();
  double fastest = 0.0;
  for (const Vec2& v : sim.state().particles.velocity) fastest = std::max(fastest, v.norm());
  EXPECT_LT(fastest, 1e-6);
}

}  // namespace
}  // namespace tide
