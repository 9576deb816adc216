# libFuzzer targets (configure with TIDE_FUZZ=ON and clang, in a build directory of their own;
# the README's "Fuzzing" section has the commands). The libraries are compiled with coverage
# instrumentation and ASan/UBSan by the top-level CMakeLists.txt; only these executables link
# libFuzzer's main. One tide_fuzzer() line per target.
function(tide_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tide_app)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE TIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

# The scene loader (apps/scene_config.cpp): seeds are the bundled scenes, configs/.
tide_fuzzer(scene_fuzzer scene_fuzzer.cpp)
# The checkpoint reader: seeds are real checkpoints of the bundled scenes.
tide_fuzzer(checkpoint_fuzzer checkpoint_fuzzer.cpp)
