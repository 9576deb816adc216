#include "apps/find_program.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <string>

namespace tide {
namespace fs = std::filesystem;

std::optional<fs::path> find_program(std::string_view program) {
  auto executable = [](const fs::path& p) {
    return ::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p);
  };
  if (program.find('/') != std::string_view::npos) {
    const fs::path p(program);
    return executable(p) ? std::optional<fs::path>(p) : std::nullopt;
  }
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  const std::string dirs = path;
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
