#pragma once
// `tide run`: a scene from its initial state through time.frames frames, writing the output
// directory of contract.md (scene.yaml, stats.csv, particles/NNNNN.{vtp,csv}) and, with
// output.render: png, frames/NNNNN.png; --video assembles those into a video.

#include <array>
#include <filesystem>
#include <iosfwd>
#include <optional>

#include "apps/output_dir.h"
#include "apps/thread_choice.h"
#include "apps/scene_config.h"
#include "solvers/flip_step.h"

namespace tide {

struct RunOptions {
  bool quiet = false;
  // kNew refuses a non-empty output directory; kForce replaces a previous run's files; kResume
  // continues the run in it from its newest good checkpoint (apps/output_dir.h).
  OutputDirMode output_mode = OutputDirMode::kNew;
  // SIGINT / SIGTERM finish the frame, write it and a checkpoint, and end the run early with
  // RunSummary::interrupted set (apps/interrupt.h). Off for runs inside tests and tools.
  bool handle_interrupts = false;
  // .mp4 or .gif made from DIR/frames/ after the run (needs output.render: png and ffmpeg).
  std::optional<std::filesystem::path> video;
  // With `threads: 0`, one frame in this many tries the other thread count (apps/thread_choice.h).
  int thread_probe_every = ThreadChoice::kDefaultProbeEvery;
};

struct RunSummary {
  int frames = 0;          // the last frame written
  int resumed_from = -1;   // the checkpoint's frame when resumed, else -1
  int interrupted = 0;     // the signal that stopped the run early (SIGINT, SIGTERM), else 0
  std::filesystem::path last_checkpoint;  // the newest checkpoint written, if any
  long substeps = 0;
  std::size_t particles = 0;  // after the last frame written (sources and drains change it)
  double wall_s = 0.0;
  std::array<double, static_cast<int>(Stage::kCount)> stage_ms{};
  // With `threads: 0`: the frames run on one thread because it was measured faster (and the
  // probes), and how often the run changed its thread count.
  int frames_on_one_thread = 0;
  int thread_switches = 0;
};

// The stats.csv columns, in order (contract.md lists the first eleven; more may be added at the
// end, never renamed).
const std::vector<std::string>& stats_columns();

// Throws InputError (bad scene, unwritable or taken output directory, no usable checkpoint to
// resume from), SimulationError (the run failed; frames already written stay complete).
RunSummary run_scene(const SceneConfig& config, const RunOptions& options, std::ostream& log);

}  // namespace tide
