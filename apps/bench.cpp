#include "apps/bench.h"

#include <sys/resource.h>

#include <cstdio>
#include <ostream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "apps/output_files.h"
#include "apps/simulation.h"
#include "core/parallel.h"
#include "core/timer.h"

namespace tide {
namespace {

// A linear solver's reports summed over a run (residual: the largest).
struct SolverTotals {
  long iterations = 0;
  double residual = 0.0;
  double setup_ms = 0.0;
  double solve_ms = 0.0;
  void add(long its, double res, double setup, double solve) {
    iterations += its;
    residual = std::max(residual, res);
    setup_ms += setup;
    solve_ms += solve;
  }
};

struct BenchRun {
  int threads = 0;
  int frames = 0;
  long substeps = 0;
  std::size_t particles = 0;
  double wall_ms = 0.0;
  std::array<double, static_cast<int>(Stage::kCount)> stage_ms{};
  SolverTotals pressure, viscosity;
};

BenchRun bench_once(const SceneConfig& config, int threads) {
  ThreadLimit limit(threads);
  Simulation sim(config);
  BenchRun run;
  run.threads = threads;
  run.particles = sim.state().particles.size();
  Stopwatch wall;
  for (int f = 0; f < config.time.frames; ++f) {
    const FrameReport r = sim.advance_frame();
    run.substeps += r.substeps;
    for (int k = 0; k < static_cast<int>(Stage::kCount); ++k) run.stage_ms[k] += r.stage_ms[k];
    run.pressure.add(r.pressure_iterations, r.pressure_residual, r.pressure_setup_ms,
                     r.pressure_solve_ms);
    run.viscosity.add(r.viscosity_iterations, r.viscosity_residual, r.viscosity_setup_ms,
                      r.viscosity_solve_ms);
  }
  run.wall_ms = wall.elapsed_ms();
  run.frames = config.time.frames;
  return run;
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace

void run_bench(const SceneConfig& config, const BenchOptions& options, std::ostream& out) {
  std::vector<BenchRun> runs;
  for (int t : options.threads) runs.push_back(bench_once(config, t));
  const BenchRun& base = runs.front();
  char line[256];
  std::snprintf(line, sizeof(line), "scene %s: %d frames, %zu particles, grid %d x %d\n",
                config.source.string().c_str(), base.frames, base.particles,
                config.grid.resolution[0], config.grid.resolution[1]);
  out << line;
  out << "ms per substep by stage (speed-up against " << base.threads << " thread"
      << (base.threads == 1 ? "" : "s") << ")\n";
  std::snprintf(line, sizeof(line), "%-22s", "stage");
  out << line;
  for (const BenchRun& r : runs) {
    std::snprintf(line, sizeof(line), " %12s %7s", ("threads=" + std::to_string(r.threads)).c_str(),
                  "speedup");
    out << line;
  }
  out << "\n";
  auto print_row = [&](const std::string& name, auto value) {
    std::snprintf(line, sizeof(line), "%-22s", name.c_str());
    out << line;
    for (const BenchRun& r : runs) {
      const double v = value(r), v0 = value(base);
      std::snprintf(line, sizeof(line), " %12.4f %6.2fx", v, v > 0.0 ? v0 / v : 0.0);
      out << line;
    }
    out << "\n";
  };
  for (int k = 0; k < static_cast<int>(Stage::kCount); ++k)
    print_row(std::string(kStageNames[k]),
              [k](const BenchRun& r) { return r.stage_ms[k] / std::max<long>(1, r.substeps); });
  print_row("total", [](const BenchRun& r) { return r.wall_ms / std::max<long>(1, r.substeps); });
  // The linear solvers' own reports (SolveReport), per substep.
  const bool viscous = config.step.viscosity > 0.0;
  for (const auto& [system, member, solver] :
       {std::tuple{"pressure", &BenchRun::pressure, &config.step.pressure_solver},
        std::tuple{"viscosity", &BenchRun::viscosity, &config.step.viscosity_solver}}) {
    if (std::string_view(system) == "viscosity" && !viscous) continue;
    out << system << " solver " << solver->name << " (per substep):\n";
    const auto per_substep = [&](double v, const BenchRun& r) { return v / std::max<long>(1, r.substeps); };
    print_row("  iterations", [&](const BenchRun& r) { return per_substep((r.*member).iterations, r); });
    print_row("  setup_ms", [&](const BenchRun& r) { return per_substep((r.*member).setup_ms, r); });
    print_row("  solve_ms", [&](const BenchRun& r) { return per_substep((r.*member).solve_ms, r); });
    for (const BenchRun& r : runs) {
      std::snprintf(line, sizeof(line), "  threads=%d: largest relative residual %.3g\n", r.threads,
                    (r.*member).residual);
      out << line;
    }
  }
  for (const BenchRun& r : runs) {
    std::snprintf(line, sizeof(line),
                  "threads=%d: %.3f s wall, %ld substeps, %.2f ms per frame, %.3g particle-substeps/s\n",
                  r.threads, r.wall_ms / 1000.0, r.substeps, r.wall_ms / std::max(1, r.frames),
                  r.particles * static_cast<double>(r.substeps) / (r.wall_ms / 1000.0));
    out << line;
  }
  std::snprintf(line, sizeof(line), "peak resident memory: %.1f MiB\n", peak_rss_mib());
  out << line;

  if (options.json) {
    std::string j = "{\n  \"scene\": \"" + config.source.string() + "\",\n  \"frames\": " +
                    std::to_string(base.frames) + ",\n  \"particles\": " +
                    std::to_string(base.particles) + ",\n  \"peak_rss_mib\": " +
                    std::to_string(peak_rss_mib()) + ",\n  \"runs\": [\n";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const BenchRun& r = runs[i];
      j += "    {\"threads\": " + std::to_string(r.threads) + ", \"substeps\": " +
           std::to_string(r.substeps) + ", \"wall_ms\": " + std::to_string(r.wall_ms) +
           ", \"stage_ms\": {";
      for (int k = 0; k < static_cast<int>(Stage::kCount); ++k)
        j += std::string(k ? ", " : "") + "\"" + std::string(kStageNames[k]) +
             "\": " + std::to_string(r.stage_ms[k]);
      j += "}";
      for (const auto& [system, totals] :
           {std::pair{"pressure", &r.pressure}, std::pair{"viscosity", &r.viscosity}})
        j += std::string(", \"") + system + "_solver\": {\"iterations\": " +
             std::to_string(totals->iterations) + ", \"max_residual\": " +
             std::to_string(totals->residual) + ", \"setup_ms\": " +
             std::to_string(totals->setup_ms) + ", \"solve_ms\": " +
             std::to_string(totals->solve_ms) + "}";
      j += "}" + std::string(i + 1 < runs.size() ? "," : "") + "\n";
    }
    j += "  ]\n}\n";
    write_file_atomically(*options.json, j);
  }
}

}  // namespace tide
