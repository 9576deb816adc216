#include "apps/validation/wave_maker.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tide::validation {

PistonWaveTheory piston_wave_theory(double depth, double omega, double g) {
  if (!(depth > 0.0 && omega > 0.0 && g > 0.0))
    throw std::invalid_argument("piston_wave_theory: depth, omega and g must be positive");
  // Newton on f(k) = g k tanh(kh) - omega^2 (increasing in k), from
  // Eckart's approximation kh = y / sqrt(tanh y), y = omega^2 h / g (within 5% of the root).
  const double y = omega * omega * depth / g;
  double k = y / std::sqrt(std::tanh(y)) / depth;
  for (int it = 0; it < 100; ++it) {
    const double t = std::tanh(k * depth);
    const double f = g * k * t - omega * omega;
    const double df = g * (t + k * depth * (1.0 - t * t));
    const double step = f / df;
    k -= step;
    if (std::abs(step) <= 1e-15 * k) break;
  }
  PistonWaveTheory w;
  w.wavenumber = k;
  const double kh = k * depth, s = std::sinh(kh);
  w.height_to_stroke = 4.0 * s * s / (std::sinh(2.0 * kh) + 2.0 * kh);
  w.phase_speed = omega / k;
  w.group_speed = 0.5 * w.phase_speed * (1.0 + 2.0 * kh / std::sinh(2.0 * kh));
  return w;
}

HarmonicFit fit_harmonic(const std::vector<double>& t, const std::vector<double>& y, double omega,
                         double t0, double t1) {
  std::vector<std::size_t> in;
  for (std::size_t i = 0; i < t.size() && i < y.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) in.push_back(i);
  HarmonicFit fit;
  fit.samples = static_cast<int>(in.size());
  if (in.size() < 10)
    throw std::invalid_argument("fit_harmonic: fewer than 10 samples in the window");
  Eigen::MatrixXd a(in.size(), 5);
  Eigen::VectorXd b(in.size());
  for (std::size_t r = 0; r < in.size(); ++r) {
    const double w = omega * t[in[r]];
    a.row(static_cast<Eigen::Index>(r)) << 1.0, std::cos(w), std::sin(w), std::cos(2.0 * w),
        std::sin(2.0 * w);
    b[static_cast<Eigen::Index>(r)] = y[in[r]];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  fit.mean = c[0];
  // c1 cos(wt) + c2 sin(wt) = amplitude cos(wt - phase).
  fit.amplitude = std::hypot(c[1], c[2]);
  fit.phase = std::atan2(c[2], c[1]);
  fit.second_amplitude = std::hypot(c[3], c[4]);
  fit.residual_rms = std::sqrt((b - a * c).squaredNorm() / static_cast<double>(in.size()));
  return fit;
}

double strip_elevation(const Particles& particles, double centre, double width,
                       double particle_area, double depth) {
  std::size_t count = 0;
  for (const Vec2& x : particles.position) count += std::abs(x.x() - centre) < 0.5 * width;
  return static_cast<double>(count) * particle_area / width - depth;
}

namespace {

// The scene's layout, read from its file rather than repeated here: the first fluid region is
// the water (a box from the floor), the one collider the piston (a box whose right side is its
// face, oscillating along x).
struct TankLayout {
  double depth = 0.0, face = 0.0, far_wall = 0.0, amplitude = 0.0, period = 0.0;
};

TankLayout tank_layout(const SceneConfig& c) {
  const auto fail = [](const std::string& what) {
    throw std::runtime_error("configs/validation/wave_maker.yaml: " + what);
  };
  if (c.fluid_regions.empty() || !c.fluid_regions[0].shape.bounds())
    fail("the first fluid region must be the water, a bounded shape");
  if (c.colliders.size() != 1 || !c.colliders[0].motion.oscillation ||
      !c.colliders[0].shape.bounds())
    fail("one collider, the piston, must oscillate");
  const Oscillation& o = *c.colliders[0].motion.oscillation;
  if (o.amplitude.y() != 0.0 || o.angle != 0.0 || !(o.amplitude.x() > 0.0))
    fail("the piston must oscillate along x only");
  TankLayout t;
  t.depth = c.fluid_regions[0].shape.bounds()->max.y();
  t.face = c.colliders[0].shape.bounds()->max.x();
  t.far_wall = c.grid.domain.max.x();
  t.amplitude = o.amplitude.x();
  t.period = o.period;
  return t;
}

}  // namespace

CaseRun run_wave_maker(const std::string& source_dir, const CaseSettings& settings) {
  const int per_depth = settings.resolution > 0 ? settings.resolution : 25;
  // The file's domain (40 depths long, 1.6 deep) in whole cells of h / per_depth: the length
  // rounded, the height rounded up.
  const SceneConfig file_config = case_scene(source_dir, "wave_maker", settings);
  const TankLayout tank = tank_layout(file_config);
  const double dx = tank.depth / per_depth;
  const int nx = static_cast<int>(std::lround(file_config.grid.domain.size().x() / dx));
  const int ny = static_cast<int>(std::ceil(file_config.grid.domain.size().y() / dx - 1e-9));
  const SceneConfig config = case_scene(
      source_dir, "wave_maker", settings,
      {"domain.resolution=[" + std::to_string(nx) + "," + std::to_string(ny) + "]",
       "domain.size=[" + override_number(nx * dx) + "," + override_number(ny * dx) + "]"});
  Simulation sim(config);

  const double g = config.step.gravity.norm();
  const double omega = 2.0 * std::numbers::pi / tank.period;
  const PistonWaveTheory theory = piston_wave_theory(tank.depth, omega, g);
  const double height_theory = theory.height_to_stroke * 2.0 * tank.amplitude;
  // Gauges 2, 3 and 4 depths from the piston's mean face: the first evanescent mode decays
  // like exp(-k1 x) with k1 h between pi/2 and pi, to below 0.2% of the stroke at two depths.
  const std::vector<double> distances = {2.0 * tank.depth, 3.0 * tank.depth, 4.0 * tank.depth};
  const double width = 0.2 * tank.depth;  // the strip; sinc(k w / 2) = 0.996 at the default
  const double strip_factor =
      std::sin(0.5 * theory.wavenumber * width) / (0.5 * theory.wavenumber * width);
  const Vec2 cell = config.grid.domain.size().cwiseQuotient(
      Vec2(config.grid.resolution[0], config.grid.resolution[1]));
  const double particle_area = cell.x() * cell.y() / config.particles.per_cell;

  std::vector<double> t;
  std::vector<std::vector<double>> eta(distances.size());
  CaseRun run;
  run_frames(
      sim, config.time.frames,
      [&](const Simulation& s) {
        t.push_back(s.state().time);
        for (std::size_t k = 0; k < distances.size(); ++k)
          eta[k].push_back(strip_elevation(s.state().particles, tank.face + distances[k], width,
                                           particle_area, tank.depth));
      },
      run);

  // Each gauge's window: from three periods after the wave train's front (at the group speed)
  // has passed it to when anything reflected at the far wall could be back: at the long-wave
  // speed sqrt(g h), the fastest a gravity wave runs (the start's net push of the piston, from
  // the back of its stroke to its mean, sends such a long pulse; ending at the wave train's
  // return, at the group speed, let it into the window and moved the heights by 5-10% from
  // period to period).
  const double run_end = t.back();
  double worst = 0.0;
  std::vector<double> phases;
  for (std::size_t k = 0; k < distances.size(); ++k) {
    const double d = distances[k];
    const double t0 = d / theory.group_speed + 3.0 * tank.period;
    const double t1 =
        std::min(run_end, (2.0 * (tank.far_wall - tank.face) - d) / std::sqrt(g * tank.depth));
    const HarmonicFit fit = fit_harmonic(t, eta[k], omega, t0, t1);
    const double height = 2.0 * fit.amplitude / strip_factor;
    const double ratio = height / height_theory;
    worst = std::max(worst, std::abs(ratio - 1.0));
    const std::string name = "g" + std::to_string(static_cast<int>(std::lround(d / tank.depth)));
    run.measures.push_back({"height_ratio_" + name, ratio});
    run.measures.push_back({"second_harmonic_" + name, fit.second_amplitude / fit.amplitude});
    run.measures.push_back({"fit_residual_" + name, fit.residual_rms / fit.amplitude});
    run.measures.push_back({"window_periods_" + name, (t1 - t0) / tank.period});
    run.measures.push_back({"window_start_" + name, t0});
    run.measures.push_back({"window_end_" + name, t1});
    run.measures.push_back({"mean_level_" + name, fit.mean});
    phases.push_back(fit.phase);
    run.series.push_back({"eta_" + name, t, eta[k]});
  }
  // The phase of cos(omega t - phase) grows by k per metre along a wave running away from the
  // piston; successive differences are taken in (-pi, pi] (k times the spacing is 1.5 here).
  std::vector<double> unwrapped = {phases[0]};
  for (std::size_t k = 1; k < phases.size(); ++k) {
    const double step = std::remainder(phases[k] - phases[k - 1], 2.0 * std::numbers::pi);
    unwrapped.push_back(unwrapped.back() + step);
  }
  const double wavenumber = fitted_slope(distances, unwrapped);
  run.measures.push_back({"wavenumber_ratio", wavenumber / theory.wavenumber});
  run.measures.push_back({"height_theory", height_theory});
  run.measures.push_back({"height_error", worst});
  run.error = worst;
  return run;
}

}  // namespace tide::validation
