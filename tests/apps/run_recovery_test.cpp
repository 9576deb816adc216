// Failure handling of `tide run` end to end (issue 6), by running the executable:
// - Ctrl-C (SIGINT) and SIGTERM finish the frame, write it and a checkpoint, exit 130; --resume
//   then completes the run, and every particle file and stats row is the same, byte for byte
//   (timing columns aside), as in an uninterrupted run;
// - periodic checkpoints: a run that stopped after its last checkpoint is resumed from it, and
//   may be extended with --frames;
// - a damaged checkpoint is refused (exit 2) and changes nothing;
// - a second run into the same directory is refused unless --force, which leaves no stale file;
// - a non-finite value stops the run with exit 3 naming frame, substep, stage and place, with
//   the frames before it complete on disk.

#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "apps/simulation.h"
#include "apps/text_util.h"
#include "core/error.h"

extern char** environ;

namespace tide {
namespace {

namespace fs = std::filesystem;
using testing::files_in;
using testing::lines_of;
using testing::read_all;
using testing::split;
using testing::temp_files;

const std::string kDamBreak = std::string(TIDE_SOURCE_DIR) + "/configs/dam_break.yaml";

fs::path tide_executable() {
  return fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "bin" / "tide";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class RunRecovery : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    root_ = fs::temp_directory_path() / ("tide_run_recovery_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(root_);
    fs::create_directories(root_);
    ASSERT_TRUE(fs::exists(tide_executable())) << tide_executable();
  }
  void TearDown() override { fs::remove_all(root_); }

  // Starts `tide ARGS...` in root_ with stdin /dev/null and stderr to root_/stderr.txt.
  pid_t start(const std::vector<std::string>& args) const {
    std::vector<std::string> argv_strings{tide_executable().string()};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_strings) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, (root_ / "stdout.txt").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, (root_ / "stderr.txt").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addchdir_np(&actions, root_.c_str());
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    return rc == 0 ? pid : -1;
  }
  // Exit status, or 128 + signal.
  static int wait_for(pid_t pid) {
    int raw = 0;
    if (pid < 0 || waitpid(pid, &raw, 0) != pid) return -1;
    if (WIFEXITED(raw)) return WEXITSTATUS(raw);
    if (WIFSIGNALED(raw)) return 128 + WTERMSIG(raw);
    return -1;
  }
  int tide(const std::vector<std::string>& args) {
    const int status = wait_for(start(args));
    err_ = read_all(root_ / "stderr.txt");
    return status;
  }

  // A small dam break into root_/NAME.
  std::vector<std::string> run_args(const std::string& name, int frames,
                                    std::vector<std::string> extra = {}) const {
    std::vector<std::string> a{"run",   kDamBreak, "--frames", std::to_string(frames),
                               "--out", (root_ / name).string(), "--set",
                               "domain.resolution=[32,32]", "--particle-format", "csv",
                               "--quiet"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  // Same particle files byte for byte, and the same stats.csv but for the timing columns
  // (wall_ms, *_ms, ms_*) and `threads`, which `threads: 0` chooses from the frames' timings.
  static void expect_same_run(const fs::path& a, const fs::path& b) {
    const std::vector<std::string> files = files_in(a / "particles");
    ASSERT_FALSE(files.empty());
    EXPECT_EQ(files_in(b / "particles"), files);
    for (const std::string& f : files)
      EXPECT_TRUE(read_all(a / "particles" / f) == read_all(b / "particles" / f))
          << "particles/" << f << " differs";
    const std::vector<std::string> rows_a = lines_of(read_all(a / "stats.csv"));
    const std::vector<std::string> rows_b = lines_of(read_all(b / "stats.csv"));
    ASSERT_EQ(rows_a.size(), rows_b.size());
    ASSERT_FALSE(rows_a.empty());
    EXPECT_EQ(rows_a[0], rows_b[0]);
    const std::vector<std::string> header = split(rows_a[0], ',');
    for (std::size_t r = 1; r < rows_a.size(); ++r) {
      const std::vector<std::string> x = split(rows_a[r], ','), y = split(rows_b[r], ',');
      ASSERT_EQ(x.size(), header.size());
      ASSERT_EQ(y.size(), header.size());
      for (std::size_t k = 0; k < header.size(); ++k) {
        const std::string& column = header[k];
        const bool timing = column.rfind("ms_", 0) == 0 ||
                            (column.size() > 3 && column.compare(column.size() - 3, 3, "_ms") == 0);
        if (timing || column == "threads") continue;
        EXPECT_EQ(x[k], y[k]) << "stats.csv row " << r << " column " << column;
      }
    }
  }

  static int stats_rows(const fs::path& dir) {
    return static_cast<int>(lines_of(read_all(dir / "stats.csv")).size()) - 1;
  }

  fs::path root_;
  std::string err_;
};

// ---------------------------------------------------------------------------------------------
// Ctrl-C and SIGTERM

class Interrupt : public RunRecovery, public ::testing::WithParamInterface<int> {};

TEST_P(Interrupt, FinishesTheFrameWritesACheckpointExits130AndResumesBitForBit) {
  const int frames = 150;
  ASSERT_EQ(tide(run_args("reference", frames)), 0) << err_;

  const pid_t pid = start(run_args("interrupted", frames));
  ASSERT_GT(pid, 0);
  // Signal once a few frames are on disk, the run being well short of its end.
  const fs::path dir = root_ / "interrupted";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         !(fs::exists(dir / "stats.csv") && stats_rows(dir) >= 4))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(::kill(pid, GetParam()), 0);
  const int status = wait_for(pid);
  const std::string err = read_all(root_ / "stderr.txt");
  ASSERT_EQ(status, 130) << err;

  // stderr says which frame was the last and how to continue.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(err, m, std::regex("interrupted after frame ([0-9]+)"))) << err;
  const int last = std::stoi(m[1]);
  EXPECT_GE(last, 3);
  ASSERT_LT(last, frames) << "the run ended before the signal; make it longer";
  EXPECT_TRUE(contains(err, "tide run --resume " + dir.string())) << err;
  // On disk: frames 0..last complete, the checkpoint of the last, nothing half-written.
  EXPECT_EQ(stats_rows(dir), last + 1);
  char name[32];
  std::snprintf(name, sizeof(name), "%05d", last);
  EXPECT_EQ(files_in(dir / "particles").back(), std::string(name) + ".csv");
  EXPECT_EQ(files_in(dir / "checkpoints"), std::vector<std::string>{std::string(name) + ".ckpt"});
  EXPECT_TRUE(temp_files(dir).empty());

  ASSERT_EQ(tide({"run", "--resume", dir.string()}), 0) << err_;
  EXPECT_TRUE(contains(err_, "resuming from frame " + std::to_string(last))) << err_;
  expect_same_run(root_ / "reference", dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) {
                           return std::string(info.param == SIGINT ? "Sigint" : "Sigterm");
                         });

// GNU timeout signals its child and then its process group: one process, the same request,
// twice within microseconds. That is one request (exit 130 with the checkpoint); a signal from
// another process after the first stops tide at once, by the signal's default action, and so
// does another signal from the same process.
TEST_F(RunRecovery, OneProcessSignallingTwiceIsOneRequestAnotherProcessStopsAtOnce) {
  // Until `done` holds, or 60 s.
  auto await = [](auto done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline && !done())
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  };
  // Frames long enough (512^2, about 0.1 s each) that the second signal reaches tide while the
  // frame after the first is still being computed.
  auto started = [&](const std::string& name) {
    const pid_t pid = start(run_args(name, 5000, {"--set", "domain.resolution=[512,512]"}));
    const fs::path dir = root_ / name;
    await([&] { return fs::exists(dir / "stats.csv") && stats_rows(dir) >= 4; });
    return pid;
  };
  // A second signal only once tide has taken the first: two pending signals are handled highest
  // number first, which would make SIGTERM the first request.
  auto first_taken = [&] {
    await([&] { return contains(read_all(root_ / "stderr.txt"), "tide: interrupted: finishing"); });
  };
  const pid_t twice = started("twice");
  ASSERT_GT(twice, 0);
  ASSERT_EQ(::kill(twice, SIGTERM), 0);
  first_taken();  // two sent before it would merge into one pending signal
  ASSERT_EQ(::kill(twice, SIGTERM), 0);
  EXPECT_EQ(wait_for(twice), 130) << read_all(root_ / "stderr.txt");
  EXPECT_TRUE(contains(read_all(root_ / "stderr.txt"), "interrupted after frame"));
  EXPECT_EQ(files_in(root_ / "twice" / "checkpoints").size(), 1u);

  const pid_t other = started("other");
  ASSERT_GT(other, 0);
  ASSERT_EQ(::kill(other, SIGINT), 0);
  first_taken();
  const pid_t helper = ::fork();
  if (helper == 0) {
    ::kill(other, SIGTERM);
    ::_exit(0);
  }
  ASSERT_GT(helper, 0);
  ::waitpid(helper, nullptr, 0);
  EXPECT_EQ(wait_for(other), 128 + SIGTERM) << "stopped by the second signal itself";
  // Stopped mid-frame, yet what is on disk is whole: every stats.csv row has the header's columns.
  const std::vector<std::string> rows = lines_of(read_all(root_ / "other" / "stats.csv"));
  ASSERT_GE(rows.size(), 5u);
  for (const std::string& row : rows) EXPECT_EQ(split(row, ',').size(), split(rows[0], ',').size());

  const pid_t escalated = started("escalated");
  ASSERT_GT(escalated, 0);
  ASSERT_EQ(::kill(escalated, SIGINT), 0);
  first_taken();
  ASSERT_EQ(::kill(escalated, SIGTERM), 0);
  EXPECT_EQ(wait_for(escalated), 128 + SIGTERM) << "INT then TERM from one process: escalation";
}

// A signal during the last frame: that frame is finished and written as always, and the run,
// complete, ends as a complete run (exit 0, no checkpoint; its video, if asked for, is made).
TEST_F(RunRecovery, ASignalDuringTheLastFrameEndsTheRunAsComplete) {
  const fs::path dir = root_ / "last";
  // One frame of a million-particle scene at a quarter of its cells: about half a second.
  const pid_t pid = start({"run", std::string(TIDE_SOURCE_DIR) + "/configs/large_dam_break.yaml",
                           "--frames", "1", "--out", dir.string(), "--set",
                           "domain.resolution=[512,512]", "--particle-format", "none"});
  ASSERT_GT(pid, 0);
  // Frame 0 is written before frame 1 starts.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline &&
         !(fs::exists(dir / "stats.csv") && stats_rows(dir) >= 1))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  // Well into frame 1: a signal right after frame 0's file can still reach tide before the loop
  // starts frame 1 when tide is descheduled there (a CI run under load: "interrupted after
  // frame 0", exit 130).
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  const int status = wait_for(pid);
  const std::string err = read_all(root_ / "stderr.txt");
  ASSERT_EQ(status, 0) << err;
  EXPECT_TRUE(contains(err, "interrupted during the last frame; the run is complete")) << err;
  EXPECT_EQ(stats_rows(dir), 2);  // frames 0 and 1
  EXPECT_FALSE(fs::exists(dir / "checkpoints") && !files_in(dir / "checkpoints").empty());
  EXPECT_TRUE(temp_files(dir).empty());
}

// ---------------------------------------------------------------------------------------------
// Periodic checkpoints

TEST_F(RunRecovery, ResumeAfterAStopPastTheLastCheckpointRedoesTheFramesAfterIt) {
  ASSERT_EQ(tide(run_args("reference", 12, {"--set", "output.checkpoint_every=4"})), 0) << err_;
  EXPECT_EQ(files_in(root_ / "reference" / "checkpoints"),
            (std::vector<std::string>{"00008.ckpt", "00012.ckpt"}))
      << "the newest two are kept";
  // A run that stopped after frame 10 (as if killed): checkpoints 4 and 8, frames 9-10 after.
  ASSERT_EQ(tide(run_args("stopped", 10, {"--set", "output.checkpoint_every=4"})), 0) << err_;
  const fs::path dir = root_ / "stopped";
  ASSERT_EQ(tide({"run", "--resume", dir.string(), "--frames", "12"}), 0) << err_;
  EXPECT_TRUE(contains(err_, "resuming from frame 8 (" + (dir / "checkpoints" / "00008.ckpt").string()))
      << err_;
  expect_same_run(root_ / "reference", dir);

  // Now lose the newest checkpoint's validity: the resume goes back to frame 8 and says so.
  ASSERT_EQ(tide(run_args("stopped2", 10, {"--set", "output.checkpoint_every=4"})), 0) << err_;
  const fs::path dir2 = root_ / "stopped2";
  ASSERT_EQ(files_in(dir2 / "checkpoints"), (std::vector<std::string>{"00004.ckpt", "00008.ckpt"}));
  fs::resize_file(dir2 / "checkpoints" / "00008.ckpt", fs::file_size(dir2 / "checkpoints" / "00008.ckpt") - 1);
  ASSERT_EQ(tide({"run", "--resume", dir2.string(), "--frames", "12"}), 0) << err_;
  EXPECT_TRUE(contains(err_, "warning: skipping " + (dir2 / "checkpoints" / "00008.ckpt").string() +
                                 ": truncated"))
      << err_;
  EXPECT_TRUE(contains(err_, "resuming from the older " + (dir2 / "checkpoints" / "00004.ckpt").string()))
      << err_;
  expect_same_run(root_ / "reference", dir2);
  // The damaged file was replaced when frame 8 was computed again.
  EXPECT_EQ(files_in(dir2 / "checkpoints"), (std::vector<std::string>{"00008.ckpt", "00012.ckpt"}));
  ASSERT_EQ(tide({"run", "--resume", dir2.string(), "--frames", "16"}), 0) << err_;
  EXPECT_TRUE(contains(err_, "resuming from frame 12")) << err_;
  EXPECT_FALSE(contains(err_, "warning")) << err_;
}

TEST_F(RunRecovery, ADamagedCheckpointIsRefusedAndNothingChanges) {
  ASSERT_EQ(tide(run_args("run", 2, {"--set", "output.checkpoint_every=2"})), 0) << err_;
  const fs::path dir = root_ / "run";
  const fs::path ckpt = dir / "checkpoints" / "00002.ckpt";
  ASSERT_TRUE(fs::exists(ckpt));
  {
    std::fstream file(ckpt, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(fs::file_size(ckpt) / 2));
    file.put('\x55');
  }
  const std::string stats_before = read_all(dir / "stats.csv");
  const std::string scene_before = read_all(dir / "scene.yaml");
  std::ofstream(dir / "particles" / "00003.csv.tmp.1") << "a killed run's leftover";
  EXPECT_EQ(tide({"run", "--resume", dir.string(), "--frames", "4"}), 2);
  EXPECT_EQ(lines_of(err_).size(), 1u) << err_;
  EXPECT_TRUE(contains(err_, ckpt.string() + ": corrupt payload (checksum")) << err_;
  EXPECT_EQ(read_all(dir / "stats.csv"), stats_before);
  EXPECT_EQ(read_all(dir / "scene.yaml"), scene_before) << "not even time.frames changed";
  EXPECT_EQ(files_in(dir / "particles"),
            (std::vector<std::string>{"00000.csv", "00001.csv", "00002.csv", "00003.csv.tmp.1"}))
      << "not even a temporary file is deleted";

  fs::resize_file(ckpt, 20);
  EXPECT_EQ(tide({"run", "--resume", dir.string()}), 2);
  EXPECT_TRUE(contains(err_, "00002.ckpt: truncated")) << err_;
}

TEST_F(RunRecovery, AResumeNeverShortensARun) {
  ASSERT_EQ(tide(run_args("run", 6, {"--set", "output.checkpoint_every=2"})), 0) << err_;
  const fs::path dir = root_ / "run";
  std::ofstream(dir / "stats.csv.tmp.1") << "a killed run's leftover";
  const std::vector<std::string> particles = files_in(dir / "particles");
  const std::string stats_before = read_all(dir / "stats.csv");
  // Ending at frame 5 would leave particles/00006.csv beside a stats.csv that ends at 5.
  EXPECT_EQ(tide({"run", "--resume", dir.string(), "--frames", "5"}), 2);
  EXPECT_EQ(lines_of(err_).size(), 1u) << err_;
  EXPECT_TRUE(contains(err_, "has written frames up to 6, past time.frames = 5")) << err_;
  EXPECT_TRUE(contains(err_, "pass --frames 6 or more")) << err_;
  EXPECT_EQ(files_in(dir / "particles"), particles);
  EXPECT_EQ(read_all(dir / "stats.csv"), stats_before);
  EXPECT_TRUE(fs::exists(dir / "stats.csv.tmp.1")) << "nothing in DIR changed";
  // Continuing past it is a resume: it goes on from frame 6, and sweeps the leftover away.
  ASSERT_EQ(tide({"run", "--resume", dir.string(), "--frames", "7"}), 0) << err_;
  EXPECT_TRUE(contains(err_, "resuming from frame 6")) << err_;
  EXPECT_FALSE(fs::exists(dir / "stats.csv.tmp.1"));
  EXPECT_EQ(files_in(dir / "particles").size(), particles.size() + 1);
}

TEST_F(RunRecovery, ResumeTakesNoFlagThatWouldChangeTheRun) {
  ASSERT_EQ(tide(run_args("run", 1, {"--set", "output.checkpoint_every=1"})), 0) << err_;
  const std::string dir = (root_ / "run").string();
  EXPECT_EQ(tide({"run", "--resume", dir, "--set", "fluid.viscosity=1"}), 2);
  EXPECT_TRUE(contains(err_, "--set would change the run")) << err_;
  EXPECT_EQ(tide({"run", kDamBreak, "--resume", dir}), 2);
  EXPECT_TRUE(contains(err_, "takes no SCENE.yaml")) << err_;
  EXPECT_EQ(tide({"run", "--resume", dir, "--force"}), 2);
  EXPECT_EQ(tide({"run", "--resume", (root_ / "nowhere").string()}), 2);
  EXPECT_TRUE(contains(err_, "not a run directory")) << err_;
  // An edited scene.yaml no longer matches the checkpoint.
  std::string scene = read_all(root_ / "run" / "scene.yaml");
  scene = std::regex_replace(scene, std::regex("viscosity: [^\n]*"), "viscosity: 0.25");
  std::ofstream(root_ / "run" / "scene.yaml") << scene;
  EXPECT_EQ(tide({"run", "--resume", dir, "--frames", "3"}), 2);
  EXPECT_TRUE(contains(err_, "written by a different scene")) << err_;
}

// ---------------------------------------------------------------------------------------------
// The output directory

TEST_F(RunRecovery, ASecondRunIntoTheSameDirectoryIsRefusedUnlessForce) {
  ASSERT_EQ(tide(run_args("run", 4, {"--set", "output.checkpoint_every=2"})), 0) << err_;
  const fs::path dir = root_ / "run";
  const std::string stats_before = read_all(dir / "stats.csv");
  EXPECT_EQ(tide(run_args("run", 1)), 2);
  EXPECT_EQ(lines_of(err_).size(), 1u) << err_;
  EXPECT_TRUE(contains(err_, "holds another run")) << err_;
  EXPECT_TRUE(contains(err_, "--force")) << err_;
  EXPECT_TRUE(contains(err_, "--resume")) << err_;
  EXPECT_EQ(read_all(dir / "stats.csv"), stats_before) << "a refused run writes nothing";

  ASSERT_EQ(tide(run_args("run", 1, {"--force"})), 0) << err_;
  EXPECT_EQ(files_in(dir / "particles"), (std::vector<std::string>{"00000.csv", "00001.csv"}))
      << "no stale frames of the earlier, longer run";
  EXPECT_FALSE(fs::exists(dir / "checkpoints")) << "nor its checkpoints";
  EXPECT_EQ(stats_rows(dir), 2);
}

// ---------------------------------------------------------------------------------------------
// Non-finite values

TEST_F(RunRecovery, ANonFiniteValueExitsThreeNamingFrameSubstepStageAndPlace) {
  // A viscosity of 1e308 Pa s overflows the implicit viscosity matrix to infinity.
  EXPECT_EQ(tide(run_args("blowup", 3, {"--set", "fluid.viscosity=1e308"})), 3);
  EXPECT_EQ(lines_of(err_).size(), 1u) << err_;
  EXPECT_TRUE(std::regex_search(
      err_, std::regex("tide: simulation failed: frame 1, substep 1: stage viscosity: "
                       "face_velocity is (-?nan|-?inf) at face [0-9]+ \\([xy]-face at "
                       "\\([-0-9.e]+, [-0-9.e]+\\) m\\)")))
      << err_;
  // The last complete frame (the initial state) is on disk, whole.
  const fs::path dir = root_ / "blowup";
  EXPECT_EQ(files_in(dir / "particles"), std::vector<std::string>{"00000.csv"});
  EXPECT_EQ(stats_rows(dir), 1);
  EXPECT_TRUE(temp_files(dir).empty());
}

// In-process: a NaN planted in one particle after two frames is caught by the first stage that
// reads it, naming the frame, the substep and a face next to that particle.
TEST(NonFiniteCheck, APlantedNanIsCaughtByTheFirstStageThatReadsIt) {
  Simulation sim(load_scene_config(kDamBreak, {"domain.resolution=[32,32]"}));
  sim.advance_frame();
  sim.advance_frame();
  const std::size_t p = sim.state().particles.size() / 2;
  const Vec2 x = sim.state().particles.position[p];
  sim.state().particles.velocity[p].x() = std::numeric_limits<double>::quiet_NaN();
  std::string msg;
  try {
    sim.advance_frame();
  } catch (const SimulationError& e) {
    msg = e.what();
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      msg, m,
      std::regex("^frame 3, substep 1: stage transfer_to_grid: face_velocity is -?nan at face "
                 "[0-9]+ \\(x-face at \\(([-0-9.e]+), ([-0-9.e]+)\\) m\\)$")))
      << msg;
  // The face is within the transfer kernel's reach of the particle (one cell, 2/32 m).
  EXPECT_LE(std::abs(std::stod(m[1]) - x.x()), 2.0 / 32 + 1e-9) << msg;
  EXPECT_LE(std::abs(std::stod(m[2]) - x.y()), 2.0 / 32 + 1e-9) << msg;
}

// A linear solve that fails names its stage too: the solver's own error (cholmod on an
// overflowing viscosity matrix) and a solve that does not converge under `fail`, whose message
// prints the tolerance as a number, not as 0.000000.
TEST(NonFiniteCheck, AFailedLinearSolveNamesFrameSubstepAndStage) {
  auto failure = [](const std::vector<std::string>& overrides) {
    Simulation sim(load_scene_config(kDamBreak, overrides));
    try {
      sim.advance_frame();
    } catch (const SimulationError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string cholmod =
      failure({"domain.resolution=[32,32]", "fluid.viscosity=1e308",
               "solver.viscosity.linear_solver=cholmod"});
  EXPECT_TRUE(std::regex_search(cholmod,
                                std::regex("^frame 1, substep 1: stage viscosity: cholmod: ")))
      << cholmod;
  const std::string unconverged =
      failure({"domain.resolution=[32,32]", "solver.pressure.tolerance=1e-9",
               "solver.pressure.max_iterations=1", "solver.pressure.on_nonconvergence=fail"});
  EXPECT_TRUE(std::regex_search(
      unconverged,
      std::regex("^frame 1, substep 1: stage pressure: pressure solve did not converge \\(1 "
                 "iterations, relative residual [0-9.e+-]+ > tolerance 1e-09\\)$")))
      << unconverged;
}

}  // namespace
}  // namespace tide
