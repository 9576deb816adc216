// Checkpoints (apps/checkpoint.h): a simulation restored from one continues bit-for-bit as if it
// had never stopped, for every pressure solver, with viscosity and with PIC; and a checkpoint
// that is damaged in any way (magic, version, sizes, checksums, records) or that belongs to
// another scene is refused with a message saying why, never partly used.

#include "apps/checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "apps/simulation.h"
#include "apps/text_util.h"
#include "core/checksum.h"

namespace tide {
namespace {

namespace fs = std::filesystem;

SceneConfig small_scene(std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(), "domain.resolution=[24,24]");
  return load_scene_config(std::string(TIDE_SOURCE_DIR) + "/configs/dam_break.yaml", overrides);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "(no CheckpointError)";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Everything a frame's outputs and the next frame depend on, compared bit for bit.
void expect_same_state(const Simulation& a, const Simulation& b) {
  ASSERT_EQ(a.frame(), b.frame());
  const SimState& s = a.state();
  const SimState& t = b.state();
  EXPECT_EQ(std::memcmp(&s.time, &t.time, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&s.cfl_speed, &t.cfl_speed, sizeof(double)), 0);
  ASSERT_EQ(s.particles.size(), t.particles.size());
  std::size_t differing = 0;
  for (std::size_t p = 0; p < s.particles.size(); ++p)
    if (s.particles.position[p] != t.particles.position[p] ||
        s.particles.velocity[p] != t.particles.velocity[p])
      ++differing;
  EXPECT_TRUE(s.particles.affine == t.particles.affine) << "APIC's C_p differ";
  EXPECT_EQ(differing, 0u) << "particles differ";
  EXPECT_TRUE(s.face_velocity == t.face_velocity);
  EXPECT_TRUE(s.cell_pressure == t.cell_pressure);
}

// ---------------------------------------------------------------------------------------------
// Round trip and bit-for-bit continuation

TEST(Checkpoint, EncodeDecodeRoundTripsEveryStateMember) {
  Simulation sim(small_scene());
  for (int f = 0; f < 3; ++f) sim.advance_frame();
  const std::string bytes = encode_checkpoint(scene_fingerprint(sim.config()), sim.frame(), 42,
                                              sim.state());
  EXPECT_EQ(bytes.substr(0, 8), "TIDECKPT");
  const Checkpoint c = decode_checkpoint(bytes);
  EXPECT_EQ(c.frame, 3);
  EXPECT_EQ(c.substeps, 42);
  EXPECT_EQ(c.scene, scene_fingerprint(sim.config()));
  EXPECT_EQ(c.state.time, sim.state().time);
  EXPECT_EQ(c.state.cfl_speed, sim.state().cfl_speed);
  EXPECT_TRUE(c.state.particles.position == sim.state().particles.position);
  EXPECT_TRUE(c.state.particles.velocity == sim.state().particles.velocity);
  EXPECT_TRUE(c.state.face_velocity == sim.state().face_velocity);
  EXPECT_TRUE(c.state.cell_pressure == sim.state().cell_pressure);
  EXPECT_TRUE(c.state.liquid_phi == sim.state().liquid_phi);
  EXPECT_NO_THROW(check_checkpoint_fits(c, sim));
  // The size is the state's: 40 header bytes, the particle arrays, three grid fields, and a
  // few dozen bytes of record headers and scalars.
  std::size_t data = 8 * (static_cast<std::size_t>(sim.grid().num_faces()) +
                          2 * static_cast<std::size_t>(sim.grid().num_cells()));
  Particles::for_each_array(sim.state().particles, [&](const char*, const auto& array) {
    data += array.size() * sizeof(array[0]);
  });
  EXPECT_GT(bytes.size(), data + kCheckpointHeaderBytes);
  EXPECT_LT(bytes.size(), data + kCheckpointHeaderBytes + 600);
}

class CheckpointResume : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(CheckpointResume, RestoredSimulationContinuesBitForBit) {
  const SceneConfig config = small_scene(GetParam());
  Simulation uninterrupted(config);
  Simulation first_half(config);
  // (kinetic energy, pressure iterations) of each frame after the checkpoint.
  std::vector<std::pair<double, long>> reference_stats, resumed_stats;
  for (int f = 0; f < 16; ++f) {
    const FrameReport r = uninterrupted.advance_frame();
    if (f >= 8)
      reference_stats.emplace_back(uninterrupted.measure().kinetic_energy, r.pressure_iterations);
  }
  for (int f = 0; f < 8; ++f) first_half.advance_frame();
  const std::string bytes = encode_checkpoint(scene_fingerprint(config), first_half.frame(), 0,
                                              first_half.state());
  // A new process would start from the scene, seed frame 0, then restore.
  Simulation resumed(config);
  Checkpoint c = decode_checkpoint(bytes);
  check_checkpoint_fits(c, resumed);
  resumed.restore(c.frame, std::move(c.state));
  for (int f = 8; f < 16; ++f) {
    const FrameReport r = resumed.advance_frame();
    resumed_stats.emplace_back(resumed.measure().kinetic_energy, r.pressure_iterations);
  }
  expect_same_state(uninterrupted, resumed);
  EXPECT_EQ(reference_stats, resumed_stats) << "the stats of frames 9-16 differ";
}

// Every pressure solver (each keeps work arrays between calls: none may carry state that a
// resumed run lacks), viscosity with PIC, a cold-started pressure solve with a FLIP blend, and
// APIC (its C_p are state too).
const std::vector<std::vector<std::string>> kResumeCases{
    {"solver.pressure.linear_solver=mic0"},
    {"solver.pressure.linear_solver=cg"},
    {"solver.pressure.linear_solver=mgpcg"},
    {"solver.pressure.linear_solver=cholmod"},
    {"fluid.viscosity=0.5", "method.transfer=pic"},
    {"solver.pressure.warm_start=false", "method.flip_ratio=0.9"},
    {"method.transfer=apic"},
    // A moving collider, a rate source and a drain: the sources' random stream and volume
    // accounts are state too.
    {"sources=[{box: {min: [0.0, 1.2], max: [0.2, 1.5]}, velocity: [2.0, 0.0], rate: 0.1}]",
     "drains=[{box: {min: [1.8, 0.0], max: [2.0, 0.5]}}]",
     "colliders=[{box: {min: [1.2, 0.2], max: [1.4, 0.6]}, angular_velocity: 2.0, "
     "rotation_center: [1.3, 0.4]}]"},
    // A keyframed collider fast at t = 0 (10 m/s for 0.01 s) and at rest after: a resumed run
    // that paced its first substep by the solids of t = 0 took a far shorter step than the
    // uninterrupted one (found by a review; the geometry is state of the time, not the scene).
    {"colliders=[{box: {min: [1.5, 0.0], max: [1.6, 0.3]}, "
     "path: [[0, 0, 0, 0], [0.01, 0.1, 0, 0], [100, 0.1, 0, 0]]}]"}};

std::string resume_case_name(const ::testing::TestParamInfo<std::vector<std::string>>& info) {
  static const char* names[] = {"Mic0", "Cg", "Mgpcg", "Cholmod", "ViscousPic", "ColdStartBlend", "Apic",
                                "SourceDrainMovingCollider", "FastStartingKeyframedCollider"};
  return names[info.index];
}

INSTANTIATE_TEST_SUITE_P(Scenes, CheckpointResume, ::testing::ValuesIn(kResumeCases),
                         resume_case_name);

// The test above can fail: a checkpoint without the warm-start pressure or the CFL speed of the
// next substep (both carried from one substep to the next) does not continue bit-for-bit.
TEST(Checkpoint, WithoutTheCarriedPressureOrCflSpeedTheContinuationDiffers) {
  // A small CFL number, so that the substeps after frame 8 depend on the speed.
  const SceneConfig config = small_scene({"time.cfl=0.25"});
  Simulation uninterrupted(config);
  for (int f = 0; f < 11; ++f) uninterrupted.advance_frame();
  Simulation first_half(config);
  for (int f = 0; f < 8; ++f) first_half.advance_frame();
  const std::string bytes = encode_checkpoint(scene_fingerprint(config), 8, 0, first_half.state());
  for (const char* dropped : {"cell_pressure", "cfl_speed"}) {
    Checkpoint c = decode_checkpoint(bytes);
    if (std::string(dropped) == "cell_pressure")
      c.state.cell_pressure.setZero();
    else
      c.state.cfl_speed = 0.0;
    Simulation resumed(config);
    resumed.restore(c.frame, std::move(c.state));
    for (int f = 0; f < 3; ++f) resumed.advance_frame();
    EXPECT_FALSE(resumed.state().particles.position == uninterrupted.state().particles.position)
        << "without " << dropped;
  }
}

TEST(Checkpoint, FingerprintIgnoresOutputLengthAndThreadsOnly) {
  const std::uint64_t base = scene_fingerprint(small_scene());
  EXPECT_EQ(scene_fingerprint(small_scene({"time.frames=7", "threads=3", "output.dir=elsewhere",
                                           "output.every=5", "output.checkpoint_every=2"})),
            base);
  EXPECT_NE(scene_fingerprint(small_scene({"fluid.viscosity=0.1"})), base);
  EXPECT_NE(scene_fingerprint(small_scene({"time.cfl=2.0"})), base);
  EXPECT_NE(scene_fingerprint(small_scene({"particles.seed=2"})), base);
}

// The comments scene.yaml adds on what an automatic 0 came to follow from the keys, and stay out
// of the fingerprint: checkpoints written before they were added (07c02dd) resume. The hash is of
// the resolved text without them, with the keys above left out.
TEST(Checkpoint, FingerprintReadsTheResolvedSceneWithoutItsComments) {
  const SceneConfig config = small_scene({"time.cfl=5"});
  SceneConfig physics = config;
  physics.source.clear();
  physics.time.frames = 0;
  physics.threads = 0;
  physics.output = OutputConfig{};
  const std::string with_comments = resolved_scene_yaml(physics);
  ASSERT_NE(with_comments.find("# used: 7 at cfl 5.0"), std::string::npos) << with_comments;
  EXPECT_EQ(scene_fingerprint(config), xxhash64(resolved_scene_yaml(physics, false)));
  EXPECT_NE(scene_fingerprint(config), xxhash64(with_comments));
}

// ---------------------------------------------------------------------------------------------
// Damaged files

class DamagedCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    sim_ = std::make_unique<Simulation>(small_scene());
    sim_->advance_frame();
    good_ = encode_checkpoint(scene_fingerprint(sim_->config()), 1, 3, sim_->state());
  }
  std::string refused(const std::string& bytes) const {
    return message_of([&] { decode_checkpoint(bytes); });
  }
  std::unique_ptr<Simulation> sim_;
  std::string good_;
};

TEST_F(DamagedCheckpoint, BadMagicIsRefused) {
  std::string bad = good_;
  bad[3] = 'X';
  EXPECT_TRUE(contains(refused(bad), "not a Tide checkpoint")) << refused(bad);
  EXPECT_TRUE(contains(refused(""), "not a Tide checkpoint"));
  EXPECT_TRUE(contains(refused("<?xml version=\"1.0\"?>"), "not a Tide checkpoint"));
}

TEST_F(DamagedCheckpoint, AnotherVersionIsRefusedNamingBoth) {
  std::string bad = good_;
  const std::uint32_t version = 2;
  std::memcpy(bad.data() + 8, &version, 4);
  // Rewrite the header checksum, as a future Tide would have written it.
  const std::uint64_t h = xxhash64(std::string_view(bad).substr(0, 32));
  std::memcpy(bad.data() + 32, &h, 8);
  EXPECT_EQ(refused(bad), "format version 2, this Tide reads version 1");
}

TEST_F(DamagedCheckpoint, EveryTruncationIsRefused) {
  for (std::size_t n : {std::size_t{0}, std::size_t{7}, std::size_t{8}, std::size_t{39},
                        std::size_t{40}, std::size_t{41}, good_.size() / 2, good_.size() - 8,
                        good_.size() - 1}) {
    const std::string msg = refused(good_.substr(0, n));
    EXPECT_TRUE(contains(msg, "truncated") || contains(msg, "not a Tide checkpoint"))
        << n << " bytes: " << msg;
  }
  EXPECT_TRUE(contains(refused(good_.substr(0, good_.size() - 1)), "truncated: the header announces"));
  EXPECT_TRUE(contains(refused(good_ + "x"), "1 bytes after the payload"));
}

TEST_F(DamagedCheckpoint, AFlippedBitAnywhereIsRefused) {
  // Every header byte, and payload bytes spread over the file.
  std::vector<std::size_t> offsets;
  for (std::size_t i = 0; i < kCheckpointHeaderBytes; ++i) offsets.push_back(i);
  for (std::size_t i = kCheckpointHeaderBytes; i < good_.size(); i += 97) offsets.push_back(i);
  offsets.push_back(good_.size() - 1);
  for (std::size_t i : offsets) {
    std::string bad = good_;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    const std::string msg = refused(bad);
    EXPECT_FALSE(contains(msg, "no CheckpointError")) << "byte " << i;
    if (i >= kCheckpointHeaderBytes) {
      EXPECT_TRUE(contains(msg, "corrupt payload (checksum")) << msg;
    }
  }
}

// Payloads with correct checksums but broken records: what a buggy writer or a future version
// could produce. Records are built by hand here, in the layout of apps/checkpoint.h.
std::string record(const std::string& name, std::uint8_t type, std::uint32_t components,
                   std::uint64_t count, const std::string& data) {
  std::string r;
  const auto n = static_cast<std::uint16_t>(name.size());
  r.append(reinterpret_cast<const char*>(&n), 2);
  r += name;
  r += static_cast<char>(type);
  r.append(reinterpret_cast<const char*>(&components), 4);
  r.append(reinterpret_cast<const char*>(&count), 8);
  return r + data;
}

std::string i64(std::int64_t v) { return std::string(reinterpret_cast<const char*>(&v), 8); }
std::string f64(double v) { return std::string(reinterpret_cast<const char*>(&v), 8); }

// The records of a valid empty-state payload, minus `skip`, plus `extra`.
std::string payload(const std::string& skip = "", const std::string& extra = "") {
  std::string p;
  auto add = [&](const std::string& name, const std::string& r) {
    if (name != skip) p += r;
  };
  add("scene", record("scene", 2, 1, 1, i64(1)));
  add("frame", record("frame", 2, 1, 1, i64(2)));
  add("substeps", record("substeps", 2, 1, 1, i64(3)));
  add("time", record("time", 1, 1, 1, f64(0.5)));
  add("cfl_speed", record("cfl_speed", 1, 1, 1, f64(0.0)));
  add("particles.position", record("particles.position", 1, 2, 1, f64(0.25) + f64(0.75)));
  add("particles.velocity", record("particles.velocity", 1, 2, 1, f64(0.0) + f64(-1.0)));
  add("particles.affine", record("particles.affine", 1, 4, 0, ""));  // not in use (no APIC)
  add("face_velocity", record("face_velocity", 1, 1, 0, ""));
  add("cell_pressure", record("cell_pressure", 1, 1, 0, ""));
  add("liquid_phi", record("liquid_phi", 1, 1, 0, ""));
  add("sources.random_counter", record("sources.random_counter", 2, 1, 1, i64(0)));
  add("sources.budget_reached", record("sources.budget_reached", 2, 1, 1, i64(0)));
  for (const char* account : {"sources.emitted_volume", "sources.owed_volume", "sources.drained_volume"})
    add(account, record(account, 1, 1, 0, ""));
  return p + extra;
}

TEST_F(DamagedCheckpoint, HandMadePayloadIsReadAsWritten) {
  const Checkpoint c = decode_checkpoint(wrap_checkpoint_payload(payload()));
  EXPECT_EQ(c.scene, 1u);
  EXPECT_EQ(c.frame, 2);
  EXPECT_EQ(c.substeps, 3);
  EXPECT_EQ(c.state.time, 0.5);
  ASSERT_EQ(c.state.particles.size(), 1u);
  EXPECT_EQ(c.state.particles.position[0], Vec2(0.25, 0.75));
  EXPECT_EQ(c.state.particles.velocity[0], Vec2(0.0, -1.0));
}

TEST_F(DamagedCheckpoint, BrokenRecordsAreRefusedNamingTheRecord) {
  auto refused_payload = [&](const std::string& p) { return refused(wrap_checkpoint_payload(p)); };
  EXPECT_EQ(refused_payload(payload("cell_pressure")), "record 'cell_pressure' is missing");
  EXPECT_EQ(refused_payload(payload("", record("frame", 2, 1, 1, i64(9)))),
            "record 'frame' appears twice");
  EXPECT_EQ(refused_payload(payload("", record("particles.spin", 1, 1, 0, ""))),
            "unknown record 'particles.spin' (written by another version of Tide?)");
  EXPECT_EQ(refused_payload(payload("time", record("time", 2, 1, 1, i64(0)))),
            "record 'time': wrong element type or component count");
  EXPECT_EQ(refused_payload(payload("time", record("time", 1, 1, 2, f64(0) + f64(1)))),
            "record 'time': expected one value");
  EXPECT_EQ(refused_payload(payload("frame", record("frame", 2, 1, 1, i64(-1)))),
            "frame -1, substeps 3: out of range");
  // A count that would overflow count * components * 8, and one just past the end.
  EXPECT_TRUE(contains(refused_payload(payload("", record("x", 1, 2, std::uint64_t{1} << 62, ""))),
                       "more than the payload holds"));
  EXPECT_TRUE(contains(refused_payload(record("x", 1, 1, 2, f64(1.0))), "more than the payload holds"));
  EXPECT_TRUE(contains(refused_payload(payload("", record("t", 9, 1, 0, ""))), "unknown element type 9"));
  EXPECT_TRUE(contains(refused_payload(payload("", record("t", 1, 0, 0, ""))), "0 components"));
  EXPECT_EQ(refused_payload(payload() + std::string(1, '\0')),
            "corrupt payload: ends inside a record name length");
  EXPECT_EQ(refused_payload(payload() + std::string(3, '\0')),
            "corrupt payload: a record name of 0 bytes");
  EXPECT_EQ(refused_payload(payload() + record("x", 1, 1, 0, "").substr(0, 6)),
            "corrupt payload: ends inside a record's component count");
  EXPECT_TRUE(contains(refused_payload(payload("", record("a\nb", 1, 1, 0, ""))), "non-printable"));
}

// ---------------------------------------------------------------------------------------------
// A checkpoint that reads but does not fit the scene

TEST_F(DamagedCheckpoint, AnotherGridIsRefusedNamingTheArray) {
  Simulation other(small_scene({"domain.resolution=[20,24]"}));
  const Checkpoint c = decode_checkpoint(good_);
  const std::string msg = message_of([&] { check_checkpoint_fits(c, other); });
  EXPECT_TRUE(contains(msg, "face_velocity has")) << msg;
}

TEST_F(DamagedCheckpoint, AnotherSceneIsRefused) {
  Simulation viscous(small_scene({"fluid.viscosity=0.1"}));
  const Checkpoint c = decode_checkpoint(good_);
  EXPECT_TRUE(contains(message_of([&] { check_checkpoint_fits(c, viscous); }), "different scene"));
}

TEST_F(DamagedCheckpoint, NonFiniteOrMisplacedValuesAreRefused) {
  Checkpoint c = decode_checkpoint(good_);
  c.state.particles.velocity[3].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message_of([&] { check_checkpoint_fits(c, *sim_); }),
            "particles.velocity holds a non-finite value");
  c = decode_checkpoint(good_);
  c.state.particles.position[0].x() = -1.0;
  EXPECT_EQ(message_of([&] { check_checkpoint_fits(c, *sim_); }),
            "particle 0 is outside the domain");
  c = decode_checkpoint(good_);
  c.state.particles.velocity.pop_back();
  EXPECT_TRUE(contains(message_of([&] { check_checkpoint_fits(c, *sim_); }), "particles.velocity has"));
  c.state.particles.velocity.clear();  // an array the scene uses may not be left out
  EXPECT_EQ(message_of([&] { check_checkpoint_fits(c, *sim_); }),
            "particles.velocity has 0 entries for " + std::to_string(c.state.particles.size()) +
                " particles");
  c = decode_checkpoint(good_);
  c.state.time += 0.01;
  EXPECT_TRUE(contains(message_of([&] { check_checkpoint_fits(c, *sim_); }), "is not the end of frame 1"));
  c = decode_checkpoint(good_);
  c.frame = 100000;
  EXPECT_TRUE(contains(message_of([&] { check_checkpoint_fits(c, *sim_); }), "past time.frames"));
}

// ---------------------------------------------------------------------------------------------
// Files: naming, pruning, and which one a resume uses

class CheckpointFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("tide_checkpoint_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CheckpointFiles, TheNewestTwoAreKept) {
  Simulation sim(small_scene());
  for (int f = 1; f <= 4; ++f) {
    sim.advance_frame();
    EXPECT_EQ(write_checkpoint(dir_, sim, f), checkpoint_path(dir_, f));
  }
  EXPECT_EQ(list_checkpoints(dir_),
            (std::vector<fs::path>{checkpoint_path(dir_, 4), checkpoint_path(dir_, 3)}));
  EXPECT_EQ(checkpoint_path(dir_, 4).filename(), "00004.ckpt");
  EXPECT_EQ(read_checkpoint(checkpoint_path(dir_, 4)).substeps, 4);
  for (const auto& e : fs::directory_iterator(dir_ / "checkpoints"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos);
}

TEST_F(CheckpointFiles, ARedoneRunDeletesTheCheckpointsItIsRedoing) {
  Simulation sim(small_scene());
  for (int f = 1; f <= 4; ++f) {
    sim.advance_frame();
    write_checkpoint(dir_, sim, f);
  }
  // Frames 3 and 4 are being computed again from frame 1 (a resume that found them unusable).
  Simulation redo(small_scene());
  redo.advance_frame();
  write_checkpoint(dir_, redo, 1);
  EXPECT_EQ(list_checkpoints(dir_), (std::vector<fs::path>{checkpoint_path(dir_, 1)}));
  redo.advance_frame();
  write_checkpoint(dir_, redo, 2);
  EXPECT_EQ(list_checkpoints(dir_),
            (std::vector<fs::path>{checkpoint_path(dir_, 2), checkpoint_path(dir_, 1)}));
}

TEST_F(CheckpointFiles, ACorruptNewestIsSkippedWithAWarningNamingBoth) {
  Simulation sim(small_scene());
  for (int f = 1; f <= 2; ++f) {
    sim.advance_frame();
    write_checkpoint(dir_, sim, f);
  }
  {  // Damage the newest, as a disk error would.
    std::fstream file(checkpoint_path(dir_, 2), std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(200);
    file.put('\x7f');
  }
  Simulation fresh(small_scene());
  std::ostringstream log;
  const Checkpoint c = load_resume_checkpoint(dir_, fresh, log);
  EXPECT_EQ(c.frame, 1);
  EXPECT_TRUE(contains(log.str(), "tide: warning: skipping " + checkpoint_path(dir_, 2).string() +
                                      ": corrupt payload"))
      << log.str();
  EXPECT_TRUE(contains(log.str(), "resuming from the older " + checkpoint_path(dir_, 1).string()))
      << log.str();
  // Both damaged: refused, naming each.
  fs::resize_file(checkpoint_path(dir_, 1), 100);
  const std::string msg = message_of([&] { load_resume_checkpoint(dir_, fresh, log); });
  EXPECT_TRUE(contains(msg, "no usable checkpoint")) << msg;
  EXPECT_TRUE(contains(msg, "00002.ckpt: corrupt payload")) << msg;
  EXPECT_TRUE(contains(msg, "00001.ckpt: truncated")) << msg;
}

TEST_F(CheckpointFiles, NoCheckpointIsRefusedSayingHowToGetOne) {
  Simulation sim(small_scene());
  std::ostringstream log;
  const std::string msg = message_of([&] { load_resume_checkpoint(dir_, sim, log); });
  EXPECT_TRUE(contains(msg, "no checkpoint in")) << msg;
  EXPECT_TRUE(contains(msg, "output.checkpoint_every")) << msg;
}

}  // namespace
}  // namespace tide
