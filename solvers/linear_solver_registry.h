#pragma once
// Linear solvers by name: the table behind `solver.*.linear_solver`, with the parameters each
// method declares (the keys `solver.*.METHOD.PARAMETER` of a scene file).

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "solvers/linear_solver.h"

namespace tide {

enum class SolverParameterType { kNumber, kInteger, kBool };

// One tunable of a registered solver. Values are held as doubles (booleans as 0 / 1); the
// config reader checks the type and the inclusive range [min, max].
struct SolverParameter {
  std::string_view name;
  SolverParameterType type;
  double default_value;
  double min;
  double max;
  std::string_view meaning;
};

// Throws InputError naming the valid names for an unknown config.name, or naming the valid
// parameters for an entry of config.parameters that the method does not declare.
std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverConfig& config);
std::vector<std::string_view> linear_solver_names();
// One line describing the solver (for help texts); empty for an unknown name.
std::string_view linear_solver_summary(std::string_view name);
// The parameters `name` declares (empty for an unknown name or a method without any).
std::span<const SolverParameter> linear_solver_parameters(std::string_view name);
// The value of `method`'s parameter `p` in config: config.parameters["method.name"] if set,
// else p's default.
double solver_parameter(const LinearSolverConfig& config, std::string_view method,
                        const SolverParameter& p);

}  // namespace tide
