#pragma once
// `tide bench-solvers`: every registered linear solver on the pressure systems of a dam break
// and of a full tank at several resolutions; setup ms, solve ms and iterations of each.

#include <iosfwd>
#include <string>
#include <vector>

#include "core/types.h"

namespace tide {

struct BenchSolversOptions {
  std::vector<Index> sizes{200, 512, 1024};  // cells per side
  std::vector<std::string> solvers;          // empty: every registered one
  double tolerance = 1e-6;
  int max_iterations = 20000;
  int threads = 0;  // 0 = all cores
  std::string source_dir = ".";  // where configs/dam_break.yaml is
};

// Prints one row per (system, size, solver). Each solve runs once (no repetitions).
void run_bench_solvers(const BenchSolversOptions& options, std::ostream& out);

}  // namespace tide
