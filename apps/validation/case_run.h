#pragma once
// What the validation cases share: the settings a study sweeps, the result of one run (cost and
// error measures), and the frame loop that drives a scene while measuring it. Each case lives in
// its own file (apps/validation/CASE.{h,cpp}) with its analytic solution or reference data and
// its error measures; the tests (tests/validation/) and `tide study` (apps/study.cpp) call the
// same functions, so what is asserted is what is plotted.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/scene_config.h"
#include "apps/simulation.h"
#include "solvers/step_params.h"

namespace tide::validation {

// Whether the scheme named `transfer` blends PIC and FLIP by method.flip_ratio
// (uses_flip_ratio; false for a name the build does not have).
inline bool blends(const std::string& transfer) {
  const std::optional<TransferScheme> t = transfer_scheme_named(transfer);
  return t && uses_flip_ratio(*t);
}

// One configuration. Every field maps to a scene key (settings_overrides); a case reads the ones
// that apply to it and documents what `resolution` means for it.
struct CaseSettings {
  int resolution = 0;              // cells per the case's reference length; 0 = its CI default
  std::string transfer = "flip";   // method.transfer: pic | flip | apic (if the build has it)
  double flip_ratio = 1.0;         // method.flip_ratio (for a scheme that blends by it)
  std::string pressure_solver = "mic0";  // solver.pressure.linear_solver
  double tolerance = 1e-6;         // solver.pressure.tolerance
  double min_surface_fraction = 0.01;  // solver.pressure.min_surface_fraction (ghost-fluid clamp)
  double cfl = 1.0;                // time.cfl
  int threads = 1;                 // threads (0 = all cores)
  std::string seeding = "jittered";  // particles.seeding
  bool advection_reflection = false;  // method.advection_reflection
  // Further scene overrides, "KEY=VALUE" as for --set, applied after the ones above (e.g. a
  // model of the case's experiment that a study row or a test turns on).
  std::vector<std::string> extra_overrides;
};

// The cost and the errors of one run.
struct CaseRun {
  double wall_seconds = 0.0;     // simulation (or solve) time, set-up excluded
  long substeps = 0;             // summed over the frames (1 per solve for the Poisson case)
  long pressure_iterations = 0;  // summed over substeps
  double error = 0.0;            // the case's headline error (dimensionless, >= 0)
  std::vector<std::pair<std::string, double>> measures;  // every error measure, by name
  // Curves for plots (e.g. the surge front against time): name, x, y.
  struct Series {
    std::string name;
    std::vector<double> x, y;
  };
  std::vector<Series> series;

  double measure(const std::string& name) const;  // throws std::out_of_range if absent
};

// v with 17 significant digits (exact for a double), for a "KEY=VALUE" override.
std::string override_number(double v);

// "--set" overrides for the settings (not resolution: each case scales its own domain).
std::vector<std::string> settings_overrides(const CaseSettings& settings);

// The scene SOURCE_DIR/configs/validation/NAME.yaml with the settings and `extra` applied.
SceneConfig case_scene(const std::string& source_dir, const std::string& name,
                       const CaseSettings& settings, const std::vector<std::string>& extra = {});

// True when this build's scene files accept `method.transfer: NAME` (APIC is being added
// separately; a sweep includes it only where it exists).
bool transfer_available(const std::string& source_dir, const std::string& name);

// Advances `frames` frames on the scene's `threads` workers, calling on_frame(sim) before the
// first (frame 0) and after each.
// Adds the frames' wall time, substeps and pressure iterations to `run`.
void run_frames(Simulation& sim, int frames, const std::function<void(const Simulation&)>& on_frame,
                CaseRun& run);

// Linear interpolation of (xs, ys) at x, xs increasing; clamped at the ends.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x);

// Least-squares slope of y against x.
double fitted_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace tide::validation
