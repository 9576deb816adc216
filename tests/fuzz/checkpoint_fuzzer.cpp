// libFuzzer target for the checkpoint reader (apps/checkpoint.h): decode_checkpoint() and
// check_checkpoint_fits() against a small dam break. Every input must either be accepted or be
// refused with a CheckpointError; anything else (a crash, a sanitizer report, another exception,
// a huge allocation) is a bug. Built with TIDE_FUZZ=ON under clang; see the README ("Fuzzing").
//
// Each input is tried twice:
//   1. as a whole file, which exercises the header checks (magic, version, sizes, checksums);
//   2. its bytes after the header as a payload under a correct header, so that mutations of a
//      real checkpoint reach the record parser and the checks against the scene instead of
//      stopping at the checksum.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "apps/checkpoint.h"
#include "apps/simulation.h"

namespace {

// The scene the seed corpus's dam-break checkpoints were written for
// (tests/fuzz/make_checkpoint_corpus.sh).
const tide::Simulation& simulation() {
  static const std::unique_ptr<tide::Simulation> sim = std::make_unique<tide::Simulation>(
      tide::load_scene_config(std::string(TIDE_SOURCE_DIR) + "/configs/dam_break.yaml",
                              {"domain.resolution=[16,16]"}));
  return *sim;
}

void read_and_fit(std::string_view bytes) {
  try {
    const tide::Checkpoint checkpoint = tide::decode_checkpoint(bytes);
    tide::check_checkpoint_fits(checkpoint, simulation());
  } catch (const tide::CheckpointError&) {
    // Refused with a message: the expected outcome for almost every input.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  read_and_fit(bytes);
  if (size >= tide::kCheckpointHeaderBytes)
    read_and_fit(tide::wrap_checkpoint_payload(bytes.substr(tide::kCheckpointHeaderBytes)));
  return 0;
}
