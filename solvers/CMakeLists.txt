add_library(tide_solvers
  linear_solver_registry.cpp
  eigen_cg_solver.cpp
  mic0_pcg_solver.cpp
  liquid_level_set.cpp
  body_force.cpp
  viscosity.cpp
  solid_boundary.cpp
  pressure_projection.cpp
  extrapolation.cpp
  substep.cpp
  flip_step.cpp
  density_correction.cpp
)
target_link_libraries(tide_solvers PUBLIC tide_transfer)
