# apps/ is the only library that links yaml-cpp (config is parsed at the edge) and libpng.
add_library(tide_app
  scene_config.cpp
  output_files.cpp
  simulation.cpp
  run_scene.cpp
  bench.cpp
  raster.cpp
  bitmap_font.cpp
  colour_map.cpp
  axis_ticks.cpp
  png_file.cpp
  frame_render.cpp
  particle_colouring.cpp
  video.cpp
  line_chart.cpp
  stats_plot.cpp
)
target_link_libraries(tide_app PUBLIC tide_solvers PRIVATE yaml-cpp PNG::PNG)

add_executable(tide tide/main.cpp)
target_link_libraries(tide PRIVATE tide_app)
set_target_properties(tide PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
