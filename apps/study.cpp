#include "apps/study.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iterator>
#include <map>
#include <ostream>
#include <sstream>

#include "apps/name_suggestion.h"
#include "apps/scene_config.h"
#include "apps/validation/case_run.h"
#include "apps/validation/martin_moyce.h"
#include "apps/validation/poisson_convergence.h"
#include "apps/validation/resting_pool.h"
#include "apps/validation/spin_down.h"
#include "apps/validation/taylor_green.h"
#include "apps/validation/volume_drift.h"
#include "apps/validation/wave_maker.h"
#include "core/error.h"
#include "solvers/linear_solver_registry.h"

namespace tide {
namespace {

using validation::blends;
using validation::CaseRun;
using validation::CaseSettings;

using Runner = std::function<CaseRun(const CaseSettings&)>;

// One planned run: the sweep it belongs to and its settings.
struct Planned {
  std::string sweep;
  CaseSettings settings;
};

struct StudyCase {
  std::string name;
  std::string what;  // one line for study.md
  std::string resolution_unit;
  Runner runner;
  std::vector<Planned> plan;
  // Why no convergence order is fitted over its resolution sweeps (empty: orders are fitted,
  // the error being against a solution the discretisation converges to).
  std::string no_order;
};

struct Row {
  std::string case_name, sweep;
  CaseSettings settings;
  CaseRun run;
  int id = 0;
};

// The extra overrides, ';'-separated (a CSV field: none of them holds a comma).
std::string overrides_label(const CaseSettings& s) {
  std::string out;
  for (const std::string& o : s.extra_overrides) out += (out.empty() ? "" : ";") + o;
  return out;
}

std::string key_of(const CaseSettings& s) {
  std::ostringstream k;
  k << s.resolution << '|' << s.transfer << '|' << s.flip_ratio << '|' << s.pressure_solver << '|'
    << s.tolerance << '|' << s.min_surface_fraction << '|' << s.cfl << '|' << s.threads << '|' << s.seeding
    << '|' << s.advection_reflection << '|' << overrides_label(s);
  return k.str();
}

std::string transfer_label(const CaseSettings& s) {
  const std::string reflection = s.advection_reflection ? "+refl" : "";
  if (!blends(s.transfer) || s.flip_ratio == 1.0) return s.transfer + reflection;
  std::ostringstream o;
  o << s.transfer << s.flip_ratio << reflection;
  return o.str();
}

// The transfer list: a plain list; apic is one entry, kept when this build accepts it.
std::vector<CaseSettings> transfer_variants(const CaseSettings& base, const std::string& source) {
  struct T {
    std::string name;
    double ratio;
  };
  const std::vector<T> transfers = {{"pic", 0.0}, {"flip", 0.9}, {"flip", 0.95}, {"flip", 0.99},
                                    {"flip", 1.0}, {"apic", 0.0}};
  std::vector<CaseSettings> out;
  for (const T& t : transfers) {
    if (!validation::transfer_available(source, t.name)) continue;
    CaseSettings s = base;
    s.transfer = t.name;
    s.flip_ratio = blends(t.name) ? t.ratio : 1.0;
    out.push_back(s);
  }
  return out;
}

void plan_one(std::vector<Planned>& plan, const std::string& name, const CaseSettings& s) {
  plan.push_back({name, s});
}

template <class T, class F>
void sweep(std::vector<Planned>& plan, const std::string& name, const CaseSettings& base,
           const std::vector<T>& values, F set) {
  for (const T& v : values) {
    CaseSettings s = base;
    set(s, v);
    plan.push_back({name, s});
  }
}

// The seed's 480-frame scenes of the volume cases (volume_SCENE); --quick runs the first (and
// those --cases names).
constexpr const char* kVolumeScenes[] = {"dam_break", "dam_break_viscous", "double_dam_break",
                                         "water_drop"};

std::vector<StudyCase> make_cases(const StudyOptions& o) {
  const std::string src = o.source_dir;
  const bool q = o.quick;
  std::vector<std::string> solvers;
  for (std::string_view name : linear_solver_names()) solvers.emplace_back(name);
  std::vector<StudyCase> cases;
  auto res = [](CaseSettings& s, int r) { s.resolution = r; };
  auto cfl = [](CaseSettings& s, double c) { s.cfl = c; };
  auto solver = [](CaseSettings& s, const std::string& n) { s.pressure_solver = n; };
  auto tol = [](CaseSettings& s, double t) { s.tolerance = t; };
  auto threads = [](CaseSettings& s, int t) { s.threads = t; };
  // The same settings with advection-reflection (method.advection_reflection).
  auto reflecting = [](CaseSettings s) {
    s.advection_reflection = true;
    return s;
  };
  auto add_transfers = [&](std::vector<Planned>& plan, const CaseSettings& base) {
    for (const CaseSettings& s : transfer_variants(base, src)) plan.push_back({"transfer", s});
  };

  {  // 1 Martin & Moyce
    StudyCase c{"martin_moyce", "dam break against Martin & Moyce (1952), square column; error = max(front, height) relative error", "cells per a",
                [src](const CaseSettings& s) { return validation::run_martin_moyce(src, s); }, {}, "the error is against an experiment, not a solution the grid converges to"};
    CaseSettings base;
    base.resolution = 32;
    sweep(c.plan, "resolution", base, q ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64, 128}, res);
    add_transfers(c.plan, base);
    sweep(c.plan, "solver", base, solvers, solver);
    sweep(c.plan, "tolerance", base, q ? std::vector<double>{1e-3, 1e-6} : std::vector<double>{1e-2, 1e-3, 1e-4, 1e-6, 1e-8}, tol);
    sweep(c.plan, "cfl", base, q ? std::vector<double>{1, 3} : std::vector<double>{0.5, 1, 2, 3, 5}, cfl);
    sweep(c.plan, "threads", base, std::vector<int>{1, 2}, threads);
    plan_one(c.plan, "reflection", reflecting(base));
    // Two other models beside the case's no-slip water: the floor's law of the wall, and the
    // inviscid scene with free-slip walls (README, Martin & Moyce notes).
    CaseSettings wall_law = base;
    wall_law.extra_overrides = validation::martin_moyce_wall_law_floor();
    sweep(c.plan, "wall_law_floor", wall_law, q ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64, 128}, res);
    CaseSettings free_slip = base;
    free_slip.extra_overrides = validation::martin_moyce_free_slip();
    sweep(c.plan, "free_slip", free_slip, q ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64, 128}, res);
    // The scene's water has surface tension (0.0728 N/m); without it, for what it changes.
    CaseSettings no_sigma = base;
    no_sigma.extra_overrides = {"fluid.surface_tension=0"};
    sweep(c.plan, "no_surface_tension", no_sigma, q ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64, 128}, res);
    cases.push_back(std::move(c));
  }
  {  // 2 resting pool
    StudyCase c{"resting_pool", "resting pool; error = max particle speed / sqrt(g h), h the cell size", "cells per m",
                [src](const CaseSettings& s) { return validation::run_resting_pool(src, s); }, {}, "a pool at rest: the lattice pool is at round-off, the jittered one's speed is read against the grid's own wave speed sqrt(g h)"};
    for (const std::string seeding : {"lattice", "jittered"}) {
      CaseSettings base;
      base.seeding = seeding;
      base.tolerance = 1e-8;  // the scene's own: a pool at rest wants a tight projection
      sweep(c.plan, "resolution", base, q ? std::vector<int>{50, 100} : std::vector<int>{50, 100, 200}, res);
    }
    if (!q) {  // around the jittered pool at the scene's 100 cells per m
      CaseSettings base;
      base.seeding = "jittered";
      base.tolerance = 1e-8;
      add_transfers(c.plan, base);
      sweep(c.plan, "solver", base, solvers, solver);
      sweep(c.plan, "cfl", base, std::vector<double>{0.5, 1, 2}, cfl);
      sweep(c.plan, "threads", base, std::vector<int>{1, 2}, threads);
    }
    cases.push_back(std::move(c));
  }
  {  // 3 Taylor-Green, viscous
    StudyCase c{"taylor_green", "Taylor-Green vortex, nu = 0.01; error = |fitted energy decay rate / (4 nu k^2) - 1|", "cells per side",
                [src](const CaseSettings& s) { return validation::run_taylor_green(src, s, true); }, {}, ""};
    CaseSettings base;
    base.resolution = q ? 64 : 128;
    sweep(c.plan, "resolution", base, q ? std::vector<int>{32, 64} : std::vector<int>{32, 64, 128, 256}, res);
    sweep(c.plan, "cfl", base, q ? std::vector<double>{1, 3} : std::vector<double>{0.5, 1, 2, 5}, cfl);
    if (!q) sweep(c.plan, "solver", base, solvers, solver);
    if (!q) sweep(c.plan, "threads", base, std::vector<int>{1, 2}, threads);
    sweep(c.plan, "resolution_reflection", reflecting(base), q ? std::vector<int>{32, 64} : std::vector<int>{32, 64, 128}, res);
    sweep(c.plan, "cfl_reflection", reflecting(base), q ? std::vector<double>{1, 3} : std::vector<double>{0.5, 1, 2, 5}, cfl);
    cases.push_back(std::move(c));
  }
  {  // 3b Taylor-Green, inviscid: the transfers' numerical dissipation
    StudyCase c{"taylor_green_inviscid", "Taylor-Green vortex, inviscid; error = share of the kinetic energy lost in 1 s (all numerical)", "cells per side",
                [src](const CaseSettings& s) { return validation::run_taylor_green(src, s, false); }, {}, ""};
    CaseSettings base;
    base.resolution = q ? 64 : 128;
    add_transfers(c.plan, base);
    sweep(c.plan, "resolution", base, q ? std::vector<int>{32, 64} : std::vector<int>{32, 64, 128, 256}, res);
    CaseSettings pic = base;
    pic.transfer = "pic";
    sweep(c.plan, "resolution_pic", pic, q ? std::vector<int>{32, 64} : std::vector<int>{32, 64, 128, 256}, res);
    for (const CaseSettings& s : transfer_variants(reflecting(base), src)) plan_one(c.plan, "transfer_reflection", s);
    sweep(c.plan, "resolution_reflection", reflecting(base), q ? std::vector<int>{32, 64} : std::vector<int>{32, 64, 128, 256}, res);
    cases.push_back(std::move(c));
  }
  {  // 4 spin-down
    StudyCase c{"spin_down", "spin-down in a no-slip circle; error = max relative error of L/L0 against the Bessel series up to R^2/nu/10", "cells per R",
                [src](const CaseSettings& s) { return validation::run_spin_down(src, s); }, {}, ""};
    CaseSettings base;
    base.resolution = q ? 32 : 64;
    sweep(c.plan, "resolution", base, q ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64, 96}, res);
    if (!q) {
      sweep(c.plan, "cfl", base, std::vector<double>{1, 2, 5}, cfl);
      add_transfers(c.plan, base);
      sweep(c.plan, "solver", base, solvers, solver);
      sweep(c.plan, "threads", base, std::vector<int>{1, 2}, threads);
    }
    cases.push_back(std::move(c));
  }
  for (const auto problem : {validation::PoissonProblem::kFreeSurface, validation::PoissonProblem::kSolid}) {  // 5
    const bool fs = problem == validation::PoissonProblem::kFreeSurface;
    StudyCase c{fs ? "poisson_free_surface" : "poisson_solid",
                fs ? "pressure Poisson, ghost-fluid Dirichlet circle; error = max-norm pressure error (relative)"
                   : "pressure Poisson, fractional Neumann circle; error = max-norm pressure error (relative)",
                "cells per side",
                [problem](const CaseSettings& s) {
                  return validation::run_poisson(problem, s.resolution > 0 ? s.resolution : 128, s);
                },
                {},
                ""};
    CaseSettings base;
    base.pressure_solver = "cholmod";
    base.tolerance = 1e-12;
    sweep(c.plan, "resolution", base, std::vector<int>{32, 64, 128, 256, 512}, res);
    if (fs) {  // the ghost-fluid clamp's own first-order error, without it
      CaseSettings tiny = base;
      tiny.min_surface_fraction = 1e-6;
      sweep(c.plan, "resolution_clamp", tiny, std::vector<int>{32, 64, 128, 256, 512}, res);
    }
    for (const std::string& name : solvers) {
      CaseSettings s = base;
      s.resolution = 256;
      s.pressure_solver = name;
      const std::vector<double> tols = name == "cholmod" ? std::vector<double>{1e-12}
                                       : q ? std::vector<double>{1e-3, 1e-6}
                                           : std::vector<double>{1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 1e-10};
      sweep(c.plan, "solver_tolerance", s, tols, tol);
    }
    cases.push_back(std::move(c));
  }
  {  // 7 piston wave maker
    StudyCase c{"wave_maker",
                "piston wave maker; error = max relative error of the wave height against linear "
                "theory (gauges 2-4 depths out)",
                "cells per depth",
                [src](const CaseSettings& s) { return validation::run_wave_maker(src, s); },
                {},
                ""};
    CaseSettings base;
    base.resolution = 25;
    sweep(c.plan, "resolution", base, q ? std::vector<int>{15, 25} : std::vector<int>{15, 25, 50},
          res);
    if (!q) {
      add_transfers(c.plan, base);
      sweep(c.plan, "cfl", base, std::vector<double>{1, 3}, cfl);
    }
    cases.push_back(std::move(c));
  }
  // 6 volume over the seed's 480-frame scenes, one case per scene (their files read only when
  // the volume cases are asked for)
  const bool volume = o.cases.empty() || std::any_of(o.cases.begin(), o.cases.end(), [](const std::string& c) {
                        return c.rfind("volume", 0) == 0;
                      });
  if (volume) {
    // --quick: the first scene and any named in --cases.
    std::vector<std::string> scenes;
    for (const char* scene : kVolumeScenes)
      if (!q || scenes.empty() ||
          std::find(o.cases.begin(), o.cases.end(), std::string("volume_") + scene) != o.cases.end())
        scenes.emplace_back(scene);
    for (const std::string& scene : scenes) {
      // The scene's own grid (its runs keep it), so the tables show its cells per side, not 0.
      CaseSettings own;
      const SceneConfig config = load_scene_config(src + "/configs/" + scene + ".yaml", {});
      if (config.grid.resolution[0] == config.grid.resolution[1])
        own.resolution = static_cast<int>(config.grid.resolution[0]);
      StudyCase v{"volume_" + scene,
                  "fluid area drift over 480 frames of configs/" + scene + ".yaml; error = |area drift| at the end",
                  "cells per side",
                  [src, scene](const CaseSettings& s) { return validation::run_volume_drift(src, scene, s); },
                  {},
                  "the error is the volume drift of a scene, not against a solution"};
      sweep(v.plan, "cfl", own, q ? std::vector<double>{1, 5} : std::vector<double>{1, 2, 5}, cfl);
      plan_one(v.plan, "reflection", reflecting(own));
      if (!q && scene == "dam_break") {  // the transfers and both cores on one scene
        add_transfers(v.plan, own);
        sweep(v.plan, "threads", own, std::vector<int>{1, 2}, threads);
      }
      cases.push_back(std::move(v));
    }
  }
  return cases;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

// A run with a physical model of its own (extra overrides), listed but never on the case's
// Pareto front (pareto_front; apps/study_plots.py draws study.csv's pareto column).
bool model_variant(const Row& r) { return !r.settings.extra_overrides.empty(); }

// A value as study.csv prints it (fmt): the front is decided on these, so that it can be
// recomputed from the file (errors that agree to the six digits shown are the same error).
double as_printed(double v) { return std::isfinite(v) ? std::stod(fmt(v)) : v; }

// Runs that compete for one front: the same case and the same seeding (the resting pool's
// lattice and jittered pools are two problems, errors six decades apart).
std::string front_group(const Row& r) { return r.case_name + "|" + r.settings.seeding; }

// The front of each row's own group, row by row (study.csv's `pareto` column, which the plots
// and study.md read rather than recompute).
std::vector<bool> pareto_by_case(const std::vector<Row>& rows) {
  std::vector<bool> marks(rows.size(), false);
  std::vector<std::string> done;
  for (const Row& first : rows) {
    const std::string group = front_group(first);
    if (std::find(done.begin(), done.end(), group) != done.end()) continue;
    done.push_back(group);
    std::vector<StudyPoint> points;
    std::vector<std::size_t> at;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (front_group(rows[i]) == group) {
        points.push_back({as_printed(rows[i].run.wall_seconds), as_printed(rows[i].run.error),
                          model_variant(rows[i])});
        at.push_back(i);
      }
    const std::vector<bool> front = pareto_front(points);
    for (std::size_t k = 0; k < at.size(); ++k) marks[at[k]] = front[k];
  }
  return marks;
}

void write_csv(const std::filesystem::path& file, const std::vector<Row>& rows,
               const std::vector<std::string>& measures) {
  std::ofstream out(file.string() + ".tmp");
  out << "run,case,sweep,resolution,transfer,flip_ratio,pressure_solver,tolerance,min_surface_fraction,cfl,threads,seeding,"
         "advection_reflection,overrides,wall_s,substeps,pressure_iterations,error,pareto";
  for (const std::string& m : measures) out << ',' << m;
  out << '\n';
  const std::vector<bool> front = pareto_by_case(rows);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const CaseSettings& s = r.settings;
    // The blend applies to flip only; pic and apic rows read 0, as the scene keys require.
    out << r.id << ',' << r.case_name << ',' << r.sweep << ',' << s.resolution << ','
        << s.transfer << ',' << (blends(s.transfer) ? s.flip_ratio : 0.0) << ','
        << s.pressure_solver << ',' << s.tolerance << ',' << s.min_surface_fraction << ','
        << s.cfl << ',' << s.threads << ',' << s.seeding << ','
        << (s.advection_reflection ? 1 : 0) << ',' << overrides_label(s) << ','
        << fmt(r.run.wall_seconds) << ',' << r.run.substeps << ',' << r.run.pressure_iterations
        << ',' << fmt(r.run.error) << ',' << (front[i] ? 1 : 0);
    for (const std::string& m : measures) {
      out << ',';
      for (const auto& [k, v] : r.run.measures)
        if (k == m) out << fmt(v);
    }
    out << '\n';
  }
  out.close();
  std::filesystem::rename(file.string() + ".tmp", file);
}

// DIR/cases.csv: what each case's numbers mean, for the plots' axes: the resolution's unit,
// the error's definition, and why no order is fitted (empty: orders are fitted).
void write_cases_csv(const std::filesystem::path& file, const std::vector<StudyCase>& cases,
                     const std::vector<Row>& rows) {
  // Quoted fields (the definitions hold commas), quotes doubled.
  auto quoted = [](const std::string& text) {
    std::string out = "\"";
    for (char ch : text) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return out + "\"";
  };
  std::ofstream out(file.string() + ".tmp");
  out << "case,resolution_unit,error,no_order\n";
  for (const StudyCase& c : cases)
    if (std::any_of(rows.begin(), rows.end(), [&](const Row& r) { return r.case_name == c.name; }))
      out << c.name << ',' << quoted(c.resolution_unit) << ',' << quoted(c.what) << ','
          << quoted(c.no_order) << '\n';
  out.close();
  std::filesystem::rename(file.string() + ".tmp", file);
}

// What an earlier study left in DIR that this one may not rewrite (fewer cases, fewer runs):
// its tables, plots and series, so that no file in DIR belongs to another study.
void remove_earlier_outputs(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  for (const char* name : {"study.csv", "study.md", "cases.csv", "study.png", "convergence.png",
                           "martin_moyce_curves.png"})
    fs::remove(dir / name);
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind("pareto_", 0) == 0 && e.path().extension() == ".png")
      fs::remove(e.path());
  }
  if (fs::is_directory(dir / "series"))
    for (const fs::directory_entry& e : fs::directory_iterator(dir / "series")) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && name.rfind("run_", 0) == 0 && e.path().extension() == ".csv")
        fs::remove(e.path());
    }
}

void write_series(const std::filesystem::path& dir, const Row& r) {
  if (r.run.series.empty()) return;
  const std::filesystem::path file = dir / ("run_" + std::to_string(r.id) + ".csv");
  std::ofstream out(file.string() + ".tmp");
  out << "name,x,y\n";
  for (const CaseRun::Series& s : r.run.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) out << s.name << ',' << fmt(s.x[i]) << ',' << fmt(s.y[i]) << '\n';
  out.close();
  std::filesystem::rename(file.string() + ".tmp", file);
}

// Least-squares order: -slope of log(error) against log(resolution) over a resolution sweep.
double fitted_order(const std::vector<const Row*>& rows, const std::function<double(const Row&)>& error) {
  std::vector<double> x, y;
  for (const Row* r : rows) {
    const double e = error(*r);
    if (e > 0.0 && r->settings.resolution > 0) x.push_back(std::log(r->settings.resolution)), y.push_back(std::log(e));
  }
  return x.size() >= 2 ? -validation::fitted_slope(x, y) : std::nan("");
}

// The settings a row has beside the table's columns: the extra overrides of another model and
// a ghost-fluid clamp other than the default.
std::string other_settings(const CaseSettings& s) {
  std::string out = overrides_label(s);
  if (s.min_surface_fraction != CaseSettings{}.min_surface_fraction)
    out += (out.empty() ? "" : "; ") + std::string("min_surface_fraction ") +
           fmt(s.min_surface_fraction);
  return out.empty() ? "-" : out;
}

void write_markdown(const std::filesystem::path& file, const std::vector<StudyCase>& cases,
                    const std::vector<Row>& rows, bool quick) {
  std::ofstream out(file.string() + ".tmp");
  out << "# tide study" << (quick ? " (--quick)" : "") << "\n\n"
      << "One row per run; `pareto` marks the runs of the case's own model for which no other "
         "such run of the same seeding is at least as fast and as accurate and better in one, "
         "on the values as study.csv prints them (`other model`: a run with a physical model of "
         "its own, the `overrides` column of study.csv, never on the front). Wall seconds are "
         "the simulation (or projection) alone, on a shared machine: compare within one study.\n";
  const std::vector<bool> front = pareto_by_case(rows);
  for (const StudyCase& c : cases) {
    std::vector<const Row*> mine;
    std::vector<bool> mine_front;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows[i].case_name == c.name) mine.push_back(&rows[i]), mine_front.push_back(front[i]);
    if (mine.empty()) continue;
    out << "\n## " << c.name << "\n\n" << c.what << ". Resolution: " << c.resolution_unit << ".\n\n";
    out << "| run | sweep | resolution | transfer | solver | tolerance | cfl | threads | seeding | other settings | wall s | substeps | iterations | error | measures | pareto |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < mine.size(); ++i) {
      const Row& r = *mine[i];
      const CaseSettings& s = r.settings;
      out << "| " << r.id << " | " << r.sweep << " | " << s.resolution << " | " << transfer_label(s) << " | "
          << s.pressure_solver << " | " << fmt(s.tolerance) << " | " << fmt(s.cfl) << " | " << s.threads << " | "
          << s.seeding << " | " << other_settings(s) << " | " << std::setprecision(3)
          << r.run.wall_seconds << " | " << r.run.substeps << " | " << r.run.pressure_iterations
          << " | " << r.run.error << std::setprecision(6) << " | ";
      for (std::size_t k = 0; k < r.run.measures.size(); ++k)
        out << (k ? ", " : "") << r.run.measures[k].first << " " << fmt(r.run.measures[k].second);
      out << " | " << (mine_front[i] ? "yes" : (model_variant(r) ? "other model" : "")) << " |\n";
    }
    if (!c.no_order.empty()) {
      out << "\nNo convergence order is fitted: " << c.no_order << ".\n";
      continue;
    }
    // Fitted orders over each resolution sweep.
    std::map<std::string, std::vector<const Row*>> by_sweep;
    for (const Row* r : mine)
      if (r->sweep.rfind("resolution", 0) == 0) by_sweep[r->sweep + " " + r->settings.seeding + " " + transfer_label(r->settings) + " clamp " + fmt(r->settings.min_surface_fraction)].push_back(r);
    for (const auto& [name, sweep_rows] : by_sweep) {
      if (sweep_rows.size() < 3) continue;
      out << "\nFitted order over `" << name << "`: error " << fmt(fitted_order(sweep_rows, [](const Row& r) { return r.run.error; }));
      bool has_gradient = false;  // the Poisson cases: the gradient's order too
      for (const auto& kv : sweep_rows.front()->run.measures) has_gradient = has_gradient || kv.first == "gradient_error";
      if (has_gradient)
        out << ", gradient_error " << fmt(fitted_order(sweep_rows, [](const Row& r) { return r.run.measure("gradient_error"); }));
      out << "\n";
    }
  }
  out.close();
  std::filesystem::rename(file.string() + ".tmp", file);
}

}  // namespace

std::vector<std::string> study_case_names() {
  return {"martin_moyce",          "resting_pool", "taylor_green",
          "taylor_green_inviscid", "spin_down",    "poisson_free_surface",
          "poisson_solid",         "wave_maker",   "volume"};
}

void run_study(const StudyOptions& options, std::ostream& log) {
  std::vector<std::string> known = study_case_names();
  for (const char* scene : kVolumeScenes) known.push_back(std::string("volume_") + scene);
  for (const std::string& c : options.cases)
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      const std::string near = closest_name(c, known);
      throw InputError("--cases: unknown case '" + c + "'" +
                       (near.empty() ? std::string() : "; did you mean '" + near + "'?") +
                       " (expected some of: " + list + ")");
    }
  auto wanted = [&](const std::string& name) {
    if (options.cases.empty()) return true;
    for (const std::string& c : options.cases)
      if (name == c || (c == "volume" && name.rfind("volume_", 0) == 0)) return true;
    return false;
  };
  // The cases read their scenes and reference data from the repository: without them every
  // run would fail at its first file, after the output directory was made.
  for (const char* needed : {"configs/validation", "tests/data"})
    if (!std::filesystem::is_directory(std::filesystem::path(options.source_dir) / needed))
      throw InputError("--source " + options.source_dir + ": no " + needed +
                       "/ there (run tide study from the repository root, or pass --source "
                       "with the repository's path)");
  std::vector<StudyCase> cases = make_cases(options);  // before the output: a bad source writes nothing
  const std::filesystem::path out = options.out_dir;
  std::filesystem::create_directories(out / "series");
  // An earlier study's files go once this one has a run to write (a bad --source fails in the
  // first run, leaving them as they were).
  bool cleared = false;
  std::vector<Row> rows;
  std::vector<std::string> measures;
  for (const StudyCase& c : cases) {
    if (!wanted(c.name)) continue;
    std::map<std::string, CaseRun> done;
    for (const Planned& p : c.plan) {
      const std::string key = key_of(p.settings);
      Row row{c.name, p.sweep, p.settings, {}, static_cast<int>(rows.size())};
      if (auto it = done.find(key); it != done.end()) {
        row.run = it->second;  // the same settings in another sweep: run once
      } else {
        log << "study: " << c.name << " [" << p.sweep << "] resolution " << p.settings.resolution << ", "
            << transfer_label(p.settings) << ", " << p.settings.pressure_solver << " tol " << p.settings.tolerance
            << ", cfl " << p.settings.cfl << ", threads " << p.settings.threads << ", " << p.settings.seeding
            << " ..." << std::flush;
        row.run = c.runner(p.settings);
        done[key] = row.run;
        log << " " << fmt(row.run.wall_seconds) << " s, error " << fmt(row.run.error) << "\n";
      }
      for (const auto& kv : row.run.measures)
        if (std::find(measures.begin(), measures.end(), kv.first) == measures.end()) measures.push_back(kv.first);
      if (!cleared) {
        remove_earlier_outputs(out);
        cleared = true;
      }
      write_series(out / "series", row);
      rows.push_back(std::move(row));
    }
    // Written after each case, so an interrupted study keeps what it measured.
    write_csv(out / "study.csv", rows, measures);
    write_markdown(out / "study.md", cases, rows, options.quick);
    write_cases_csv(out / "cases.csv", cases, rows);
  }
  if (options.python.empty()) return;
  const std::string script = options.source_dir + "/apps/study_plots.py";
  if (!std::filesystem::exists(script)) {
    log << "study: no plotting script at " << script << " (run from the repository root or pass "
           "--source DIR); study.csv and study.md are written\n";
    return;
  }
  const std::string command = "'" + options.python + "' '" + script + "' '" + out.string() + "'";
  log << "study: plots: " << command << "\n";
  if (std::system(command.c_str()) != 0)
    log << "study: the plots failed (needs python3 with numpy and matplotlib: apt-get install "
           "python3-matplotlib); study.csv and study.md are written\n";
}

std::vector<bool> pareto_front(const std::vector<StudyPoint>& runs) {
  std::vector<bool> front(runs.size(), true);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    // A run whose error or time is not a number is beaten by none and beats none: off it.
    front[i] = !runs[i].other_model && std::isfinite(runs[i].error) &&
               std::isfinite(runs[i].wall_seconds);
    for (std::size_t j = 0; j < runs.size() && front[i]; ++j) {
      const StudyPoint &a = runs[i], &b = runs[j];
      if (j != i && !b.other_model && b.wall_seconds <= a.wall_seconds && b.error <= a.error &&
          (b.wall_seconds < a.wall_seconds || b.error < a.error))
        front[i] = false;
    }
  }
  return front;
}

}  // namespace tide
