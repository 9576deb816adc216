#include "solvers/linear_solver_registry.h"

#include <array>
#include <functional>
#include <string>

#include "core/error.h"
#include "solvers/eigen_cg_solver.h"
#include "solvers/mic0_pcg_solver.h"

namespace tide {
namespace {

struct Entry {
  std::string_view name;
  std::string_view summary;
  std::function<std::unique_ptr<LinearSolver>(const LinearSolverConfig&)> make;
};

// The table of registered solvers. Adding a solver: one file in solvers/, one line here.
const std::array<Entry, 3>& registry() {
  static const std::array<Entry, 3> entries{{
      {"cg", "Eigen conjugate gradients, diagonal (Jacobi) preconditioner",
       [](const LinearSolverConfig& c) {
         return std::make_unique<EigenCgSolver>(c, EigenCgPreconditioner::kDiagonal);
       }},
      {"iccg", "Eigen conjugate gradients, incomplete Cholesky preconditioner",
       [](const LinearSolverConfig& c) {
         return std::make_unique<EigenCgSolver>(c, EigenCgPreconditioner::kIncompleteCholesky);
       }},
      {"mic0", "conjugate gradients with modified incomplete Cholesky MIC(0) (Bridson)",
       [](const LinearSolverConfig& c) { return std::make_unique<Mic0PcgSolver>(c); }},
  }};
  return entries;
}

}  // namespace

std::vector<std::string_view> linear_solver_names() {
  std::vector<std::string_view> names;
  for (const Entry& e : registry()) names.push_back(e.name);
  return names;
}

std::string_view linear_solver_summary(std::string_view name) {
  for (const Entry& e : registry())
    if (e.name == name) return e.summary;
  return {};
}

std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverConfig& config) {
  for (const Entry& e : registry())
    if (e.name == config.name) return e.make(config);
  std::string valid;
  for (const Entry& e : registry()) valid += (valid.empty() ? "" : ", ") + std::string(e.name);
  throw InputError("unknown linear solver '" + config.name + "'; expected one of: " + valid);
}

}  // namespace tide
