#pragma once
// `tide study`: speed against error over the validation cases (apps/validation/). For each case
// it runs a baseline configuration and sweeps one setting at a time around it (resolution,
// transfer scheme, pressure solver, solver tolerance, CFL number, thread count, seeding, where
// each applies), then writes
//   DIR/study.csv   one row per run: case, sweep, every setting, wall seconds, substeps,
//                   pressure iterations, the headline error and every error measure;
//   DIR/study.md    the same as tables per case, the Pareto-optimal runs and fitted orders;
//   DIR/cases.csv   per case: the resolution's unit, the error's definition, and why no order
//                   is fitted where none is (an experiment, a pool at rest);
//   DIR/series/run_N.csv  the curves of run N (name,x,y), e.g. the surge front against time;
//   DIR/*.png       plots by apps/study_plots.py (matplotlib, via /usr/bin/python3): error
//                   against wall time per case with the Pareto front, and convergence plots.
// Wall times come from one process on a shared machine: compare within one study. An earlier
// study's files in DIR (these names) are removed once the first run is done, so none is left
// from another study (and a study that cannot start leaves them as they were).

#include <iosfwd>
#include <string>
#include <vector>

namespace tide {

struct StudyOptions {
  std::vector<std::string> cases;  // empty: all (study_case_names())
  bool quick = false;              // fewer and smaller runs (all cases: about 35 s, 2 cores)
  std::string out_dir = "out/study";
  std::string source_dir = ".";    // where configs/, tests/data/ and apps/study_plots.py are
  std::string python = "/usr/bin/python3";  // runs apps/study_plots.py; "" skips the plots
};

std::vector<std::string> study_case_names();

// Runs the study; progress lines on `log`. Throws InputError for an unknown case name.
void run_study(const StudyOptions& options, std::ostream& log);

// One run of a case as the Pareto front sees it. other_model: the run has a physical model of
// its own (the case's extra overrides: another wall model, no surface tension), so its error
// answers another question than the case's settings do.
struct StudyPoint {
  double wall_seconds = 0.0, error = 0.0;
  bool other_model = false;
};
// front[i]: run i is of the case's own model and no other such run is at least as cheap and as
// accurate and better in one. Runs of other models are never on it and dominate nothing, nor
// are runs whose error or time is not finite. (The study passes the values as study.csv prints
// them, one front per case and seeding.)
std::vector<bool> pareto_front(const std::vector<StudyPoint>& runs);

}  // namespace tide
