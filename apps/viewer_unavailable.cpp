// `tide view` in a build without GLFW, OpenGL or Dear ImGui: says what is missing.

#include <string>

#include "apps/viewer.h"
#include "core/error.h"

#ifndef TIDE_VIEWER_MISSING
#define TIDE_VIEWER_MISSING "the viewer's libraries"
#endif

namespace tide {

bool viewer_available() { return false; }

int run_viewer(const ViewerOptions&, std::ostream&) {
  throw NotImplementedError(
      std::string("tide view: this build has no viewer: CMake did not find ") +
      TIDE_VIEWER_MISSING +
      ". Install them (Debian 12: apt-get install libglfw3-dev libimgui-dev libgl-dev) and "
      "rebuild (cmake -S . -B build && cmake --build build).");
}

}  // namespace tide
