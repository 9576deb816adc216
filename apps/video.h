#pragma once
// `tide run --video FILE.mp4|.gif`: the rendered frames of a run assembled by ffmpeg, when it is
// installed. Tide does no video encoding itself.

#include <filesystem>
#include <iosfwd>
#include <string_view>
#include <vector>

namespace tide {

enum class VideoFormat { kMp4, kGif };

// The format named by the file's extension; throws InputError naming `option` otherwise.
VideoFormat video_format(const std::filesystem::path& file, std::string_view option);

// Encodes `frames` (PNG files, in order) at `fps` frames per second into `file` (mp4: H.264,
// yuv420p; gif: one palette for the whole clip, at most 30 fps), written to a temporary name and
// renamed. Returns false, having told `log` how to get ffmpeg and the command to run by hand,
// when ffmpeg is not on PATH. Throws std::runtime_error when ffmpeg fails.
bool assemble_video(const std::vector<std::filesystem::path>& frames, double fps,
                    const std::filesystem::path& file, std::ostream& log);

}  // namespace tide
