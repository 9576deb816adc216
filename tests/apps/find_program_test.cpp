// Finding a program as a shell would (apps/find_program.h): by path, or on $PATH.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <unistd.h>

#include "apps/find_program.h"

namespace tide {
namespace {
namespace fs = std::filesystem;

TEST(FindProgram, APathMustBeAnExecutableFileAndANameIsLookedUpOnPath) {
  const fs::path dir = fs::temp_directory_path() / ("tide_find_program_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path tool = dir / "tide-test-tool", data = dir / "tide-test-data";
  std::ofstream(tool) << "#!/bin/sh\n";
  std::ofstream(data) << "not a program\n";
  fs::permissions(tool, fs::perms::owner_all);
  fs::permissions(data, fs::perms::owner_read | fs::perms::owner_write);

  EXPECT_EQ(find_program(tool.string()), tool);
  EXPECT_EQ(find_program(data.string()), std::nullopt) << "not executable";
  EXPECT_EQ(find_program((dir / "missing").string()), std::nullopt);
  EXPECT_EQ(find_program(dir.string()), std::nullopt) << "a directory is no program";

  const char* const path = std::getenv("PATH");
  const std::optional<std::string> saved = path ? std::optional<std::string>(path) : std::nullopt;
  setenv("PATH", ("/nonexistent:" + dir.string()).c_str(), 1);
  EXPECT_EQ(find_program("tide-test-tool"), dir / "tide-test-tool");  // the second entry
  EXPECT_EQ(find_program("tide-test-data"), std::nullopt);
  EXPECT_EQ(find_program("tide-no-such-tool"), std::nullopt);
  // An empty entry is the working directory.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  setenv("PATH", "/nonexistent:", 1);
  EXPECT_EQ(find_program("tide-test-tool"), fs::path(".") / "tide-test-tool");
  fs::current_path(cwd);
  // Without PATH, the system's default path, which holds sh.
  unsetenv("PATH");
  EXPECT_NE(find_program("sh"), std::nullopt);
  if (saved) setenv("PATH", saved->c_str(), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tide
