# apps/ is the only library that links yaml-cpp (config is parsed at the edge) and libpng.
add_library(tide_app
  scene_config.cpp
  memory_estimate.cpp
  name_suggestion.cpp
  output_files.cpp
  checkpoint.cpp
  interrupt.cpp
  output_dir.cpp
  simulation.cpp
  run_scene.cpp
  thread_choice.cpp
  bench.cpp
  json_text.cpp
  bench_solvers.cpp
  system_capture.cpp
  raster.cpp
  bitmap_font.cpp
  colour_map.cpp
  axis_ticks.cpp
  png_file.cpp
  frame_render.cpp
  particle_colouring.cpp
  video.cpp
  find_program.cpp
  line_chart.cpp
  stats_plot.cpp
  fluid_edits.cpp
  study.cpp
  validation/case_run.cpp
  validation/martin_moyce.cpp
  validation/resting_pool.cpp
  validation/taylor_green.cpp
  validation/spin_down.cpp
  validation/poisson_convergence.cpp
  validation/volume_drift.cpp
  validation/wave_maker.cpp
)
target_link_libraries(tide_app PUBLIC tide_solvers PRIVATE yaml-cpp PNG::PNG)

# The viewer (`tide view`): GLFW + OpenGL 3 + Dear ImGui, all Debian packages. Debian's
# libimgui-dev ships the core as a static library and the platform/renderer backends only as
# sources (under its documentation's examples); they are compiled here as they are, into
# tide_imgui_backends. Without any of these the rest builds and `tide view` says what is missing.
option(TIDE_VIEWER "Build the tide view window when its libraries are found" ON)
set(TIDE_VIEWER_MISSING "")
if(TIDE_VIEWER)
  find_package(glfw3 3.3 QUIET)
  find_package(OpenGL QUIET)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
  endif()
  find_path(TIDE_IMGUI_BACKENDS imgui_impl_glfw.cpp
            PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH)
  find_path(TIDE_IMGUI_BACKEND_HEADERS imgui_impl_glfw.h PATHS /usr/include/imgui/backends)
  if(NOT glfw3_FOUND)
    list(APPEND TIDE_VIEWER_MISSING "GLFW 3.3 (libglfw3-dev)")
  endif()
  if(NOT OPENGL_FOUND)
    list(APPEND TIDE_VIEWER_MISSING "OpenGL (libgl-dev)")
  endif()
  if(NOT IMGUI_FOUND OR NOT TIDE_IMGUI_BACKENDS OR NOT TIDE_IMGUI_BACKEND_HEADERS)
    list(APPEND TIDE_VIEWER_MISSING "Dear ImGui with its GLFW/OpenGL 3 backend sources (libimgui-dev)")
  endif()
endif()

if(TIDE_VIEWER AND TIDE_VIEWER_MISSING STREQUAL "")
  add_library(tide_imgui_backends STATIC
    ${TIDE_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
    ${TIDE_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
  target_include_directories(tide_imgui_backends PUBLIC ${TIDE_IMGUI_BACKEND_HEADERS})
  target_link_libraries(tide_imgui_backends PUBLIC PkgConfig::IMGUI glfw OpenGL::GL ${CMAKE_DL_LIBS})
  target_compile_options(tide_imgui_backends PRIVATE -w)  # third-party code, as shipped
  set_target_properties(tide_imgui_backends PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
  add_library(tide_viewer STATIC viewer.cpp)
  target_link_libraries(tide_viewer PUBLIC tide_app PRIVATE tide_imgui_backends)
  set(TIDE_HAVE_VIEWER 1 PARENT_SCOPE)
  message(STATUS "tide view: building the viewer (GLFW, OpenGL, Dear ImGui ${IMGUI_VERSION})")
else()
  if(TIDE_VIEWER)
    string(REPLACE ";" ", " TIDE_VIEWER_MISSING "${TIDE_VIEWER_MISSING}")
    set(TIDE_VIEWER_WHY "CMake did not find ${TIDE_VIEWER_MISSING}. Install them (Debian 12: apt-get install libglfw3-dev libimgui-dev libgl-dev) and rebuild")
  else()
    set(TIDE_VIEWER_WHY "it was configured with -DTIDE_VIEWER=OFF. Reconfigure with -DTIDE_VIEWER=ON and rebuild")
  endif()
  # (no semicolons in TIDE_VIEWER_WHY: CMake would split the definition at them)
  add_library(tide_viewer STATIC viewer_unavailable.cpp)
  target_link_libraries(tide_viewer PUBLIC tide_app)
  target_compile_definitions(tide_viewer PRIVATE TIDE_VIEWER_WHY="${TIDE_VIEWER_WHY}")
  set(TIDE_HAVE_VIEWER 0 PARENT_SCOPE)
  message(STATUS "tide view: not built: ${TIDE_VIEWER_WHY}")
endif()

add_executable(tide tide/main.cpp)
target_link_libraries(tide PRIVATE tide_app tide_viewer)
set_target_properties(tide PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
