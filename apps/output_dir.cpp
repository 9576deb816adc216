#include "apps/output_dir.h"

#include <algorithm>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "apps/checkpoint.h"
#include "core/error.h"

namespace tide {
namespace fs = std::filesystem;
namespace {

bool is_temporary(const fs::path& p) { return p.filename().string().find(".tmp.") != std::string::npos; }

bool all_digits(const std::string& text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// NNNNN.EXT with a frame number of digits only.
bool is_frame_file(const fs::path& p, const char* extension) {
  return p.extension() == extension && all_digits(p.stem().string());
}

// The value of a string of 1 to 9 decimal digits; -1 for anything else.
int digits_value(const std::string& text) {
  return text.size() <= 9 && all_digits(text) ? std::stoi(text) : -1;
}

std::vector<fs::path> entries(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    out.push_back(it->path());
  std::sort(out.begin(), out.end());
  return out;
}

// "scene.yaml, stats.csv, particles/ and 3 more"
std::string summary(const std::vector<fs::path>& items) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(items.size(), 3);
  for (std::size_t i = 0; i < shown; ++i) {
    if (i > 0) out += ", ";
    out += items[i].filename().string();
    if (fs::is_directory(items[i])) out += "/";
  }
  if (items.size() > shown) out += " and " + std::to_string(items.size() - shown) + " more";
  return out;
}

void remove_file(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
  if (ec) throw InputError("output.dir: cannot delete " + p.string() + ": " + ec.message());
}

// Deletes dir/sub's files that `owned` accepts, and dir/sub itself if it is then empty.
template <class Owned>
void clear_folder(const fs::path& folder, Owned&& owned) {
  if (!fs::is_directory(folder)) return;
  for (const fs::path& p : entries(folder))
    if (fs::is_regular_file(p) && (owned(p) || is_temporary(p))) remove_file(p);
  if (entries(folder).empty()) remove_file(folder);
}

void clear_previous_run(const fs::path& dir) {
  for (const char* name : {"scene.yaml", "stats.csv", "plot.png"})
    if (fs::exists(dir / name)) remove_file(dir / name);
  for (const fs::path& p : entries(dir))
    if (fs::is_regular_file(p) && is_temporary(p)) remove_file(p);
  clear_folder(dir / "particles",
               [](const fs::path& p) { return is_frame_file(p, ".vtp") || is_frame_file(p, ".csv"); });
  clear_folder(dir / "frames", [](const fs::path& p) { return is_frame_file(p, ".png"); });
  clear_folder(dir / "checkpoints", [](const fs::path& p) { return is_frame_file(p, ".ckpt"); });
}

}  // namespace

void remove_temporary_files(const fs::path& dir) {
  for (const fs::path& folder : {dir, dir / "particles", dir / "frames", dir / "checkpoints"})
    for (const fs::path& p : entries(folder))
      if (fs::is_regular_file(p) && is_temporary(p)) remove_file(p);
}

int last_written_frame(const fs::path& dir) {
  int last = -1;
  auto take = [&](const fs::path& folder, std::initializer_list<const char*> extensions) {
    for (const fs::path& p : entries(folder))
      for (const char* extension : extensions)
        if (fs::is_regular_file(p) && is_frame_file(p, extension))
          last = std::max(last, digits_value(p.stem().string()));
  };
  take(dir / "particles", {".vtp", ".csv"});
  take(dir / "frames", {".png"});
  take(dir / "checkpoints", {".ckpt"});
  // stats.csv: the frame column of the last row (the first field of the last non-empty line).
  std::ifstream in(dir / "stats.csv");
  std::string line, row;
  for (bool header = true; std::getline(in, line); header = false)
    if (!header && !line.empty()) row = line;
  return std::max(last, digits_value(row.substr(0, row.find(','))));
}

void prepare_output_dir(const fs::path& dir, OutputDirMode mode) {
  const std::string where = "output.dir '" + dir.string() + "'";
  std::error_code ec;
  const bool exists = fs::exists(dir, ec);
  if (exists && !fs::is_directory(dir)) throw InputError(where + " exists and is not a directory");
  const std::vector<fs::path> items = exists ? entries(dir) : std::vector<fs::path>{};
  const bool is_run = exists && fs::is_regular_file(dir / "scene.yaml");
  switch (mode) {
    case OutputDirMode::kNew:
      if (items.empty()) break;
      // Continuing it is offered only where there is a checkpoint to continue from.
      if (is_run)
        throw InputError(where + " holds another run (" + summary(items) +
                         "); pass --force to replace it, " +
                         (list_checkpoints(dir).empty()
                              ? std::string("or --out DIR to write elsewhere (it has no "
                                            "checkpoint to resume from)")
                              : "or continue it with tide run --resume " + dir.string()));
      throw InputError(where + " is not empty (" + summary(items) +
                       ") and holds no run; choose a new or empty directory, or pass --force to "
                       "write into it anyway");
    case OutputDirMode::kForce:
      if (is_run) clear_previous_run(dir);
      break;
    case OutputDirMode::kResume:
      if (!is_run)
        throw InputError("--resume " + dir.string() + ": not a run directory (no scene.yaml)");
      break;
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(where + ": cannot create it: " + ec.message());
}

}  // namespace tide
