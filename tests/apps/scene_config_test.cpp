// Tests of apps/scene_config: defaults, every key, overrides, the resolved-YAML round trip, the
// schema text, and one test per kind of bad input (each error names file, line and key path).

#include "apps/scene_config.h"

#include <gtest/gtest.h>

#include <map>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "solvers/linear_solver_registry.h"
#include "solvers/step_params.h"

namespace tide {
namespace {

namespace fs = std::filesystem;

class SceneConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("tide_scene_config_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& text, const std::string& name = "scene.yaml") const {
    const fs::path file = dir_ / name;
    std::ofstream(file) << text;
    return file;
  }

  // The InputError message of loading `file` (a test failure if it loads).
  static std::string error_of(const fs::path& file,
                              const std::vector<std::string>& overrides = {}) {
    try {
      load_scene_config(file, overrides);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "expected InputError loading " << file;
    return "";
  }

  // Writes `text`, loads it and checks the error names the file, line and key path.
  void expect_error(const std::string& text, int line, const std::string& key_path,
                    const std::string& expected_part) const {
    const fs::path file = write(text);
    const std::string message = error_of(file);
    const std::string location = file.string() + ":" + std::to_string(line) + ":";
    EXPECT_EQ(message.rfind(location, 0), 0u) << "message: " << message;
    EXPECT_NE(message.find(": " + key_path + ": "), std::string::npos) << "message: " << message;
    EXPECT_NE(message.find(expected_part), std::string::npos) << "message: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }

  fs::path dir_;
};

void expect_same_shape(const Shape& a, const Shape& b) {
  ASSERT_EQ(a.kind(), b.kind());
  EXPECT_EQ(a.is_inverted(), b.is_inverted());
  switch (a.kind()) {
    case Shape::Kind::kBox:
      EXPECT_EQ(a.box_min(), b.box_min());
      EXPECT_EQ(a.box_max(), b.box_max());
      break;
    case Shape::Kind::kCircle:
      EXPECT_EQ(a.center(), b.center());
      EXPECT_EQ(a.radius(), b.radius());
      break;
    case Shape::Kind::kPolygon:
      EXPECT_EQ(a.vertices(), b.vertices());
      break;
    default:
      ASSERT_EQ(a.parts().size(), b.parts().size());
      for (std::size_t i = 0; i < a.parts().size(); ++i)
        expect_same_shape(a.parts()[i], b.parts()[i]);
  }
  for (double x = -1.0; x <= 3.0; x += 0.137)
    for (double y = -1.0; y <= 3.0; y += 0.173)
      EXPECT_EQ(a.signed_distance(Vec2(x, y)), b.signed_distance(Vec2(x, y))) << x << ", " << y;
}

void expect_same_solver(const LinearSolverConfig& a, const LinearSolverConfig& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.tolerance, b.tolerance);
  EXPECT_EQ(a.max_iterations, b.max_iterations);
  EXPECT_EQ(a.on_nonconvergence, b.on_nonconvergence);
  EXPECT_EQ(a.warm_start, b.warm_start);
  // Absent parameter entries mean the default: compare the values in effect.
  for (std::string_view method : linear_solver_names())
    for (const SolverParameter& p : linear_solver_parameters(method))
      EXPECT_EQ(solver_parameter(a, method, p), solver_parameter(b, method, p))
          << method << "." << p.name;
}

// Every field except `source`, exactly.
void expect_same_config(const SceneConfig& a, const SceneConfig& b) {
  EXPECT_EQ(a.grid.type, b.grid.type);
  EXPECT_EQ(a.grid.domain.min, b.grid.domain.min);
  EXPECT_EQ(a.grid.domain.max, b.grid.domain.max);
  EXPECT_EQ(a.grid.resolution, b.grid.resolution);
  EXPECT_EQ(a.step.gravity, b.step.gravity);
  EXPECT_EQ(a.step.density, b.step.density);
  EXPECT_EQ(a.step.viscosity, b.step.viscosity);
  EXPECT_EQ(a.step.transfer, b.step.transfer);
  EXPECT_EQ(a.step.flip_ratio, b.step.flip_ratio);
  EXPECT_EQ(a.step.friction, b.step.friction);
  EXPECT_EQ(a.step.min_surface_fraction, b.step.min_surface_fraction);
  EXPECT_EQ(a.step.extrapolation_layers, b.step.extrapolation_layers);
  expect_same_solver(a.step.pressure_solver, b.step.pressure_solver);
  expect_same_solver(a.step.viscosity_solver, b.step.viscosity_solver);
  EXPECT_EQ(a.time.fps, b.time.fps);
  EXPECT_EQ(a.time.frames, b.time.frames);
  EXPECT_EQ(a.time.cfl, b.time.cfl);
  EXPECT_EQ(a.time.max_substeps, b.time.max_substeps);
  EXPECT_EQ(a.particles.per_cell, b.particles.per_cell);
  EXPECT_EQ(a.particles.pattern, b.particles.pattern);
  EXPECT_EQ(a.particles.seed, b.particles.seed);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.output.dir, b.output.dir);
  EXPECT_EQ(a.output.every, b.output.every);
  EXPECT_EQ(a.output.particle_format, b.output.particle_format);
  ASSERT_EQ(a.fluid_regions.size(), b.fluid_regions.size());
  for (std::size_t i = 0; i < a.fluid_regions.size(); ++i) {
    SCOPED_TRACE("fluid_regions[" + std::to_string(i) + "]");
    EXPECT_EQ(a.fluid_regions[i].velocity, b.fluid_regions[i].velocity);
    expect_same_shape(a.fluid_regions[i].shape, b.fluid_regions[i].shape);
  }
  ASSERT_EQ(a.colliders.size(), b.colliders.size());
  for (std::size_t i = 0; i < a.colliders.size(); ++i) {
    SCOPED_TRACE("colliders[" + std::to_string(i) + "]");
    expect_same_shape(a.colliders[i].shape, b.colliders[i].shape);
    const ColliderMotion& ma = a.colliders[i].motion;
    const ColliderMotion& mb = b.colliders[i].motion;
    EXPECT_EQ(ma.velocity, mb.velocity);
    EXPECT_EQ(ma.angular_velocity, mb.angular_velocity);
    ASSERT_EQ(ma.oscillation.has_value(), mb.oscillation.has_value());
    if (ma.oscillation) {
      EXPECT_EQ(ma.oscillation->amplitude, mb.oscillation->amplitude);
      EXPECT_EQ(ma.oscillation->angle, mb.oscillation->angle);
      EXPECT_EQ(ma.oscillation->period, mb.oscillation->period);
      EXPECT_EQ(ma.oscillation->phase, mb.oscillation->phase);
    }
    EXPECT_EQ(ma.rotation_center, mb.rotation_center);
    ASSERT_EQ(ma.path.size(), mb.path.size());
    for (std::size_t k = 0; k < ma.path.size(); ++k) {
      EXPECT_EQ(ma.path[k].time, mb.path[k].time);
      EXPECT_EQ(ma.path[k].offset, mb.path[k].offset);
      EXPECT_EQ(ma.path[k].angle, mb.path[k].angle);
    }
    EXPECT_EQ(a.colliders[i].material.friction, b.colliders[i].material.friction);
    EXPECT_EQ(a.colliders[i].material.slip, b.colliders[i].material.slip);
  }
  for (std::size_t w = 0; w < 4; ++w) {
    EXPECT_EQ(a.walls[w].friction, b.walls[w].friction);
    EXPECT_EQ(a.walls[w].slip, b.walls[w].slip);
  }
  const SourceParams& sa = a.step.sources;
  const SourceParams& sb = b.step.sources;
  EXPECT_EQ(sa.max_particles, sb.max_particles);
  ASSERT_EQ(sa.sources.size(), sb.sources.size());
  for (std::size_t i = 0; i < sa.sources.size(); ++i) {
    expect_same_shape(sa.sources[i].shape, sb.sources[i].shape);
    EXPECT_EQ(sa.sources[i].velocity, sb.sources[i].velocity);
    EXPECT_EQ(sa.sources[i].rate, sb.sources[i].rate);
    EXPECT_EQ(sa.sources[i].keep_full, sb.sources[i].keep_full);
  }
  ASSERT_EQ(sa.drains.size(), sb.drains.size());
  for (std::size_t i = 0; i < sa.drains.size(); ++i) expect_same_shape(sa.drains[i], sb.drains[i]);
}

// --- Defaults, values, overrides ------------------------------------------------------------

TEST_F(SceneConfigTest, EmptyFileKeepsEveryStructDefault) {
  const SceneConfig config = load_scene_config(write(""));
  // Named: a SceneConfig{} temporary trips GCC 12's -Wmaybe-uninitialized.
  const SceneConfig defaults;
  expect_same_config(config, defaults);
  EXPECT_EQ(config.source, dir_ / "scene.yaml");
  EXPECT_EQ(config.grid_type_at, (dir_ / "scene.yaml").string());  // the default type: the file
}

TEST_F(SceneConfigTest, AbsentKeysKeepTheirDefaults) {
  const SceneConfig config = load_scene_config(
      write("fluid:\n  viscosity: 0.25\nsolver:\n  pressure:\n    tolerance: 1.0e-8\n"
            "domain: {}\nboundary:\n"));
  SceneConfig expected;
  expected.step.viscosity = 0.25;
  expected.step.pressure_solver.tolerance = 1e-8;
  expect_same_config(config, expected);
}

TEST_F(SceneConfigTest, ReadsEveryKey) {
  const SceneConfig c = load_scene_config(
      write(R"(domain: { size: [2.0, 1.5], origin: [-1, 0.5], resolution: [200, 150], grid: mac }
gravity: [0.5, -9.8]
fluid: { density: 1.0, viscosity: 0.1 }
time: { fps: 30, frames: 12, cfl: 2.5, max_substeps: 40 }
method: { transfer: flip, flip_ratio: 0.95 }
solver:
  pressure: { linear_solver: iccg, tolerance: 1e-5, max_iterations: 300, on_nonconvergence: fail, min_surface_fraction: 0.05 }
  viscosity: { linear_solver: cg, tolerance: 1e-4, max_iterations: 77, on_nonconvergence: fail }
  extrapolation: { layers: 5 }
boundary: { friction: .inf }
particles: { per_cell: 9, seed: 42, seeding: lattice }
threads: 3
fluid_regions:
  - { box: { min: [-1, 0.5], max: [0, 1] }, velocity: [1, -2] }
  - { circle: { center: [0.5, 1.0], radius: 0.25 } }
colliders:
  - { box: { min: [-1, 0.5], max: [1, 2] }, invert: true }
output: { dir: out/every_key, every: 2, particle_format: csv }
)"));
  EXPECT_EQ(c.grid.domain.min, Vec2(-1.0, 0.5));
  EXPECT_EQ(c.grid.domain.max, Vec2(1.0, 2.0));
  EXPECT_EQ(c.grid.resolution, (std::array<Index, 2>{200, 150}));
  EXPECT_EQ(c.grid.type, "mac");
  EXPECT_EQ(c.grid_type_at, (dir_ / "scene.yaml").string() + ":1:78");  // where "mac" stands
  EXPECT_EQ(c.step.gravity, Vec2(0.5, -9.8));
  EXPECT_EQ(c.step.density, 1.0);
  EXPECT_EQ(c.step.viscosity, 0.1);
  EXPECT_EQ(c.time.fps, 30.0);
  EXPECT_EQ(c.time.frames, 12);
  EXPECT_EQ(c.time.cfl, 2.5);
  EXPECT_EQ(c.time.max_substeps, 40);
  EXPECT_EQ(c.step.transfer, TransferScheme::kFlip);
  EXPECT_EQ(c.step.flip_ratio, 0.95);
  EXPECT_EQ(c.step.pressure_solver.name, "iccg");
  EXPECT_EQ(c.step.pressure_solver.tolerance, 1e-5);
  EXPECT_EQ(c.step.pressure_solver.max_iterations, 300);
  EXPECT_EQ(c.step.pressure_solver.on_nonconvergence, NonConvergencePolicy::kFail);
  EXPECT_EQ(c.step.min_surface_fraction, 0.05);
  EXPECT_EQ(c.step.viscosity_solver.name, "cg");
  EXPECT_EQ(c.step.viscosity_solver.tolerance, 1e-4);
  EXPECT_EQ(c.step.viscosity_solver.max_iterations, 77);
  EXPECT_EQ(c.step.viscosity_solver.on_nonconvergence, NonConvergencePolicy::kFail);
  EXPECT_EQ(c.step.extrapolation_layers, 5);
  EXPECT_EQ(c.step.friction, std::numeric_limits<double>::infinity());
  EXPECT_EQ(c.particles.per_cell, 9);
  EXPECT_EQ(c.particles.seed, 42u);
  EXPECT_EQ(c.particles.pattern, SeedingPattern::kLattice);
  EXPECT_EQ(c.threads, 3);
  ASSERT_EQ(c.fluid_regions.size(), 2u);
  EXPECT_EQ(c.fluid_regions[0].shape.kind(), Shape::Kind::kBox);
  EXPECT_EQ(c.fluid_regions[0].velocity, Vec2(1.0, -2.0));
  EXPECT_EQ(c.fluid_regions[1].shape.kind(), Shape::Kind::kCircle);
  EXPECT_EQ(c.fluid_regions[1].shape.radius(), 0.25);
  EXPECT_EQ(c.fluid_regions[1].velocity, Vec2::Zero());
  ASSERT_EQ(c.colliders.size(), 1u);
  EXPECT_TRUE(c.colliders[0].shape.is_inverted());
  EXPECT_TRUE(c.colliders[0].shape.contains(Vec2(5.0, 5.0)));
  EXPECT_EQ(c.output.dir, fs::path("out/every_key"));
  EXPECT_EQ(c.output.every, 2);
  EXPECT_EQ(c.output.particle_format, ParticleFormat::kCsv);
}

TEST_F(SceneConfigTest, PicSetsFlipRatioZeroAndFlipKeepsTheDefault) {
  EXPECT_EQ(load_scene_config(write("method: {transfer: pic}\n")).step.flip_ratio, 0.0);
  EXPECT_EQ(load_scene_config(write("method: {transfer: pic, flip_ratio: 0}\n")).step.flip_ratio,
            0.0);
  EXPECT_EQ(load_scene_config(write("method: {transfer: flip}\n")).step.flip_ratio,
            StepParams{}.flip_ratio);
  const SceneConfig apic = load_scene_config(write("method: {transfer: apic}\n"));
  EXPECT_EQ(apic.step.transfer, TransferScheme::kApic);
  EXPECT_EQ(apic.step.flip_ratio, 0.0);
  // The resolved scene names it, and reads back as the same scheme.
  EXPECT_NE(resolved_scene_yaml(apic).find("transfer: apic"), std::string::npos);
}

TEST_F(SceneConfigTest, OverridesApplyInOrderAndTakePrecedence) {
  const fs::path file = write(
      "fluid: {viscosity: 0.1, density: 2.0}\nmethod: {transfer: flip}\n"
      "fluid_regions: [{box: {min: [0, 0], max: [0.5, 0.5]}}]\n");
  const SceneConfig c = load_scene_config(
      file, {"fluid.viscosity=0.2", "domain.resolution=[128,128]", "fluid.viscosity=0.05",
             "method.transfer=pic", "solver.pressure.linear_solver=iccg", "time.fps = 30",
             "fluid_regions=[{circle: {center: [0.5, 0.5], radius: 0.2}, velocity: [0, 1]}]",
             "output.dir=out/x=y"});
  EXPECT_EQ(c.step.viscosity, 0.05);  // the last override wins over the earlier one and the file
  EXPECT_EQ(c.step.density, 2.0);     // the rest of the file's map is kept
  EXPECT_EQ(c.grid.resolution, (std::array<Index, 2>{128, 128}));
  EXPECT_EQ(c.step.transfer, TransferScheme::kPic);
  EXPECT_EQ(c.step.flip_ratio, 0.0);
  EXPECT_EQ(c.step.pressure_solver.name, "iccg");  // the intermediate maps were created
  EXPECT_EQ(c.step.viscosity_solver.name, LinearSolverConfig{}.name);
  EXPECT_EQ(c.time.fps, 30.0);
  ASSERT_EQ(c.fluid_regions.size(), 1u);
  EXPECT_EQ(c.fluid_regions[0].shape.kind(), Shape::Kind::kCircle);
  EXPECT_EQ(c.fluid_regions[0].velocity, Vec2(0.0, 1.0));
  EXPECT_EQ(c.output.dir, fs::path("out/x=y"));  // split at the first '='
}

TEST_F(SceneConfigTest, OverrideCanReplaceAWholeSection) {
  const SceneConfig c =
      load_scene_config(write("time: {fps: 24, frames: 3}\n"), {"time={frames: 7}", "time.cfl=3"});
  EXPECT_EQ(c.time.frames, 7);
  EXPECT_EQ(c.time.fps, TimeParams{}.fps);  // the whole map was replaced
  EXPECT_EQ(c.time.cfl, 3.0);
}

// --- Round trip -----------------------------------------------------------------------------

TEST_F(SceneConfigTest, ResolvedYamlRoundTripsEveryShapeKindExactly) {
  const fs::path file =
      write(R"(domain: { size: [0.7, 1.1], origin: [0.1, -0.3], resolution: [70, 110], grid: mac }
gravity: [0.1, -9.80665]
fluid: { density: 998.2071, viscosity: 0.0010016 }
time: { fps: 59.94, frames: 3, cfl: 0.3333333333333333, max_substeps: 17 }
method: { transfer: flip, flip_ratio: 0.97 }
solver:
  pressure: { linear_solver: iccg, tolerance: 1.0e-9, max_iterations: 4321, on_nonconvergence: fail, min_surface_fraction: 0.001 }
  viscosity: { tolerance: 3e-7, max_iterations: 12 }
  extrapolation: { layers: 4 }
boundary: { friction: 1.5, left: { friction: 0.75 }, top: { slip: no }, bottom: { slip: wall_law } }
particles: { per_cell: 16, seed: 123456789012, seeding: lattice, max_count: 12345 }
threads: 2
fluid_regions:
  - { box: { min: [0.1, -0.3], max: [0.4, 0.2] }, velocity: [0.1, -0.7] }
  - { circle: { center: [0.5, 0.5], radius: 0.123456789 } }
  - { polygon: { vertices: [[0.2, 0.1], [0.6, 0.15], [0.45, 0.6], [0.3, 0.3]] } }
  - { union: [ { box: { min: [0.1, 0.6], max: [0.3, 0.7] } }, { circle: { center: [0.6, 0.7], radius: 0.05 } } ] }
  - intersection:
      - { circle: { center: [0.4, 0.4], radius: 0.3 } }
      - { box: { min: [0.3, 0.3], max: [0.9, 0.9] } }
    velocity: [0, 2.5]
  - { difference: [ { box: { min: [0.1, -0.3], max: [0.8, 0.1] } }, { circle: { center: [0.45, -0.15], radius: 0.1 } }, { polygon: { vertices: [[0.1, -0.3], [0.2, -0.3], [0.1, -0.2]] } } ] }
colliders:
  - { box: { min: [0.1, -0.3], max: [0.8, 0.8] }, invert: true }
  - { circle: { center: [0.6, 0.2], radius: 0.05 }, invert: false }
  - { polygon: { vertices: [[0.7, 0.0], [0.8, 0.0], [0.75, 0.1]] } }
  - union:
      - { difference: [ { circle: { center: [0.3, 0.3], radius: 0.2 } }, { box: { min: [0.25, 0.25], max: [0.35, 0.35] }, invert: true } ] }
      - { intersection: [ { box: { min: [0.0, 0.0], max: [1.0, 1.0] } }, { circle: { center: [1.0, 1.0], radius: 0.5 }, invert: true } ], invert: true }
  - { box: { min: [0.2, 0.2], max: [0.3, 0.25] }, velocity: [0.5, -0.25], angular_velocity: 1.5, rotation_center: [0.25, 0.225], friction: 0.3, slip: free }
  - { circle: { center: [0.6, 0.6], radius: 0.04 }, path: [[0, 0, 0, 0], [0.5, 0.1, 0.0, 0.7], [1.25, -0.1, 0.05, -0.7]], rotation_center: [0.6, 0.6], slip: no }
  - { box: { min: [0.15, 0.4], max: [0.18, 0.6] }, velocity: [0.01, 0.0], oscillation: { amplitude: [0.03, 0.0], angle: 0.1, period: 1.2, phase: 0.5 }, rotation_center: [0.165, 0.4] }
sources:
  - { box: { min: [0.1, 0.7], max: [0.2, 0.8] }, velocity: [1.0, 0.0], rate: 0.0125 }
  - { circle: { center: [0.5, 0.7], radius: 0.05 }, velocity: [0.0, -1.5], keep_full: true }
drains:
  - { box: { min: [0.7, -0.3], max: [0.8, -0.2] } }
output: { dir: "out/round trip: #1", every: 3, particle_format: none }
)");
  // (Every region reaches outside the colliders: below y = 0 the last collider is solid, and a
  // region entirely inside colliders is an error.)
  const SceneConfig first = load_scene_config(file);
  ASSERT_EQ(first.fluid_regions.size(), 6u);
  ASSERT_EQ(first.colliders.size(), 7u);
  EXPECT_EQ(first.colliders[4].motion.angular_velocity, 1.5);
  EXPECT_EQ(first.colliders[5].motion.path.size(), 3u);
  EXPECT_EQ(first.colliders[5].material.slip, SlipCondition::kNo);
  ASSERT_TRUE(first.colliders[6].motion.oscillation.has_value());
  EXPECT_EQ(first.colliders[6].motion.oscillation->amplitude, Vec2(0.03, 0.0));
  EXPECT_EQ(first.colliders[6].motion.oscillation->phase, 0.5);
  EXPECT_FALSE(first.colliders[4].motion.oscillation.has_value());
  EXPECT_EQ(first.walls[kWallBottom].slip, SlipCondition::kWallLaw);
  EXPECT_EQ(first.step.sources.sources.size(), 2u);
  EXPECT_TRUE(first.step.sources.sources[1].keep_full);
  EXPECT_EQ(first.step.sources.drains.size(), 1u);

  const std::string yaml = resolved_scene_yaml(first);
  const SceneConfig second = load_scene_config(write(yaml, "resolved.yaml"));
  expect_same_config(first, second);
  const auto body = [](const std::string& text) { return text.substr(text.find('\n')); };
  EXPECT_EQ(body(resolved_scene_yaml(second)), body(yaml));  // stable apart from the comment

  // The domain box itself survives origin/size exactly.
  EXPECT_EQ(second.grid.domain.max, Vec2(0.1 + 0.7, -0.3 + 1.1));
}

TEST_F(SceneConfigTest, ResolvedYamlOfDefaultsRoundTripsAndNamesEveryKey) {
  const SceneConfig defaults = load_scene_config(write(""));
  const std::string yaml = resolved_scene_yaml(defaults);
  const SceneConfig struct_defaults;
  expect_same_config(load_scene_config(write(yaml, "resolved.yaml")), struct_defaults);
  for (const char* key : {"size:",
                          "origin:",
                          "resolution:",
                          "grid:",
                          "gravity:",
                          "density:",
                          "viscosity:",
                          "fps:",
                          "frames:",
                          "cfl:",
                          "max_substeps:",
                          "transfer:",
                          "flip_ratio:",
                          "linear_solver:",
                          "tolerance:",
                          "max_iterations:",
                          "on_nonconvergence:",
                          "min_surface_fraction:",
                          "layers:",
                          "friction:",
                          "per_cell:",
                          "seed:",
                          "seeding:",
                          "threads:",
                          "fluid_regions:",
                          "colliders:",
                          "dir:",
                          "every:",
                          "particle_format:"})
    EXPECT_NE(yaml.find(key), std::string::npos) << key << " missing from\n" << yaml;
}

// A key whose 0 names a rule keeps the 0 (a rerun at another CFL number or surface method
// follows the rule again) and says what the rule gave; a value given is stated alone.
TEST_F(SceneConfigTest, ResolvedYamlSaysWhatTheAutomaticValuesCameTo) {
  const auto line_of = [](const std::string& yaml, const std::string& key) {
    const std::size_t at = yaml.find("\n    " + key + ":");
    return at == std::string::npos ? std::string("(missing)")
                                   : yaml.substr(at + 5, yaml.find('\n', at + 1) - at - 5);
  };
  const SceneConfig cfl5 = load_scene_config(write("time: {cfl: 5}\n"));
  const std::string yaml = resolved_scene_yaml(cfl5);
  EXPECT_EQ(line_of(yaml, "layers"), "layers: 0  # used: 7 at cfl 5.0");
  EXPECT_EQ(line_of(yaml, "radius"), "radius: 0.0  # used: 1.2 for averaged");
  EXPECT_EQ(line_of(resolved_scene_yaml(cfl5, false), "layers"), "layers: 0");
  EXPECT_EQ(line_of(resolved_scene_yaml(cfl5, false), "radius"), "radius: 0.0");
  // What a run uses: ceil(2.5) + 2.
  EXPECT_EQ(extrapolation_layers_used(0, 2.5), 5);
  EXPECT_EQ(extrapolation_layers_used(3, 2.5), 3);

  const SceneConfig nearest = load_scene_config(write("solver: {surface: {method: nearest}}\n"));
  EXPECT_EQ(line_of(resolved_scene_yaml(nearest), "radius"),
            "radius: 0.0  # used: 0.8485 for nearest");
  const SceneConfig given =
      load_scene_config(write("solver: {extrapolation: {layers: 4}, surface: {radius: 1.5}}\n"));
  EXPECT_EQ(line_of(resolved_scene_yaml(given), "layers"), "layers: 4");
  EXPECT_EQ(line_of(resolved_scene_yaml(given), "radius"), "radius: 1.5");
  // The comments change nothing that is read back.
  expect_same_config(load_scene_config(write(yaml, "resolved.yaml")), cfl5);
}

TEST_F(SceneConfigTest, SchemaTextDocumentsEveryKeyAndTheShapeSyntax) {
  const std::string schema = scene_schema_text();
  for (const char* key : {"domain.size",
                          "domain.origin",
                          "domain.resolution",
                          "domain.grid",
                          "gravity",
                          "fluid.density",
                          "fluid.viscosity",
                          "fluid.surface_tension",
                          "time.fps",
                          "time.frames",
                          "time.cfl",
                          "time.max_substeps",
                          "method.transfer",
                          "method.flip_ratio",
                          "solver.pressure.linear_solver",
                          "solver.pressure.tolerance",
                          "solver.pressure.max_iterations",
                          "solver.pressure.on_nonconvergence",
                          "solver.pressure.min_surface_fraction",
                          "solver.viscosity.linear_solver",
                          "solver.viscosity.tolerance",
                          "solver.viscosity.max_iterations",
                          "solver.viscosity.on_nonconvergence",
                          "solver.extrapolation.layers",
                          "boundary.friction",
                          "particles.per_cell",
                          "particles.seed",
                          "particles.seeding",
                          "threads",
                          "fluid_regions",
                          "colliders",
                          "output.dir",
                          "output.every",
                          "output.particle_format"})
    EXPECT_NE(schema.find(std::string("\n") + key + " "), std::string::npos) << key;
  for (const char* part : {"box:", "circle:", "polygon:", "union:", "intersection:", "difference:",
                           "invert:", "velocity:", "kg/m^3", "Pa*s", "m/s^2"})
    EXPECT_NE(schema.find(part), std::string::npos) << part;
  for (std::string_view name : linear_solver_names())
    EXPECT_NE(schema.find(std::string(name)), std::string::npos) << name;
}

// --- Errors ---------------------------------------------------------------------------------

TEST_F(SceneConfigTest, MissingFile) {
  const fs::path file = dir_ / "no_such_scene.yaml";
  const std::string message = error_of(file);
  EXPECT_EQ(message.rfind(file.string() + ": cannot open scene file: ", 0), 0u) << message;
  EXPECT_NE(message.find("No such file"), std::string::npos) << message;
}

TEST_F(SceneConfigTest, MalformedYaml) {
  const fs::path file = write("domain:\n  size: [2.0, 2.0\n  resolution: [10, 10]\n");
  const std::string message = error_of(file);
  EXPECT_EQ(message.rfind(file.string() + ":", 0), 0u) << message;
  EXPECT_NE(message.find("malformed YAML"), std::string::npos) << message;
  EXPECT_NE(message.find(":3:"), std::string::npos) << message;  // where yaml-cpp notices it
  EXPECT_EQ(message.find("tab"), std::string::npos) << message;
  // A tab in the indentation: yaml-cpp's message does not say so, the hint does (and a blank
  // line of tabs before it is no indentation).
  const std::string tabbed = error_of(
      write("time: {frames: 5}\n\t\nfluid_regions:\n  - box: {min: [0, 0], max: [0.5, 0.5]}\n"
            "\tvelocity: [1, 0]\n"));
  EXPECT_NE(tabbed.find("malformed YAML"), std::string::npos) << tabbed;
  EXPECT_NE(tabbed.find("(line 5 indents with a tab; YAML indents with spaces only)"),
            std::string::npos)
      << tabbed;
  // A tab before a comment is legal YAML and no cause of a later error.
  const std::string commented =
      error_of(write("time: {frames: 5}\n\t# a comment\nfluid_regions: [\n"));
  EXPECT_NE(commented.find("malformed YAML"), std::string::npos) << commented;
  EXPECT_EQ(commented.find("tab"), std::string::npos) << commented;
}

TEST_F(SceneConfigTest, TopLevelMustBeAMap) {
  const fs::path file = write("- 1\n- 2\n");
  EXPECT_NE(error_of(file).find("expected a map of: domain"), std::string::npos);
}

TEST_F(SceneConfigTest, UnknownKeySuggestsTheNearestValidKey) {
  expect_error("solver:\n  pressure:\n    tolerance: 1e-6\n    tolerence: 1e-7\n", 4,
               "solver.pressure.tolerence", "unknown key; did you mean 'tolerance'?");
  expect_error("fluid:\n  densty: 1.0\n", 2, "fluid.densty", "did you mean 'density'?");
  expect_error("frobnicate: 1\n", 1, "frobnicate", "unknown key; expected one of: domain,");
}

TEST_F(SceneConfigTest, PerMethodSolverParametersNestUnderTheMethod) {
  // Read into config.parameters["method.name"]; the resolved YAML writes every declared
  // parameter of every method and reads back to the same values.
  const SceneConfig c = load_scene_config(write(
      "solver:\n  pressure:\n    linear_solver: cholmod\n    warm_start: false\n"
      "    mic0: {tuning: 0.9, blocks: 2}\n    cholmod: {fixed_pattern: true}\n"));
  EXPECT_FALSE(c.step.pressure_solver.warm_start);
  EXPECT_TRUE(c.step.viscosity_solver.warm_start);
  const std::map<std::string, double> want{
      {"mic0.tuning", 0.9}, {"mic0.blocks", 2.0}, {"cholmod.fixed_pattern", 1.0}};
  EXPECT_EQ(c.step.pressure_solver.parameters, want);
  const std::string yaml = resolved_scene_yaml(c);
  EXPECT_NE(yaml.find("      tuning: 0.9\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("      safety: 0.25\n"), std::string::npos) << yaml;  // the default, written
  const SceneConfig again = load_scene_config(write(yaml, "resolved.yaml"));
  EXPECT_EQ(again.step.pressure_solver.parameters.at("mic0.tuning"), 0.9);
  EXPECT_EQ(again.step.pressure_solver.parameters.at("cholmod.fixed_pattern"), 1.0);
  EXPECT_EQ(again.step.pressure_solver.parameters.at("mic0.safety"), 0.25);
}

TEST_F(SceneConfigTest, UnknownOrBadSolverParametersNameTheKeyAndTheValidOnes) {
  expect_error("solver:\n  pressure:\n    mic0:\n      tunning: 0.9\n", 4,
               "solver.pressure.mic0.tunning", "(expected one of: tuning, safety, blocks, twisted)");
  expect_error("solver:\n  viscosity:\n    cholmod: {ordering: amd}\n", 3,
               "solver.viscosity.cholmod.ordering",
               "unknown key; expected one of: supernodal, fixed_pattern");
  expect_error("solver:\n  pressure:\n    mic0: {tuning: 1.5}\n", 3, "solver.pressure.mic0.tuning",
               "expected a number in [0.0, 1.0]");
  expect_error("solver:\n  pressure:\n    mic0: {blocks: 0.5}\n", 3, "solver.pressure.mic0.blocks",
               "expected an integer");
  expect_error("solver:\n  pressure:\n    cholmod: {supernodal: 1}\n", 3,
               "solver.pressure.cholmod.supernodal", "expected true or false");
}

TEST_F(SceneConfigTest, DuplicateKey) {
  expect_error("time:\n  fps: 30\n  fps: 60\n", 3, "time.fps", "duplicate key");
}

TEST_F(SceneConfigTest, WrongTypes) {
  expect_error("fluid:\n  density: heavy\n", 2, "fluid.density", "got 'heavy'; expected a number");
  expect_error("fluid:\n  density: \"1.0\"\n", 2, "fluid.density", "expected a number");
  expect_error("gravity: [0, -9.8, 0]\n", 1, "gravity", "expected a list of 2 numbers");
  expect_error("gravity: [0, down]\n", 1, "gravity[1]", "expected a number");
  expect_error("domain:\n  size: 2\n", 2, "domain.size", "expected a list of 2 numbers");
  expect_error("time: 5\n", 1, "time", "expected a map of: fps, frames, cfl, max_substeps");
  expect_error("time:\n  frames: 2.0\n", 2, "time.frames", "expected an integer");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.1}, invert: maybe}\n", 2,
               "colliders[0].invert", "expected true or false");
  expect_error("fluid_regions: {box: {min: [0, 0], max: [1, 1]}}\n", 1, "fluid_regions",
               "expected a list of shapes");
  expect_error("output:\n  dir:\n", 2, "output.dir", "expected a string");
}

TEST_F(SceneConfigTest, ResolutionMustBePositiveIntegers) {
  expect_error("domain:\n  size: [2, 2]\n  resolution: [-10, 10]\n", 3, "domain.resolution[0]",
               "expected an integer >= 1");
  expect_error("domain:\n  resolution: [10, 0]\n", 2, "domain.resolution[1]",
               "expected an integer >= 1");
  expect_error("domain:\n  resolution: [2.5, 10]\n", 2, "domain.resolution[0]",
               "got '2.5'; expected an integer");
  expect_error("domain:\n  resolution: [10]\n", 2, "domain.resolution", "a list of 2 integers");
}

TEST_F(SceneConfigTest, ValuesOutOfRange) {
  expect_error("time:\n  fps: 60\n  cfl: 0\n", 3, "time.cfl", "expected a number > 0");
  expect_error("fluid:\n  viscosity: -0.1\n", 2, "fluid.viscosity", "expected a viscosity >= 0");
  expect_error("fluid:\n  surface_tension: -0.07\n", 2, "fluid.surface_tension",
               "expected a surface tension >= 0");
  expect_error("fluid:\n  density: -1000\n", 2, "fluid.density", "expected a density > 0");
  expect_error("domain:\n  size: [2, -1]\n", 2, "domain.size[1]", "expected a size > 0");
  expect_error("solver:\n  pressure: {tolerance: 1.5}\n", 2, "solver.pressure.tolerance",
               "expected a number in (0, 1)");
  expect_error("particles:\n  per_cell: 5\n", 2, "particles.per_cell", "perfect square");
  expect_error("method:\n  flip_ratio: 1.2\n", 2, "method.flip_ratio", "in [0, 1]");
  expect_error("boundary:\n  friction: -.inf\n", 2, "boundary.friction", "expected a finite");
  expect_error("time:\n  fps: .inf\n", 2, "time.fps", "expected a finite number");
  expect_error("threads: -1\n", 1, "threads", "expected an integer >= 0");
}

TEST_F(SceneConfigTest, UnknownNames) {
  std::string schemes;  // every scheme the build has, in their order (a new one joins the list)
  for (std::string_view name : kTransferSchemeNames)
    schemes += (schemes.empty() ? "" : ", ") + std::string(name);
  expect_error("method:\n  transfer: apic2\n", 2, "method.transfer",
               "got 'apic2'; expected one of: " + schemes + " (did you mean 'apic'?)");
  expect_error("domain:\n  grid: hexagonal\n", 2, "domain.grid", "expected one of: mac");
  const fs::path file = write("solver:\n  viscosity:\n    linear_solver: gauss_seidel\n");
  const std::string message = error_of(file);
  EXPECT_EQ(message.rfind(file.string() + ":3:", 0), 0u) << message;
  EXPECT_NE(message.find("solver.viscosity.linear_solver: got 'gauss_seidel'; expected one of: "),
            std::string::npos)
      << message;
  for (std::string_view name : linear_solver_names())
    EXPECT_NE(message.find(std::string(name)), std::string::npos) << message;
}

TEST_F(SceneConfigTest, ContradictoryTransferSettings) {
  expect_error("method:\n  transfer: pic\n  flip_ratio: 0.5\n", 3, "method.flip_ratio",
               "contradicts method.transfer: pic");
  expect_error("method:\n  transfer: apic\n  flip_ratio: 1\n", 3, "method.flip_ratio",
               "contradicts method.transfer: apic");
}

// The file's flip_ratio belongs to the file's scheme: --set method.transfer to another scheme
// drops it (a FLIP run's scene.yaml says flip_ratio 1, a PIC run's 0), while one given by an
// override too is kept and checked, and an override to the same scheme keeps the file's blend.
TEST_F(SceneConfigTest, AnOverrideToAnotherSchemeDropsTheFilesFlipRatio) {
  const fs::path blend = write("method: {transfer: flip, flip_ratio: 0.95}\n", "blend.yaml");
  const SceneConfig pic = load_scene_config(blend, {"method.transfer=pic"});
  EXPECT_EQ(pic.step.transfer, TransferScheme::kPic);
  EXPECT_EQ(pic.step.flip_ratio, 0.0);
  EXPECT_EQ(load_scene_config(blend, {"method.transfer=apic"}).step.transfer,
            TransferScheme::kApic);
  EXPECT_EQ(load_scene_config(blend, {"method.transfer=flip"}).step.flip_ratio, 0.95);
  EXPECT_NE(error_of(blend, {"method.flip_ratio=0.5", "method.transfer=pic"})
                .find("--set method.flip_ratio=0.5: method.flip_ratio: flip_ratio 0.5 "
                      "contradicts method.transfer: pic"),
            std::string::npos);
  // The resolved scene of a PIC run, rerun as FLIP, is FLIP with the default blend, not PIC.
  const fs::path resolved = write(
      resolved_scene_yaml(load_scene_config(write("method: {transfer: pic}\n", "pic.yaml"))),
      "resolved.yaml");
  const SceneConfig flip = load_scene_config(resolved, {"method.transfer=flip"});
  EXPECT_EQ(flip.step.transfer, TransferScheme::kFlip);
  EXPECT_EQ(flip.step.flip_ratio, StepParams{}.flip_ratio);
  // A file without method.transfer is the default scheme, FLIP: --set it to flip changes nothing.
  EXPECT_EQ(load_scene_config(write("method: {flip_ratio: 0.9}\n"), {"method.transfer=flip"})
                .step.flip_ratio,
            0.9);
}

TEST_F(SceneConfigTest, BadShapes) {
  expect_error(
      "fluid_regions:\n  - {box: {min: [0, 0], max: [1, 1]}}\n"
      "  - {circle: {center: [1, 1], radius: -0.5}}\n",
      3, "fluid_regions[1].circle.radius", "expected a radius > 0");
  expect_error("colliders:\n  - box: {min: [1, 0], max: [0.5, 1]}\n", 2, "colliders[0].box",
               "expected min < max");
  expect_error("fluid_regions:\n  - {sphere: {center: [1, 1], radius: 0.5}}\n", 2,
               "fluid_regions[0].sphere", "unknown key");
  expect_error("fluid_regions:\n  - {circel: {center: [1, 1], radius: 0.5}}\n", 2,
               "fluid_regions[0].circel", "did you mean 'circle'?");
  expect_error(
      "fluid_regions:\n  - box: {min: [0, 0], max: [1, 1]}\n    circle: {center: [1, 1], "
      "radius: 0.5}\n",
      3, "fluid_regions[0].circle", "expected exactly one shape key");
  expect_error("fluid_regions:\n  - {velocity: [1, 0]}\n", 2, "fluid_regions[0]", "no shape key");
  expect_error("colliders:\n  - union: [{circle: {center: [1, 1], radius: 0.5}, velocity: [1, 0]}]\n",
               2, "colliders[0].union[0].velocity", "not to a part of a combination");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5}, velocity: [1, 0],\n"
               "     path: [[0, 0, 0, 0], [1, 1, 0, 0]]}\n",
               3, "colliders[0].path", "either a path or velocity");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5}, path: [[0, 0, 0, 0], [0, 1, 0, 0]]}\n",
               2, "colliders[0].path[1][0]", "strictly increasing");
  expect_error(
      "colliders:\n  - polygon: {vertices: [[0.6, 0], [0.95, 0.3], [0.95, 0], [0.6, 0.1]]}\n", 2,
      "colliders[0].polygon", "not simple: the edge from vertex 0");
  // An oscillation needs its period, a positive one, and known keys; not beside a path.
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5}, oscillation: {amplitude: [0.1, 0]}}\n",
               2, "colliders[0].oscillation", "period required");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5},\n"
               "     oscillation: {amplitude: [0.1, 0], period: 0}}\n",
               3, "colliders[0].oscillation.period", "a period > 0");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5},\n"
               "     oscillation: {amplitude: [0.1, 0], period: 1e-310}}\n",
               3, "colliders[0].oscillation.period", "a period > 0");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5},\n"
               "     oscillation: {amplitude: [0.1, 0], period: 1, frequency: 2}}\n",
               3, "colliders[0].oscillation.frequency", "unknown key");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5}, oscillation: {period: 1},\n"
               "     path: [[0, 0, 0, 0], [1, 1, 0, 0]]}\n",
               3, "colliders[0].path", "either a path or velocity/angular_velocity/oscillation");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5},\n"
               "     oscillation: {angle: 0.2, period: 1}}\n",
               3, "colliders[0].oscillation", "the point the collider turns about");
  // A keyframe of the wrong length is named as such; a turning collider needs its centre.
  expect_error(
      "colliders:\n  - {circle: {center: [1, 1], radius: 0.5}, path: [[0, 0, 0], [1, 1, 0]]}\n", 2,
      "colliders[0].path[0]", "a keyframe of 4 numbers [t, dx, dy, angle]");
  expect_error("colliders:\n  - {box: {min: [0.4, 0.4], max: [0.6, 0.5]}, angular_velocity: 1.0}\n",
               2, "colliders[0].angular_velocity", "rotation_center: [x, y] (m) beside it");
  expect_error(
      "colliders:\n  - {circle: {center: [1, 1], radius: 0.5},\n"
      "     path: [[0, 0, 0, 0], [1, 0, 0, 0], [2, 0, 0, 0.5]]}\n",
      3, "colliders[0].path[2][3]", "the point the collider turns about");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5}, slip: partial}\n", 2,
               "colliders[0].slip", "expected one of: free, no");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5}, slip: wall_law}\n", 2,
               "colliders[0].slip", "wall_law is for the domain walls");
  expect_error("colliders:\n  - {circle: {center: [1, 1], radius: 0.5}, friction: 2, slip: no}\n",
               2, "colliders[0].slip", "the friction would be ignored");
  expect_error("boundary:\n  bottom: {slip: no, friction: 2}\n", 2, "boundary.bottom.slip",
               "the friction would be ignored");
  expect_error("fluid: {viscosity: 0}\nboundary:\n  bottom: {slip: wall_law}\n", 3,
               "boundary.bottom.slip", "expected fluid.viscosity > 0");
  expect_error("fluid: {viscosity: 1e-3}\nboundary:\n  bottom: {slip: wall_law, friction: 0.5}\n",
               3, "boundary.bottom.slip", "the law of the wall replaces the friction law");
  expect_error("fluid: {viscosity: 1e-3}\nboundary:\n  friction: .inf\n  top: {slip: wall_law}\n",
               4, "boundary.top.slip", "expected a finite boundary.friction with wall_law");
  expect_error("sources:\n  - {circle: {center: [1, 1], radius: 0.5}, velocity: [1, 0]}\n", 2,
               "sources[0]", "rate: r [m^2/s] or keep_full: true");
  expect_error("sources:\n  - {box: {min: [0, 0], max: [1, 1]}, invert: true, rate: 1}\n", 2,
               "sources[0]", "a bounded shape");
  expect_error("sources:\n  - {box: {min: [0, 0], max: [1, 1]}, rate: 1, keep_full: true}\n", 2,
               "sources[0].rate", "either rate or keep_full");
  expect_error("boundary:\n  left: {friction: -1}\n", 2, "boundary.left.friction",
               "a number >= 0, .inf or ~");
  expect_error("particles:\n  max_count: -5\n", 2, "particles.max_count", "an integer >= 0");
  expect_error("fluid_regions:\n  - circle: {center: [1, 1]}\n", 2, "fluid_regions[0].circle",
               "missing key 'radius'");
  expect_error("fluid_regions:\n  - polygon: {vertices: [[0, 0], [1, 0]]}\n", 2,
               "fluid_regions[0].polygon.vertices", "at least 3 vertices");
  expect_error(
      "colliders:\n  - union:\n      - {box: {min: [0, 0], max: [1, 1]}}\n"
      "      - {circle: {center: [1, 1], radius: 0}}\n",
      4, "colliders[0].union[1].circle.radius", "expected a radius > 0");
  expect_error("colliders:\n  - difference: [{box: {min: [0, 0], max: [1, 1]}}]\n", 2,
               "colliders[0].difference", "at least 2 shape(s)");
  // The factory's own check (collinear vertices), located by the parser.
  expect_error("fluid_regions:\n  - polygon: {vertices: [[0, 0], [1, 1], [2, 2]]}\n", 2,
               "fluid_regions[0].polygon", "bad shape: ");
}

TEST_F(SceneConfigTest, FluidRegionOutsideTheDomain) {
  expect_error(
      "domain: {size: [1, 1]}\nfluid_regions:\n  - {box: {min: [0, 0], max: [0.5, 0.5]}}\n"
      "  - {circle: {center: [3, 3], radius: 0.5}}\n",
      4, "fluid_regions[1]", "lies outside the domain");
  // Unbounded (inverted) regions and colliders are fine; so is no region. A bounded collider
  // outside the domain does nothing and is an error (tests/apps/bad_scene_table_test.cpp).
  EXPECT_NO_THROW(load_scene_config(
      write("domain: {size: [1, 1]}\nfluid_regions:\n  - {circle: {center: [3, 3], radius: 0.5}, "
            "invert: true}\ncolliders:\n  - {circle: {center: [3, 3], radius: 4.0}, invert: "
            "true}\n")));
  EXPECT_TRUE(load_scene_config(write("fluid_regions: []\n")).fluid_regions.empty());
}

TEST_F(SceneConfigTest, BadOverrides) {
  const fs::path file = write("fluid: {viscosity: 0.1}\n");
  // One element of a list cannot be set: the message says to give the whole list.
  EXPECT_EQ(error_of(file, {"fluid_regions[0].box.max=[0.3,0.3]"}),
            "--set fluid_regions[0].box.max=[0.3,0.3]: fluid_regions[0].box.max: an override sets "
            "a whole key, not one element of its value; expected fluid_regions=VALUE with the "
            "whole value (every element)");
  EXPECT_EQ(error_of(file, {"fluid.viscosity[0]=1"}),
            "--set fluid.viscosity[0]=1: fluid.viscosity[0]: an override sets a whole key, not "
            "one element of its value; expected fluid.viscosity=VALUE with the whole value");
  EXPECT_EQ(error_of(file, {"method[0].transfer=pic"}),
            "--set method[0].transfer=pic: method[0].transfer: method is a section, not a list; "
            "expected method.KEY=VALUE");
  std::string message = error_of(file, {"fluid.viscosity"});
  EXPECT_EQ(message.rfind("--set fluid.viscosity: malformed override; expected KEY=VALUE", 0), 0u)
      << message;

  message = error_of(file, {"time.fps=30", "fluid.viscosty=1"});
  EXPECT_EQ(message.rfind("--set fluid.viscosty=1: fluid.viscosty: unknown key; did you mean "
                          "'viscosity'?",
                          0),
            0u)
      << message;

  message = error_of(file, {"domain.size.x=3"});
  EXPECT_EQ(message.rfind("--set domain.size.x=3: ", 0), 0u) << message;

  message = error_of(file, {"=3"});
  EXPECT_EQ(message.rfind("--set =3: ", 0), 0u) << message;

  message = error_of(file, {"domain.resolution=[1, 2"});
  EXPECT_EQ(message.rfind("--set domain.resolution=[1, 2: domain.resolution: malformed value", 0),
            0u)
      << message;

  // Type and range errors in overridden values name the override, not a line of the file.
  message = error_of(file, {"fluid.viscosity=-0.05"});
  EXPECT_EQ(message.rfind("--set fluid.viscosity=-0.05: fluid.viscosity: ", 0), 0u) << message;
  EXPECT_NE(message.find("expected a viscosity >= 0"), std::string::npos) << message;

  message = error_of(file, {"domain.resolution=[128, 2.5]"});
  EXPECT_EQ(message.rfind("--set domain.resolution=[128, 2.5]: domain.resolution[1]: ", 0), 0u)
      << message;

  message = error_of(file, {"fluid_regions=[{circle: {center: [0.5, 0.5], radius: -1}}]"});
  EXPECT_NE(message.find("--set fluid_regions=[{circle: {center: [0.5, 0.5], radius: -1}}]: "
                         "fluid_regions[0].circle.radius: "),
            std::string::npos)
      << message;

  // A later override of the same key replaces the bad one.
  EXPECT_EQ(load_scene_config(file, {"fluid.viscosity=abc", "fluid.viscosity=0.3"}).step.viscosity,
            0.3);
}

TEST_F(SceneConfigTest, ErrorsInTheFileStillNameTheFileBesideOverrides) {
  const fs::path file = write("fluid:\n  viscosity: 0.1\n  density: -1\n");
  const std::string message = error_of(file, {"fluid.viscosity=0.2"});
  EXPECT_EQ(message.rfind(file.string() + ":3:", 0), 0u) << message;
  EXPECT_NE(message.find("fluid.density"), std::string::npos) << message;
}

}  // namespace
}  // namespace tide

namespace tide {
namespace {

// Every bundled scene loads: a typo in a shipped config is caught here, not by a user.
TEST(BundledScenes, EveryConfigLoads) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(std::string(TIDE_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW({
      const SceneConfig c = load_scene_config(entry.path(), {});
      EXPECT_GT(c.grid.resolution[0], 0);
    });
    ++count;
  }
  EXPECT_GE(count, 7);
}

}  // namespace
}  // namespace tide
