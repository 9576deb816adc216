#pragma once
// Linear solvers by name: the table behind `solver.*.linear_solver`.

#include <memory>
#include <string_view>
#include <vector>

#include "solvers/linear_solver.h"

namespace tide {

// Throws InputError naming the valid names for an unknown config.name.
std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverConfig& config);
std::vector<std::string_view> linear_solver_names();
// One line describing the solver (for help texts).
std::string_view linear_solver_summary(std::string_view name);

}  // namespace tide
