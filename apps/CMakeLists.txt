# apps/ is the only library that links yaml-cpp: config is parsed at the edge.
add_library(tide_app
  scene_config.cpp
  output_files.cpp
  simulation.cpp
  run_scene.cpp
  bench.cpp
  bench_solvers.cpp
  system_capture.cpp
)
target_link_libraries(tide_app PUBLIC tide_solvers PRIVATE yaml-cpp)

add_executable(tide tide/main.cpp)
target_link_libraries(tide PRIVATE tide_app)
set_target_properties(tide PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
