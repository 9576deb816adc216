#pragma once
// `tide view SCENE.yaml`: the simulation live in a window (GLFW, OpenGL 3, Dear ImGui), with
// play / pause / step / reset, a scene picker over the scene's folder, live controls of the
// step parameters, colour by speed, pressure or vorticity, per-stage timings and the frame
// rate; drag the mouse to push the fluid, click to drop a disc of liquid. The picture is the
// one `tide run --render png` writes (apps/frame_render.h), uploaded as a texture.
//
// Only an app: it drives apps/simulation.h and edits particles through apps/fluid_edits.h.

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace tide {

struct ViewerOptions {
  std::filesystem::path scene;
  std::vector<std::string> overrides;  // --set KEY=VALUE, as for tide run
  // > 0: advance exactly this many frames (playing, no vsync), then stop; for scripted and
  // headless runs under Xvfb. The frame rate is then printed on `log`.
  int frames = 0;
  std::optional<std::filesystem::path> screenshot;  // PNG of the window after the last frame
  int window_width = 1280;
  int window_height = 800;
};

// True when this build has the viewer (CMake found GLFW, OpenGL and Dear ImGui).
bool viewer_available();

// Runs the window until it is closed (or `frames` are done). Returns the exit status: 0, or 1
// when no window can be opened (the message on `log` says why). Throws InputError for a bad
// scene, NotImplementedError when the viewer was not built (naming what is missing), and
// SimulationError when a scripted run fails.
int run_viewer(const ViewerOptions& options, std::ostream& log);

}  // namespace tide
