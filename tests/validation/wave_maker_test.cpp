// Case 7: a piston wave maker against linear wave-maker theory (apps/validation/wave_maker.h).

#include "apps/validation/wave_maker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "record_number.h"
#include "validation/validation_test_util.h"

namespace tide::validation {
namespace {

// The root of omega^2 = g k tanh(kh) by bisection, to compare Newton's with.
double bisected_wavenumber(double depth, double omega, double g) {
  double lo = 1e-12, hi = 1e3;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g * mid * std::tanh(mid * depth) < omega * omega ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(PistonWaveTheory, SolvesTheDispersionRelationAndHasTheShallowAndDeepLimits) {
  const double g = 9.81;
  for (double depth : {0.01, 0.1, 0.5, 2.0, 50.0})
    for (double omega : {0.5, 2.0, 5.236, 20.0}) {
      const PistonWaveTheory w = piston_wave_theory(depth, omega, g);
      const double k = w.wavenumber, kh = k * depth;
      EXPECT_NEAR(k, bisected_wavenumber(depth, omega, g), 1e-9 * k) << depth << " " << omega;
      EXPECT_NEAR(g * k * std::tanh(kh), omega * omega, 1e-12 * omega * omega);
      // Dean & Dalrymple's form, 2 (cosh 2kh - 1) / (sinh 2kh + 2kh), where it is not
      // cancellation-bound.
      if (kh > 0.1 && kh < 20.0) {
        EXPECT_NEAR(w.height_to_stroke,
                    2.0 * (std::cosh(2.0 * kh) - 1.0) / (std::sinh(2.0 * kh) + 2.0 * kh), 1e-12);
      }
      EXPECT_DOUBLE_EQ(w.phase_speed, omega / k);
      // The group speed against a central difference of omega(k) = sqrt(g k tanh kh).
      const double dk = 1e-6 * k;
      auto omega_of = [&](double kk) { return std::sqrt(g * kk * std::tanh(kk * depth)); };
      EXPECT_NEAR(w.group_speed, (omega_of(k + dk) - omega_of(k - dk)) / (2.0 * dk),
                  1e-6 * w.group_speed);
    }
  // Shallow water (kh -> 0): a piston pushes the whole column, H / S = kh, and waves run at
  // sqrt(g h). Deep water: H / S = 2, the group speed is half the phase speed.
  const PistonWaveTheory shallow = piston_wave_theory(0.01, 0.05, g);
  const double kh = shallow.wavenumber * 0.01;
  EXPECT_LT(kh, 0.002);
  EXPECT_NEAR(shallow.height_to_stroke / kh, 1.0, 1e-5);
  EXPECT_NEAR(shallow.group_speed, std::sqrt(g * 0.01), 1e-5 * std::sqrt(g * 0.01));
  const PistonWaveTheory deep = piston_wave_theory(50.0, 5.0, g);
  EXPECT_NEAR(deep.height_to_stroke, 2.0, 1e-12);
  EXPECT_NEAR(deep.group_speed, 0.5 * deep.phase_speed, 1e-12);
  // The bundled case: h = 0.5 m, T = 1.2 s.
  const PistonWaveTheory tank = piston_wave_theory(0.5, 2.0 * std::numbers::pi / 1.2, g);
  EXPECT_NEAR(tank.wavenumber * 0.5, 1.534, 0.001);
  EXPECT_NEAR(tank.height_to_stroke, 1.417, 0.001);
  EXPECT_THROW(piston_wave_theory(0.0, 1.0, g), std::invalid_argument);
}

TEST(HarmonicFit, RecoversAmplitudePhaseAndMeanAndIgnoresTheSecondHarmonic) {
  const double omega = 2.0 * std::numbers::pi / 1.2;
  std::vector<double> t, y;
  for (int i = 0; i <= 300; ++i) {
    t.push_back(i / 30.0);
    y.push_back(0.3 + 0.05 * std::cos(omega * t.back() - 0.7) +
                0.01 * std::cos(2.0 * omega * t.back() + 0.2));
  }
  // A window that is not a whole number of periods, so the terms are not orthogonal on it.
  const HarmonicFit f = fit_harmonic(t, y, omega, 1.11, 7.9);
  EXPECT_NEAR(f.mean, 0.3, 1e-12);
  EXPECT_NEAR(f.amplitude, 0.05, 1e-12);
  EXPECT_NEAR(f.phase, 0.7, 1e-10);
  EXPECT_NEAR(f.second_amplitude, 0.01, 1e-12);
  EXPECT_NEAR(f.residual_rms, 0.0, 1e-12);
  EXPECT_EQ(f.samples, 204);  // t = 34/30 ... 237/30
  // A phase across the branch cut comes back in (-pi, pi].
  for (double& v : y) v = std::cos(omega * t[&v - y.data()] + 3.0);
  EXPECT_NEAR(fit_harmonic(t, y, omega, 0.0, 10.0).phase, -3.0, 1e-10);
  EXPECT_THROW(fit_harmonic(t, y, omega, 20.0, 30.0), std::invalid_argument);
}

TEST(StripElevation, CountsTheLiquidInTheStripAsAreaOverWidth) {
  // A lattice 0.05 m apart (each particle 0.0025 m^2) 0.5 m deep, and over x in (0.45, 0.55)
  // one more row: a strip of width 0.2 about 0.5 holds 4 columns, 2 of them a row higher.
  Particles p;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10 + (i == 9 || i == 10); ++j)
      p.position.push_back(Vec2(0.025 + 0.05 * i, 0.025 + 0.05 * j));
  p.velocity.assign(p.position.size(), Vec2::Zero());
  EXPECT_NEAR(strip_elevation(p, 0.5, 0.2, 0.0025, 0.5), 2 * 0.0025 / 0.2, 1e-12);
  EXPECT_NEAR(strip_elevation(p, 0.2, 0.2, 0.0025, 0.5), 0.0, 1e-12);
}

// What the run reads, printed and recorded.
CaseRun run_and_record(int cells_per_depth) {
  const CaseRun run = run_wave_maker(testing::source_dir(), testing::ci_settings(cells_per_depth));
  for (const auto& [name, value] : run.measures) {
    std::printf("%d cells per depth: %s %.5f\n", cells_per_depth, name.c_str(), value);
    testing::record_number(name + "_" + std::to_string(cells_per_depth), value);
  }
  return run;
}

// 25 cells per depth, FLIP, CFL 1: the wave height at each gauge within 10% of linear theory.
// Measured (2026-12-25, the 20 m tank): 1.007, 1.062 and 1.015 of theory at 2, 3 and 4 depths;
// 0.65, 0.61 and 0.63 in the 10 m tank of the first version while the density correction
// packed particles against the piston (solvers/density_correction.cpp). Within 5% only from 50
// cells per depth on (the slow test below). The waves are 5.5% shorter than theory's
// (wavenumber_ratio 1.055): the level set's radius puts the free surface about a cell above the
// particles, and the pressure solve moves that particle-free band as liquid, added mass that
// slows the waves (README, "Piston wave maker").
TEST(WaveMaker, WaveHeightWithinTenPercentOfLinearTheoryAt25CellsPerDepth) {
  const CaseRun run = run_and_record(25);
  EXPECT_LE(run.measure("height_error"), 0.10);
  EXPECT_NEAR(run.measure("wavenumber_ratio"), 1.0, 0.10);
}

// At 50 cells per depth every gauge's height is within 5% of theory (measured: 1.009, 1.008,
// 1.012), and the wavenumber's error is the grid's: halving the cells' size takes it from
// 0.055 to 0.016 (measured), faster than first-order convergence's half; asserted: below 0.6
// of it.
TEST(WaveMakerSlow, WithinFivePercentAt50CellsPerDepthAndTheWavenumberErrorShrinks) {
  const CaseRun coarse = run_and_record(25), fine = run_and_record(50);
  EXPECT_LE(fine.measure("height_error"), 0.05);
  const double e25 = std::abs(coarse.measure("wavenumber_ratio") - 1.0);
  const double e50 = std::abs(fine.measure("wavenumber_ratio") - 1.0);
  EXPECT_LT(e50, 0.6 * e25);
}

}  // namespace
}  // namespace tide::validation
