#pragma once
// Plain parameter structs of a simulation step. Defaults live here, not in the config parser.

#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "core/types.h"
#include "solvers/fluid_sources.h"

namespace tide {

enum class TransferScheme {  // in the order of kTransferSchemeNames
  kPic,   // particle-in-cell (Harlow 1964): particles take the grid velocity
  kFlip,  // FLIP (Brackbill & Ruppel 1986), blended with PIC by flip_ratio
  kApic,  // affine PIC (Jiang, Schroeder, Selle, Teran & Stomakhin 2015); flip_ratio unused
  kCount  // not a scheme: the number of them
};

// The names `method.transfer` takes, in TransferScheme order.
inline constexpr std::array<std::string_view, static_cast<std::size_t>(TransferScheme::kCount)>
    kTransferSchemeNames{"pic", "flip", "apic"};
static_assert(!kTransferSchemeNames.back().empty(), "a TransferScheme without a name");

constexpr std::string_view transfer_scheme_name(TransferScheme t) {
  return kTransferSchemeNames[static_cast<std::size_t>(t)];
}
inline std::optional<TransferScheme> transfer_scheme_named(std::string_view name) {
  for (std::size_t k = 0; k < kTransferSchemeNames.size(); ++k)
    if (kTransferSchemeNames[k] == name) return static_cast<TransferScheme>(k);
  return std::nullopt;
}

// What each scheme asks of the step and of the scene keys; a new scheme gives its answers here
// (README, "Adding a transfer scheme"), and the config check, the step, the memory estimate,
// the viewer and the study read them.
// The grid-to-particle update blends PIC and FLIP by flip_ratio (the other schemes take 0).
constexpr bool uses_flip_ratio(TransferScheme t) { return t == TransferScheme::kFlip; }
// Each particle carries an affine velocity matrix C_p (Particles::affine, allocated only then).
constexpr bool carries_affine(TransferScheme t) { return t == TransferScheme::kApic; }

enum class NonConvergencePolicy {
  kWarn,  // a line on stderr and a flag in stats.csv
  kFail,  // stop the run with exit status 3
};

// How the liquid level set is rebuilt from the particles (solvers/liquid_level_set.h).
enum class SurfaceMethod {
  kAveraged,  // Zhu & Bridson 2005: distance to the kernel-averaged particle position, minus r
  kNearest,   // the seed's: distance to the nearest particle, minus r
};

struct LiquidSurfaceParams {
  SurfaceMethod method = SurfaceMethod::kAveraged;
  // r in cells; 0 = the method's own: 1.2 for averaged, the seed's 1.2 / sqrt(2) for nearest.
  double radius = 0.0;
  double radius_cells() const {
    if (radius > 0.0) return radius;
    return method == SurfaceMethod::kAveraged ? 1.2 : 1.2 / 1.4142135623730951;
  }
};

struct LinearSolverConfig {
  std::string name = "cg";  // a name from linear_solver_names()
  // Stop when ||b - A x||_2 <= tolerance * ||b||_2 (relative residual, 2-norm).
  double tolerance = 1e-6;
  int max_iterations = 1000;
  NonConvergencePolicy on_nonconvergence = NonConvergencePolicy::kWarn;
  // Start from the previous solution (pressure: last substep's cell pressure; viscosity: the
  // explicit velocity) instead of 0. Measured in the README ("Warm start").
  bool warm_start = true;
  // Per-method parameters, "method.parameter" -> value (e.g. "mic0.tuning"); an absent entry
  // keeps the default the registry declares (linear_solver_parameters()). Integers and
  // booleans (0 / 1) are stored as doubles; the config reader has checked type and range.
  std::map<std::string, double> parameters{};
};

struct StepParams {
  Vec2 gravity = Vec2(0.0, -9.81);  // [m/s^2]
  double density = 1000.0;          // [kg/m^3]
  double viscosity = 0.0;           // dynamic viscosity mu [Pa*s]; 0 skips the viscosity stage
  // Surface tension coefficient sigma [N/m]: the Laplace pressure jump sigma kappa at the free
  // surface (solvers/surface_curvature.h); 0 leaves the free surface at pressure 0.
  double surface_tension = 0.0;
  TransferScheme transfer = TransferScheme::kFlip;
  double flip_ratio = 1.0;  // FLIP share of the G2P update (kFlip only): 0 = PIC, 1 = pure FLIP
  // Advection-reflection (Zehnder et al. 2018, solvers/advection_reflection.h): each step is a
  // reflecting half step and an ordinary one (two projections); off = one projection per step.
  bool advection_reflection = false;
  // Friction coefficient lambda of the seed's Eq. (10) on walls and colliders; 0 = free slip.
  double friction = 0.0;
  // Smallest ghost-fluid fraction theta at the free surface (clamps 1/theta in the pressure
  // matrix; Gibou et al. 2002 / Batty's 0.01).
  double min_surface_fraction = 0.01;
  LiquidSurfaceParams surface;
  // Layers of faces the velocity is extrapolated into air; 0 = ceil(cfl) + 2
  // (extrapolation_layers_used).
  int extrapolation_layers = 0;
  // Fraction of the particle density error removed once per frame by the density correction
  // (solvers/density_correction.h); 0 turns it off.
  double density_correction = 1.0;
  // MIC(0)-PCG is the fastest measured on the seed's scenes (README, "Measured").
  LinearSolverConfig pressure_solver{.name = "mic0"};
  LinearSolverConfig viscosity_solver;
  // Continuous sources, drains and the particle budget (solvers/fluid_sources.h); empty: the
  // stage does nothing.
  SourceParams sources;
  // Every stage over the whole grid instead of the region near the liquid
  // (grids/active_region.h): the same bits, more work. Not a scene key: the reference the tests
  // hold the region to.
  bool whole_grid = false;
};

struct TimeParams {
  double fps = 60.0;      // output frames per simulated second [1/s]
  int frames = 480;       // frames after the initial one
  double cfl = 1.0;       // max distance a particle travels per substep, in cells
  int max_substeps = 1000;  // per frame; more is a simulation failure
};

// The layers a step extrapolates: `layers`, or for 0 the cells a particle can travel in a
// substep at this CFL number, rounded up, plus two.
inline int extrapolation_layers_used(int layers, double cfl) {
  return layers > 0 ? layers : static_cast<int>(std::ceil(cfl)) + 2;
}

}  // namespace tide
