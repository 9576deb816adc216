#pragma once
// Validation case 1: the dam break against the experiment of Martin & Moyce (1952), square
// column (n^2 = 1, side a). Scene configs/validation/martin_moyce.yaml; reference points
// tests/data/martin_moyce_1952_square.csv (where they come from is in its header).
//
// Measured, against T = t sqrt(g/a):
// - the surge front Z = z/a: the furthest liquid in a thin band above the floor (height
//   max(0.1 a, 2 h)), counting only the band's cell columns connected to the column along the
//   floor (a gap of two empty columns ends it), so a drop of spray ahead is not the front;
// - the residual height H = h/a: the highest liquid in the cell column at the wall, connected
//   to the floor the same way.
// The experiment's column was not freed at its T = 0: the simulated curves are compared at
// T - shift, one documented shift (martin_moyce_time_shift(), at most 0.2 as the issue allows)
// for both curves.
//
// Errors: front, the largest |Z_sim - Z_exp| / Z_exp over the points with 1 <= T <= 3;
// height, the largest |H_sim - H_exp| / H_exp over the points with T <= 3; ritter, the largest
// Z_sim(T) - (1 + 2 T + 0.1) over the run (unshifted; <= 0: behind the shallow-water bound of
// Ritter 1892, whose front runs at 2 sqrt(g a)).

#include <string>
#include <vector>

#include "apps/validation/case_run.h"
#include "core/particles.h"

namespace tide::validation {

inline constexpr double kMartinMoyceTimeShiftMax = 0.2;

struct MartinMoyceData {
  std::vector<double> front_T, front_Z;    // surge front
  std::vector<double> height_T, height_H;  // residual column height
};

// Reads the reference file (CSV with '#' comment lines, header quantity,T,value). Throws
// InputError naming the file and line on a malformed one.
MartinMoyceData load_martin_moyce(const std::string& file);

// The furthest x [m] of the liquid within `band` of the floor y = floor, connected to x = 0 by
// cell columns of width h holding particles (a run of two empty columns ends it).
double connected_front(const Particles& particles, double floor, double band, double h);
// The highest y [m] of the particles with x < wall + h, connected to the floor by cells of
// height h holding particles.
double connected_height(const Particles& particles, double wall, double floor, double h);

struct MartinMoyceErrors {
  double front = 0.0;   // max relative front error over 1 <= T <= 3
  double height = 0.0;  // max relative height error over T <= 3
  double ritter = 0.0;  // max of Z - (1 + 2T + 0.1) (<= 0 passes)
};
// Errors of a simulated curve (T, Z, H) against the data at the given shift.
MartinMoyceErrors martin_moyce_errors(const MartinMoyceData& data, const std::vector<double>& T,
                                      const std::vector<double>& Z, const std::vector<double>& H,
                                      double shift);

// The documented shift for the column's release (see the source).
double martin_moyce_time_shift();

// The release's delay as the experiment's own early points give it, outside the window the front
// is scored on: the shift in [-0.5, 0.5] (steps of 0.005; negative: the run starts late) that
// minimises the RMS relative front error over the points with T < 1; NaN when the minimum is
// at an end of that range. For information: it tells a late start (the release) from a front that
// runs too fast (an error growing with T), which no shift removes. The points are read to
// 0.11 in Z, which leaves the shift uncertain by about +-0.05 (README).
double martin_moyce_early_shift(const MartinMoyceData& data, const std::vector<double>& T,
                                const std::vector<double>& Z);

// The experiment's own clock. Martin & Moyce could not record when the motion began, so each
// record's times were normalised to read the same T at one extent of spread, Z = 1.44 (T = 0.80
// for the square column; their section 4 and table footnote as quoted in public reproduction
// code, the paper not read here; the CSV header). This is the shift that puts the run on that
// clock: the data's T at Z = 1.44 minus the run's first T at Z = 1.44 (both linearly
// interpolated); NaN when the run never reaches it or starts past it.
// For information beside the documented shift: looked at after the front had failed, and
// resting on one point of a re-plotted figure (+-0.05 in T between digitisations; README).
inline constexpr double kMartinMoyceNormalisedZ = 1.44;
double martin_moyce_normalised_shift(const MartinMoyceData& data, const std::vector<double>& T,
                                     const std::vector<double>& Z);

// The least-squares slope dZ/dT of (T, Z) over T in [t0, t1] (at least two samples).
double front_speed(const std::vector<double>& T, const std::vector<double>& Z, double t0, double t1);

// Other models of the experiment (scene overrides for CaseSettings::extra_overrides; the study's
// sweeps). The case's scene is water (viscosity 1e-3 Pa s, surface tension 0.0728 N/m) on
// no-slip walls, the laminar Navier-Stokes problem of the experiment in 2D; its front runs ahead
// of the experiment's (README, "Validation"). The surge's tip is a few mm thick, the floor's
// boundary layer sqrt(nu t) = 0.48 mm at T = 3 (t = 0.23 s).
// - martin_moyce_free_slip(): inviscid, free-slip walls (the case until the fifteenth session;
//   until then a no-slip wall held its first row of faces at rest, half a cell into the fluid,
//   and the laminar floor did not converge; solvers/solid_boundary.h).
// - martin_moyce_wall_law_floor(): the stress of Spalding's law of the wall on the floor
//   (slip: wall_law, solvers/wall_law.h) instead of the laminar no-slip floor, a model of a
//   turbulent floor layer. Not the case: it was tried after the other models had missed this
//   target, and on a second column that was not used to choose it (n^2 = 2) it did not do what
//   was set beforehand as the test of the hypothesis (README).
std::vector<std::string> martin_moyce_free_slip();
std::vector<std::string> martin_moyce_wall_law_floor();

// Runs the scene with `settings`; resolution = cells per a (default 32: 256 x 64).
// Measures: front_error, height_error, ritter_margin, best_shift (the shift in [0, 0.2] that
// minimises the front error, for information), front_error_best_shift, early_shift and
// front_error_early_shift (martin_moyce_early_shift), normalised_shift and
// front_error_normalised (martin_moyce_normalised_shift), front_speed and front_speed_exp (dZ/dT
// over the data's T = 2.07..3.04, the simulation's at the documented shift); error = max(front,
// height). Series: Z and H against T (shifted), and the data.
CaseRun run_martin_moyce(const std::string& source_dir, const CaseSettings& settings);

}  // namespace tide::validation
