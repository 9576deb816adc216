#pragma once
// Validation case 7: a piston wave maker against linear wave-maker theory
// (configs/validation/wave_maker.yaml). A vertical piston spanning the depth h oscillates with
// stroke S (twice the amplitude) and angular frequency omega; far from it (beyond about two
// depths, where the evanescent modes have died out) linear theory (Havelock 1929; Dean &
// Dalrymple 1991, Sec. 6.2) gives a progressive wave of height
//   H / S = 4 sinh^2(kh) / (sinh 2kh + 2kh),
// k the root of the dispersion relation omega^2 = g k tanh(kh). Gauges read the surface
// elevation, a least-squares fit at omega gives each gauge's amplitude and phase, and the phase
// against distance gives the wave number. Error: the largest relative difference of a gauge's
// wave height from theory.

#include <string>
#include <vector>

#include "apps/validation/case_run.h"
#include "core/particles.h"

namespace tide::validation {

// Linear theory of a piston wave maker in water `depth` deep driven at angular frequency
// `omega` under gravity g.
struct PistonWaveTheory {
  double wavenumber = 0.0;        // k [1/m], omega^2 = g k tanh(k h)
  double height_to_stroke = 0.0;  // H / S
  double phase_speed = 0.0;       // omega / k [m/s]
  double group_speed = 0.0;       // d omega / dk [m/s]
};
PistonWaveTheory piston_wave_theory(double depth, double omega, double g);

// The least-squares fit y(t) ~ mean + amplitude cos(omega t - phase) + (a second harmonic at
// 2 omega, fitted so that it does not leak into the first), over samples with t in [t0, t1].
struct HarmonicFit {
  double mean = 0.0;
  double amplitude = 0.0;
  double phase = 0.0;             // [rad], in (-pi, pi]
  double second_amplitude = 0.0;  // of the 2 omega term
  double residual_rms = 0.0;      // what the fit leaves
  int samples = 0;
};
HarmonicFit fit_harmonic(const std::vector<double>& t, const std::vector<double>& y, double omega,
                         double t0, double t1);

// The surface elevation above `depth` read from the liquid in the strip |x - centre| < width / 2:
// particles there times `particle_area` (the area each represents), over the width, minus
// `depth`. It is the strip's mean elevation, sinc(k width / 2) times a wave's elevation at the
// centre.
double strip_elevation(const Particles& particles, double centre, double width,
                       double particle_area, double depth);

// Runs the scene; resolution = cells per depth (default 25). Measures per gauge g2, g3, g4 (2, 3
// and 4 depths from the piston): height_ratio_gN (measured H over theory's),
// second_harmonic_gN and fit_residual_gN (over the fitted amplitude), window_periods_gN,
// window_start_gN and window_end_gN [s] (the fit's window), mean_level_gN [m] (the fitted mean
// elevation); and wavenumber_ratio (the fitted k over theory's), height_theory [m],
// height_error (the error). Series: eta_gN, the elevation against time.
CaseRun run_wave_maker(const std::string& source_dir, const CaseSettings& settings);

}  // namespace tide::validation
