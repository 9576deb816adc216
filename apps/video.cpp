#include "apps/video.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

#include "apps/find_program.h"
#include "core/error.h"

extern char** environ;

namespace tide {
namespace fs = std::filesystem;

VideoFormat video_format(const fs::path& file, std::string_view option) {
  const std::string ext = file.extension().string();
  if (ext == ".mp4") return VideoFormat::kMp4;
  if (ext == ".gif") return VideoFormat::kGif;
  throw InputError(std::string(option) + " " + file.string() +
                   ": expected a file name ending in .mp4 or .gif");
}

namespace {

// Runs argv[0] with argv, waits, returns its exit status (-1 if it could not start).
int run_program(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string format_fps(double fps) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", fps);
  return text;
}

}  // namespace

bool assemble_video(const std::vector<fs::path>& frames, double fps, const fs::path& file,
                    std::ostream& log) {
  const VideoFormat format = video_format(file, "--video");
  const std::optional<fs::path> ffmpeg = find_program("ffmpeg");
  const fs::path first = frames.empty() ? fs::path("DIR/frames/00000.png") : frames.front();
  if (!ffmpeg) {
    log << "tide: --video: ffmpeg is not installed (not found on PATH), so no " << file.string()
        << " was made; the frames are in " << first.parent_path().string()
        << ".\n  Install it (Debian/Ubuntu: apt-get install ffmpeg) and run tide again, or by "
           "hand:\n  ffmpeg -framerate "
        << format_fps(fps) << " -i " << (first.parent_path() / "%05d.png").string()
        << (format == VideoFormat::kMp4 ? " -pix_fmt yuv420p " : " ") << file.string() << "\n";
    return false;
  }
  if (frames.empty()) throw std::runtime_error("--video: no frames to assemble");
  // ffmpeg's image sequence input wants consecutive numbers: number links to the frames 0, 1, ..
  // in a scratch folder beside the output (frames may be every N-th, and older runs may have
  // left further files in frames/).
  const std::string tag = ".tmp." + std::to_string(::getpid());
  const fs::path out_dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  fs::create_directories(out_dir);
  const fs::path links = out_dir / (".video_frames" + tag);
  fs::remove_all(links);
  fs::create_directories(links);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "%05zu.png", k);
    fs::create_symlink(fs::absolute(frames[k]), links / name);
  }
  fs::path tmp = file;
  tmp += tag;
  std::vector<std::string> argv{ffmpeg->string(), "-nostdin", "-y", "-loglevel", "error",
                                "-framerate", format_fps(fps), "-i", (links / "%05d.png").string()};
  if (format == VideoFormat::kMp4) {
    // H.264 with 4:2:0 chroma needs even sizes.
    argv.insert(argv.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                             "-pix_fmt", "yuv420p", "-crf", "20", "-f", "mp4", tmp.string()});
  } else {
    const std::string rate = format_fps(std::min(fps, 30.0));
    argv.insert(argv.end(), {"-vf",
                             "fps=" + rate +
                                 ",split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse",
                             "-f", "gif", tmp.string()});
  }
  const int status = run_program(argv);
  fs::remove_all(links);
  if (status != 0) {
    fs::remove(tmp);
    throw std::runtime_error("ffmpeg failed (exit status " + std::to_string(status) +
                             ") making " + file.string() + "; the frames are in " +
                             first.parent_path().string());
  }
  fs::rename(tmp, file);
  return true;
}

}  // namespace tide
