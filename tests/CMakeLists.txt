include(GoogleTest)

# One test executable per source folder; every TEST becomes a CTest test.
# Tests whose name contains "Slow" get the CTest label "slow" and are left out of the default
# suite (run them with `ctest -L slow`).
function(tide_test_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tide_app GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE TIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} TEST_FILTER "-*Slow*" DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "default")
  gtest_discover_tests(${name} TEST_FILTER "*Slow*" TEST_PREFIX "slow." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "slow")
endfunction()

tide_test_executable(tide_core_tests
  core/shapes_test.cpp
  core/point_hash_grid_test.cpp
  core/particle_seeding_test.cpp
  core/checksum_test.cpp
  core/collider_test.cpp
  core/fork_join_team_test.cpp
)
tide_test_executable(tide_grids_tests
  grids/grid_conformance_test.cpp
  grids/mac_grid_test.cpp
  grids/active_region_test.cpp
)
tide_test_executable(tide_transfer_tests
  transfer/transfer_test.cpp
  transfer/advect_particles_test.cpp
  transfer/apic_transfer_test.cpp
)
tide_test_executable(tide_solvers_tests
  solvers/linear_solver_contract_test.cpp
  solvers/cholmod_solver_test.cpp
  solvers/mgpcg_solver_test.cpp
  solvers/mic0_solver_test.cpp
  solvers/padded_rows_test.cpp
  solvers/pressure_projection_test.cpp
  solvers/surface_curvature_test.cpp
  solvers/viscosity_test.cpp
  solvers/solid_boundary_test.cpp
  solvers/wall_law_test.cpp
  solvers/extrapolation_test.cpp
  solvers/liquid_level_set_test.cpp
  solvers/finite_check_test.cpp
  solvers/fluid_sources_test.cpp
  solvers/advection_reflection_test.cpp
  solvers/body_force_test.cpp
  solvers/density_correction_test.cpp
)
tide_test_executable(tide_apps_tests
  apps/scene_config_test.cpp
  apps/output_files_test.cpp
  apps/output_dir_test.cpp
  apps/memory_estimate_test.cpp
  apps/thread_choice_test.cpp
  apps/checkpoint_test.cpp
  apps/run_recovery_test.cpp
  apps/cli_test.cpp
  apps/frame_render_test.cpp
  apps/fluid_edits_test.cpp
  apps/bad_scene_table_test.cpp
  apps/study_test.cpp
  apps/line_chart_test.cpp
  apps/name_suggestion_test.cpp
  apps/find_program_test.cpp
  apps/stats_plot_test.cpp
  apps/json_text_test.cpp
)
tide_test_executable(tide_scene_tests
  scenes/hydrostatic_test.cpp
  scenes/seed_scenes_test.cpp
  scenes/determinism_test.cpp
  scenes/stress_scenes_test.cpp
  scenes/rotating_container_test.cpp
  scenes/apic_scenes_test.cpp
  scenes/solids_and_sources_test.cpp
  scenes/active_region_test.cpp
)

tide_test_executable(tide_validation_tests
  validation/martin_moyce_test.cpp
  validation/taylor_green_test.cpp
  validation/spin_down_test.cpp
  validation/poisson_convergence_test.cpp
  validation/capillary_drop_test.cpp
  validation/resting_pool_volume_test.cpp
  validation/wave_maker_test.cpp
)

# The viewer test runs `tide view` under xvfb-run only when the viewer was built.
target_compile_definitions(tide_apps_tests PRIVATE TIDE_HAVE_VIEWER=${TIDE_HAVE_VIEWER})
