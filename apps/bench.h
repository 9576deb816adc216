#pragma once
// `tide bench`: the same scene at several thread counts, per-stage milliseconds and speed-ups.

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <vector>

#include "apps/scene_config.h"

namespace tide {

struct BenchOptions {
  std::vector<int> threads{1, 2};
  std::optional<std::filesystem::path> json;  // also write the table as JSON here
};

// Runs config (time.frames frames, no output files) once per thread count; prints the table.
void run_bench(const SceneConfig& config, const BenchOptions& options, std::ostream& out);

// Runs each config (the same scene at growing resolutions) at one thread count and prints the
// time per substep against the cell count with the fitted exponent (log-log least squares).
void run_scaling(const std::vector<SceneConfig>& configs, int threads, std::ostream& out);

}  // namespace tide
