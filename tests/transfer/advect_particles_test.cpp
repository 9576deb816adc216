// Particle advection (RK2 through a face field), the domain/collider constraint on particles,
// and the CFL substep rule that bounds how far a particle may travel in one step.

#include <gtest/gtest.h>

#include "transfer/sample_on_faces.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/substep.h"
#include "transfer/advect_particles.h"
#include "transfer/faces_to_particles.h"

namespace tide {
namespace {

const Box2 kUnit{Vec2(0.0, 0.0), Vec2(1.0, 1.0)};

using tide::testing::sample_on_faces;

// ---------------------------------------------------------------------------------------------
// advect_particles

// G2P hands its grid velocity at each particle to the advection as RK2's first stage: the
// positions must be bitwise those of the advection that interpolates the stage itself, on a
// rotating (non-uniform) field, for PIC, a FLIP blend and APIC.
TEST(AdvectParticles, HandedOverFirstStageGivesBitwiseTheSamePositions) {
  const MacGrid grid(kUnit, 32, 32);
  const FaceField u = sample_on_faces(grid, [](const Vec2& x) {
    return Vec2(-(x.y() - 0.5) + 0.3 * x.x() * x.x(), (x.x() - 0.5) - 0.2 * x.y());
  });
  const FaceField u_old = 0.5 * u;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(0.05, 0.95);
  Particles start;
  for (int k = 0; k < 2000; ++k) start.push_back(Vec2(pos(rng), pos(rng)), Vec2(0.1, -0.2));
  for (int scheme = 0; scheme < 3; ++scheme) {
    SCOPED_TRACE(scheme);
    Particles a = start, b = start;
    std::vector<Vec2> grid_velocity;
    if (scheme < 2) {
      const double flip = scheme == 0 ? 0.0 : 0.95;
      faces_to_particles(grid, u, u_old, flip, a, &grid_velocity);
      faces_to_particles(grid, u, u_old, flip, b);
    } else {
      a.set_affine_enabled(true);
      b.set_affine_enabled(true);
      faces_to_particles_apic(grid, u, a, &grid_velocity);
      faces_to_particles_apic(grid, u, b);
    }
    ASSERT_EQ(grid_velocity.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_EQ(grid_velocity[i], interpolate_velocity(grid, u, start.position[i])) << i;
    advect_particles(grid, u, 0.01, grid_velocity, a);
    advect_particles(grid, u, 0.01, b);
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.position[i], b.position[i]) << i;
      ASSERT_EQ(a.velocity[i], b.velocity[i]) << i;
    }
  }
  Particles c = start;
  EXPECT_THROW(advect_particles(grid, u, 0.01, std::vector<Vec2>(3), c), std::logic_error);
}

TEST(AdvectParticles, UniformFieldMovesEveryParticleByDtTimesU) {
  // Uniform on every face (walls included), so the interpolated velocity is u everywhere, even
  // in the clamped stencils next to the walls. The only error is the round-off of the stencil
  // weights summing to 1: tolerance 1e-15 on O(1) positions.
  const MacGrid grid(kUnit, 32, 32);
  const Vec2 u0(0.37, -0.21);
  const FaceField u = sample_on_faces(grid, [&](const Vec2&) { return u0; });
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(0.0, 1.0);
  Particles p;
  for (int k = 0; k < 3000; ++k) p.push_back(Vec2(pos(rng), pos(rng)), Vec2::Zero());
  const std::vector<Vec2> before = p.position;
  const double dt = 0.05;
  advect_particles(grid, u, dt, p);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2 want = before[k] + dt * u0;
    EXPECT_NEAR(p.position[k].x(), want.x(), 1e-15) << k;
    EXPECT_NEAR(p.position[k].y(), want.y(), 1e-15) << k;
  }
}

TEST(AdvectParticles, RigidRotationStepHasTheMidpointRuleErrorAndOrder) {
  // u = omega * (-(y - cy), x - cx), sampled on faces; interpolation is exact for this linear
  // field inside the sample hull. One midpoint step is x' - c = (I + dt A + dt^2/2 A^2)(x - c)
  // with A^2 = -omega^2 I, so with theta = omega dt:
  //   |x' - c| = r sqrt(1 + theta^4 / 4)                        (radius error ~ r theta^4 / 8)
  //   |x' - R(theta) x| = r |(cos th - 1 + th^2/2, sin th - th)|  (position error ~ r th^3 / 6)
  // Checked exactly (1e-12 relative), and the orders: halving dt cuts the one-step position
  // error by ~8 (local error O(dt^3)) and the radius error by ~16 (>= 6 in any case).
  const MacGrid grid(kUnit, 32, 32);
  const Vec2 c(0.5, 0.5);
  const double omega = 1.3;
  auto rotation = [&](const Vec2& x) { return Vec2(-omega * (x.y() - c.y()), omega * (x.x() - c.x())); };
  const FaceField u = sample_on_faces(grid, rotation);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> radius(0.05, 0.3), angle(0.0, 2.0 * M_PI);
  Particles start;
  for (int k = 0; k < 500; ++k) {
    const double r = radius(rng), a = angle(rng);
    start.push_back(c + r * Vec2(std::cos(a), std::sin(a)), Vec2::Zero());
  }
  auto errors = [&](double dt, std::vector<double>& radius_error, std::vector<double>& position_error) {
    Particles p = start;
    advect_particles(grid, u, dt, p);
    const double th = omega * dt;
    const Eigen::Rotation2Dd rot(th);
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Vec2 d0 = start.position[k] - c;
      const double r = d0.norm();
      const double r1 = (p.position[k] - c).norm();
      EXPECT_NEAR(r1 / r, std::sqrt(1.0 + th * th * th * th / 4.0), 1e-12) << k;
      const double pos_err = (p.position[k] - (c + rot * d0)).norm();
      const double pos_want = r * std::hypot(std::cos(th) - 1.0 + th * th / 2.0, std::sin(th) - th);
      EXPECT_NEAR(pos_err, pos_want, 1e-12 + 1e-9 * pos_want) << k;
      radius_error.push_back(r1 - r);
      position_error.push_back(pos_err);
    }
  };
  std::vector<double> re1, pe1, re2, pe2;
  errors(0.1 / omega, re1, pe1);
  errors(0.05 / omega, re2, pe2);
  for (std::size_t k = 0; k < start.size(); ++k) {
    ASSERT_GT(re2[k], 0.0);
    EXPECT_GE(re1[k] / re2[k], 6.0) << k;
    EXPECT_NEAR(re1[k] / re2[k], 16.0, 0.1) << k;
    EXPECT_NEAR(pe1[k] / pe2[k], 8.0, 0.1) << k;
  }
}

// ---------------------------------------------------------------------------------------------
// keep_particles_in_fluid_domain

TEST(KeepParticlesInFluidDomain, ClampsToTheMarginAndPushesOutOfACircleRadially) {
  // A circle collider in the middle. Particles everywhere in [-0.1, 1.1]^2. After the call:
  // - every particle is within [margin, 1 - margin]^2;
  // - every particle has exact collider distance >= margin - 1e-12;
  // - a particle pushed out of the circle lands on its ray from the centre at radius R + margin
  //   (to 1e-6: the push direction is a finite-difference gradient of step 1e-4 h, whose
  //   truncation error grows like (step / distance to the centre)^2 near the centre);
  // - particles that were valid are untouched bitwise;
  // - the return value counts the particles pushed out of the collider.
  const MacGrid grid(kUnit, 32, 32);
  const Vec2 c(0.5, 0.5);
  const double R = 0.2;
  const SolidGeometry solids = build_solid_geometry(grid, {Shape::circle(c, R)});
  const double margin = 0.01;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-0.1, 1.1);
  Particles p;
  for (int k = 0; k < 4000; ++k) {
    Vec2 x(pos(rng), pos(rng));
    if ((x - c).norm() < 1e-3) continue;  // the centre has no outward direction
    p.push_back(x, Vec2::Zero());
  }
  const std::vector<Vec2> before = p.position;
  const std::size_t pushed = keep_particles_in_fluid_domain(grid, solids, margin, p);

  const Vec2 lo = Vec2::Constant(margin), hi = Vec2::Constant(1.0 - margin);
  std::size_t expected_pushed = 0, valid = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2& x = p.position[k];
    EXPECT_GE(x.x(), margin) << k;
    EXPECT_LE(x.x(), 1.0 - margin) << k;
    EXPECT_GE(x.y(), margin) << k;
    EXPECT_LE(x.y(), 1.0 - margin) << k;
    EXPECT_GE((x - c).norm() - R, margin - 1e-12) << k;
    const Vec2 clamped = before[k].cwiseMax(lo).cwiseMin(hi);
    if ((clamped - c).norm() - R < margin) {
      ++expected_pushed;
      const Vec2 want = c + (R + margin) * (clamped - c).normalized();
      EXPECT_NEAR((x - want).norm(), 0.0, 1e-6) << k;
    } else {
      EXPECT_EQ(x.x(), clamped.x()) << k;
      EXPECT_EQ(x.y(), clamped.y()) << k;
    }
    const bool was_valid = before[k].x() >= margin && before[k].x() <= 1.0 - margin &&
                           before[k].y() >= margin && before[k].y() <= 1.0 - margin &&
                           (before[k] - c).norm() - R >= margin;
    if (was_valid) {
      ++valid;
      EXPECT_EQ(x.x(), before[k].x()) << k;
      EXPECT_EQ(x.y(), before[k].y()) << k;
    }
  }
  EXPECT_EQ(pushed, expected_pushed);
  EXPECT_GT(expected_pushed, 300u);  // the circle covers ~9% of the sampled square
  EXPECT_GT(valid, 2000u);
}

// Regression (fixed: a zero gradient falls back to +y): the push direction is the central
// finite-difference gradient of the collider distance, which is exactly zero where the distance
// is symmetric about the particle (the centre of a circle or of a box collider). There the loop
// breaks on `len == 0.0`, the particle stays inside the collider and is not counted as pushed,
// although the header promises to move every particle out of every collider.
TEST(KeepParticlesInFluidDomain, MovesAParticleAtTheCentreOfACircleOutOfIt) {
  const MacGrid grid(kUnit, 32, 32);
  const Vec2 c(0.5, 0.5);
  const double R = 0.2, margin = 1e-3 / 32.0;
  const SolidGeometry solids = build_solid_geometry(grid, {Shape::circle(c, R)});
  Particles p;
  p.push_back(c, Vec2::Zero());
  const std::size_t pushed = keep_particles_in_fluid_domain(grid, solids, margin, p);
  EXPECT_EQ(pushed, 1u) << "zero finite-difference normal at the collider centre";
  EXPECT_GE(solids.collider_distance(p.position[0]), margin - 1e-12)
      << "particle left inside the collider at " << p.position[0].transpose();
}

TEST(KeepParticlesInFluidDomain, WithoutCollidersOnlyClampsAndReportsNoPushes) {
  const MacGrid grid(Box2{Vec2(-1.0, 2.0), Vec2(3.0, 4.0)}, 16, 8);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  const double margin = 1e-3;
  Particles p;
  p.push_back(Vec2(-2.0, 3.0), Vec2::Zero());
  p.push_back(Vec2(3.5, 5.0), Vec2::Zero());
  p.push_back(Vec2(0.25, 2.0), Vec2::Zero());
  p.push_back(Vec2(1.0, 3.0), Vec2::Zero());
  EXPECT_EQ(keep_particles_in_fluid_domain(grid, solids, margin, p), 0u);
  EXPECT_EQ(p.position[0], Vec2(-1.0 + margin, 3.0));
  EXPECT_EQ(p.position[1], Vec2(3.0 - margin, 4.0 - margin));
  EXPECT_EQ(p.position[2], Vec2(0.25, 2.0 + margin));
  EXPECT_EQ(p.position[3], Vec2(1.0, 3.0));
}

// ---------------------------------------------------------------------------------------------
// Substeps (solvers/substep.h): the CFL step bounds the advection distance.

TEST(CflTimeStep, SolvesTheAcceleratedReachEquation) {
  // (v + g dt) dt == cfl h to 1e-12 relative, over a sweep that includes v >> sqrt(g h) (where
  // the naive quadratic formula cancels) and v = 0.
  for (double v : {0.0, 1e-6, 0.1, 1.0, 10.0, 1e4}) {
    for (double g : {9.81, 1e-3, 100.0}) {
      for (double cfl : {0.5, 1.0, 3.0}) {
        const double h = 1.0 / 128.0;
        const double dt = cfl_time_step(v, g, cfl, h, 1e9);
        ASSERT_GT(dt, 0.0);
        EXPECT_NEAR((v + g * dt) * dt / (cfl * h), 1.0, 1e-12) << v << " " << g << " " << cfl;
      }
    }
  }
}

TEST(CflTimeStep, WithoutGravityIsReachOverSpeedAndIsCappedAtMaxDt) {
  EXPECT_DOUBLE_EQ(cfl_time_step(2.0, 0.0, 1.5, 0.01, 1.0), 1.5 * 0.01 / 2.0);
  EXPECT_EQ(cfl_time_step(0.0, 0.0, 1.0, 0.01, 0.02), 0.02);  // at rest: max_dt
  EXPECT_EQ(cfl_time_step(1e-9, 9.81, 1.0, 0.01, 1e-3), 1e-3);
  EXPECT_EQ(cfl_time_step(1e-9, 0.0, 1.0, 0.01, 1e-3), 1e-3);
}

TEST(StableTimeStep, IsTheCflStepOrTheCapillaryLimitWhicheverIsShorter) {
  // Water at h = 1 mm: the capillary limit sqrt(rho h^3 / (2 pi sigma)) = 1.4786 ms. At 0.5 m/s
  // under g the CFL step solves (0.5 + 9.81 dt) dt = 1e-3: 1.962 ms, so the capillary limit
  // binds; at 2 m/s it is 0.4988 ms and binds itself.
  StepParams p;
  p.gravity = Vec2(0.0, -9.81);
  p.density = 1000.0;
  p.surface_tension = 0.0728;
  const double h = 1e-3;
  const double capillary = std::sqrt(1000.0 * h * h * h / (2.0 * std::numbers::pi * 0.0728));
  auto reach = [&](double v) {  // the positive root of 9.81 dt^2 + v dt - h = 0
    return (-v + std::sqrt(v * v + 4.0 * 9.81 * h)) / (2.0 * 9.81);
  };
  ASSERT_GT(reach(0.5), capillary);
  ASSERT_LT(reach(2.0), capillary);
  EXPECT_NEAR(stable_time_step(0.5, 1.0, h, 1.0, p), capillary, 1e-15);
  EXPECT_NEAR(stable_time_step(2.0, 1.0, h, 1.0, p), reach(2.0), 1e-12 * reach(2.0));
  EXPECT_EQ(stable_time_step(0.5, 1.0, h, 1e-4, p), 1e-4) << "max_dt below both";
  p.surface_tension = 0.0;
  EXPECT_NEAR(stable_time_step(0.5, 1.0, h, 1.0, p), reach(0.5), 1e-12 * reach(0.5))
      << "no surface tension, no capillary limit";
}

TEST(NextSubstep, FillsTheFrameExactlyWithoutASliver) {
  // Every step is <= the CFL step, and >= half of it unless the whole frame is shorter; the
  // steps add up to the frame (the loop reaches exactly 0 remaining).
  for (double frame : {1.0 / 60.0, 1.0 / 24.0, 0.1}) {
    for (double cfl_dt : {1e-4, 3.3e-3, 0.006, 0.0165, 0.05, 0.2}) {
      double remaining = frame, sum = 0.0;
      int steps = 0;
      while (remaining > 0.0) {
        const double dt = next_substep(remaining, cfl_dt);
        ASSERT_GT(dt, 0.0);
        EXPECT_LE(dt, cfl_dt) << frame << " " << cfl_dt;
        EXPECT_GE(dt, 0.5 * std::min(cfl_dt, frame)) << frame << " " << cfl_dt;
        remaining -= dt;
        sum += dt;
        ASSERT_LT(++steps, 100000);
      }
      EXPECT_EQ(remaining, 0.0);
      EXPECT_NEAR(sum, frame, 1e-12 * frame);
      EXPECT_LE(steps, static_cast<int>(std::ceil(frame / cfl_dt)) + 1);
    }
  }
  // By hand: 2.5 CFL steps left -> one full step, then two equal halves of the 1.5 remaining.
  EXPECT_DOUBLE_EQ(next_substep(2.5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(next_substep(1.5, 1.0), 0.75);
  EXPECT_DOUBLE_EQ(next_substep(0.75, 1.0), 0.75);
}

TEST(NextSubstep, AFrameTheCflStepDoesNotLimitIsOneStepWhateverItsRoundOff) {
  // The CFL step capped at the frame's length 1 / fps; the frame's remainder as the simulation
  // computes it, frame_end - frame_start, which for some frames exceeds 1 / fps by an ulp.
  for (double fps : {24.0, 30.0, 60.0, 100.0}) {
    const double frame_dt = 1.0 / fps;
    int over = 0;
    for (int f = 1; f <= 2000; ++f) {
      const double remaining = f * frame_dt - (f - 1) * frame_dt;
      over += remaining > frame_dt;
      EXPECT_EQ(next_substep(remaining, frame_dt), remaining) << "fps " << fps << " frame " << f;
    }
    if (fps == 60.0) {
      EXPECT_GT(over, 0) << "the case this test is for: some remainders exceed 1 / 60";
    }
  }
}

TEST(CflSpeed, FluidCellVelocityComponentIsTheLargestCellCentreMeanOverLiquidCells) {
  // u = (2x - 1, 3y) sampled on faces: the mean of a cell's two x-faces is 2 x_c - 1 and of its
  // two y-faces 3 y_c, exactly (up to round-off). Only cells with phi < 0 count.
  const MacGrid grid(Box2{Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, 8, 8);
  const FaceField u = sample_on_faces(grid, [](const Vec2& x) { return Vec2(2.0 * x.x() - 1.0, 3.0 * x.y()); });
  CellField phi = CellField::Ones(grid.num_cells());
  double want = 0.0;
  for (CellId c = 0; c < grid.num_cells(); ++c) {
    const Vec2 x = grid.cell_center(c);
    if ((x - Vec2(0.3, 0.4)).norm() > 0.25) continue;
    phi[c] = -1.0;
    want = std::max({want, std::abs(2.0 * x.x() - 1.0), std::abs(3.0 * x.y())});
  }
  EXPECT_NEAR(max_fluid_cell_velocity_component(grid, phi, u), want, 1e-14);
  EXPECT_EQ(max_fluid_cell_velocity_component(grid, CellField::Ones(grid.num_cells()), u), 0.0);
}

TEST(CflSpeed, ParticleVelocityComponentIsTheLargestAbsoluteComponent) {
  Particles p;
  p.push_back(Vec2(0.1, 0.1), Vec2(0.5, -0.2));
  p.push_back(Vec2(0.2, 0.1), Vec2(-1.5, 1.0));
  p.push_back(Vec2(0.3, 0.1), Vec2(1.2, -1.4));
  EXPECT_EQ(max_particle_velocity_component(p), 1.5);
  EXPECT_DOUBLE_EQ(max_particle_speed(p), std::hypot(1.2, -1.4));
  EXPECT_EQ(max_particle_velocity_component(Particles{}), 0.0);
}


// --- Thin walls at a large CFL (issue 9) ----------------------------------------------------

TEST(KeepParticlesInFluidDomain, SweptPathsDoNotTunnelThroughAOneCellWallAtCfl5) {
  // A wall one cell thick (h = 1/32) at x in [0.5 - h/2, 0.5 + h/2]; particles left of it are
  // carried 5 cells to the right in one step (CFL 5), from every start between 1 and 5 cells
  // before the wall. Without the sweep the push-out sends those that land inside or beyond it
  // to the far side; with it every one stays on the near side, outside the wall.
  const MacGrid g(kUnit, 32, 32);
  const double h = 1.0 / 32;
  const SolidGeometry solids =
      build_solid_geometry(g, {Shape::box(Vec2(0.5 - 0.5 * h, 0.0), Vec2(0.5 + 0.5 * h, 1.0))});
  Particles start;
  for (int k = 0; k < 200; ++k) start.push_back(Vec2(0.5 - 0.5 * h - h * (0.01 + 4.98 * k / 199.0),
                                                     0.2 + 0.003 * k), Vec2::Zero());
  FaceField u = FaceField::Zero(g.num_faces());
  for (FaceId f = 0; f < g.num_faces(); ++f) if (g.face_axis(f) == Axis::kX) u[f] = 5.0 * h;
  const double margin = 1e-3 * h;

  Particles swept = start;
  advect_particles(g, u, 1.0, swept);
  keep_particles_in_fluid_domain(g, solids, margin, start.position, swept);
  Particles unswept = start;
  advect_particles(g, u, 1.0, unswept);
  keep_particles_in_fluid_domain(g, solids, margin, unswept);

  std::size_t leaked_unswept = 0;
  for (std::size_t p = 0; p < start.size(); ++p) {
    EXPECT_LT(swept.position[p].x(), 0.5 - 0.5 * h) << p;
    EXPECT_GE(solids.collider_distance(swept.position[p]), 0.0) << p;
    if (unswept.position[p].x() > 0.5) ++leaked_unswept;
  }
  EXPECT_GT(leaked_unswept, 100u);  // the sweep is what prevents it
}

}  // namespace
}  // namespace tide
