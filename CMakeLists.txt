cmake_minimum_required(VERSION 3.25)
project(tide VERSION 0.1.0 LANGUAGES CXX)

# Release by default: every timing in the README is a Release build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TIDE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TIDE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TIDE_LTO "Link-time optimisation in Release (off: faster rebuilds while developing)" ON)
option(TIDE_FUZZ "Build the libFuzzer targets in tests/fuzz/ (clang only, in a build directory of their own)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# Link-time optimisation in Release: the grid's small accessors (cell_faces, face_cells, ...)
# live in .cpp files and are called from every stage; LTO inlines them across libraries.
include(CheckIPOSupported)
check_ipo_supported(RESULT TIDE_IPO_SUPPORTED OUTPUT TIDE_IPO_MESSAGE LANGUAGES CXX)
if(TIDE_LTO AND TIDE_IPO_SUPPORTED AND NOT TIDE_SANITIZE AND NOT TIDE_FUZZ)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
  # GCC 12 reports a false -Wstringop-overflow inside libstdc++'s char_traits when the whole
  # program is visible (GCC bug 105329); it names no Tide code.
  add_link_options($<$<CONFIG:Release>:-Wno-stringop-overflow>)
endif()
if(TIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_compile_definitions(TIDE_SANITIZED=1)  # tests that run a reduced size under sanitizers
  add_link_options(-fsanitize=address,undefined)
endif()
if(TIDE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TIDE_FUZZ=ON needs clang (libFuzzer): configure a separate build "
                        "directory with CXX=clang++ (see the README, \"Fuzzing\")")
  endif()
  # Every library gets coverage instrumentation and the sanitizers; only the fuzz targets link
  # libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: Debian packages only (see README "Dependencies").
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)  # libpng-dev: rendered frames and plots (apps/ only)

add_subdirectory(core)
add_subdirectory(grids)
add_subdirectory(transfer)
add_subdirectory(solvers)
add_subdirectory(apps)
if(TIDE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(TIDE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
