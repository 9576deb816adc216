// End-to-end tests of the `tide` executable against contract.md: help texts, exit statuses and
// one-line messages for bad input, the output directory of a short run, --set overrides, solver
// non-convergence (fail / warn), progress on stderr, `tide bench` and `tide study`.
//
// The executable is ${PROJECT_BINARY_DIR}/bin/tide; this test binary is in
// ${PROJECT_BINARY_DIR}/tests, so it is found from /proc/self/exe. Every test runs it in a fresh
// temporary working directory, with stdout and stderr captured to files beside that directory.
// Runs are small (40 x 40 cells, a few frames): the whole file takes a few seconds.

#include <gtest/gtest.h>

#include "grids/grid_factory.h"
#include "solvers/linear_solver_registry.h"
#include "solvers/step_params.h"

#include "apps/colour_map.h"
#include "apps/frame_render.h"
#include "apps/line_chart.h"
#include "apps/png_file.h"
#include "apps/text_util.h"
#include "apps/find_program.h"
#include "apps/video.h"
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <initializer_list>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::string kDamBreak = std::string(TIDE_SOURCE_DIR) + "/configs/dam_break.yaml";
const std::string kSmall = "domain.resolution=[40,40]";

const std::vector<std::string> kContractStatsColumns = {
    "frame",          "time",           "substeps",  "particles",
    "wall_ms",        "pressure_iterations", "pressure_residual", "divergence_max",
    "max_speed",      "kinetic_energy", "fluid_volume"};

fs::path tide_executable() {
  return fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "bin" / "tide";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

using tide::testing::files_in;
using tide::testing::lines_of;
using tide::testing::read_all;
using tide::testing::split;
using tide::testing::temp_files;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// The scalar (or flow) value at a dotted key path in block-style YAML such as the resolved
// scene.yaml: "solver.pressure.linear_solver" -> "cg". Empty if absent.
std::string yaml_value(const std::string& yaml, const std::string& dotted) {
  std::vector<std::pair<std::size_t, std::string>> stack;  // (indent, key)
  for (const std::string& raw : lines_of(yaml)) {
    const std::size_t indent = raw.find_first_not_of(' ');
    if (indent == std::string::npos || raw[indent] == '#' || raw[indent] == '-') continue;
    const std::size_t colon = raw.find(':', indent);
    if (colon == std::string::npos) continue;
    while (!stack.empty() && stack.back().first >= indent) stack.pop_back();
    stack.emplace_back(indent, trim(raw.substr(indent, colon - indent)));
    std::string path;
    for (const auto& entry : stack) {
      if (!path.empty()) path += '.';
      path += entry.second;
    }
    if (path == dotted) {
      std::string value = trim(raw.substr(colon + 1));
      const std::size_t comment = value.find(" #");
      if (comment != std::string::npos) value = trim(value.substr(0, comment));
      if (value.size() >= 2 && (value.front() == '"' || value.front() == '\''))
        value = value.substr(1, value.size() - 2);
      return value;
    }
  }
  return "";
}

// `s` with control characters spelled out (<TAB>, <LF>, <0xNN>), for failure messages.
std::string visible(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c == '\t') {
      out += "<TAB>";
    } else if (c == '\n') {
      out += "<LF>";
    } else if (c < 0x20) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "<0x%02X>", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string without_spaces(const std::string& s) {
  std::string out;
  for (char c : s)
    if (c != ' ') out += c;
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    return -1;
  }
};

Csv read_csv(const fs::path& file) {
  Csv csv;
  const std::vector<std::string> lines = lines_of(read_all(file));
  if (lines.empty()) return csv;
  csv.header = split(lines[0], ',');
  for (std::size_t i = 1; i < lines.size(); ++i) csv.rows.push_back(split(lines[i], ','));
  return csv;
}

struct Result {
  int status = -1;  // exit status; 128 + signal if it died of a signal; 124 on timeout
  std::string out;
  std::string err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("tide_cli_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(root_);
    work_ = root_ / "work";
    fs::create_directories(work_);
    ASSERT_TRUE(fs::exists(tide_executable())) << tide_executable();
  }
  // Runs one frame (the fewest a scene accepts) into work_/name and expects the output exactly
  // there.
  void expect_out_dir_taken_literally(const std::string& name) {
    const Result r =
        tide({"run", kDamBreak, "--frames", "1", "--out", name, "--set", kSmall, "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::exists(work_ / name / "stats.csv"))
        << "output went elsewhere; --out '" << visible(name) << "', work dir holds: "
        << [&] {
             std::string all;
             for (const std::string& f : files_in(work_)) all += " '" + visible(f) + "'";
             return all;
           }();
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs `tide ARGS...` in work_ with stdin from /dev/null, killed after `timeout_s` seconds
  // (status 124); `wrapper` (a command such as {"env", "PATH=/x"} or {"xvfb-run", "-a"}) runs
  // tide when given.
  Result tide(const std::vector<std::string>& args, const std::vector<std::string>& wrapper = {},
              int timeout_s = 120) const {
    const fs::path out = root_ / "stdout.txt", err = root_ / "stderr.txt";
    std::string cmd = "cd ";
    cmd += shell_quote(work_.string());
    cmd += " && exec timeout " + std::to_string(timeout_s) + " ";
    for (const std::string& w : wrapper) cmd += shell_quote(w) + ' ';
    cmd += shell_quote(tide_executable().string());
    for (const std::string& a : args) {
      cmd += ' ';
      cmd += shell_quote(a);
    }
    cmd += " </dev/null >";
    cmd += shell_quote(out.string());
    cmd += " 2>";
    cmd += shell_quote(err.string());
    const int raw = std::system(cmd.c_str());
    Result r;
    if (raw == -1)
      r.status = -1;
    else if (WIFEXITED(raw))
      r.status = WEXITSTATUS(raw);
    else if (WIFSIGNALED(raw))
      r.status = 128 + WTERMSIG(raw);
    r.out = read_all(out);
    r.err = read_all(err);
    return r;
  }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = work_ / name;
    std::ofstream(file) << text;
    return file;
  }

  // Exit status 2 and exactly one line on stderr, containing every part.
  static void expect_bad_input(const Result& r, std::initializer_list<std::string> parts) {
    EXPECT_EQ(r.status, 2) << "stderr: " << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_EQ(lines_of(r.err).size(), 1u) << "one message expected, stderr:\n" << r.err;
    for (const std::string& part : parts)
      EXPECT_TRUE(contains(r.err, part)) << "'" << part << "' not in stderr: " << r.err;
  }

  fs::path root_;
  fs::path work_;
};

// ---------------------------------------------------------------------------------------------
// Help and schema

TEST_F(CliTest, MainHelpListsCommands) {
  const Result r = tide({"--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "tide run")) << r.out;
  EXPECT_TRUE(contains(r.out, "tide bench")) << r.out;
}

TEST_F(CliTest, RunHelpListsEveryContractFlag) {
  const Result r = tide({"run", "--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* flag :
       {"--out", "--frames", "--threads", "--set", "--particle-format", "--quiet"})
    EXPECT_TRUE(contains(r.out, flag)) << flag << " missing from:\n" << r.out;
  for (const char* format : {"vtp", "csv", "none"}) EXPECT_TRUE(contains(r.out, format)) << format;
}

TEST_F(CliTest, BenchHelpListsItsFlags) {
  const Result r = tide({"bench", "--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* flag : {"--threads", "--frames", "--set", "--json"})
    EXPECT_TRUE(contains(r.out, flag)) << flag << " missing from:\n" << r.out;
}

TEST_F(CliTest, SolversPrintsOneLinePerRegisteredSolverWithItsParameters) {
  const Result r = tide({"solvers"});
  EXPECT_EQ(r.status, 0) << r.err;
  const auto names = tide::linear_solver_names();
  EXPECT_EQ(static_cast<std::size_t>(std::count(r.out.begin(), r.out.end(), '\n')), names.size())
      << r.out;
  for (std::string_view name : names) {
    EXPECT_TRUE(contains(r.out, std::string(name) + "\t")) << name << " missing from:\n" << r.out;
    for (const tide::SolverParameter& p : tide::linear_solver_parameters(name))
      EXPECT_TRUE(contains(r.out, std::string(p.name) + " = ")) << p.name;
  }
}

TEST_F(CliTest, BenchSolversTimesEverySolverOnASmallSize) {
  const Result r = tide({"bench-solvers", "--sizes", "24", "--threads", "1", "--source",
                         TIDE_SOURCE_DIR});
  EXPECT_EQ(r.status, 0) << r.err;
  for (std::string_view name : tide::linear_solver_names())
    for (const char* scene : {"dam_break ", "full_tank "})
      EXPECT_TRUE(contains(r.out, std::string(scene)) &&
                  contains(r.out, "  " + std::string(name) + " "))
          << name << " missing from:\n" << r.out;
  EXPECT_FALSE(contains(r.out, "NOT CONVERGED")) << r.out;
  EXPECT_EQ(tide({"bench-solvers", "--solvers", "nope"}).status, 2);
}

TEST_F(CliTest, RunSchemaListsEveryContractKey) {
  const Result r = tide({"run", "--schema"});
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* key :
       {"domain.size", "domain.resolution", "gravity", "fluid.density", "fluid.viscosity",
        "time.fps", "time.frames", "time.cfl", "method.transfer", "method.flip_ratio",
        "solver.pressure.linear_solver", "solver.pressure.tolerance",
        "solver.viscosity.linear_solver", "particles.per_cell", "particles.seed", "threads"})
    EXPECT_TRUE(contains(r.out, key)) << key << " missing from the schema";
}

TEST_F(CliTest, RunSchemaRefusesAWordItWouldIgnore) {
  for (const std::vector<std::string>& words :
       {std::vector<std::string>{"run", "--schema", "configs/dam_break.yaml"},
        std::vector<std::string>{"run", "configs/dam_break.yaml", "--schema"},
        std::vector<std::string>{"run", "--schema", "--frames", "3"}}) {
    const Result r = tide(words);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_TRUE(contains(r.err, "--schema: takes no other argument")) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input: exit 2, one message naming the file, line and key

TEST_F(CliTest, MissingSceneFile) {
  const fs::path missing = work_ / "no_such_scene.yaml";
  expect_bad_input(tide({"run", missing.string(), "--quiet"}), {missing.string()});
}

TEST_F(CliTest, MalformedYaml) {
  const fs::path file = write("malformed.yaml",
                              "domain:\n"
                              "  size: [2.0, 2.0]\n"
                              "  resolution: [20, 20]]\n"
                              "gravity: [0.0, -9.8]\n");
  expect_bad_input(tide({"run", file.string(), "--quiet"}), {file.string() + ":3:"});
}

TEST_F(CliTest, UnknownKey) {
  const fs::path file = write("unknown.yaml",
                              "domain:\n"
                              "  size: [2.0, 2.0]\n"
                              "  resolution: [20, 20]\n"
                              "  bogus: 3\n");
  expect_bad_input(tide({"run", file.string(), "--quiet"}),
                   {file.string() + ":4:", "domain.bogus"});
}

TEST_F(CliTest, WrongTypeForDensity) {
  const fs::path file = write("wrong_type.yaml",
                              "domain:\n"
                              "  size: [2.0, 2.0]\n"
                              "  resolution: [20, 20]\n"
                              "fluid:\n"
                              "  density: water\n");
  const fs::path out = work_ / "never";
  expect_bad_input(tide({"run", file.string(), "--out", out.string(), "--quiet"}),
                   {file.string() + ":5:", "fluid.density", "water"});
  EXPECT_FALSE(fs::exists(out)) << "bad input must not start writing output";
}

TEST_F(CliTest, NegativeResolution) {
  const fs::path file = write("negative.yaml",
                              "domain:\n"
                              "  size: [2.0, 2.0]\n"
                              "  resolution: [-20, 20]\n");
  expect_bad_input(tide({"run", file.string(), "--quiet"}),
                   {file.string() + ":3:", "domain.resolution"});
}

TEST_F(CliTest, UnknownFlag) {
  expect_bad_input(tide({"run", kDamBreak, "--no-such-flag"}), {"--no-such-flag"});
}

TEST_F(CliTest, MisspeltFlagGetsTheNearestOne) {
  expect_bad_input(tide({"run", kDamBreak, "--frmes", "3"}),
                   {"unknown option '--frmes'", "did you mean '--frames'?", "tide run --help"});
  expect_bad_input(tide({"study", "--quik"}), {"did you mean '--quick'?"});
}

// Every command answers --help (contract: "tide CMD --help"); without a command tide is told
// what it is missing, in one message on stderr.
TEST_F(CliTest, SolversAndGridsHaveHelpAndNoCommandIsOneError) {
  for (const std::string cmd : {"solvers", "grids"}) {
    const Result r = tide({cmd, "--help"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(contains(r.out, "usage: tide " + cmd + "\n")) << r.out;
  }
  const Result none = tide({});
  expect_bad_input(none, {"missing command; expected one of: run, bench", "tide --help"});
  EXPECT_TRUE(none.out.empty()) << none.out;
}

TEST_F(CliTest, SolversAndGridsRefuseAnArgument) {
  expect_bad_input(tide({"solvers", "--bogus"}), {"tide solvers: takes no argument ('--bogus')"});
  expect_bad_input(tide({"solvers", "extra"}), {"tide solvers: takes no argument ('extra')"});
  expect_bad_input(tide({"grids", "--bogus"}), {"tide grids: takes no argument ('--bogus')"});
}

TEST_F(CliTest, GridsSaysWhichTypesAreNotImplementedYet) {
  const Result r = tide({"grids"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  // One line per registered type, in the registry's order, marked from its `complete` flag (a
  // type added by grids/README.md's steps needs no change here).
  const std::vector<std::string_view> names = tide::grid_type_names();
  ASSERT_EQ(lines.size(), names.size()) << r.out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(lines[k].rfind(std::string(names[k]) + " ", 0), 0u) << r.out;
    EXPECT_NE(lines[k].find(tide::grid_type_summary(names[k])), std::string::npos) << r.out;
    EXPECT_EQ(lines[k].find("not implemented yet") != std::string::npos,
              !tide::grid_type_complete(names[k]))
        << r.out;
    // The mark comes before the summary, not as if it were the summary's last words.
    if (!tide::grid_type_complete(names[k])) {
      EXPECT_NE(lines[k].find("(not implemented yet) " +
                              std::string(tide::grid_type_summary(names[k]))),
                std::string::npos)
          << r.out;
    }
  }
  // Today's two: the MAC grid simulates, the quadtree is a slot.
  EXPECT_TRUE(tide::grid_type_complete("mac"));
  EXPECT_FALSE(tide::grid_type_complete("quadtree"));
}

TEST_F(CliTest, SceneWithoutLiquidRunsButWarns) {
  const fs::path out = work_ / "empty";
  const Result r = tide({"run", kDamBreak, "--set", "fluid_regions=[]", "--set", kSmall,
                         "--frames", "2", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "warning: the scene seeds no particles and has no sources")) << r.err;
}

TEST_F(CliTest, FramesNotAnIntegerOrZero) {
  expect_bad_input(tide({"run", kDamBreak, "--frames", "abc"}), {"--frames", "abc"});
  expect_bad_input(tide({"run", kDamBreak, "--frames", "0"}),
                   {"--frames 0: time.frames: expected an integer >= 1"});
  expect_bad_input(tide({"run", kDamBreak, "--threads", "-1"}),
                   {"--threads -1: threads: expected an integer >= 0"});
  expect_bad_input(tide({"bench", kDamBreak, "--threads", "1,0"}),
                   {"--threads 0: threads: expected an integer >= 1"});
}

TEST_F(CliTest, SetUnknownKey) {
  expect_bad_input(tide({"run", kDamBreak, "--set", "nokey=1", "--quiet"}), {"--set", "nokey"});
}

TEST_F(CliTest, SetQuadtreeIsNotImplementedYet) {
  const fs::path out = work_ / "quadtree_out";
  const Result r = tide({"run", kDamBreak, "--set", "domain.grid=quadtree", "--set", kSmall,
                         "--frames", "1", "--out", out.string(), "--quiet"});
  // The message points at where the type was chosen: here the override.
  expect_bad_input(r,
                   {"--set domain.grid=quadtree: domain.grid: quadtree:", "not implemented yet"});
  EXPECT_TRUE(temp_files(out).empty());
}

TEST_F(CliTest, QuadtreeInASceneFileNamesItsLineAndColumn) {
  const fs::path file = write("quadtree.yaml",
                              "domain:\n"
                              "  size: [1.0, 1.0]\n"
                              "  resolution: [16, 16]\n"
                              "  grid: quadtree\n"
                              "fluid_regions:\n"
                              "  - box: {min: [0.0, 0.0], max: [0.5, 0.5]}\n");
  const std::string where = file.string() + ":4:9: domain.grid: quadtree:";
  const fs::path out = work_ / "quadtree_file_out";
  expect_bad_input(tide({"run", file.string(), "--frames", "1", "--out", out.string(), "--quiet"}),
                   {where, "not implemented yet"});
  expect_bad_input(tide({"bench", file.string(), "--frames", "1", "--threads", "1"}),
                   {where, "not implemented yet"});
}

// ---------------------------------------------------------------------------------------------
// A short run and its output directory

TEST_F(CliTest, ShortRunWritesTheOutputDirectory) {
  const fs::path out = work_ / "run";
  const Result r =
      tide({"run", kDamBreak, "--frames", "3", "--out", out.string(), "--set", kSmall, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "") << "--quiet: stderr must be empty on success";

  // scene.yaml: fully resolved, with the overrides and flags applied.
  const std::string scene = read_all(out / "scene.yaml");
  ASSERT_FALSE(scene.empty());
  EXPECT_EQ(without_spaces(yaml_value(scene, "domain.resolution")), "[40,40]") << scene;
  EXPECT_EQ(yaml_value(scene, "time.frames"), "3") << scene;
  EXPECT_EQ(fs::path(yaml_value(scene, "output.dir")), out) << scene;
  for (const char* key : {"solver.pressure.linear_solver", "solver.pressure.tolerance",
                          "method.transfer", "fluid.viscosity", "particles.per_cell", "threads"})
    EXPECT_NE(yaml_value(scene, key), "") << key << " not resolved in:\n" << scene;

  // stats.csv: the contract's columns first, frames 0..3, frame 0 the initial state at t = 0.
  const Csv stats = read_csv(out / "stats.csv");
  ASSERT_GE(stats.header.size(), kContractStatsColumns.size());
  for (std::size_t k = 0; k < kContractStatsColumns.size(); ++k)
    EXPECT_EQ(stats.header[k], kContractStatsColumns[k]) << "column " << k;
  const std::string first_line = lines_of(read_all(out / "stats.csv")).at(0);
  EXPECT_EQ(first_line.rfind(
                "frame,time,substeps,particles,wall_ms,pressure_iterations,pressure_residual,"
                "divergence_max,max_speed,kinetic_energy,fluid_volume",
                0),
            0u)
      << first_line;
  ASSERT_EQ(stats.rows.size(), 4u);
  long particles = -1;
  for (std::size_t f = 0; f < stats.rows.size(); ++f) {
    SCOPED_TRACE("frame row " + std::to_string(f));
    const std::vector<std::string>& row = stats.rows[f];
    ASSERT_EQ(row.size(), stats.header.size());
    EXPECT_EQ(row[0], std::to_string(f));
    EXPECT_NEAR(std::stod(row[1]), f / 60.0, 1e-7);
    if (f == 0) {
      EXPECT_EQ(row[1], "0");
      particles = std::stol(row[3]);
      EXPECT_GT(particles, 0);
    } else {
      EXPECT_GE(std::stol(row[2]), 1) << "substeps";
      EXPECT_EQ(std::stol(row[3]), particles);
      EXPECT_GT(std::stod(row[9]), 0.0) << "kinetic energy once the column falls";
    }
    EXPECT_GT(std::stod(row[10]), 0.0) << "fluid volume";
  }

  // particles/00000.vtp .. 00003.vtp, whole files with every particle.
  EXPECT_EQ(files_in(out / "particles"),
            (std::vector<std::string>{"00000.vtp", "00001.vtp", "00002.vtp", "00003.vtp"}));
  for (const std::string& name : files_in(out / "particles")) {
    const std::string vtp = read_all(out / "particles" / name);
    EXPECT_TRUE(contains(vtp, "NumberOfPoints=\"" + std::to_string(particles) + "\"")) << name;
    EXPECT_TRUE(contains(vtp.substr(vtp.size() > 32 ? vtp.size() - 32 : 0), "</VTKFile>"))
        << name;
  }
  EXPECT_TRUE(temp_files(out).empty());

  // The resolved scene is itself a valid scene that resolves to the same config.
  const fs::path out2 = work_ / "rerun";
  const Result r2 =
      tide({"run", (out / "scene.yaml").string(), "--frames", "1", "--out", out2.string()});
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_EQ(read_csv(out2 / "stats.csv").rows.size(), 2u);
  EXPECT_EQ(files_in(out2 / "particles"), (std::vector<std::string>{"00000.vtp", "00001.vtp"}));
  const std::string scene2 = read_all(out2 / "scene.yaml");
  const std::vector<std::string> a = lines_of(scene), b = lines_of(scene2);
  ASSERT_EQ(a.size(), b.size()) << scene << "\n---\n" << scene2;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == b[i] || (a[i].rfind("#", 0) == 0 && b[i].rfind("#", 0) == 0)) continue;
    const std::string key = trim(a[i].substr(0, a[i].find(':')));
    EXPECT_TRUE(key == "frames" || key == "dir") << "line " << i + 1 << ": '" << a[i]
                                                 << "' became '" << b[i] << "'";
  }
  EXPECT_EQ(read_all(out2 / "particles" / "00000.vtp"), read_all(out / "particles" / "00000.vtp"))
      << "same scene, same seed: the same initial particles";
}

TEST_F(CliTest, ParticleFormatCsv) {
  const fs::path out = work_ / "csv out";  // a space in the path, too
  const Result r = tide({"run", kDamBreak, "--frames", "1", "--out", out.string(), "--set", kSmall,
                         "--particle-format", "csv", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(files_in(out / "particles"), (std::vector<std::string>{"00000.csv", "00001.csv"}));
  const Csv particles = read_csv(out / "particles" / "00000.csv");
  EXPECT_EQ(particles.header, (std::vector<std::string>{"x", "y", "u", "v"}));
  const Csv stats = read_csv(out / "stats.csv");
  ASSERT_FALSE(stats.rows.empty());
  EXPECT_EQ(particles.rows.size(), std::stoul(stats.rows[0][3]));
  for (const auto& row : particles.rows) ASSERT_EQ(row.size(), 4u);
  EXPECT_EQ(yaml_value(read_all(out / "scene.yaml"), "output.particle_format"), "csv");
  EXPECT_TRUE(temp_files(out).empty());
}

TEST_F(CliTest, ParticleFormatNone) {
  const fs::path out = work_ / "none";
  const Result r = tide({"run", kDamBreak, "--frames", "1", "--out", out.string(), "--set", kSmall,
                         "--particle-format", "none", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(files_in(out / "particles").empty());
  EXPECT_EQ(read_csv(out / "stats.csv").rows.size(), 2u);
  EXPECT_TRUE(fs::exists(out / "scene.yaml"));
  EXPECT_TRUE(temp_files(out).empty());
}

TEST_F(CliTest, SetOverridesAreAcceptedAndResolved) {
  const fs::path out = work_ / "overrides";
  const Result r = tide({"run", kDamBreak, "--frames", "2", "--out", out.string(), "--set", kSmall,
                         "--set", "method.transfer=pic", "--set", "fluid.viscosity=0.05", "--set",
                         "solver.pressure.linear_solver=cg", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string scene = read_all(out / "scene.yaml");
  EXPECT_EQ(yaml_value(scene, "method.transfer"), "pic") << scene;
  EXPECT_DOUBLE_EQ(std::stod(yaml_value(scene, "fluid.viscosity")), 0.05) << scene;
  EXPECT_EQ(yaml_value(scene, "solver.pressure.linear_solver"), "cg") << scene;
  EXPECT_EQ(read_csv(out / "stats.csv").rows.size(), 3u);
}

// ---------------------------------------------------------------------------------------------
// Pressure solve that does not converge

TEST_F(CliTest, NonConvergenceFailExitsThreeNamingFrameSubstepAndStage) {
  const fs::path out = work_ / "fail";
  const Result r = tide({"run", kDamBreak, "--frames", "2", "--out", out.string(), "--set", kSmall,
                         "--set", "solver.pressure.max_iterations=1", "--set",
                         "solver.pressure.on_nonconvergence=fail", "--quiet"});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("frame [0-9]+"))) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("substep [0-9]+"))) << r.err;
  EXPECT_TRUE(contains(r.err, "pressure")) << r.err;
  // What was written before the failure is complete: the resolved scene and frame 0.
  EXPECT_TRUE(fs::exists(out / "scene.yaml"));
  const Csv stats = read_csv(out / "stats.csv");
  ASSERT_FALSE(stats.rows.empty());
  EXPECT_EQ(stats.rows[0][0], "0");
  for (const auto& row : stats.rows) EXPECT_EQ(row.size(), stats.header.size());
  EXPECT_TRUE(fs::exists(out / "particles" / "00000.vtp"));
  EXPECT_TRUE(temp_files(out).empty());
}

// Too many substeps is a failure of the time step, named as the others are.
TEST_F(CliTest, TooManySubstepsExitsThreeNamingFrameSubstepAndStage) {
  // CFL 0.05: the step is shorter than a frame from the start (at rest, sqrt(0.05 h / g) =
  // 0.016 s at h = 2 m / 40, against 1 / 60 s), so the first frame needs a second substep.
  const Result r = tide({"run", kDamBreak, "--frames", "3", "--out", (work_ / "substeps").string(),
                         "--set", kSmall, "--set", "time.cfl=0.05", "--set", "time.max_substeps=1",
                         "--quiet"});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("frame 1, substep 2: stage time step")))
      << r.err;
  EXPECT_TRUE(contains(r.err, "time.max_substeps = 1")) << r.err;
}

TEST_F(CliTest, NonConvergenceWarnContinuesAndFlagsStats) {
  const fs::path out = work_ / "warn";
  const Result r = tide({"run", kDamBreak, "--frames", "2", "--out", out.string(), "--set", kSmall,
                         "--set", "solver.pressure.max_iterations=1", "--set",
                         "solver.pressure.on_nonconvergence=warn", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  bool warned = false;
  for (const std::string& line : lines_of(r.err))
    warned = warned || (contains(line, "warning") && contains(line, "pressure"));
  EXPECT_TRUE(warned) << "stderr: " << r.err;
  const Csv stats = read_csv(out / "stats.csv");
  const int converged = stats.column("pressure_converged");
  ASSERT_GE(converged, 0) << "no pressure_converged column";
  ASSERT_EQ(stats.rows.size(), 3u);
  bool flagged = false;
  for (std::size_t f = 1; f < stats.rows.size(); ++f) flagged = flagged || stats.rows[f][converged] == "0";
  EXPECT_TRUE(flagged);
}

// ---------------------------------------------------------------------------------------------
// Progress on stderr

TEST_F(CliTest, ProgressIsPlainLinesWhenStderrIsNotATerminal) {
  const Result r =
      tide({"run", kDamBreak, "--frames", "3", "--out", (work_ / "p").string(), "--set", kSmall});
  ASSERT_EQ(r.status, 0) << r.err;
  bool frame_line = false;
  for (const std::string& line : lines_of(r.err)) frame_line = frame_line || contains(line, "frame");
  EXPECT_TRUE(frame_line) << "stderr: " << r.err;
  EXPECT_FALSE(contains(r.err, "\r")) << "no carriage returns when not a terminal";
  EXPECT_FALSE(contains(r.err, "\033")) << "no escape sequences when not a terminal";
}

TEST_F(CliTest, QuietSilencesStderrOnSuccess) {
  const Result r = tide({"run", kDamBreak, "--frames", "3", "--out", (work_ / "q").string(),
                         "--set", kSmall, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

// The closing line counts the particles after the last frame: a scene with a source starts
// empty and ends with what stats.csv's last row has (it once repeated the starting 0).
TEST_F(CliTest, DoneLineCountsTheParticlesAfterTheLastFrame) {
  const fs::path out = work_ / "jet";
  const Result r = tide({"run", std::string(TIDE_SOURCE_DIR) + "/configs/jet_fill.yaml",
                         "--frames", "5", "--out", out.string(), "--set", "domain.resolution=[50,50]",
                         "--set", "output.particle_format=none"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv stats = read_csv(out / "stats.csv");
  const int column = stats.column("particles");
  ASSERT_GE(column, 0);
  ASSERT_EQ(stats.rows.size(), 6u);
  EXPECT_EQ(stats.rows.front()[column], "0");
  const std::string last = stats.rows.back()[column];
  EXPECT_NE(last, "0");
  EXPECT_TRUE(contains(r.err, "done: 5 frames, ")) << r.err;
  EXPECT_TRUE(contains(r.err, " substeps, " + last + " particles")) << "last row " << last << ": " << r.err;
}

// ---------------------------------------------------------------------------------------------
// --out is a path, taken literally

TEST_F(CliTest, OutDirWithBackslashIsTakenLiterally) {
  expect_out_dir_taken_literally("dir\\tname");  // a backslash, then 't': not a TAB
}

TEST_F(CliTest, OutDirWithDoubleQuoteIsTakenLiterally) {
  expect_out_dir_taken_literally("say\"cheese");
}

// ---------------------------------------------------------------------------------------------
// tide bench

TEST_F(CliTest, BenchPrintsEveryStageAndWritesJson) {
  const fs::path json = work_ / "bench.json";
  const Result r = tide({"bench", kDamBreak, "--threads", "1,2", "--frames", "2", "--set", kSmall,
                         "--json", json.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* stage : {"transfer_to_grid", "forces", "viscosity", "boundary", "pressure",
                            "extrapolation", "transfer_to_particles", "advection", "total"})
    EXPECT_TRUE(contains(r.out, stage)) << stage << " missing from:\n" << r.out;
  const std::string text = read_all(json);
  EXPECT_TRUE(contains(text, "\"runs\"")) << text;
  EXPECT_TRUE(std::regex_search(text, std::regex("\"threads\": *1\\b"))) << text;
  EXPECT_TRUE(std::regex_search(text, std::regex("\"threads\": *2\\b"))) << text;
  EXPECT_FALSE(fs::exists(work_ / "out")) << "bench writes no run output";
  EXPECT_TRUE(temp_files(work_).empty());
  // The dam break has no sources: that stage takes no time and shows no speed-up ("-").
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\nsources +0\\.0000 +- +0\\.0000 +-\n"))) << r.out;
}

// The JSON holds a scene path with a quote as a valid string and small numbers with their
// digits (std::to_string wrote a 1e-10 residual as 0.000000); a --json that cannot be written
// fails before the runs.
TEST_F(CliTest, BenchJsonEscapesThePathKeepsSmallNumbersAndChecksItsFileFirst) {
  const fs::path dir = work_ / "q\"d";
  fs::create_directories(dir);
  fs::copy_file(kDamBreak, dir / "scene.yaml");
  const fs::path json = work_ / "bench.json";
  const Result r = tide({"bench", (dir / "scene.yaml").string(), "--threads", "1", "--frames",
                         "1", "--set", kSmall, "--set", "solver.pressure.tolerance=1e-10",
                         "--json", json.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = read_all(json);
  EXPECT_TRUE(contains(text, "\"scene\": \"" + work_.string() + "/q\\\"d/scene.yaml\",")) << text;
  EXPECT_TRUE(std::regex_search(
      text, std::regex("\"pressure_solver\": \\{\"iterations\": [0-9]+, \"max_residual\": "
                       "[1-9][.0-9]*e-1[0-9],")))
      << text;
  const Result bad = tide({"bench", kDamBreak, "--threads", "1", "--frames", "1", "--set", kSmall,
                           "--json", "/proc/no_such/bench.json"});
  expect_bad_input(bad, {"--json /proc/no_such/bench.json: cannot write in /proc/no_such"});
  EXPECT_TRUE(bad.out.empty()) << "no run before the check:\n" << bad.out;
  for (const fs::path& directory : {work_, work_ / "new" / "dir" / ""}) {
    const Result r_dir = tide({"bench", kDamBreak, "--threads", "1", "--frames", "1", "--set",
                               kSmall, "--json", directory.string()});
    expect_bad_input(r_dir, {"--json " + directory.string() + ": a directory; expected a file"});
  }
  EXPECT_FALSE(fs::exists(work_ / "new")) << "a refused --json makes no directory";
  // A bare file name, as the README's example gives it, goes to the working directory (the
  // unwritten file's is_directory error was once taken for the directory's).
  const Result bare = tide({"bench", kDamBreak, "--threads", "1", "--frames", "1", "--set", kSmall,
                            "--json", "bench.json"});
  ASSERT_EQ(bare.status, 0) << bare.err;
  EXPECT_TRUE(contains(read_all(work_ / "bench.json"), "\"runs\"")) << bare.out;
}


// ---------------------------------------------------------------------------------------------
// Pictures: rendered frames, video, plots

constexpr tide::Rgba kAtRest{68, 1, 84, 255};  // viridis(0): the speed of still fluid

// The pixel of world point (x, y) in a frame of the 2 m x 2 m seed scenes.
tide::Rgba frame_pixel(const tide::Image& image, double x, double y) {
  const tide::FrameLayout l =
      tide::frame_layout(tide::Box2{tide::Vec2(0, 0), tide::Vec2(2, 2)}, image.width);
  return image.at(static_cast<int>(l.domain.x0 + x / 2.0 * l.domain.width()),
                  static_cast<int>(l.domain.y1 - y / 2.0 * l.domain.height()));
}

TEST_F(CliTest, RenderPngWritesEveryFrameAtTheConfiguredWidth) {
  const fs::path out = work_ / "render";
  const Result r = tide({"run", kDamBreak, "--frames", "2", "--out", out.string(), "--set", kSmall,
                         "--set", "output.render_width=300", "--particle-format", "none",
                         "--render", "png", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(files_in(out / "frames"),
            (std::vector<std::string>{"00000.png", "00001.png", "00002.png"}));
  const tide::Image first = tide::read_png(out / "frames" / "00000.png");
  EXPECT_EQ(first.width, 300);
  EXPECT_EQ(first.height,
            tide::frame_layout(tide::Box2{tide::Vec2(0, 0), tide::Vec2(2, 2)}, 300).height);
  // The dam's column (0.51 m square in the corner) at rest; empty domain above it.
  EXPECT_EQ(frame_pixel(first, 0.25, 0.25), kAtRest);
  EXPECT_EQ(frame_pixel(first, 1.5, 1.5), tide::kDomainColour);
  EXPECT_EQ(frame_pixel(first, 0.25, 0.8), tide::kDomainColour);
  // Two frames later the column has started to fall: its top corner moves.
  const tide::Image last = tide::read_png(out / "frames" / "00002.png");
  EXPECT_FALSE(last.pixels == first.pixels);
  EXPECT_EQ(yaml_value(read_all(out / "scene.yaml"), "output.render"), "png");
  EXPECT_EQ(yaml_value(read_all(out / "scene.yaml"), "output.render_width"), "300");
  EXPECT_TRUE(temp_files(out).empty());
}

TEST_F(CliTest, RenderBadValuesExitTwoNamingTheKey) {
  // A flag's bad value is named as typed, beside the key it sets; not as a --set the user never
  // wrote.
  const Result render = tide({"run", kDamBreak, "--frames", "1", "--render", "jpg"});
  expect_bad_input(render, {"--render jpg: output.render", "png"});
  EXPECT_FALSE(contains(render.err, "--set")) << render.err;
  const Result format = tide({"run", kDamBreak, "--frames", "1", "--particle-format", "ply"});
  expect_bad_input(format, {"--particle-format ply: output.particle_format", "vtp"});
  EXPECT_FALSE(contains(format.err, "--set")) << format.err;
  // --set keeps its own wording.
  expect_bad_input(tide({"run", kDamBreak, "--frames", "1", "--set", "output.render=jpg"}),
                   {"--set output.render=jpg: output.render", "png"});
  expect_bad_input(tide({"run", kDamBreak, "--frames", "1", "--set", "output.render_width=10"}),
                   {"output.render_width", "[240, 8192]"});
  expect_bad_input(tide({"run", kDamBreak, "--frames", "1", "--set", "output.render_field=heat"}),
                   {"output.render_field", "vorticity"});
  expect_bad_input(tide({"run", kDamBreak, "--frames", "1", "--video", "clip.avi"}),
                   {"--video", "clip.avi", ".mp4", ".gif"});
}

TEST_F(CliTest, VideoWithoutFfmpegStillSucceedsAndSaysHowToGetIt) {
  const fs::path out = work_ / "noffmpeg";
  const Result r = tide({"run", kDamBreak, "--frames", "1", "--out", out.string(), "--set", kSmall,
                         "--set", "output.render_width=240", "--particle-format", "none",
                         "--video", (work_ / "clip.mp4").string(), "--quiet"},
                        {"env", "PATH=/nonexistent"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "ffmpeg is not installed")) << r.err;
  EXPECT_TRUE(contains(r.err, "apt-get install ffmpeg")) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "clip.mp4"));
  // --video implies --render png: the frames are there to assemble by hand.
  EXPECT_EQ(files_in(out / "frames"), (std::vector<std::string>{"00000.png", "00001.png"}));
}

TEST_F(CliTest, VideoMp4AndGifWithFfmpeg) {
  if (!tide::find_program("ffmpeg")) GTEST_SKIP() << "ffmpeg not installed (apt-get install ffmpeg)";
  for (const std::string name : {"clip.mp4", "clip.gif"}) {
    const fs::path out = work_ / ("video_" + name);
    const Result r = tide({"run", kDamBreak, "--frames", "3", "--out", out.string(), "--set", kSmall,
                           "--set", "output.every=2", "--set", "output.render_width=241",
                           "--particle-format", "none", "--video", (work_ / name).string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "video: ")) << r.err;
    const std::string bytes = read_all(work_ / name);
    ASSERT_GT(bytes.size(), 100u) << name;
    if (name == "clip.mp4")
      EXPECT_EQ(bytes.substr(4, 4), "ftyp");  // an MP4 (ISO base media) file
    else
      EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
    // Frames 0 and 2 (every 2nd); no scratch links or temporary files left behind.
    EXPECT_EQ(files_in(out / "frames"), (std::vector<std::string>{"00000.png", "00002.png"}));
    EXPECT_TRUE(temp_files(work_).empty());
  }
}

TEST_F(CliTest, PlotDrawsTheStatsOfARun) {
  const fs::path out = work_ / "plotted";
  ASSERT_EQ(tide({"run", kDamBreak, "--frames", "6", "--out", out.string(), "--set", kSmall,
                  "--particle-format", "none", "--quiet"})
                .status,
            0);
  const Result r = tide({"plot", out.string(), "--width", "800"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "plot.png"));
  const tide::Image plot = tide::read_png(out / "plot.png");
  EXPECT_EQ(plot.width, 800);
  EXPECT_EQ(plot.height, 720);
  // Ink for axes, ticks and labels, and lines in the series colours (the first series blue in
  // every panel, the residual red).
  int ink = 0;
  for (const tide::Rgba& c : plot.pixels) ink += c == tide::kInkColour;
  EXPECT_GT(ink, 5000);
  // The panels are 3 rows x 2 columns: energy, volume drift; substeps, pressure iterations;
  // the residual (red), the wall time per stage. Each line runs from its first frame to the
  // last, so it reaches most pixel columns of its panel's axis: in each of the five panels
  // whose values do not depend on timing, count the columns that hold the line's colour.
  // (The wall-time panel is left out: its lines follow the machine's load.) A pixel counts when
  // it leans to the line's hue (blue: b well above r and above g; red: r well above b and above
  // g), so a line blended into two rows, or over a grid line, still counts; the page, the grid
  // and the ink are grey.
  auto tinted = [](tide::Rgba c, bool blue) {
    return blue ? c.b - c.r > 30 && c.b > c.g : c.r - c.b > 30 && c.r > c.g;
  };
  auto columns_with = [&](bool blue, int panel) {
    const int pw = plot.width / 2, ph = plot.height / 3;
    const int x0 = (panel % 2) * pw, y0 = (panel / 2) * ph;
    int count = 0;
    for (int x = x0; x < x0 + pw; ++x) {
      bool found = false;
      for (int y = y0; y < y0 + ph && !found; ++y)
        found = tinted(plot.pixels[static_cast<std::size_t>(y) * plot.width + x], blue);
      count += found;
    }
    return count;
  };
  // Of a panel's 400 columns the axis takes about 330, and a line spans frames 0 (energy,
  // volume) or 1 (the solver's counts) to 6 of its 0-6 range: measured 327, 327, 273, 273 blue
  // columns and 273 red. At least 200 in each: a line drawn across the panel.
  ASSERT_EQ(tide::series_colour(0), (tide::Rgba{31, 119, 180, 255}));
  ASSERT_EQ(tide::series_colour(3), (tide::Rgba{214, 39, 40, 255}));
  for (int panel = 0; panel < 4; ++panel) {
    EXPECT_GT(columns_with(true, panel), 200) << "panel " << panel;
  }
  EXPECT_GT(columns_with(false, 4), 200) << "the residual panel";
  // --out elsewhere.
  EXPECT_EQ(tide({"plot", out.string(), "--out", (work_ / "p.png").string()}).status, 0);
  EXPECT_EQ(tide::read_png(work_ / "p.png").width, 1200);
}

TEST_F(CliTest, PlotBadInputExitsTwo) {
  expect_bad_input(tide({"plot", "nowhere"}), {"nowhere/stats.csv"});
  expect_bad_input(tide({"plot"}), {"missing DIR"});
  expect_bad_input(tide({"plot", ".", "--width", "5"}), {"--width"});
  expect_bad_input(tide({"plot", ".", "--colour"}), {"--colour"});
  fs::create_directories(work_ / "bad");
  std::ofstream(work_ / "bad" / "stats.csv") << "frame,time\n0,0\n1,x\n";
  expect_bad_input(tide({"plot", "bad"}), {"bad/stats.csv:3", "time"});
  std::ofstream(work_ / "bad" / "stats.csv") << "frame,time\n0,0\n";
  expect_bad_input(tide({"plot", "bad"}), {"kinetic_energy"});
  const Result help = tide({"--help"});
  EXPECT_TRUE(contains(help.out, "tide plot DIR"));
  EXPECT_TRUE(contains(help.out, "tide view SCENE.yaml"));
}

// ---------------------------------------------------------------------------------------------
// The viewer

TEST_F(CliTest, ViewBadInputExitsTwo) {
  expect_bad_input(tide({"view", "nowhere.yaml"}), {"nowhere.yaml"});
  expect_bad_input(tide({"view"}), {"missing SCENE.yaml"});
  expect_bad_input(tide({"view", kDamBreak, "--frames", "2", "--screenshot", "shot.jpg"}),
                   {"--screenshot", ".png"});
  expect_bad_input(tide({"view", kDamBreak, "--screenshot", "shot.png"}), {"--frames"});
  expect_bad_input(tide({"view", kDamBreak, "--window", "big"}), {"--window"});
  expect_bad_input(tide({"view", kDamBreak, "--set", "fluid.density=-1"}), {"fluid.density"});
  const Result help = tide({"view", "--help"});
  EXPECT_EQ(help.status, 0);
  for (const std::string flag : {"--frames", "--screenshot", "--set", "--window", "xvfb-run"})
    EXPECT_TRUE(contains(help.out, flag)) << flag;
}

// Without a display the viewer cannot open a window: status 1 (not bad input: the same command
// works under a virtual X server), one line in the house form saying how to run it.
TEST_F(CliTest, ViewWithoutADisplayExitsOneAndNamesTheVirtualXServer) {
#if !TIDE_HAVE_VIEWER
  GTEST_SKIP() << "this build has no viewer (CMake did not find libglfw3-dev / libimgui-dev)";
#endif
  const Result r = tide({"view", kDamBreak}, {"env", "-u", "DISPLAY", "-u", "WAYLAND_DISPLAY"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "tide: error: view: cannot open a window")) << r.err;
  EXPECT_TRUE(contains(r.err, "xvfb-run -a " + tide_executable().string() + " view")) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

// Pixels inside the simulation box of the picture in `shot` (placed at `x0, y0`, `width` px
// wide) that have a colour of the viridis map: the particles, coloured by speed.
struct FluidPixels {
  std::vector<bool> mask;
  long count = 0;
  double mean_x = 0.0;  // [px from the box's left edge]
};

FluidPixels fluid_pixels(const tide::Image& shot, int x0, int y0, int width) {
  std::vector<tide::Rgba> map;
  for (int k = 0; k <= 255; ++k) map.push_back(tide::colour_at(tide::ColourMap::kViridis, k / 255.0));
  const tide::FrameLayout l =
      tide::frame_layout(tide::Box2{tide::Vec2(0, 0), tide::Vec2(2, 2)}, width);
  FluidPixels f;
  f.mask.assign(shot.pixels.size(), false);
  for (int y = y0 + static_cast<int>(l.domain.y0); y < y0 + l.domain.y1; ++y)
    for (int x = x0 + static_cast<int>(l.domain.x0); x < x0 + l.domain.x1; ++x) {
      const tide::Rgba c = shot.at(x, y);
      for (const tide::Rgba& m : map)
        if (std::abs(c.r - m.r) + std::abs(c.g - m.g) + std::abs(c.b - m.b) <= 6) {
          f.mask[static_cast<std::size_t>(y) * shot.width + x] = true;
          ++f.count;
          f.mean_x += x - x0 - l.domain.x0;
          break;
        }
    }
  if (f.count > 0) f.mean_x /= static_cast<double>(f.count);
  return f;
}

// The stack frames of LeakSanitizer's reports in `err` that are Tide's: in its binary, in a
// source file of its tree or in its namespace, one per line ("" when there are none).
std::string leak_frames_in_tide(const std::string& err) {
  std::string found;
  const std::size_t report = err.find("LeakSanitizer: detected memory leaks");
  if (report == std::string::npos) return found;
  std::istringstream lines(err.substr(report));
  for (std::string line; std::getline(lines, line);) {
    const std::size_t hash = line.find_first_not_of(' ');
    const bool frame = hash != std::string::npos && line[hash] == '#';
    if (frame && (contains(line, "/bin/tide") || contains(line, tide_executable().string()) ||
                  contains(line, TIDE_SOURCE_DIR) || contains(line, " in tide::")))
      found += line + "\n";
  }
  return found;
}

// The bytes LeakSanitizer's summary line in `err` counts (0 without a report).
long leaked_bytes(const std::string& err) {
  const std::size_t at = err.find("SUMMARY: AddressSanitizer: ");
  long bytes = 0;
  if (at != std::string::npos)
    std::sscanf(err.c_str() + at, "SUMMARY: AddressSanitizer: %ld byte(s) leaked", &bytes);
  return bytes;
}

TEST(LeakFramesInTide, PicksTheFramesInTidesBinaryOrSourceFromALeakReport) {
  const std::string driver = "==1==ERROR: LeakSanitizer: detected memory leaks\n\n"
                             "Direct leak of 128 byte(s) in 1 object(s) allocated from:\n"
                             "    #0 0x7f in __interceptor_realloc asan_malloc_linux.cpp:85\n"
                             "    #1 0x7e  (<unknown module>)\n";
  EXPECT_EQ(leak_frames_in_tide(driver), "");
  const std::string ours = driver + "    #2 0x55 in tide::run_viewer() " + TIDE_SOURCE_DIR +
                           "/apps/viewer.cpp:9\n    #3 0x56  (/x/build-asan/bin/tide+0x10)\n";
  EXPECT_EQ(leak_frames_in_tide(ours), "    #2 0x55 in tide::run_viewer() " + std::string(TIDE_SOURCE_DIR) +
                                          "/apps/viewer.cpp:9\n    #3 0x56  (/x/build-asan/bin/tide+0x10)\n");
  // Lines before the report (the viewer's own log) are not frames of it.
  EXPECT_EQ(leak_frames_in_tide(std::string("view: ") + TIDE_SOURCE_DIR + "\n" + driver), "");
  EXPECT_EQ(leak_frames_in_tide(driver + "    #2 0x57 in tide::Simulation::step()\n"),
            "    #2 0x57 in tide::Simulation::step()\n");
  EXPECT_EQ(leaked_bytes(driver + "\nSUMMARY: AddressSanitizer: 240 byte(s) leaked in 3 allocation(s).\n"), 240);
  EXPECT_EQ(leaked_bytes("no report\n"), 0);
}

TEST_F(CliTest, ViewerUnderXvfbShowsFluidThatMoves) {
#if !TIDE_HAVE_VIEWER
  GTEST_SKIP() << "this build has no viewer (CMake did not find libglfw3-dev / libimgui-dev)";
#endif
  if (!tide::find_program("xvfb-run"))
    GTEST_SKIP() << "xvfb-run not found: install Debian's xvfb package (apt-get install xvfb "
                    "xauth) to run the viewer under a virtual X server";
  std::vector<std::string> xvfb{"xvfb-run", "-a", "-s", "-screen 0 800x600x24"};
#if TIDE_SANITIZED
  // Mesa's software driver (swrast_dri.so on Debian 12) leaks 240 bytes of its own set-up and is
  // unloaded before LeakSanitizer reports, so its frames cannot be named in a suppression
  // (tests/sanitizers/README.md). Here the sanitizers exit with 23 instead of 1, and the test
  // reads the report: it fails on any ASan or UBSan error, on a leak frame in Tide's code or
  // binary, and on more than the driver's 240 bytes.
  const char* lsan = std::getenv("LSAN_OPTIONS");
  xvfb.insert(xvfb.begin(), {"env", std::string("LSAN_OPTIONS=") + (lsan ? lsan : "") + ":exitcode=23"});
  constexpr int kSanitizerExit = 23;
  constexpr long kDriverLeakBytes = 240;
#endif
  std::vector<FluidPixels> fluid;
  double box_px = 0.0;
  for (const int frames : {1, 30}) {
    const fs::path shot = work_ / ("shot" + std::to_string(frames) + ".png");
    const Result r = tide({"view", kDamBreak, "--set", "domain.resolution=[50,50]", "--threads",
                           "1", "--frames", std::to_string(frames), "--screenshot", shot.string(),
                           "--window", "800x600"},
                          xvfb);
#if TIDE_SANITIZED
    ASSERT_TRUE(r.status == 0 || r.status == kSanitizerExit) << r.status << "\n" << r.err;
    EXPECT_FALSE(contains(r.err, "ERROR: AddressSanitizer")) << r.err;
    EXPECT_FALSE(contains(r.err, "runtime error:")) << r.err;
    EXPECT_EQ(leak_frames_in_tide(r.err), "") << r.err;
    EXPECT_LE(leaked_bytes(r.err), kDriverLeakBytes) << r.err;
    if (r.status == kSanitizerExit) {
      EXPECT_GT(leaked_bytes(r.err), 0) << "exit 23 without a leak report:\n" << r.err;
    }
#else
    ASSERT_EQ(r.status, 0) << r.err;
#endif
    EXPECT_TRUE(contains(r.err, "view: " + std::to_string(frames) + " frames in")) << r.err;
    EXPECT_TRUE(contains(r.err, "frames/s")) << r.err;
    int x0 = 0, y0 = 0, width = 0, height = 0;
    const std::size_t at = r.err.find("view: picture at");
    ASSERT_NE(at, std::string::npos) << r.err;
    ASSERT_EQ(std::sscanf(r.err.c_str() + at, "view: picture at x=%d y=%d, %d x %d", &x0, &y0,
                          &width, &height),
              4);
    const tide::Image image = tide::read_png(shot);
    ASSERT_EQ(image.width, 800);
    ASSERT_EQ(image.height, 600);
    ASSERT_LE(x0 + width, 800);
    ASSERT_LE(y0 + height, 600);
    fluid.push_back(fluid_pixels(image, x0, y0, width));
    box_px = tide::frame_layout(tide::Box2{tide::Vec2(0, 0), tide::Vec2(2, 2)}, width).domain.width();
  }
  // Fluid appears: the 0.51 m square column covers 6.5% of the 2 m box (less the gaps between
  // the jittered discs at this coarse grid); the same volume stays in the box.
  const double box_area = box_px * box_px;
  EXPECT_GT(fluid[0].count, 0.04 * box_area);
  EXPECT_LT(fluid[0].count, 0.08 * box_area);
  EXPECT_GT(fluid[1].count, 0.03 * box_area);
  // ... and moves: after half a second the column has collapsed and surged right: the mean x
  // of the fluid goes from half the column's width (0.26 m) past 0.5 m.
  long changed = 0;
  for (std::size_t i = 0; i < fluid[0].mask.size(); ++i) changed += fluid[0].mask[i] != fluid[1].mask[i];
  EXPECT_GT(changed, 0.03 * box_area);
  EXPECT_NEAR(fluid[0].mean_x, 0.255 / 2.0 * box_px, 0.05 / 2.0 * box_px);
  EXPECT_GT(fluid[1].mean_x, 0.5 / 2.0 * box_px);
}

}  // namespace

namespace {

TEST_F(CliTest, BenchReportsPerFrameTimesAndParticleStorage) {
  const Result r = tide({"bench", kDamBreak, "--threads", "1", "--frames", "2", "--set", kSmall});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "ms per frame by stage")) << r.out;
  // Position and velocity (2 x 16 bytes) plus the bin arrays (2 x 4 bytes) per particle.
  EXPECT_TRUE(contains(r.out, "particle storage: 40 bytes per particle")) << r.out;
}

TEST_F(CliTest, BenchResolutionsFitsTheCostExponent) {
  const Result r = tide({"bench", kDamBreak, "--frames", "1", "--resolutions", "16,32"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "16 x 16")) << r.out;
  EXPECT_TRUE(contains(r.out, "32 x 32")) << r.out;
  // The exponent itself is a timing (not asserted here; the README reports measured ones).
  EXPECT_TRUE(std::regex_search(r.out, std::regex("fitted: ms per substep ~ cells\\^-?[0-9]+\\.[0-9]+")))
      << r.out;
  const Result bad = tide({"bench", kDamBreak, "--resolutions", "16,x"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(contains(bad.err, "--resolutions")) << bad.err;
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string all;
  for (std::size_t k = 0; k < parts.size(); ++k) all += (k ? sep : "") + parts[k];
  return all;
}

// A quick study of one case takes a few seconds in a Release build; under the sanitizers about
// 40 times that.
#if TIDE_SANITIZED
constexpr int kStudyTimeoutS = 1200;
#else
constexpr int kStudyTimeoutS = 120;
#endif

// The resting pool's two seedings are two problems (lattice at round-off, jittered six decades
// above): each has a front of its own, and a wrong --source fails before an earlier study's
// files in DIR are touched.
TEST_F(CliTest, StudyDrawsAFrontPerSeedingAndAWrongSourceLeavesAnEarlierStudy) {
  const int timeout_s = kStudyTimeoutS;
  const fs::path dir = work_ / "pool_study";
  fs::create_directories(dir);
  std::ofstream(dir / "study.csv") << "earlier\n";
  std::ofstream(dir / "pareto_resting_pool.png") << "earlier\n";
  fs::create_directories(work_ / "empty_source");
  const Result bad = tide({"study", "--quick", "--cases", "resting_pool", "--source",
                           (work_ / "empty_source").string(), "--out", "pool_study"},
                          {}, timeout_s);
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("no configs/validation/ there (run tide study from the repository root"),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(read_all(dir / "study.csv"), "earlier\n");
  EXPECT_TRUE(fs::exists(dir / "pareto_resting_pool.png"));
  EXPECT_FALSE(fs::exists(dir / "series")) << "nothing made in DIR";
  const Result elsewhere = tide({"study", "--quick", "--source", (work_ / "empty_source").string(),
                                 "--out", "new_study"}, {}, timeout_s);
  EXPECT_EQ(elsewhere.status, 2) << elsewhere.err;
  EXPECT_FALSE(fs::exists(work_ / "new_study")) << "no empty study directory left behind";

  // A --python that is not there fails at once, not with a matplotlib hint after the runs.
  for (const std::string& python :
       {(work_ / "no_python").string(), std::string("no-such-python3")}) {
    const Result missing = tide({"study", "--quick", "--cases", "resting_pool", "--source",
                                 TIDE_SOURCE_DIR, "--out", "pool_study", "--python", python},
                                {}, timeout_s);
    expect_bad_input(missing, {"--python " + python + ": no such executable"});
    EXPECT_EQ(read_all(dir / "study.csv"), "earlier\n");
  }
  const Result bench = tide({"bench-solvers", "--sizes", "24", "--source",
                             (work_ / "empty_source").string()});
  expect_bad_input(bench, {"no configs/dam_break.yaml there", "--source"});

  const Result r = tide({"study", "--quick", "--cases", "resting_pool", "--source",
                         TIDE_SOURCE_DIR, "--out", "pool_study", "--python", ""},
                        {}, timeout_s);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "pareto_resting_pool.png"));  // the earlier study's
  const Csv csv = read_csv(dir / "study.csv");
  const int seeding = csv.column("seeding"), pareto = csv.column("pareto");
  std::map<std::string, int> rows, on_front;
  for (const std::vector<std::string>& row : csv.rows) {
    ++rows[row[seeding]];
    on_front[row[seeding]] += row[pareto] == "1";
  }
  ASSERT_GE(rows["lattice"], 2);
  ASSERT_GE(rows["jittered"], 2);
  EXPECT_GE(on_front["lattice"], 1);
  EXPECT_GE(on_front["jittered"], 1);  // with one front over both, none was
  const std::string md = read_all(dir / "study.md");
  EXPECT_TRUE(contains(md, "No convergence order is fitted")) << md;
  EXPECT_FALSE(contains(md, "Fitted order")) << md;
}

// `tide study` end to end on its quickest case (taylor_green_inviscid --quick: 11 runs, a few
// seconds): the files the issue names, every setting and measure as a column, and the blend
// ratio only on flip rows (pic and apic read 0, as the scene keys require).
TEST_F(CliTest, StudyWritesItsCsvTablesAndPlots) {
  const int timeout_s = kStudyTimeoutS;  // 15 runs, 4 s in a Release build
  // An earlier study's plot and series in the directory go; a file of another name stays.
  const fs::path dir = work_ / "study";
  fs::create_directories(dir / "series");
  for (const fs::path& stale : {dir / "pareto_spin_down.png", dir / "series" / "run_99.csv",
                                dir / "notes.txt"})
    std::ofstream(stale) << "earlier\n";
  const Result r = tide({"study", "--quick", "--cases", "taylor_green_inviscid", "--source",
                         TIDE_SOURCE_DIR, "--out", "study"},
                        {}, timeout_s);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "pareto_spin_down.png"));
  EXPECT_FALSE(fs::exists(dir / "series" / "run_99.csv"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  const Csv csv = read_csv(dir / "study.csv");
  for (const char* column : {"case", "sweep", "resolution", "transfer", "flip_ratio",
                             "pressure_solver", "tolerance", "cfl", "threads", "wall_s",
                             "substeps", "pressure_iterations", "error", "energy_loss"})
    EXPECT_GE(csv.column(column), 0) << column << " missing from " << join(csv.header, ",");
  ASSERT_GE(csv.rows.size(), 6u);
  const int transfer = csv.column("transfer"), ratio = csv.column("flip_ratio"),
            sweep = csv.column("sweep"), wall = csv.column("wall_s"), error = csv.column("error");
  std::vector<std::string> transfers, ratios;
  for (const std::vector<std::string>& row : csv.rows) {
    ASSERT_EQ(row.size(), csv.header.size()) << join(row, ",");
    EXPECT_EQ(row[csv.column("case")], "taylor_green_inviscid");
    const std::optional<tide::TransferScheme> scheme = tide::transfer_scheme_named(row[transfer]);
    ASSERT_TRUE(scheme.has_value()) << join(row, ",");
    if (tide::uses_flip_ratio(*scheme)) {
      ratios.push_back(row[ratio]);
    } else {
      EXPECT_EQ(row[ratio], "0") << join(row, ",");
    }
    EXPECT_GT(std::stod(row[wall]), 0.0) << join(row, ",");
    EXPECT_TRUE(std::isfinite(std::stod(row[error]))) << join(row, ",");
    if (row[sweep] == "transfer") transfers.push_back(row[transfer]);
  }
  for (std::string_view scheme : tide::kTransferSchemeNames)
    EXPECT_NE(std::find(transfers.begin(), transfers.end(), scheme), transfers.end()) << scheme;
  for (const char* blend : {"0.9", "0.95", "0.99", "1"})  // the transfer sweep's flip rows
    EXPECT_NE(std::find(ratios.begin(), ratios.end(), blend), ratios.end()) << blend;
  const std::string md = read_all(dir / "study.md");
  EXPECT_TRUE(contains(md, "| run | sweep |")) << md.substr(0, 400);
  // The Pareto front: marked in study.csv (which the plots read) and in study.md alike.
  const int pareto = csv.column("pareto");
  ASSERT_GE(pareto, 0);
  std::size_t on_front = 0, marked_in_md = 0;
  for (const std::vector<std::string>& row : csv.rows) on_front += row[pareto] == "1";
  for (const std::string& line : lines_of(md)) marked_in_md += line.ends_with(" | yes |");
  EXPECT_GE(on_front, 1u);
  EXPECT_LT(on_front, csv.rows.size());  // the sweep's slow, inaccurate runs are dominated
  EXPECT_EQ(on_front, marked_in_md);
  // The front follows from the file's own values (as printed): a run is on it exactly when no
  // run of the same seeding and no other model is at least as fast and as accurate and better
  // in one.
  const int seeding = csv.column("seeding"), overrides = csv.column("overrides");
  for (const std::vector<std::string>& a : csv.rows) {
    bool beaten = false;
    for (const std::vector<std::string>& b : csv.rows) {
      const double at = std::stod(a[wall]), ae = std::stod(a[error]);
      const double bt = std::stod(b[wall]), be = std::stod(b[error]);
      beaten = beaten || (&a != &b && b[seeding] == a[seeding] && b[overrides].empty() &&
                          bt <= at && be <= ae && (bt < at || be < ae));
    }
    const bool finite = std::isfinite(std::stod(a[wall])) && std::isfinite(std::stod(a[error]));
    EXPECT_EQ(a[pareto] == "1", a[overrides].empty() && finite && !beaten) << join(a, ",");
  }
  // What the case's numbers mean, for the plots' axes.
  // (Quoted fields: the definitions hold commas.)
  const std::vector<std::string> cases = lines_of(read_all(dir / "cases.csv"));
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0], "case,resolution_unit,error,no_order");
  EXPECT_TRUE(cases[1].starts_with("taylor_green_inviscid,\"cells per side\",\"")) << cases[1];
  EXPECT_TRUE(contains(cases[1], "error = share of the kinetic energy lost")) << cases[1];
  EXPECT_TRUE(cases[1].ends_with(",\"\"")) << cases[1];  // orders are fitted
  // The plots need /usr/bin/python3 with matplotlib (`make deps` installs it).
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) {
    for (const char* png : {"study.png", "pareto_taylor_green_inviscid.png"}) {
      const std::string bytes = read_all(dir / png);
      EXPECT_EQ(bytes.substr(0, 4), "\x89PNG") << png;
    }
  }
}

}  // namespace
