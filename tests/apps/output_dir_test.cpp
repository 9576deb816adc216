// The output directory rules of `tide run` (apps/output_dir.h): a new run refuses a directory
// that holds anything, --force deletes exactly a previous run's files (so no stale frame or
// checkpoint survives) and nothing else, --resume needs a run directory and changes nothing
// in it; remove_temporary_files sweeps away only leftover temporary files, and
// last_written_frame finds the newest frame any of a run's files holds.

#include "apps/output_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace tide {
namespace {

namespace fs = std::filesystem;

class OutputDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("tide_output_dir_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    dir_ = root_ / "run";
  }
  void TearDown() override { fs::remove_all(root_); }

  void touch(const fs::path& relative) {
    fs::create_directories((dir_ / relative).parent_path());
    std::ofstream(dir_ / relative) << "x";
  }
  // A previous run's directory, plus a file of the user's.
  void make_previous_run() {
    for (const char* f : {"scene.yaml", "stats.csv", "plot.png", "particles/00000.vtp",
                          "particles/00001.vtp", "particles/00002.csv", "frames/00000.png",
                          "checkpoints/00002.ckpt", "stats.csv.tmp.123",
                          "particles/00003.vtp.tmp.123", "notes.txt"})
      touch(f);
  }
  std::vector<std::string> listing() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      out.push_back(fs::relative(e.path(), dir_).string());
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::string refusal(const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "(accepted)";
  }

  fs::path root_, dir_;
};

TEST_F(OutputDir, NewRunCreatesAnAbsentDirectoryAndAcceptsAnEmptyOne) {
  prepare_output_dir(dir_ / "a" / "b", OutputDirMode::kNew);
  EXPECT_TRUE(fs::is_directory(dir_ / "a" / "b"));
  prepare_output_dir(dir_ / "a" / "b", OutputDirMode::kNew);  // still empty
}

TEST_F(OutputDir, NewRunRefusesAnotherRunNamingForceAndResume) {
  make_previous_run();
  const std::string msg = refusal([&] { prepare_output_dir(dir_, OutputDirMode::kNew); });
  EXPECT_NE(msg.find("output.dir '" + dir_.string() + "' holds another run ("), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tide run --resume " + dir_.string()), std::string::npos) << msg;
  EXPECT_EQ(listing().size(), 14u) << "nothing deleted";
}

TEST_F(OutputDir, NewRunWithoutACheckpointOffersForceAndOutNotResume) {
  for (const char* f : {"scene.yaml", "stats.csv", "particles/00000.vtp"}) touch(f);
  const std::string msg = refusal([&] { prepare_output_dir(dir_, OutputDirMode::kNew); });
  EXPECT_NE(msg.find("holds another run ("), std::string::npos) << msg;
  EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--out DIR"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("--resume"), std::string::npos) << msg;
}

TEST_F(OutputDir, NewRunRefusesANonEmptyDirectoryThatIsNoRun) {
  touch("thesis.tex");
  const std::string msg = refusal([&] { prepare_output_dir(dir_, OutputDirMode::kNew); });
  EXPECT_NE(msg.find("is not empty (thesis.tex) and holds no run"), std::string::npos) << msg;
}

TEST_F(OutputDir, ForceDeletesThePreviousRunsFilesOnly) {
  make_previous_run();
  touch("particles/mine.txt");
  prepare_output_dir(dir_, OutputDirMode::kForce);
  EXPECT_EQ(listing(), (std::vector<std::string>{"notes.txt", "particles", "particles/mine.txt"}));
}

TEST_F(OutputDir, ForceIntoADirectoryThatIsNoRunDeletesNothing) {
  touch("stats.csv");  // no scene.yaml: not a run directory
  touch("particles/00000.vtp");
  prepare_output_dir(dir_, OutputDirMode::kForce);
  EXPECT_EQ(listing(), (std::vector<std::string>{"particles", "particles/00000.vtp", "stats.csv"}));
}

TEST_F(OutputDir, ResumeNeedsARunAndChangesNothingAndTheSweepTakesOnlyTemporaryFiles) {
  touch("notes.txt");
  EXPECT_NE(refusal([&] { prepare_output_dir(dir_, OutputDirMode::kResume); })
                .find("not a run directory (no scene.yaml)"),
            std::string::npos);
  make_previous_run();
  const std::vector<std::string> before = listing();
  prepare_output_dir(dir_, OutputDirMode::kResume);
  EXPECT_EQ(listing(), before) << "the resume's checks come before any change";
  remove_temporary_files(dir_);
  const std::vector<std::string> left = listing();
  EXPECT_EQ(left.size(), before.size() - 2);
  for (const std::string& f : left) EXPECT_EQ(f.find(".tmp."), std::string::npos) << f;
}

TEST_F(OutputDir, TheLastWrittenFrameIsTheNewestOfAnyOfTheRunsFiles) {
  EXPECT_EQ(last_written_frame(dir_), -1) << "no directory";
  touch("notes.txt");
  touch("particles/00099.vtp.tmp.5");  // a temporary file is no frame
  touch("frames/0001x.png");
  EXPECT_EQ(last_written_frame(dir_), -1);
  touch("particles/00003.csv");
  EXPECT_EQ(last_written_frame(dir_), 3);
  touch("frames/00007.png");
  EXPECT_EQ(last_written_frame(dir_), 7);
  touch("checkpoints/00005.ckpt");
  EXPECT_EQ(last_written_frame(dir_), 7);
  std::ofstream(dir_ / "stats.csv") << "frame,time\n0,0\n1,0.1\n11,1.1\n\n";
  EXPECT_EQ(last_written_frame(dir_), 11) << "stats.csv's last row";
  std::ofstream(dir_ / "stats.csv") << "frame,time\n0,0\n1,0.";  // cut short in its last row
  EXPECT_EQ(last_written_frame(dir_), 7);
  touch("particles/0000000000000000000042.vtp");  // more digits than a frame number has
  EXPECT_EQ(last_written_frame(dir_), 7);
}

TEST_F(OutputDir, AFileInTheWayIsRefused) {
  std::ofstream(dir_) << "x";
  EXPECT_NE(refusal([&] { prepare_output_dir(dir_, OutputDirMode::kForce); })
                .find("exists and is not a directory"),
            std::string::npos);
}

}  // namespace
}  // namespace tide
