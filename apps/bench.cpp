#include "apps/bench.h"

#include <sys/resource.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "apps/json_text.h"
#include "apps/output_files.h"
#include "apps/simulation.h"
#include "core/error.h"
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
  double bytes_per_particle = 0.0;  // particle arrays and their bins, as allocated
  std::array<double, static_cast<int>(Stage::kCount)> stage_ms{};
  SolverTotals pressure, viscosity;
};

template <class T>
double bytes_of(const std::vector<T>& v) {
  return static_cast<double>(v.capacity() * sizeof(T));
}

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
  const SimState& st = sim.state();
  if (run.particles > 0)
    run.bytes_per_particle = (bytes_of(st.particles.position) + bytes_of(st.particles.velocity) +
                              bytes_of(st.particles.affine) + bytes_of(st.bins.particle_cell) +
                              bytes_of(st.bins.order)) /
                             static_cast<double>(run.particles);
  return run;
}

// One untimed frame, so that thread-pool start-up and first touches of memory do not land on
// the first timed run only.
void warm_up(const SceneConfig& config, int threads) {
  SceneConfig warm = config;
  warm.time.frames = 1;
  bench_once(warm, threads);
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace

void run_bench(const SceneConfig& config, const BenchOptions& options, std::ostream& out) {
  // Where --json goes must be writable before the runs, not found unwritable after them.
  if (options.json) {
    const std::filesystem::path& file = *options.json;
    std::error_code ec;
    if (!file.has_filename() || std::filesystem::is_directory(file, ec))
      throw InputError("--json " + file.string() + ": a directory; expected a file name");
    // is_directory of a file not written yet sets ec ("No such file or directory"): that is
    // no error here, and left in ec it refused every bare file name (bench.json).
    ec.clear();
    const std::filesystem::path dir = file.parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    if (ec || (!dir.empty() && !std::filesystem::is_directory(dir, ec)) ||
        ::access(dir.empty() ? "." : dir.c_str(), W_OK) != 0)
      throw InputError("--json " + file.string() + ": cannot write in " +
                       (dir.empty() ? std::string(".") : dir.string()) +
                       (ec ? " (" + ec.message() + ")" : std::string()) +
                       "; expected a file in a writable directory");
  }
  std::vector<BenchRun> runs;
  warm_up(config, options.threads.front());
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
      // A stage that took no time, or under a microsecond (no sources, no viscosity: what is
      // measured is the timer itself), has no speed-up to show.
      constexpr double kTimerFloorMs = 1e-3;
      if (v >= kTimerFloorMs && v0 >= kTimerFloorMs)
        std::snprintf(line, sizeof(line), " %12.4f %6.2fx", v, v0 / v);
      else
        std::snprintf(line, sizeof(line), " %12.4f %7s", v, "-");
      out << line;
    }
    out << "\n";
  };
  for (int k = 0; k < static_cast<int>(Stage::kCount); ++k)
    print_row(std::string(kStageNames[k]),
              [k](const BenchRun& r) { return r.stage_ms[k] / std::max<long>(1, r.substeps); });
  print_row("total", [](const BenchRun& r) { return r.wall_ms / std::max<long>(1, r.substeps); });
  out << "ms per frame by stage\n";
  for (int k = 0; k < static_cast<int>(Stage::kCount); ++k)
    print_row(std::string(kStageNames[k]),
              [k](const BenchRun& r) { return r.stage_ms[k] / std::max(1, r.frames); });
  print_row("total", [](const BenchRun& r) { return r.wall_ms / std::max(1, r.frames); });
  // The linear solvers' own reports (SolveReport), per substep.
  const bool viscous = config.step.viscosity > 0.0;
  for (const auto& [system, system_member, solver] :
       {std::tuple{"pressure", &BenchRun::pressure, &config.step.pressure_solver},
        std::tuple{"viscosity", &BenchRun::viscosity, &config.step.viscosity_solver}}) {
    // A copy, not the structured binding: lambdas may capture bindings only from C++20 compilers
    // that implement P1091 (not clang 14, which builds the fuzzers).
    const auto member = system_member;
    if (std::string_view(system) == "viscosity" && !viscous) continue;
    out << system << " solver " << solver->name << " (per substep):\n";
    const auto per_substep = [&](double v, const BenchRun& r) { return v / std::max<long>(1, r.substeps); };
    const auto totals = member;  // clang 14 cannot capture a structured binding (fuzz build)
    print_row("  iterations", [&](const BenchRun& r) { return per_substep((r.*totals).iterations, r); });
    print_row("  setup_ms", [&](const BenchRun& r) { return per_substep((r.*totals).setup_ms, r); });
    print_row("  solve_ms", [&](const BenchRun& r) { return per_substep((r.*totals).solve_ms, r); });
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
  std::snprintf(line, sizeof(line),
                "peak resident memory: %.1f MiB; particle storage: %.0f bytes per particle\n",
                peak_rss_mib(), base.bytes_per_particle);
  out << line;

  if (options.json) {
    std::string j = "{\n  \"scene\": " + json_string(config.source.string()) +
                    ",\n  \"frames\": " + std::to_string(base.frames) +
                    ",\n  \"particles\": " + std::to_string(base.particles) +
                    ",\n  \"peak_rss_mib\": " + json_number(peak_rss_mib()) +
                    ",\n  \"bytes_per_particle\": " + json_number(base.bytes_per_particle) +
                    ",\n  \"runs\": [\n";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const BenchRun& r = runs[i];
      j += "    {\"threads\": " + std::to_string(r.threads) + ", \"substeps\": " +
           std::to_string(r.substeps) + ", \"wall_ms\": " + json_number(r.wall_ms) +
           ", \"stage_ms\": {";
      for (int k = 0; k < static_cast<int>(Stage::kCount); ++k)
        j += std::string(k ? ", " : "") + json_string(kStageNames[k]) + ": " +
             json_number(r.stage_ms[k]);
      j += "}";
      for (const auto& [system, totals] :
           {std::pair{"pressure", &r.pressure}, std::pair{"viscosity", &r.viscosity}})
        j += std::string(", \"") + system + "_solver\": {\"iterations\": " +
             std::to_string(totals->iterations) + ", \"max_residual\": " +
             json_number(totals->residual) + ", \"setup_ms\": " +
             json_number(totals->setup_ms) + ", \"solve_ms\": " +
             json_number(totals->solve_ms) + "}";
      j += i + 1 < runs.size() ? "},\n" : "}\n";
    }
    j += "  ]\n}\n";
    write_file_atomically(*options.json, j);
  }
}

void run_scaling(const std::vector<SceneConfig>& configs, int threads, std::ostream& out) {
  char line[256];
  out << "time per substep against grid size (" << threads << " thread"
      << (threads == 1 ? "" : "s") << ")\n";
  std::snprintf(line, sizeof(line), "%12s %10s %10s %9s %14s %16s\n", "resolution", "cells",
                "particles", "substeps", "ms/substep", "ns/particle-step");
  out << line;
  if (!configs.empty()) warm_up(configs.front(), threads);
  // Least-squares fit of log(ms per substep) = a + exponent * log(cells).
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (const SceneConfig& config : configs) {
    const BenchRun r = bench_once(config, threads);
    const double cells =
        static_cast<double>(config.grid.resolution[0]) * config.grid.resolution[1];
    const double ms = r.wall_ms / std::max<long>(1, r.substeps);
    std::snprintf(line, sizeof(line), "%5d x %-5d %10.0f %10zu %9ld %14.3f %16.1f\n",
                  config.grid.resolution[0], config.grid.resolution[1], cells, r.particles,
                  r.substeps, ms, r.particles > 0 ? 1e6 * ms / r.particles : 0.0);
    out << line;
    sx += std::log(cells);
    sy += std::log(ms);
    sxx += std::log(cells) * std::log(cells);
    sxy += std::log(cells) * std::log(ms);
  }
  const double n = static_cast<double>(configs.size());
  if (configs.size() >= 2 && n * sxx - sx * sx > 0.0) {
    std::snprintf(line, sizeof(line), "fitted: ms per substep ~ cells^%.3f\n",
                  (n * sxy - sx * sy) / (n * sxx - sx * sx));
    out << line;
  }
}

}  // namespace tide
