#pragma once
// The output directory of `tide run` (contract.md "Output directory"): a new run never mixes
// its files with another run's. A directory that holds scene.yaml is a run directory.
//
//   kNew     DIR must be absent or empty; otherwise InputError (exit 2) saying what is in it
//            and how to go on (--force, --resume DIR).
//   kForce   a previous run's files are deleted first, so no stale frame or checkpoint stays:
//            scene.yaml, stats.csv, plot.png, particles/NNNNN.{vtp,csv}, frames/NNNNN.png,
//            checkpoints/NNNNN.ckpt and leftover temporary files (NAME.tmp.PID); anything else
//            is kept. A non-empty directory that is not a run directory is written into, and
//            nothing in it is deleted.
//   kResume  DIR must be a run directory; nothing in it is changed here (the resume checks its
//            checkpoint and stats.csv first, then calls remove_temporary_files).

#include <filesystem>

namespace tide {

enum class OutputDirMode { kNew, kForce, kResume };

// Prepares `dir` for a run as described above and creates it. Throws InputError.
void prepare_output_dir(const std::filesystem::path& dir, OutputDirMode mode);

// Deletes leftover temporary files (NAME.tmp.PID) in DIR, particles/, frames/ and checkpoints/:
// what a killed run was writing when it stopped. Throws InputError.
void remove_temporary_files(const std::filesystem::path& dir);

// The newest frame a run in `dir` wrote: the largest NNNNN of particles/NNNNN.{vtp,csv},
// frames/NNNNN.png and checkpoints/NNNNN.ckpt, and the frame of stats.csv's last row; -1 if
// there is none. A resume that would end before it would leave those later files stale.
int last_written_frame(const std::filesystem::path& dir);

}  // namespace tide
