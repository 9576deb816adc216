#include "apps/find_program.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <string>

namespace tide {
namespace fs = std::filesystem;

std::optional<fs::path> find_program(std::string_view program) {
  auto executable = [](const fs::path& p) {
    std::error_code ec;
    return ::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p, ec);
  };
  if (program.find('/') != std::string_view::npos) {
    const fs::path p(program);
    return executable(p) ? std::optional<fs::path>(p) : std::nullopt;
  }
  // Without PATH, the system's default search path, as the shell that std::system runs has.
  const char* path = std::getenv("PATH");
  std::string dirs;
  if (path) {
    dirs = path;
  } else {
    dirs.resize(::confstr(_CS_PATH, nullptr, 0));
    if (!dirs.empty()) ::confstr(_CS_PATH, dirs.data(), dirs.size());
    dirs.resize(dirs.empty() ? 0 : dirs.size() - 1);  // without the terminating NUL
  }
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = std::min(dirs.find(':', start), dirs.size());
    const fs::path dir = colon > start ? fs::path(dirs.substr(start, colon - start)) : fs::path(".");
    const fs::path candidate = dir / program;
    if (executable(candidate)) return candidate;
    start = colon + 1;
  }
  return std::nullopt;
}

}  // namespace tide
