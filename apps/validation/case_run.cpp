#include "apps/validation/case_run.h"

#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "core/parallel.h"

namespace tide::validation {

double CaseRun::measure(const std::string& name) const {
  for (const auto& [key, value] : measures)
    if (key == name) return value;
  throw std::out_of_range("no measure '" + name + "'");
}

std::string override_number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::vector<std::string> settings_overrides(const CaseSettings& s) {
  std::vector<std::string> o = {
      "method.transfer=" + s.transfer,
      "solver.pressure.linear_solver=" + s.pressure_solver,
      "solver.pressure.tolerance=" + override_number(s.tolerance),
      "solver.pressure.min_surface_fraction=" + override_number(s.min_surface_fraction),
      "time.cfl=" + override_number(s.cfl),
      "threads=" + std::to_string(s.threads),
      "particles.seeding=" + s.seeding,
      std::string("method.advection_reflection=") + (s.advection_reflection ? "true" : "false"),
  };
  if (blends(s.transfer)) o.push_back("method.flip_ratio=" + override_number(s.flip_ratio));
  o.insert(o.end(), s.extra_overrides.begin(), s.extra_overrides.end());
  return o;
}

SceneConfig case_scene(const std::string& source_dir, const std::string& name,
                       const CaseSettings& settings, const std::vector<std::string>& extra) {
  std::vector<std::string> overrides = settings_overrides(settings);
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return load_scene_config(source_dir + "/configs/validation/" + name + ".yaml", overrides);
}

bool transfer_available(const std::string& source_dir, const std::string& name) {
  // The scene key table is the authority: a transfer is available if a scene accepts it.
  try {
    (void)load_scene_config(source_dir + "/configs/validation/taylor_green.yaml",
                            {"method.transfer=" + name});
    return true;
  } catch (const InputError&) {
    return false;
  }
}

void run_frames(Simulation& sim, int frames, const std::function<void(const Simulation&)>& on_frame,
                CaseRun& run) {
  const ThreadLimit limit(sim.config().threads);  // the scene's `threads`, as tide run applies it
  on_frame(sim);
  for (int f = 0; f < frames; ++f) {
    const FrameReport r = sim.advance_frame();
    run.wall_seconds += r.wall_ms * 1e-3;
    run.substeps += r.substeps;
    run.pressure_iterations += r.pressure_iterations;
    on_frame(sim);
  }
}

double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.empty()) return 0.0;
  if (x <= xs.front()) return ys.front();
  for (std::size_t i = 1; i < xs.size(); ++i)
    if (x <= xs[i]) return ys[i - 1] + (ys[i] - ys[i - 1]) * (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys.back();
}

double fitted_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i] / n, my += y[i] / n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

}  // namespace tide::validation
