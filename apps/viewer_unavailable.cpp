// `tide view` in a build without GLFW, OpenGL or Dear ImGui: says what is missing.

#include <string>

#include "apps/viewer.h"
#include "core/error.h"

#ifndef TIDE_VIEWER_WHY
#define TIDE_VIEWER_WHY "CMake did not find GLFW, OpenGL or Dear ImGui"
#endif

namespace tide {

bool viewer_available() { return false; }

int run_viewer(const ViewerOptions&, std::ostream&) {
  throw NotImplementedError(std::string("tide view: this build has no viewer: ") +
                            TIDE_VIEWER_WHY + " (cmake -S . -B build && cmake --build build)");
}

}  // namespace tide
