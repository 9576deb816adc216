#include "apps/checkpoint.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>
#include <span>
#include <type_traits>

#include "apps/output_files.h"
#include "apps/simulation.h"
#include "core/checksum.h"
#include "solvers/finite_check.h"

namespace tide {
namespace fs = std::filesystem;
namespace {

static_assert(std::endian::native == std::endian::little, "checkpoints are little endian");

constexpr char kMagic[8] = {'T', 'I', 'D', 'E', 'C', 'K', 'P', 'T'};
constexpr std::size_t kMaxNameBytes = 128;
constexpr std::uint32_t kMaxComponents = 64;

enum class ElementType : std::uint8_t { kF64 = 1, kI64 = 2 };

template <class T>
void put(std::string& out, T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

void put_record(std::string& out, std::string_view name, ElementType type,
                std::uint32_t components, std::uint64_t count, const void* data) {
  put(out, static_cast<std::uint16_t>(name.size()));
  out.append(name);
  put(out, static_cast<std::uint8_t>(type));
  put(out, components);
  put(out, count);
  out.append(static_cast<const char*>(data), count * components * 8);
}

void put_i64(std::string& out, std::string_view name, std::int64_t v) {
  put_record(out, name, ElementType::kI64, 1, 1, &v);
}

void put_f64(std::string& out, std::string_view name, double v) {
  put_record(out, name, ElementType::kF64, 1, 1, &v);
}

void put_field(std::string& out, std::string_view name, const Eigen::VectorXd& v) {
  put_record(out, name, ElementType::kF64, 1, static_cast<std::uint64_t>(v.size()), v.data());
}

// Components per element of a particle array of T: double, or a fixed-size Eigen matrix of
// doubles (Vec2, Mat2, ...), stored packed.
template <class T>
constexpr std::uint32_t components_of() {
  if constexpr (std::is_same_v<T, double>) {
    return 1;
  } else {
    static_assert(std::is_same_v<typename T::Scalar, double> && T::SizeAtCompileTime > 0,
                  "particle arrays hold doubles or fixed-size Eigen matrices of doubles");
    static_assert(sizeof(T) == sizeof(double) * T::SizeAtCompileTime, "packed elements");
    return static_cast<std::uint32_t>(T::SizeAtCompileTime);
  }
}

// ---------------------------------------------------------------------------------------------
// Reading

struct Record {
  ElementType type;
  std::uint32_t components;
  std::uint64_t count;
  const char* data;
};

// A bounds-checked reader over the payload.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : rest_(bytes) {}
  bool done() const { return rest_.empty(); }
  std::size_t left() const { return rest_.size(); }
  template <class T>
  T take(const char* what) {
    if (rest_.size() < sizeof(T))
      throw CheckpointError(std::string("corrupt payload: ends inside ") + what);
    T v;
    std::memcpy(&v, rest_.data(), sizeof(T));
    rest_.remove_prefix(sizeof(T));
    return v;
  }
  std::string_view take_bytes(std::size_t n, const std::string& what) {
    if (rest_.size() < n) throw CheckpointError("corrupt payload: ends inside " + what);
    const std::string_view v = rest_.substr(0, n);
    rest_.remove_prefix(n);
    return v;
  }

 private:
  std::string_view rest_;
};

std::map<std::string, Record, std::less<>> parse_records(std::string_view payload) {
  std::map<std::string, Record, std::less<>> records;
  Cursor in(payload);
  while (!in.done()) {
    const auto name_bytes = in.take<std::uint16_t>("a record name length");
    if (name_bytes == 0 || name_bytes > kMaxNameBytes)
      throw CheckpointError("corrupt payload: a record name of " + std::to_string(name_bytes) +
                            " bytes");
    const std::string name(in.take_bytes(name_bytes, "a record name"));
    for (char c : name)
      if (c < 0x21 || c > 0x7e)
        throw CheckpointError("corrupt payload: a record name with non-printable bytes");
    const auto type = in.take<std::uint8_t>("a record type");
    const auto components = in.take<std::uint32_t>("a record's component count");
    const auto count = in.take<std::uint64_t>("a record's element count");
    if (type != static_cast<std::uint8_t>(ElementType::kF64) &&
        type != static_cast<std::uint8_t>(ElementType::kI64))
      throw CheckpointError("record '" + name + "': unknown element type " + std::to_string(type));
    if (components == 0 || components > kMaxComponents)
      throw CheckpointError("record '" + name + "': " + std::to_string(components) +
                            " components per element");
    // count * components * 8 must fit in what is left, without overflowing on the way.
    if (count > in.left() / (8 * static_cast<std::uint64_t>(components)))
      throw CheckpointError("record '" + name + "': " + std::to_string(count) +
                            " elements, more than the payload holds (truncated or corrupt)");
    const std::string_view data =
        in.take_bytes(static_cast<std::size_t>(count * components * 8), "record '" + name + "'");
    if (!records.emplace(name, Record{static_cast<ElementType>(type), components, count,
                                      data.data()})
             .second)
      throw CheckpointError("record '" + name + "' appears twice");
  }
  return records;
}

class RecordTable {
 public:
  explicit RecordTable(std::string_view payload) : records_(parse_records(payload)) {}

  const Record& need(const std::string& name, ElementType type, std::uint32_t components) {
    const auto it = records_.find(name);
    if (it == records_.end()) throw CheckpointError("record '" + name + "' is missing");
    const Record& r = it->second;
    if (r.type != type || r.components != components)
      throw CheckpointError("record '" + name + "': wrong element type or component count");
    used_.push_back(name);
    return r;
  }
  std::int64_t scalar_i64(const std::string& name) {
    const Record& r = need(name, ElementType::kI64, 1);
    if (r.count != 1) throw CheckpointError("record '" + name + "': expected one value");
    std::int64_t v;
    std::memcpy(&v, r.data, sizeof(v));
    return v;
  }
  double scalar_f64(const std::string& name) {
    const Record& r = need(name, ElementType::kF64, 1);
    if (r.count != 1) throw CheckpointError("record '" + name + "': expected one value");
    double v;
    std::memcpy(&v, r.data, sizeof(v));
    return v;
  }
  Eigen::VectorXd field(const std::string& name) {
    const Record& r = need(name, ElementType::kF64, 1);
    if (r.count > static_cast<std::uint64_t>(std::numeric_limits<Index>::max()))
      throw CheckpointError("record '" + name + "': too many values");
    Eigen::VectorXd v(static_cast<Eigen::Index>(r.count));
    if (r.count > 0) std::memcpy(v.data(), r.data, r.count * 8);
    return v;
  }
  template <class T>
  void array(const std::string& name, std::vector<T>& out) {
    const Record& r = need(name, ElementType::kF64, components_of<T>());
    out.resize(static_cast<std::size_t>(r.count));
    if (r.count > 0) std::memcpy(static_cast<void*>(out.data()), r.data, r.count * sizeof(T));
  }
  // Every record was asked for: a file with more in it comes from another version of Tide.
  void require_all_used() const {
    for (const auto& [name, r] : records_)
      if (std::find(used_.begin(), used_.end(), name) == used_.end())
        throw CheckpointError("unknown record '" + name + "' (written by another version of Tide?)");
  }

 private:
  std::map<std::string, Record, std::less<>> records_;
  std::vector<std::string> used_;
};

std::string hex(std::uint64_t v) {
  char text[20];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(v));
  return text;
}

template <class T>
T load(std::string_view bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

bool all_finite(std::span<const double> v) { return first_non_finite(v) < 0; }

}  // namespace

std::uint64_t scene_fingerprint(const SceneConfig& config) {
  SceneConfig physics = config;
  physics.source.clear();
  physics.time.frames = 0;
  physics.threads = 0;
  physics.output = OutputConfig{};
  // Without the comments on what the rules give: they follow from the keys, and checkpoints
  // written before they were added resume.
  return xxhash64(resolved_scene_yaml(physics, false));
}

std::string encode_checkpoint(std::uint64_t scene, int frame, long substeps,
                              const SimState& state) {
  std::string payload;
  put_i64(payload, "scene", static_cast<std::int64_t>(scene));
  put_i64(payload, "frame", frame);
  put_i64(payload, "substeps", substeps);
  put_f64(payload, "time", state.time);
  put_f64(payload, "cfl_speed", state.cfl_speed);
  Particles::for_each_array(state.particles, [&](const char* name, const auto& array) {
    using T = typename std::decay_t<decltype(array)>::value_type;
    put_record(payload, std::string("particles.") + name, ElementType::kF64, components_of<T>(),
               array.size(), array.data());
  });
  put_field(payload, "face_velocity", state.face_velocity);
  put_field(payload, "cell_pressure", state.cell_pressure);
  put_field(payload, "liquid_phi", state.liquid_phi);
  // The sources' state (solvers/fluid_sources.h): the random stream and the volume accounts.
  put_i64(payload, "sources.random_counter", static_cast<std::int64_t>(state.sources.random_counter));
  put_i64(payload, "sources.budget_reached", state.sources.budget_reached ? 1 : 0);
  for (const auto& [name, values] :
       {std::pair{"sources.emitted_volume", &state.sources.emitted_volume},
        std::pair{"sources.owed_volume", &state.sources.owed_volume},
        std::pair{"sources.drained_volume", &state.sources.drained_volume}})
    put_record(payload, name, ElementType::kF64, 1, values->size(), values->data());

  return wrap_checkpoint_payload(payload);
}

std::string wrap_checkpoint_payload(std::string_view payload) {
  std::string out(kMagic, sizeof(kMagic));
  put(out, kCheckpointVersion);
  put(out, static_cast<std::uint32_t>(kCheckpointHeaderBytes));
  put(out, static_cast<std::uint64_t>(payload.size()));
  put(out, xxhash64(payload));
  put(out, xxhash64(out));
  out.append(payload);
  return out;
}

Checkpoint decode_checkpoint(std::string_view bytes) {
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw CheckpointError("not a Tide checkpoint (no TIDECKPT magic)");
  if (bytes.size() < kCheckpointHeaderBytes)
    throw CheckpointError("truncated: " + std::to_string(bytes.size()) +
                          " bytes, shorter than the header");
  const auto version = load<std::uint32_t>(bytes, 8);
  const auto header_bytes = load<std::uint32_t>(bytes, 12);
  const auto payload_bytes = load<std::uint64_t>(bytes, 16);
  const auto payload_hash = load<std::uint64_t>(bytes, 24);
  const auto header_hash = load<std::uint64_t>(bytes, 32);
  // The version first: another version may lay out the rest of its header differently.
  if (version != kCheckpointVersion)
    throw CheckpointError("format version " + std::to_string(version) + ", this Tide reads version " +
                          std::to_string(kCheckpointVersion));
  if (header_bytes != kCheckpointHeaderBytes)
    throw CheckpointError("corrupt header (header size " + std::to_string(header_bytes) + ")");
  if (xxhash64(bytes.substr(0, 32)) != header_hash)
    throw CheckpointError("corrupt header (checksum mismatch)");
  const std::uint64_t have = bytes.size() - kCheckpointHeaderBytes;
  if (have < payload_bytes)
    throw CheckpointError("truncated: the header announces " + std::to_string(payload_bytes) +
                          " payload bytes, the file holds " + std::to_string(have));
  if (have > payload_bytes)
    throw CheckpointError("corrupt: " + std::to_string(have - payload_bytes) +
                          " bytes after the payload");
  const std::string_view payload = bytes.substr(kCheckpointHeaderBytes);
  const std::uint64_t actual = xxhash64(payload);
  if (actual != payload_hash)
    throw CheckpointError("corrupt payload (checksum " + hex(actual) + ", header says " +
                          hex(payload_hash) + ")");

  RecordTable records(payload);
  Checkpoint c;
  c.scene = static_cast<std::uint64_t>(records.scalar_i64("scene"));
  const std::int64_t frame = records.scalar_i64("frame");
  const std::int64_t substeps = records.scalar_i64("substeps");
  if (frame < 0 || frame > std::numeric_limits<int>::max() || substeps < 0)
    throw CheckpointError("frame " + std::to_string(frame) + ", substeps " +
                          std::to_string(substeps) + ": out of range");
  c.frame = static_cast<int>(frame);
  c.substeps = static_cast<long>(substeps);
  c.state.time = records.scalar_f64("time");
  c.state.cfl_speed = records.scalar_f64("cfl_speed");
  Particles::for_each_array(c.state.particles, [&](const char* name, auto& array) {
    records.array(std::string("particles.") + name, array);
  });
  // An array that is not empty was in use (APIC's C_p): mark it so.
  c.state.particles.set_affine_enabled(!c.state.particles.affine.empty());
  c.state.face_velocity = records.field("face_velocity");
  c.state.cell_pressure = records.field("cell_pressure");
  c.state.liquid_phi = records.field("liquid_phi");
  c.state.sources.random_counter =
      static_cast<std::uint64_t>(records.scalar_i64("sources.random_counter"));
  c.state.sources.budget_reached = records.scalar_i64("sources.budget_reached") != 0;
  records.array("sources.emitted_volume", c.state.sources.emitted_volume);
  records.array("sources.owed_volume", c.state.sources.owed_volume);
  records.array("sources.drained_volume", c.state.sources.drained_volume);
  records.require_all_used();
  return c;
}

void check_checkpoint_fits(const Checkpoint& checkpoint, const Simulation& sim) {
  const SimState& s = checkpoint.state;
  const Grid& grid = sim.grid();
  auto expect_size = [](const char* name, std::size_t have, std::size_t want) {
    if (have != want)
      throw CheckpointError(std::string(name) + " has " + std::to_string(have) +
                            " values, this scene's grid needs " + std::to_string(want));
  };
  expect_size("face_velocity", static_cast<std::size_t>(s.face_velocity.size()),
              static_cast<std::size_t>(grid.num_faces()));
  expect_size("cell_pressure", static_cast<std::size_t>(s.cell_pressure.size()),
              static_cast<std::size_t>(grid.num_cells()));
  expect_size("liquid_phi", static_cast<std::size_t>(s.liquid_phi.size()),
              static_cast<std::size_t>(grid.num_cells()));
  // One volume account per source (per drain), or none before the first substep used them.
  const std::size_t sources = sim.config().step.sources.sources.size();
  const std::size_t drains = sim.config().step.sources.drains.size();
  auto expect_accounts = [](const char* name, std::size_t have, std::size_t count,
                            const char* what) {
    if (have != count && have != 0)
      throw CheckpointError(std::string(name) + " has " + std::to_string(have) +
                            " values, this scene has " + std::to_string(count) + " " + what);
  };
  expect_accounts("sources.emitted_volume", s.sources.emitted_volume.size(), sources, "sources");
  expect_accounts("sources.owed_volume", s.sources.owed_volume.size(), sources, "sources");
  expect_accounts("sources.drained_volume", s.sources.drained_volume.size(), drains, "drains");
  const std::size_t n = s.particles.size();
  // An array is either per particle or, where the scene does not use it (the simulation's own
  // is empty while it has particles, e.g. a scheme's extra vectors), empty. A simulation that
  // starts without particles cannot tell, and accepts either.
  const bool known = !sim.state().particles.empty();
  std::vector<bool> used;
  Particles::for_each_array(sim.state().particles, [&](const char*, const auto& array) {
    used.push_back(!array.empty());
  });
  std::size_t k = 0;
  Particles::for_each_array(s.particles, [&](const char* name, const auto& array) {
    const bool fits = known ? array.size() == (used[k] ? n : 0)
                            : array.empty() || array.size() == n;
    ++k;
    if (!fits)
      throw CheckpointError(std::string("particles.") + name + " has " +
                            std::to_string(array.size()) + " entries for " + std::to_string(n) +
                            " particles");
    using T = typename std::decay_t<decltype(array)>::value_type;
    const std::span<const double> values(reinterpret_cast<const double*>(array.data()),
                                         array.size() * components_of<T>());
    if (!all_finite(values))
      throw CheckpointError(std::string("particles.") + name + " holds a non-finite value");
  });
  for (const auto& [name, field] :
       {std::pair<const char*, const Eigen::VectorXd*>{"face_velocity", &s.face_velocity},
        {"cell_pressure", &s.cell_pressure},
        {"liquid_phi", &s.liquid_phi}})
    if (!all_finite(std::span<const double>(field->data(), static_cast<std::size_t>(field->size()))))
      throw CheckpointError(std::string(name) + " holds a non-finite value");
  if (!std::isfinite(s.cfl_speed) || s.cfl_speed < 0.0)
    throw CheckpointError("cfl_speed " + std::to_string(s.cfl_speed) + ": expected >= 0");
  for (std::size_t p = 0; p < n; ++p)
    if (!grid.domain().contains(s.particles.position[p]))
      throw CheckpointError("particle " + std::to_string(p) + " is outside the domain");
  const SceneConfig& config = sim.config();
  if (checkpoint.frame > config.time.frames)
    throw CheckpointError("frame " + std::to_string(checkpoint.frame) + " is past time.frames = " +
                          std::to_string(config.time.frames) + " (pass --frames to run longer)");
  const double frame_end = checkpoint.frame * (1.0 / config.time.fps);
  if (!(std::abs(s.time - frame_end) <= 1e-9 * std::max(1.0, frame_end)))
    throw CheckpointError("time " + std::to_string(s.time) + " s is not the end of frame " +
                          std::to_string(checkpoint.frame));
  if (checkpoint.scene != scene_fingerprint(config))
    throw CheckpointError("written by a different scene (its fingerprint differs from that of " +
                          std::string("the run's scene.yaml)"));
}

fs::path checkpoint_path(const fs::path& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%05d.ckpt", frame);
  return dir / "checkpoints" / name;
}

std::vector<fs::path> list_checkpoints(const fs::path& dir) {
  std::vector<std::pair<long, fs::path>> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir / "checkpoints", ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string stem = p.stem().string();
    if (p.extension() != ".ckpt" || stem.empty() || stem.size() > 9 ||
        !std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    found.emplace_back(std::stol(stem), p);
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<fs::path> out;
  for (auto& [frame, p] : found) out.push_back(std::move(p));
  return out;
}

fs::path write_checkpoint(const fs::path& dir, const Simulation& sim, long substeps, int keep) {
  const fs::path file = checkpoint_path(dir, sim.frame());
  try {
    fs::create_directories(file.parent_path());
    write_file_atomically(
        file, encode_checkpoint(scene_fingerprint(sim.config()), sim.frame(), substeps, sim.state()),
        FileSync::kToDisk);
  } catch (const std::exception& e) {
    throw InputError("output.dir: cannot write checkpoint " + file.string() + ": " + e.what());
  }
  // Newer files than this one are what a resume skipped as unusable: the frames after this
  // one are being computed again. Of the rest, the newest `keep` stay.
  int kept = 0;
  for (const fs::path& p : list_checkpoints(dir)) {
    const bool newer = std::stol(p.stem().string()) > sim.frame();
    if (newer || ++kept > std::max(keep, 1)) {
      std::error_code ec;
      fs::remove(p, ec);
    }
  }
  return file;
}

Checkpoint read_checkpoint(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(file.string() + ": cannot read");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw CheckpointError(file.string() + ": cannot read");
  try {
    return decode_checkpoint(bytes);
  } catch (const CheckpointError& e) {
    throw CheckpointError(file.string() + ": " + e.what());
  }
}

Checkpoint load_resume_checkpoint(const fs::path& dir, const Simulation& sim, std::ostream& log) {
  const std::vector<fs::path> files = list_checkpoints(dir);
  if (files.empty())
    throw CheckpointError("--resume " + dir.string() + ": no checkpoint in " +
                          (dir / "checkpoints").string() +
                          " (set output.checkpoint_every, or interrupt a run with Ctrl-C)");
  std::vector<std::string> problems;
  for (const fs::path& file : files) {
    try {
      Checkpoint c = read_checkpoint(file);
      try {
        check_checkpoint_fits(c, sim);
      } catch (const CheckpointError& e) {
        throw CheckpointError(file.string() + ": " + e.what());
      }
      for (const std::string& p : problems)
        log << "tide: warning: skipping " << p << "; resuming from the older " << file.string()
            << "\n";
      return c;
    } catch (const CheckpointError& e) {
      problems.push_back(e.what());
    }
  }
  std::string all;
  for (const std::string& p : problems) all += (all.empty() ? "" : "; ") + p;
  throw CheckpointError("--resume " + dir.string() + ": no usable checkpoint: " + all);
}

}  // namespace tide
