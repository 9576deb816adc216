#pragma once
// A scene file, parsed. This is the only place that knows YAML (apps/scene_config.cpp); the rest
// of Tide sees plain structs.

#include <filesystem>
#include <string>
#include <vector>

#include "core/collider.h"
#include "core/particle_seeding.h"
#include "core/shapes.h"
#include "grids/grid_factory.h"
#include "grids/solid_geometry.h"
#include "solvers/step_params.h"

namespace tide {

enum class ParticleFormat { kVtp, kCsv, kNone };
enum class RenderFormat { kNone, kPng };
// What rendered particles are coloured by (apps/particle_colouring.h).
enum class ColourField { kSpeed, kPressure, kVorticity };

struct OutputConfig {
  std::filesystem::path dir = "out";  // relative paths are relative to the working directory
  int every = 1;                      // write particles (and frames) every N frames
  int checkpoint_every = 0;  // write DIR/checkpoints/NNNNN.ckpt every N frames; 0 = none
  ParticleFormat particle_format = ParticleFormat::kVtp;
  RenderFormat render = RenderFormat::kNone;  // png: DIR/frames/NNNNN.png
  int render_width = 800;                     // [px]; the height follows the domain's aspect
  ColourField render_field = ColourField::kSpeed;
  double render_range = 0.0;  // top of the colour scale in the field's unit; 0 = automatic
};

struct SceneConfig {
  std::filesystem::path source;  // the scene file it was read from
  GridConfig grid;
  // Where domain.grid was given, for errors about the grid type ("FILE:LINE:COLUMN", or
  // "--set domain.grid=..."); the file alone when the key is absent (the default type).
  std::string grid_type_at;
  StepParams step;
  TimeParams time;
  SeedingParams particles;
  bool sort_particles = true;  // particles reordered by cell once a frame (particles.sort_by_cell)
  std::vector<FluidRegion> fluid_regions;
  std::vector<Collider> colliders;  // solids besides the domain walls, static or moving
  WallMaterials walls;              // friction and slip of the domain walls
  int threads = 0;               // 0 = all cores
  OutputConfig output;
};

// Reads `file`, then applies each override "dotted.key=VALUE" (VALUE in YAML syntax) in order.
// Every problem throws InputError with one message naming the file, line and column, the key path
// and what was expected (overrides name "--set KEY=VALUE" instead of a line, or, where
// `override_origins[i]` is given and not empty, that text: the command-line flag the user typed,
// e.g. "--render jpg", for an override the flag stands for).
SceneConfig load_scene_config(const std::filesystem::path& file,
                              const std::vector<std::string>& overrides = {},
                              const std::vector<std::string>& override_origins = {});
// The same for the text of a scene file; `file` only names it in messages (and in source).
SceneConfig parse_scene_config(const std::string& text, const std::filesystem::path& file,
                               const std::vector<std::string>& overrides = {},
                               const std::vector<std::string>& override_origins = {});

// The fully resolved config (defaults and overrides applied) as YAML that load_scene_config
// accepts and that resolves to the same SceneConfig. Where a key's value names a rule (0 =
// automatic), a comment after it gives the value the rule gives, unless `notes` is false.
std::string resolved_scene_yaml(const SceneConfig& config, bool notes = true);

// Every key: path, type, unit, default, meaning. Printed by `tide run --schema`.
std::string scene_schema_text();

}  // namespace tide
