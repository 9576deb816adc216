#pragma once
// Finding a program to run (ffmpeg for --video, the Python of tide study) as a shell would.

#include <filesystem>
#include <optional>
#include <string_view>

namespace tide {

// `program` itself when it holds a '/' and is an executable file; otherwise the first
// executable `program` in the directories of $PATH (an empty entry is the working directory;
// without PATH, the system's default path, confstr(_CS_PATH)).
std::optional<std::filesystem::path> find_program(std::string_view program);

}  // namespace tide
