// libFuzzer target for the scene loader (apps/scene_config): whatever the bytes, parsing a scene
// either succeeds or throws tide::InputError (exit status 2 in `tide run`); any other exception,
// a crash, a sanitizer report or a hang is a bug. A scene that loads must also survive the
// resolved-YAML round trip: resolved_scene_yaml() of it loads again and resolves to the same text.
//
// Input: optional leading lines "@KEY=VALUE" are --set overrides, the rest is the scene file, so
// the fuzzer reaches the override parser too. Seeds: configs/ (see the Makefile's fuzz target).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "apps/scene_config.h"
#include "core/error.h"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "scene_fuzzer: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  while (!text.empty() && text.front() == '@') {
    const std::size_t end = text.find('\n');
    overrides.push_back(text.substr(1, end == std::string::npos ? std::string::npos : end - 1));
    text.erase(0, end == std::string::npos ? text.size() : end + 1);
  }

  tide::SceneConfig config;
  try {
    config = tide::parse_scene_config(text, "fuzz.yaml", overrides);
  } catch (const tide::InputError&) {
    return 0;  // rejected with a message: the expected outcome for most inputs
  }
  // Any other exception escapes and libFuzzer reports it (uncaught exception: abort).

  const std::string resolved = tide::resolved_scene_yaml(config);
  tide::SceneConfig again;
  try {
    again = tide::parse_scene_config(resolved, "fuzz.yaml");
  } catch (const tide::InputError& e) {
    fail("the resolved YAML of a loaded scene does not load",
         std::string(e.what()) + "\n" + resolved);
  }
  if (tide::resolved_scene_yaml(again) != resolved)
    fail("the resolved YAML does not round-trip", resolved);
  return 0;
}
