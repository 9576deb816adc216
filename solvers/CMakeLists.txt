# SuiteSparse CHOLMOD (Debian libsuitesparse-dev ships no CMake config for SuiteSparse 5): found
# by header and library, linked only here.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)

add_library(tide_solvers
  linear_solver_registry.cpp
  eigen_cg_solver.cpp
  mic0_pcg_solver.cpp
  cholmod_solver.cpp
  mgpcg_solver.cpp
  liquid_level_set.cpp
  body_force.cpp
  viscosity.cpp
  solid_boundary.cpp
  wall_law.cpp
  pressure_projection.cpp
  surface_curvature.cpp
  extrapolation.cpp
  active_fields.cpp
  substep.cpp
  flip_step.cpp
  advection_reflection.cpp
  finite_check.cpp
  density_correction.cpp
  fluid_sources.cpp
)
target_link_libraries(tide_solvers PUBLIC tide_transfer
                      PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})
target_include_directories(tide_solvers PRIVATE ${CHOLMOD_INCLUDE_DIR})
