#pragma once
// Checkpoints: the whole simulation state at the end of a frame, written every
// output.checkpoint_every frames and when a run is interrupted (apps/run_scene.cpp), read by
// `tide run --resume DIR`. A run resumed from one writes bit-for-bit the frames of an
// uninterrupted run (tests/apps/run_recovery_test.cpp).
//
// What "the whole state" is: everything flip_step() and the frame loop carry from one substep
// to the next. The other members of SimState (face_velocity_saved, face_weight, face_valid,
// bins, the density correction's scratch) are rebuilt from these before they are read, every
// substep; the record of where the fields differ from their background (the regions,
// solid_faces_written, pressure_cells: solvers/active_fields.h) is cleared on a restore, so the
// first substep after it resets the fields whole.
//   frame, time, cfl_speed (the next substep's CFL speed), substeps (a total, for the summary),
//   every array of Particles (Particles::for_each_array), face_velocity (the viewer and the
//   vorticity colouring read it), cell_pressure (the pressure solve's warm start), liquid_phi.
// Seeding is the only random process and runs once, before frame 0; the linear solvers keep
// only work arrays between calls, so no solver state is needed.
//
// File layout, little endian, version 1:
//   bytes 0-7    magic "TIDECKPT"
//         8-11   u32 format version (kCheckpointVersion)
//        12-15   u32 header size (40)
//        16-23   u64 payload size in bytes
//        24-31   u64 XXH64 of the payload (core/checksum.h)
//        32-39   u64 XXH64 of bytes 0-31
//   bytes 40-    the payload: records one after another, each
//                  u16 name length, the name, u8 element type (1 = f64, 2 = i64),
//                  u32 components per element, u64 element count, count x components values.
//   Records: scene (i64: scene_fingerprint()), frame, substeps (i64), time, cfl_speed (f64),
//   particles.NAME for each particle array, face_velocity, cell_pressure, liquid_phi (f64).
// A file with a wrong magic, version, size or checksum, a missing, repeated or unknown record,
// or a record of the wrong type or length is refused (CheckpointError), never partly used.

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "apps/scene_config.h"
#include "core/error.h"
#include "solvers/sim_state.h"

namespace tide {

class Simulation;

inline constexpr std::uint32_t kCheckpointVersion = 1;
inline constexpr std::size_t kCheckpointHeaderBytes = 40;

// A checkpoint that cannot be used: bad input (exit status 2), with a message saying why.
class CheckpointError : public InputError {
 public:
  using InputError::InputError;
};

struct Checkpoint {
  std::uint64_t scene = 0;  // scene_fingerprint() of the run that wrote it
  int frame = 0;            // the state is the one at the end of this frame
  long substeps = 0;        // substeps run up to the end of `frame`
  SimState state;           // the members listed above; the others are empty
};

// What must be equal for a checkpoint to belong to a scene: XXH64 of the resolved scene without
// the keys that do not change the simulation (output.*, time.frames, threads), so a resumed run
// may run longer or on other threads (results do not depend on the thread count).
std::uint64_t scene_fingerprint(const SceneConfig& config);

// The checkpoint file's bytes.
std::string encode_checkpoint(std::uint64_t scene, int frame, long substeps,
                              const SimState& state);

// A payload (records as above) with its header: magic, version, sizes and checksums. Encoding is
// wrap_checkpoint_payload(records); tests and the fuzzer use it to reach the record parser with
// payloads they made.
std::string wrap_checkpoint_payload(std::string_view payload);

// Parses a checkpoint file's bytes. Throws CheckpointError naming the first problem.
Checkpoint decode_checkpoint(std::string_view bytes);

// Throws CheckpointError unless `checkpoint` can continue `sim`: written for the same scene,
// arrays of the grid's and the particles' sizes, every value finite, time at the frame's end.
void check_checkpoint_fits(const Checkpoint& checkpoint, const Simulation& sim);

// DIR/checkpoints/NNNNN.ckpt for frame NNNNN.
std::filesystem::path checkpoint_path(const std::filesystem::path& dir, int frame);

// Writes the checkpoint of `sim` at its current frame (whole: a temporary name, flushed to disk,
// then renamed), then deletes all but the newest `keep` checkpoints up to that frame, and any of
// a later frame (left by a run that is now being redone from an earlier checkpoint). Returns the
// path written.
std::filesystem::path write_checkpoint(const std::filesystem::path& dir, const Simulation& sim,
                                       long substeps, int keep = 2);

// The checkpoint files in DIR/checkpoints/, newest (highest frame) first.
std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& dir);

// Reads and decodes one checkpoint file; errors name the file.
Checkpoint read_checkpoint(const std::filesystem::path& file);

// The newest checkpoint in DIR/checkpoints/ that reads and fits `sim`. A newer one that does
// not is skipped with a warning on `log` naming it, why, and which one is used instead. Throws
// CheckpointError when none is usable, naming each file and its problem.
Checkpoint load_resume_checkpoint(const std::filesystem::path& dir, const Simulation& sim,
                                  std::ostream& log);

}  // namespace tide
