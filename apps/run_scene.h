#pragma once
// `tide run`: a scene from its initial state through time.frames frames, writing the output
// directory of contract.md (scene.yaml, stats.csv, particles/NNNNN.{vtp,csv}) and, with
// output.render: png, frames/NNNNN.png; --video assembles those into a video.

#include <array>
#include <filesystem>
#include <iosfwd>
#include <optional>

#include "apps/scene_config.h"
#include "solvers/flip_step.h"

namespace tide {

struct RunOptions {
  bool quiet = false;
  // .mp4 or .gif made from DIR/frames/ after the run (needs output.render: png and ffmpeg).
  std::optional<std::filesystem::path> video;
};

struct RunSummary {
  int frames = 0;
  long substeps = 0;
  std::size_t particles = 0;
  double wall_s = 0.0;
  std::array<double, static_cast<int>(Stage::kCount)> stage_ms{};
};

// The stats.csv columns, in order (contract.md lists the first eleven; more may be added at the
// end, never renamed).
const std::vector<std::string>& stats_columns();

// Throws InputError (bad scene, unwritable output), SimulationError (the run failed; frames
// already written stay complete).
RunSummary run_scene(const SceneConfig& config, const RunOptions& options, std::ostream& log);

}  // namespace tide
