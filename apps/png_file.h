#pragma once
// PNG files through libpng (its simplified API). Only apps/ links libpng.

#include <filesystem>
#include <string>

#include "apps/image.h"

namespace tide {

// The image as PNG bytes (8-bit RGB; alpha dropped: frames and plots are opaque).
std::string encode_png(const Image& image);

// Encodes and writes whole (temporary name, then rename). Throws std::runtime_error naming the
// path.
void write_png(const std::filesystem::path& path, const Image& image);

// Reads any PNG as 8-bit RGBA. Throws std::runtime_error naming the path and libpng's message.
Image read_png(const std::filesystem::path& path);

}  // namespace tide
