// Bad scene files, one table row each (issue 6, "Bad input"): `tide run FILE` must exit with
// status 2, print exactly one line on stderr that starts with FILE:LINE:COLUMN: and the key path
// of the offending value, say what was expected, and write nothing. Rows cover unknown keys
// (with "did you mean"), wrong types, values out of range, shapes outside the domain, and
// settings that contradict each other or leave nothing to simulate.
//
// Each row's LINE:COLUMN is the place of the offending token in its text (1-based), counted by
// hand: the value for a bad value, the key for an unknown or duplicate key, the list entry for a
// region or collider as a whole.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apps/scene_config.h"
#include "apps/text_util.h"
#include "core/error.h"

extern char** environ;

namespace tide {
namespace {

namespace fs = std::filesystem;

struct BadScene {
  const char* name;  // also the file name: NAME.yaml
  std::string text;
  int line, column;  // where the message must point
  // "" for a YAML syntax error (no key yet); ending in "*": only its start is given (a long
  // generated path).
  std::string key_path;
  std::vector<std::string> expected;  // further parts of the message
};

std::ostream& operator<<(std::ostream& out, const BadScene& s) { return out << s.name; }

// A union nested `depth` levels deep around one circle, in flow style on one line.
std::string nested_union(int depth) {
  std::string open, close;
  for (int i = 0; i < depth; ++i) {
    open += "{union: [";
    close += "]}";
  }
  return "fluid_regions: [" + open + "{circle: {center: [0.5, 0.5], radius: 0.1}}" + close + "]\n";
}

// The key path of the union list `levels` levels inside fluid_regions[0].
std::string nested_union_path(int levels) {
  std::string path = "fluid_regions[0]";
  for (int i = 0; i < levels; ++i) path += ".union[0]";
  return path + ".union";
}

// YAML aliases doubling a shape 20 times: entry i of fluid_regions is a union of 2^i circles,
// about 2 million in a 1 kB file.
std::string alias_bomb() {
  std::string text = "fluid_regions:\n  - &a0 {circle: {center: [0.5, 0.5], radius: 0.1}}\n";
  for (int i = 1; i <= 20; ++i)
    text += "  - &a" + std::to_string(i) + " {union: [*a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + "]}\n";
  return text;
}

const std::vector<BadScene>& bad_scenes() {
  // One row per entry, its fields on as few lines as fit.
  // clang-format off
  static const std::vector<BadScene> rows{
      // Unknown keys, with a suggestion when one is close.
      {"unknown_top_level", "gravty: [0.0, -9.8]\n", 1, 1, "gravty",
       {"unknown key; did you mean 'gravity'?"}},
      {"unknown_nested", "fluid:\n  viscosty: 0.1\n", 2, 3, "fluid.viscosty",
       {"did you mean 'viscosity'?", "expected one of: density, viscosity"}},
      {"unknown_solver_key", "solver:\n  pressure:\n    linear_solvr: cg\n", 3, 5,
       "solver.pressure.linear_solvr", {"did you mean 'linear_solver'?"}},
      {"unknown_shape_key", "fluid_regions:\n  - box: {min: [0, 0], maks: [1, 1]}\n", 2, 24,
       "fluid_regions[0].box.maks", {"did you mean 'max'?"}},
      {"unknown_solver_parameter", "solver:\n  pressure:\n    mic0: {tunning: 0.9}\n", 3, 12,
       "solver.pressure.mic0.tunning", {"did you mean 'tuning'?"}},
      {"unknown_far_from_all", "frobnicate: 1\n", 1, 1, "frobnicate",
       {"unknown key; expected one of: domain,"}},
      {"non_scalar_key", "fluid:\n  ? [a, b]\n  : 1\n", 2, 5, "fluid",
       {"got a non-scalar key; expected key names"}},
      {"duplicate_key", "time:\n  fps: 30\n  fps: 60\n", 3, 3, "time.fps", {"duplicate key"}},
      // Wrong types.
      {"grid_name", "domain:\n  grid: hex\n", 2, 9, "domain.grid",
       {"got 'hex'; expected one of: mac"}},
      {"choice_near_miss", "solver:\n  pressure:\n    linear_solver: mic\n", 3, 20,
       "solver.pressure.linear_solver",
       {"got 'mic'; expected one of: cg, iccg, mic0", "(did you mean 'mic0'?)"}},
      {"density_word", "fluid:\n  density: heavy\n", 2, 12, "fluid.density",
       {"got 'heavy'; expected a number"}},
      {"density_quoted", "fluid:\n  density: \"1000\"\n", 2, 12, "fluid.density",
       {"expected a number"}},
      {"resolution_scalar", "domain:\n  resolution: 64\n", 2, 15, "domain.resolution",
       {"got '64'; expected a list of 2 integers"}},
      {"resolution_fraction", "domain:\n  resolution: [64, 64.5]\n", 2, 20,
       "domain.resolution[1]", {"got '64.5'; expected an integer"}},
      {"frames_word", "time:\n  frames: many\n", 2, 11, "time.frames", {"expected an integer"}},
      {"gravity_component", "gravity: [0.0, down]\n", 1, 16, "gravity[1]",
       {"got 'down'; expected a number"}},
      {"gravity_map", "gravity: {x: 0, y: -9.8}\n", 1, 10, "gravity",
       {"got a map; expected a list of 2 numbers"}},
      {"transfer_list", "method:\n  transfer: [pic]\n", 2, 13, "method.transfer",
       {"expected one of: pic, flip"}},
      {"bool_yes", "solver:\n  pressure:\n    warm_start: yes\n", 3, 17,
       "solver.pressure.warm_start", {"got 'yes'; expected true or false"}},
      {"regions_map", "fluid_regions:\n  box: {min: [0, 0], max: [1, 1]}\n", 2, 3,
       "fluid_regions", {"got a map; expected a list of shapes"}},
      {"section_scalar", "time: 60\n", 1, 7, "time",
       {"expected a map of: fps, frames, cfl, max_substeps"}},
      {"solver_name", "solver:\n  viscosity:\n    linear_solver: gauss_seidel\n", 3, 20,
       "solver.viscosity.linear_solver", {"got 'gauss_seidel'; expected one of: ", "mic0"}},
      {"invert_maybe",
       "colliders:\n  - {circle: {center: [0.5, 0.5], radius: 0.1}, invert: maybe}\n", 2, 57,
       "colliders[0].invert", {"expected true or false"}},
      // Values out of range.
      {"size_negative", "domain:\n  size: [2.0, -1.0]\n", 2, 15, "domain.size[1]",
       {"out of range", "expected a size > 0 [m]"}},
      {"size_zero", "domain:\n  size: [0, 2]\n", 2, 10, "domain.size[0]",
       {"expected a size > 0 [m]"}},
      {"resolution_zero", "domain:\n  resolution: [0, 64]\n", 2, 16, "domain.resolution[0]",
       {"got '0' (out of range); expected an integer >= 1"}},
      {"resolution_negative", "domain:\n  resolution: [64, -8]\n", 2, 20,
       "domain.resolution[1]", {"expected an integer >= 1"}},
      {"resolution_beyond_ids", "domain:\n  resolution: [100000, 100000]\n", 2, 15,
       "domain.resolution", {"more faces than 32-bit grid ids", "e.g. 32767 x 32767"}},
      {"cfl_zero", "time:\n  cfl: 0\n", 2, 8, "time.cfl", {"expected a number > 0"}},
      {"cfl_negative", "time:\n  cfl: -1.5\n", 2, 8, "time.cfl", {"expected a number > 0"}},
      {"fps_zero", "time:\n  fps: 0\n", 2, 8, "time.fps", {"expected a frame rate > 0"}},
      {"fps_infinite", "time:\n  fps: .inf\n", 2, 8, "time.fps", {"expected a finite number"}},
      // A run of no frames would write the initial state only: refused, not silently accepted.
      {"frames_zero", "time:\n  frames: 0\n", 2, 11, "time.frames",
       {"got '0' (out of range); expected an integer >= 1"}},
      {"viscosity_negative", "fluid:\n  viscosity: -0.01\n", 2, 14, "fluid.viscosity",
       {"expected a viscosity >= 0"}},
      {"viscosity_nan", "fluid:\n  viscosity: .nan\n", 2, 14, "fluid.viscosity",
       {"got '.nan'; expected a number"}},
      {"density_negative", "fluid:\n  density: -1000\n", 2, 12, "fluid.density",
       {"expected a density > 0"}},
      {"density_zero", "fluid:\n  density: 0\n", 2, 12, "fluid.density",
       {"expected a density > 0"}},
      {"tolerance_zero", "solver:\n  pressure: {tolerance: 0}\n", 2, 25,
       "solver.pressure.tolerance", {"expected a number in (0, 1)"}},
      {"max_iterations_zero", "solver:\n  viscosity: {max_iterations: 0}\n", 2, 31,
       "solver.viscosity.max_iterations", {"expected an integer >= 1"}},
      // 46340^2 per cell in a quarter of 64^2 cells: about 130 TB, beyond any machine.
      {"per_cell_beyond_memory",
       "fluid_regions:\n  - box: {min: [0, 0], max: [0.5, 0.5]}\nparticles:\n  per_cell: 2147395600\n",
       4, 13, "particles.per_cell",
       {"the scene needs about", "of memory at the start", "more than the", "this machine has",
        "expected fewer particles.per_cell or a coarser domain.resolution"}},
      {"per_cell_not_square", "particles:\n  per_cell: 3\n", 2, 13, "particles.per_cell",
       {"not a perfect square"}},
      {"threads_negative", "threads: -2\n", 1, 10, "threads", {"expected an integer >= 0"}},
      {"flip_ratio_above_one", "method:\n  flip_ratio: 1.5\n", 2, 15, "method.flip_ratio",
       {"expected a number in [0, 1]"}},
      {"friction_negative", "boundary:\n  friction: -1\n", 2, 13, "boundary.friction",
       {"expected a number >= 0 or .inf"}},
      {"every_zero", "output:\n  every: 0\n", 2, 10, "output.every", {"expected an integer >= 1"}},
      {"render_width_small", "output:\n  render_width: 10\n", 2, 17, "output.render_width",
       {"expected an integer in [240, 8192]"}},
      {"domain_overflows", "domain:\n  origin: [1.0e308, 0]\n  size: [1.0e308, 2]\n", 3, 9,
       "domain.size", {"has no finite positive cell size"}},
      // Shapes: bad in themselves, or outside the domain.
      {"radius_negative", "fluid_regions:\n  - circle: {center: [0.5, 0.5], radius: -0.2}\n", 2,
       42, "fluid_regions[0].circle.radius", {"expected a radius > 0"}},
      {"box_inverted", "colliders:\n  - box: {min: [1, 1], max: [0.5, 2]}\n", 2, 10,
       "colliders[0].box", {"expected min < max in both x and y"}},
      {"polygon_two_vertices", "fluid_regions:\n  - polygon: {vertices: [[0, 0], [1, 0]]}\n", 2,
       25, "fluid_regions[0].polygon.vertices", {"a list of at least 3 vertices"}},
      {"two_shape_keys",
       "fluid_regions:\n  - box: {min: [0, 0], max: [1, 1]}\n    circle: {center: [1, 1], "
       "radius: 0.1}\n",
       3, 5, "fluid_regions[0].circle", {"a second shape key 'circle' beside 'box'"}},
      // Colliders move (issue 9), but a velocity belongs to a whole entry, not a part.
      {"collider_part_velocity",
       "colliders:\n  - {union: [{circle: {center: [0.5, 0.5], radius: 0.1}, velocity: [1, 0]}]}\n",
       2, 58, "colliders[0].union[0].velocity", {"not to a part of a combination"}},
      {"region_outside_domain", "fluid_regions:\n  - {box: {min: [3, 3], max: [4, 4]}}\n", 2, 5,
       "fluid_regions[0]", {"lies outside the domain [0.0, 0.0] .. [1.0, 1.0]"}},
      {"collider_outside_domain", "colliders:\n  - {circle: {center: [5, 5], radius: 0.5}}\n", 2,
       5, "colliders[0]", {"lies outside the domain", "a collider that overlaps the domain"}},
      // A source or drain that can never act (it ran, emitting or removing nothing, exit 0).
      {"source_outside_domain",
       "sources:\n  - {box: {min: [3, 3], max: [4, 4]}, velocity: [0, -1], rate: 0.1}\n", 2, 5,
       "sources[0]", {"the source", "lies outside the domain", "a source that overlaps the domain"}},
      {"drain_outside_domain", "drains:\n  - {box: {min: [3, 3], max: [4, 4]}}\n", 2, 5,
       "drains[0]", {"the drain", "lies outside the domain", "a drain that overlaps the domain"}},
      {"source_inside_a_static_collider",
       "sources:\n  - {box: {min: [0.1, 0.1], max: [0.2, 0.2]}, velocity: [0, -1], rate: 0.1}\n"
       "colliders:\n  - {box: {min: [0, 0], max: [0.3, 0.3]}}\n",
       2, 5, "sources[0]", {"entirely inside colliders that do not move", "would never emit"}},
      // The 33rd union's list: 16 characters of "fluid_regions: [", 9 of "{union: [" per level.
      {"nested_too_deep", nested_union(40), 1, 16 + 9 * 32 + 9, nested_union_path(32),
       {"nested more than 32 levels deep"}},
      // Where the budget runs out: inside entry 15 (2^15 circles; entries 0..14 hold 2^16 - 1),
      // at the aliased circle, whose place is its anchor's.
      {"alias_bomb", alias_bomb(), 2, 5, "fluid_regions[15].union[*", {"more than 100000"}},
      // Contradictory settings, or nothing to simulate.
      {"pic_with_flip_ratio", "method:\n  transfer: pic\n  flip_ratio: 0.5\n", 3, 15,
       "method.flip_ratio", {"contradicts method.transfer: pic"}},
      {"collider_covers_fluid",
       "fluid_regions:\n  - {box: {min: [0, 0], max: [0.5, 0.5]}}\ncolliders:\n"
       "  - {box: {min: [-0.1, -0.1], max: [0.6, 0.6]}}\n",
       2, 5, "fluid_regions[0]", {"lies entirely inside colliders"}},
      {"inverted_collider_covers_fluid",
       "fluid_regions:\n  - {circle: {center: [0.8, 0.8], radius: 0.1}}\ncolliders:\n"
       "  - {circle: {center: [0.3, 0.3], radius: 0.25}, invert: true}\n",
       2, 5, "fluid_regions[0]", {"lies entirely inside colliders"}},
      {"region_between_seeding_points",
       "domain: {size: [1, 1], resolution: [10, 10]}\nparticles: {per_cell: 1, seeding: "
       "lattice}\nfluid_regions:\n  - {box: {min: [0.01, 0.01], max: [0.02, 0.02]}}\n",
       4, 5, "fluid_regions[0]", {"holds none of the seeding points", "spaced 0.1 m"}},
      // Not YAML, or not a map.
      {"malformed_yaml", "domain:\n  size: [2.0, 2.0\n  resolution: [10, 10]\n", 3, 13, "",
       {"malformed YAML"}},
      {"top_level_list", "- 1\n- 2\n", 1, 1, "(top level)", {"expected a map of: domain"}},
  };
  // clang-format on
  return rows;
}

fs::path tide_executable() {
  return fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "bin" / "tide";
}

struct Exit {
  int status = -1;
  std::string err;
};

// Runs the tide executable with `args`, stdout to /dev/null, stderr to `err_file`.
Exit run_tide(const std::vector<std::string>& args, const fs::path& err_file) {
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&io, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&io, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::string exe = tide_executable().string();
  std::vector<std::string> argv_text{exe};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  Exit e;
  if (posix_spawn(&pid, exe.c_str(), &io, nullptr, argv.data(), environ) == 0) {
    int raw = 0;
    if (waitpid(pid, &raw, 0) == pid)
      e.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  }
  posix_spawn_file_actions_destroy(&io);
  e.err = testing::read_all(err_file);
  return e;
}

class BadSceneTable : public ::testing::TestWithParam<BadScene> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tide_bad_scene_" + std::to_string(::getpid()) + "_" + GetParam().name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(BadSceneTable, ExitsWithStatus2AndOneLineNamingFileLineColumnAndKey) {
  const BadScene& row = GetParam();
  const fs::path file = dir_ / (std::string(row.name) + ".yaml");
  std::ofstream(file) << row.text;
  const fs::path out = dir_ / "out";
  const Exit e = run_tide({"run", file.string(), "--out", out.string(), "--quiet"}, dir_ / "err");

  EXPECT_EQ(e.status, 2) << e.err;
  ASSERT_EQ(testing::lines_of(e.err).size(), 1u) << e.err;
  const std::string where =
      file.string() + ":" + std::to_string(row.line) + ":" + std::to_string(row.column) + ": ";
  std::string prefix = "tide: error: " + where;
  if (!row.key_path.empty() && row.key_path.back() == '*')
    prefix += row.key_path.substr(0, row.key_path.size() - 1);
  else if (!row.key_path.empty())
    prefix += row.key_path + ": ";
  EXPECT_EQ(e.err.rfind(prefix, 0), 0u)
      << "expected the message to start with\n  " << prefix << "\ngot\n  " << e.err;
  for (const std::string& part : row.expected)
    EXPECT_NE(e.err.find(part), std::string::npos) << "'" << part << "' not in: " << e.err;
  EXPECT_FALSE(fs::exists(out)) << "a rejected scene must write nothing";

  // The library says the same (the message the executable prints after "tide: error: ").
  try {
    load_scene_config(file);
    ADD_FAILURE() << "load_scene_config accepted " << row.name;
  } catch (const InputError& error) {
    EXPECT_EQ("tide: error: " + std::string(error.what()) + "\n", e.err);
  }
}

INSTANTIATE_TEST_SUITE_P(Issue6, BadSceneTable, ::testing::ValuesIn(bad_scenes()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(BadSceneTableSize, HasAtLeast30Rows) { EXPECT_GE(bad_scenes().size(), 30u); }

}  // namespace
}  // namespace tide
