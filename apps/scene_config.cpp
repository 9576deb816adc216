#include "apps/scene_config.h"

// The only translation unit of Tide that includes yaml-cpp (style.md section 8).
//
// One table of key specs (key_specs() below) drives everything: the parser walks the YAML tree
// and looks each key up in it, the emitter writes the resolved config in its order, and the
// schema text prints it. Defaults are never written here: a reader only overwrites a field of
// the plain structs when its key is present, and the schema shows the default by running the
// writer on a default-constructed SceneConfig.
//
// Every error is one tide::InputError of the form (contract.md)
//   FILE:LINE:COL: KEY.PATH: what is wrong; expected WHAT
// with LINE and COL 1-based from the YAML mark; a value that came from an override names
// "--set KEY=VALUE" instead of FILE:LINE:COL.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include "apps/memory_estimate.h"
#include "apps/name_suggestion.h"
#include "core/error.h"
#include "solvers/linear_solver_registry.h"

namespace tide {
namespace {

// ---------------------------------------------------------------------------------------------
// Small text helpers

std::string join(const std::vector<std::string>& items, std::string_view sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += items[i];
  }
  return out;
}

std::vector<std::string> to_strings(const std::vector<std::string_view>& views) {
  return std::vector<std::string>(views.begin(), views.end());
}

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// "unknown key; did you mean 'x'?" when a valid key is within edit distance 2, else the list.
std::string unknown_key_message(std::string_view key, const std::vector<std::string>& valid) {
  const std::string suggestion = closest_name(key, valid);
  // The valid names always follow, so that a near miss still shows what else is there.
  if (!suggestion.empty())
    return "unknown key; did you mean '" + suggestion + "'? (expected one of: " + join(valid) + ")";
  return "unknown key; expected one of: " + join(valid);
}

// Shortest text that parses back to exactly `v` (std::to_chars), always recognisable as a
// floating-point number ("2.0", not "2"); infinities as YAML's .inf.
std::string format_double(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) return ".nan";
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s(buf.data(), res.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// A number for a comment: 4 significant digits.
std::string format_short(double v) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.4g", v);
  return buf.data();
}

std::string format_vec2(const Vec2& v) {
  return "[" + format_double(v.x()) + ", " + format_double(v.y()) + "]";
}

std::string format_string(const std::string& s) {
  YAML::Emitter out;
  out << s;
  return out.c_str();
}

// A size s with origin + s == max exactly, so that origin/size round-trip the box's max.
double exact_extent(double origin, double max) {
  double s = max - origin;
  if (origin + s == max) return s;
  for (double candidate : {std::nextafter(s, -INFINITY), std::nextafter(s, INFINITY)})
    if (origin + candidate == max) return candidate;
  return s;
}

// ---------------------------------------------------------------------------------------------
// Locations and errors

// Where the values came from: the file name and the overrides applied to the tree.
struct Sources {
  std::string file;
  // (dotted key path, origin: "--set KEY=VALUE" or the flag as typed, "--render jpg"), in the
  // order applied; a later override of a path replaces every earlier one at or below it.
  std::vector<std::pair<std::string, std::string>> overrides;

  // The override that produced `path` (the longest key path that is a prefix of it), if any.
  const std::string* override_for(const std::string& path) const {
    const std::string* found = nullptr;
    std::size_t found_len = 0;
    for (const auto& [key, text] : overrides) {
      const bool prefix =
          path.compare(0, key.size(), key) == 0 &&
          (path.size() == key.size() || path[key.size()] == '.' || path[key.size()] == '[');
      if (prefix && key.size() >= found_len) {
        found = &text;
        found_len = key.size();
      }
    }
    return found;
  }

  // Where the value at `path` came from: its override's origin, or FILE:LINE:COLUMN.
  std::string where(const YAML::Mark& mark, const std::string& path) const {
    if (const std::string* text = override_for(path)) return *text;
    if (!mark.is_null() && mark.line >= 0)
      return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    return file;
  }

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& path,
                         const std::string& message) const {
    throw InputError(where(mark, path) + ": " + (path.empty() ? "" : path + ": ") + message);
  }
};

// A value in the tree with the key path that reached it.
struct Field {
  YAML::Node node;
  YAML::Mark key_mark;  // the key's mark (null values have no useful mark of their own)
  std::string path;
  const Sources* sources = nullptr;

  YAML::Mark mark() const {
    if (!node.IsDefined() || node.IsNull() || node.Mark().is_null()) return key_mark;
    return node.Mark();
  }
  [[noreturn]] void fail(const std::string& what, const std::string& expected) const {
    sources->fail(mark(), path, what + "; expected " + expected);
  }
  [[noreturn]] void fail(const std::string& message) const { sources->fail(mark(), path, message); }
  Field child(const YAML::Node& value, const YAML::Mark& at, const std::string& name) const {
    return Field{value, at, path + "." + name, sources};
  }
  Field element(std::size_t i) const {
    return Field{node[i], mark(), path + "[" + std::to_string(i) + "]", sources};
  }
};

// What a node is, for "got ..." in messages.
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size()) + " item(s)";
  return "a map";
}

// ---------------------------------------------------------------------------------------------
// Scalar readers (strict: YAML 1.2 core schema numbers, no quoted strings for numbers)

bool is_plain_or_numeric(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

// A YAML 1.2 decimal number: [-+]? ( digits [. digits*] | . digits ) ([eE] [-+]? digits)?
bool is_decimal_number(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

bool is_integer_text(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

std::optional<double> parse_double(std::string_view s) {
  s = trim(s);
  if (s == ".inf" || s == ".Inf" || s == ".INF" || s == "+.inf" || s == "+.Inf" || s == "+.INF")
    return std::numeric_limits<double>::infinity();
  if (s == "-.inf" || s == "-.Inf" || s == "-.INF") return -std::numeric_limits<double>::infinity();
  if (!is_decimal_number(s)) return std::nullopt;
  if (s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// A finite number; `allow_inf` also accepts .inf (not -.inf: no key wants it).
double read_number(const Field& f, bool allow_inf = false) {
  if (!f.node.IsScalar() || !is_plain_or_numeric(f.node))
    f.fail("got " + describe(f.node), "a number");
  const std::optional<double> v = parse_double(f.node.Scalar());
  if (!v) f.fail("got " + describe(f.node), "a number");
  if (std::isinf(*v) && !(allow_inf && *v > 0))
    f.fail("got " + describe(f.node) + " (out of range)",
           allow_inf ? "a finite number or .inf" : "a finite number");
  return *v;
}

std::int64_t read_integer(const Field& f, std::int64_t lo, std::int64_t hi,
                          const std::string& expected) {
  if (!f.node.IsScalar() || !is_plain_or_numeric(f.node) || !is_integer_text(trim(f.node.Scalar())))
    f.fail("got " + describe(f.node), "an integer");
  std::string_view s = trim(f.node.Scalar());
  if (s.front() == '+') s.remove_prefix(1);
  std::int64_t v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || v < lo || v > hi)
    f.fail("got " + describe(f.node) + " (out of range)", expected);
  return v;
}

int read_int(const Field& f, int lo, const std::string& expected) {
  return static_cast<int>(read_integer(f, lo, std::numeric_limits<int>::max(), expected));
}

std::string read_string(const Field& f) {
  if (!f.node.IsScalar() || f.node.Scalar().empty()) f.fail("got " + describe(f.node), "a string");
  return f.node.Scalar();
}

bool read_bool(const Field& f) {
  if (f.node.IsScalar() && f.node.Tag() != "!") {
    const std::string& s = f.node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  f.fail("got " + describe(f.node), "true or false");
}

// One of `names`; returns its index.
std::size_t read_choice(const Field& f, const std::vector<std::string>& names) {
  if (f.node.IsScalar()) {
    const auto it = std::find(names.begin(), names.end(), f.node.Scalar());
    if (it != names.end()) return static_cast<std::size_t>(it - names.begin());
  }
  // A near miss ("mic" for "mic0") is named too, as for unknown keys.
  const std::string near = f.node.IsScalar() ? closest_name(f.node.Scalar(), names) : std::string();
  f.fail("got " + describe(f.node),
         "one of: " + join(names) + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
}

Vec2 read_vec2(const Field& f) {
  if (!f.node.IsSequence() || f.node.size() != 2)
    f.fail("got " + describe(f.node), "a list of 2 numbers");
  return Vec2(read_number(f.element(0)), read_number(f.element(1)));
}

double read_checked(const Field& f, bool ok_if(double), const std::string& expected,
                    bool allow_inf = false) {
  const double v = read_number(f, allow_inf);
  if (!ok_if(v)) f.fail("got " + describe(f.node) + " (out of range)", expected);
  return v;
}

// ---------------------------------------------------------------------------------------------
// Shapes

const std::vector<std::string>& shape_kind_names() {
  static const std::vector<std::string> names{"box",   "circle",       "polygon",
                                              "union", "intersection", "difference"};
  return names;
}

std::string_view shape_kind_name(Shape::Kind kind) {
  switch (kind) {
    case Shape::Kind::kBox:
      return "box";
    case Shape::Kind::kCircle:
      return "circle";
    case Shape::Kind::kPolygon:
      return "polygon";
    case Shape::Kind::kUnion:
      return "union";
    case Shape::Kind::kIntersection:
      return "intersection";
    case Shape::Kind::kDifference:
      return "difference";
    case Shape::Kind::kMoved:
      return "moved";  // internal only (moving colliders); scene files hold unmoved shapes
  }
  return "box";
}

// The keys of a map as Fields, rejecting non-scalar, duplicate and unknown keys.
std::map<std::string, Field> read_map_keys(const Field& f, const std::vector<std::string>& valid,
                                           const std::string& expected_map) {
  if (!f.node.IsMap()) f.fail("got " + describe(f.node), expected_map);
  std::map<std::string, Field> out;
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    if (!it->first.IsScalar()) f.fail("got a non-scalar key", "key names");
    const std::string key = it->first.Scalar();
    Field child = f.child(it->second, it->first.Mark(), key);
    if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
      child.node = it->first;
      child.fail(unknown_key_message(key, valid));
    }
    if (out.count(key) != 0) {
      child.node = it->first;
      child.fail("duplicate key", "each key once");
    }
    out.emplace(key, child);
  }
  return out;
}

const Field& required(const std::map<std::string, Field>& keys, const Field& parent,
                      const std::string& key, const std::string& expected) {
  const auto it = keys.find(key);
  if (it == keys.end()) parent.fail("missing key '" + key + "'", expected);
  return it->second;
}

// Limits that keep a hostile or mistaken file from exhausting the stack or memory: shapes nest
// at most kMaxShapeDepth deep, and a file holds at most kMaxShapeItems shapes and polygon vertices
// in all (YAML aliases can repeat one list many times over without making the file longer).
constexpr int kMaxShapeDepth = 32;
constexpr long kMaxShapeItems = 100000;

struct ShapeBudget {
  long items_left = kMaxShapeItems;
  void take(const Field& f, std::size_t n) {
    items_left -= static_cast<long>(n);
    if (items_left < 0)
      f.fail("more than " + std::to_string(kMaxShapeItems) +
                 " shapes and polygon vertices in the file (YAML aliases count each time used)",
             "fewer shapes");
  }
};

// The keys an entry may carry beside its shape key (and `invert`), and where they were found.
using EntryKeys = std::map<std::string, Field>;
Shape read_shape_entry(const Field& f, const std::vector<std::string>& extra_keys,
                       EntryKeys* extras, int depth, ShapeBudget& budget);

// Calls a Shape factory; its own checks (e.g. a self-intersecting polygon) throw InputError with
// no location, which is added here.
template <class Factory>
Shape make_shape(const Field& f, Factory&& factory) {
  try {
    return factory();
  } catch (const InputError& e) {
    f.fail(std::string("bad shape: ") + e.what());
  }
}

Shape read_shape_body(const std::string& kind, const Field& f, int depth, ShapeBudget& budget) {
  if (kind == "box") {
    const std::string expected = "a map {min: [x, y], max: [x, y]}";
    const auto keys = read_map_keys(f, {"min", "max"}, expected);
    const Vec2 min = read_vec2(required(keys, f, "min", expected));
    const Vec2 max = read_vec2(required(keys, f, "max", expected));
    if (!(min.x() < max.x() && min.y() < max.y()))
      f.fail("min " + format_vec2(min) + " is not below max " + format_vec2(max),
             "min < max in both x and y");
    return make_shape(f, [&] { return Shape::box(min, max); });
  }
  if (kind == "circle") {
    const std::string expected = "a map {center: [x, y], radius: r}";
    const auto keys = read_map_keys(f, {"center", "radius"}, expected);
    const Vec2 center = read_vec2(required(keys, f, "center", expected));
    const Field& r = required(keys, f, "radius", expected);
    const double radius = read_checked(
        r, [](double v) { return v > 0.0; }, "a radius > 0 [m]");
    return make_shape(f, [&] { return Shape::circle(center, radius); });
  }
  if (kind == "polygon") {
    const std::string expected = "a map {vertices: [[x, y], [x, y], [x, y], ...]}";
    const auto keys = read_map_keys(f, {"vertices"}, expected);
    const Field& vf = required(keys, f, "vertices", expected);
    if (!vf.node.IsSequence() || vf.node.size() < 3)
      vf.fail("got " + describe(vf.node), "a list of at least 3 vertices [x, y]");
    budget.take(vf, vf.node.size());
    std::vector<Vec2> vertices;
    for (std::size_t i = 0; i < vf.node.size(); ++i) vertices.push_back(read_vec2(vf.element(i)));
    return make_shape(f, [&] { return Shape::polygon(std::move(vertices)); });
  }
  // Combinations: a list of shape entries.
  const std::size_t min_parts = kind == "difference" ? 2 : 1;
  const std::string expected = "a list of at least " + std::to_string(min_parts) + " shape(s)" +
                               (kind == "difference" ? " (the first minus the rest)" : "");
  if (!f.node.IsSequence() || f.node.size() < min_parts)
    f.fail("got " + describe(f.node), expected);
  if (depth >= kMaxShapeDepth)
    f.fail("shapes nested more than " + std::to_string(kMaxShapeDepth) + " levels deep",
           "at most " + std::to_string(kMaxShapeDepth) + " levels of union, intersection and "
           "difference");
  std::vector<Shape> parts;
  for (std::size_t i = 0; i < f.node.size(); ++i)
    parts.push_back(read_shape_entry(f.element(i), {}, nullptr, depth + 1, budget));
  return make_shape(f, [&] {
    if (kind == "union") return Shape::union_of(std::move(parts));
    if (kind == "intersection") return Shape::intersection_of(std::move(parts));
    return Shape::difference_of(std::move(parts));
  });
}

// A list entry: a map with exactly one shape key, plus `invert` and the entry's extra keys
// (fluid_regions: velocity; colliders: motion and material; sources: velocity and rate).
Shape read_shape_entry(const Field& f, const std::vector<std::string>& extra_keys,
                       EntryKeys* extras, int depth, ShapeBudget& budget) {
  budget.take(f, 1);
  const std::vector<std::string>& kinds = shape_kind_names();
  std::string extra_text = "invert";
  for (const std::string& k : extra_keys) extra_text += ", " + k;
  const std::string expected =
      "a map with exactly one shape key (" + join(kinds) + ") and optional " + extra_text;
  if (!f.node.IsMap()) f.fail("got " + describe(f.node), expected);

  std::vector<std::string> valid = kinds;
  valid.push_back("invert");
  valid.insert(valid.end(), extra_keys.begin(), extra_keys.end());
  std::optional<Field> shape_field;
  std::string shape_kind;
  bool invert = false;
  std::set<std::string> seen;
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    if (!it->first.IsScalar()) f.fail("got a non-scalar key", expected);
    const std::string key = it->first.Scalar();
    const Field child = f.child(it->second, it->first.Mark(), key);
    const Field key_field{it->first, it->first.Mark(), child.path, f.sources};
    if (!seen.insert(key).second) key_field.fail("duplicate key", "each key once");
    if (std::find(kinds.begin(), kinds.end(), key) != kinds.end()) {
      if (shape_field)
        key_field.fail("a second shape key '" + key + "' beside '" + shape_kind + "'",
                       "exactly one shape key per entry (combine shapes with union, "
                       "intersection or difference)");
      shape_field = child;
      shape_kind = key;
    } else if (key == "invert") {
      invert = read_bool(child);
    } else if (std::find(extra_keys.begin(), extra_keys.end(), key) != extra_keys.end()) {
      extras->emplace(key, child);
    } else if (key == "velocity") {
      key_field.fail("unknown key (velocity belongs to a whole entry of fluid_regions, "
                     "colliders or sources, not to a part of a combination)",
                     "one of: " + join(valid));
    } else {
      key_field.fail(unknown_key_message(key, valid));
    }
  }
  if (!shape_field) f.fail("no shape key", expected);
  const Shape shape = read_shape_body(shape_kind, *shape_field, depth, budget);
  return invert ? shape.inverted() : shape;
}

std::string shape_yaml(const Shape& shape) {
  std::string body;
  switch (shape.kind()) {
    case Shape::Kind::kBox:
      body =
          "{min: " + format_vec2(shape.box_min()) + ", max: " + format_vec2(shape.box_max()) + "}";
      break;
    case Shape::Kind::kCircle:
      body = "{center: " + format_vec2(shape.center()) +
             ", radius: " + format_double(shape.radius()) + "}";
      break;
    case Shape::Kind::kPolygon: {
      std::vector<std::string> v;
      for (const Vec2& p : shape.vertices()) v.push_back(format_vec2(p));
      body = "{vertices: [" + join(v) + "]}";
      break;
    }
    default: {
      std::vector<std::string> parts;
      for (const Shape& p : shape.parts()) parts.push_back(shape_yaml(p));
      body = "[" + join(parts) + "]";
    }
  }
  return "{" + std::string(shape_kind_name(shape.kind())) + ": " + body +
         (shape.is_inverted() ? ", invert: true" : "") + "}";
}

// ---------------------------------------------------------------------------------------------
// The key table

// What readers remember for checks that span keys (run after the whole tree is read).
struct ReadState {
  std::optional<Vec2> origin, size;
  std::optional<Field> origin_field, size_field;
  std::optional<Field> transfer, flip_ratio;
  std::optional<Field> resolution, per_cell;  // domain.resolution, particles.per_cell
  std::array<std::optional<Field>, 4> wall_slip;  // boundary.<wall>.slip, in WallMaterials order
  std::vector<Field> region_fields;    // fluid_regions[i], parallel to config.fluid_regions
  std::vector<Field> collider_fields;  // colliders[i], parallel to config.colliders
  std::vector<Field> source_fields;    // sources[i], parallel to config.step.sources.sources
  std::vector<Field> drain_fields;     // drains[i], parallel to config.step.sources.drains
  ShapeBudget shape_budget;            // shared by fluid_regions and colliders
};

struct KeySpec {
  std::string path;  // dotted
  std::string type;  // with its range, e.g. "number > 0"
  std::string unit;  // "-" when dimensionless
  std::string doc;
  std::function<void(const Field&, SceneConfig&, ReadState&)> read;
  std::function<std::string(const SceneConfig&)> write;  // YAML text; a block list starts "\n"
  // For a key whose value names a rule (0 = automatic): the value the rule gives for this
  // config, which scene.yaml states in a comment after the key. Empty: none.
  std::function<std::string(const SceneConfig&)> used = {};
};

const std::vector<std::string> kTransferNames(kTransferSchemeNames.begin(),  // TransferScheme order
                                              kTransferSchemeNames.end());
// The schemes that blend by method.flip_ratio (or, with blending false, those that take 0),
// as "a or b".
std::string schemes_that_blend(bool blending) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < kTransferNames.size(); ++k)
    if (uses_flip_ratio(static_cast<TransferScheme>(k)) == blending)
      names.push_back(kTransferNames[k]);
  return join(names, " or ");
}
const std::vector<std::string> kPolicyNames{"warn", "fail"};
const std::vector<std::string> kSeedingNames{"jittered", "lattice"};
const std::vector<std::string> kFormatNames{"vtp", "csv", "none"};
const std::vector<std::string> kRenderNames{"none", "png"};
const std::vector<std::string> kColourFieldNames{"speed", "pressure", "vorticity"};
bool positive(double v) { return v > 0.0; }
bool non_negative(double v) { return v >= 0.0; }
// SlipCondition order; colliders take the first two (the law of the wall is for domain walls).
const std::vector<std::string> kSlipNames{"free", "no", "wall_law"};
const std::vector<std::string> kColliderSlipNames{"free", "no"};
const std::vector<std::string> kWallNames{"left", "right", "bottom", "top"};  // WallMaterials order

std::optional<double> read_friction(const Field& f) {
  if (f.node.IsNull()) return std::nullopt;
  return read_checked(f, [](double v) { return v >= 0.0; }, "a number >= 0, .inf or ~",
                      /*allow_inf=*/true);
}

// colliders[i]: a shape entry with motion and material keys.
Collider read_collider_entry(const Field& f, ShapeBudget& budget) {
  EntryKeys x;
  Collider c{read_shape_entry(f, {"velocity", "angular_velocity", "rotation_center",
                                  "oscillation", "path", "friction", "slip"},
                              &x, 0, budget),
             ColliderMotion{}, BoundaryMaterial{}};
  if (x.count("velocity")) c.motion.velocity = read_vec2(x.at("velocity"));
  if (x.count("angular_velocity")) c.motion.angular_velocity = read_number(x.at("angular_velocity"));
  if (x.count("rotation_center")) c.motion.rotation_center = read_vec2(x.at("rotation_center"));
  if (x.count("oscillation")) {
    const Field& of = x.at("oscillation");
    const std::string expected =
        "a map {amplitude: [ax, ay], angle: a, period: T, phase: p} (m, rad, s, rad; period "
        "required, the others 0 by default)";
    const auto keys = read_map_keys(of, {"amplitude", "angle", "period", "phase"}, expected);
    Oscillation o;
    // A period so short that 2 pi / T overflows would make every pose NaN.
    o.period = read_checked(
        required(keys, of, "period", expected),
        [](double v) { return v > 0.0 && std::isfinite(2.0 * M_PI / v); }, "a period > 0 [s]");
    if (keys.count("amplitude")) o.amplitude = read_vec2(keys.at("amplitude"));
    if (keys.count("angle")) o.angle = read_number(keys.at("angle"));
    if (keys.count("phase")) o.phase = read_number(keys.at("phase"));
    c.motion.oscillation = o;
  }
  if (x.count("path")) {
    const Field& pf = x.at("path");
    const std::string expected = "a list of at least 2 keyframes [t, dx, dy, angle] (s, m, m, "
                                 "rad) with increasing t";
    if (!pf.node.IsSequence() || pf.node.size() < 2) pf.fail("got " + describe(pf.node), expected);
    for (std::size_t i = 0; i < pf.node.size(); ++i) {
      const Field kf = pf.element(i);
      if (!kf.node.IsSequence() || kf.node.size() != 4)
        kf.fail("got " + describe(kf.node),
                "a keyframe of 4 numbers [t, dx, dy, angle] (s, m, m, rad)");
      Keyframe k{read_number(kf.element(0)), Vec2(read_number(kf.element(1)), read_number(kf.element(2))),
                 read_number(kf.element(3))};
      if (!c.motion.path.empty() && !(k.time > c.motion.path.back().time))
        kf.element(0).fail("time " + format_double(k.time) + " does not follow " +
                               format_double(c.motion.path.back().time),
                           "strictly increasing keyframe times");
      c.motion.path.push_back(k);
    }
    if (x.count("velocity") || x.count("angular_velocity") || x.count("oscillation"))
      pf.fail("path given together with velocity, angular_velocity or oscillation",
              "either a path or velocity/angular_velocity/oscillation, not both");
  }
  // A turning collider turns about rotation_center, which no default could guess (the domain
  // origin, the old default, swung a bar spinning in place about the corner).
  if (!x.count("rotation_center")) {
    const ColliderMotion& m = c.motion;
    const std::string expected =
        "rotation_center: [x, y] (m) beside it, the point the collider turns about";
    if (m.angular_velocity != 0.0)
      x.at("angular_velocity")
          .fail(
              "angular_velocity " + format_double(m.angular_velocity) + " without rotation_center",
              expected);
    if (m.oscillation && m.oscillation->angle != 0.0)
      x.at("oscillation")
          .fail("an oscillation that turns (angle " + format_double(m.oscillation->angle) +
                    " rad) without rotation_center",
                expected);
    for (std::size_t i = 0; i < m.path.size(); ++i)
      if (m.path[i].angle != 0.0)
        x.at("path").element(i).element(3).fail(
            "a path that turns (angle " + format_double(m.path[i].angle) +
                " rad) without rotation_center",
            expected);
  }
  if (x.count("friction")) c.material.friction = read_friction(x.at("friction"));
  if (x.count("slip")) {
    const Field& sf = x.at("slip");
    if (sf.node.IsScalar() && sf.node.Scalar() == kSlipNames[2])
      sf.fail("wall_law on a collider (the law of the wall needs a wall's distance and direction)",
              "free or no; wall_law is for the domain walls, boundary.<wall>.slip");
    c.material.slip = static_cast<SlipCondition>(read_choice(sf, kColliderSlipNames));
    if (c.material.slip == SlipCondition::kNo && c.material.friction)
      sf.fail("slip no with friction " + format_double(*c.material.friction) +
                  " (a no-slip surface has no friction law: the friction would be ignored)",
              "either slip no or a friction (with slip free)");
  }
  return c;
}

std::string collider_yaml(const Collider& c) {
  std::string entry = shape_yaml(c.shape);
  entry.pop_back();
  const ColliderMotion& m = c.motion;
  if (m.path.empty()) {
    entry += ", velocity: " + format_vec2(m.velocity) +
             ", angular_velocity: " + format_double(m.angular_velocity);
    if (const std::optional<Oscillation>& o = m.oscillation)
      entry += ", oscillation: {amplitude: " + format_vec2(o->amplitude) +
               ", angle: " + format_double(o->angle) + ", period: " + format_double(o->period) +
               ", phase: " + format_double(o->phase) + "}";
  } else {
    std::vector<std::string> keys;
    for (const Keyframe& k : m.path)
      keys.push_back("[" + format_double(k.time) + ", " + format_double(k.offset.x()) + ", " +
                     format_double(k.offset.y()) + ", " + format_double(k.angle) + "]");
    entry += ", path: [" + join(keys) + "]";
  }
  entry += ", rotation_center: " + format_vec2(m.rotation_center);
  entry += ", friction: " + (c.material.friction ? format_double(*c.material.friction) : "~");
  entry += ", slip: " + kSlipNames[static_cast<std::size_t>(c.material.slip)];
  return entry + "}";
}

// sources[i]: a bounded shape entry with velocity and either rate or keep_full.
FluidSource read_source_entry(const Field& f, ShapeBudget& budget) {
  EntryKeys x;
  FluidSource src{read_shape_entry(f, {"velocity", "rate", "keep_full"}, &x, 0, budget)};
  if (!src.shape.bounds()) f.fail("an unbounded source (inverted)", "a bounded shape");
  if (x.count("velocity")) src.velocity = read_vec2(x.at("velocity"));
  if (x.count("keep_full")) src.keep_full = read_bool(x.at("keep_full"));
  if (x.count("rate")) {
    src.rate = read_checked(x.at("rate"), non_negative, "a volume rate >= 0 [m^2/s]");
    if (src.keep_full)
      x.at("rate").fail("rate given together with keep_full: true",
                        "either rate or keep_full: true");
  } else if (!src.keep_full) {
    f.fail("a source without rate or keep_full: true", "rate: r [m^2/s] or keep_full: true");
  }
  return src;
}

std::vector<std::string> grid_names() { return to_strings(grid_type_names()); }
std::vector<std::string> solver_names() { return to_strings(linear_solver_names()); }


void add_solver_keys(std::vector<KeySpec>& specs, const std::string& prefix,
                     LinearSolverConfig StepParams::*member, const std::string& stage) {
  specs.push_back(
      {prefix + ".linear_solver", "one of: " + join(solver_names()), "-",
       "Linear solver of the " + stage + " system (names from the solver registry).",
       [member](const Field& f, SceneConfig& c, ReadState&) {
         (c.step.*member).name = solver_names()[read_choice(f, solver_names())];
       },
       [member](const SceneConfig& c) { return format_string((c.step.*member).name); }});
  specs.push_back(
      {prefix + ".tolerance", "number in (0, 1)", "-",
       "Stop when ||b - A x||_2 <= tolerance * ||b||_2 (relative residual).",
       [member](const Field& f, SceneConfig& c, ReadState&) {
         (c.step.*member).tolerance = read_checked(
             f, [](double v) { return v > 0.0 && v < 1.0; }, "a number in (0, 1)");
       },
       [member](const SceneConfig& c) { return format_double((c.step.*member).tolerance); }});
  specs.push_back(
      {prefix + ".max_iterations", "integer >= 1", "-",
       "Iteration limit of the " + stage + " solve.",
       [member](const Field& f, SceneConfig& c, ReadState&) {
         (c.step.*member).max_iterations = read_int(f, 1, "an integer >= 1");
       },
       [member](const SceneConfig& c) { return std::to_string((c.step.*member).max_iterations); }});
  specs.push_back(
      {prefix + ".on_nonconvergence", "one of: " + join(kPolicyNames), "-",
       "When the " + stage +
           " solve misses the tolerance: warn (stderr line, flag in stats.csv) or fail "
           "(stop with exit status 3).",
       [member](const Field& f, SceneConfig& c, ReadState&) {
         (c.step.*member).on_nonconvergence = read_choice(f, kPolicyNames) == 0
                                                  ? NonConvergencePolicy::kWarn
                                                  : NonConvergencePolicy::kFail;
       },
       [member](const SceneConfig& c) {
         return kPolicyNames[(c.step.*member).on_nonconvergence == NonConvergencePolicy::kWarn ? 0
                                                                                               : 1];
       }});
  specs.push_back(
      {prefix + ".warm_start", "true or false", "-",
       "Start the " + stage + " solve from the previous solution (" +
           (stage == "pressure" ? "the last substep's pressure" : "the explicit velocity") +
           ") instead of 0.",
       [member](const Field& f, SceneConfig& c, ReadState&) {
         (c.step.*member).warm_start = read_bool(f);
       },
       [member](const SceneConfig& c) {
         return std::string((c.step.*member).warm_start ? "true" : "false");
       }});
  // Per-method parameters, nested under the method: PREFIX.METHOD.PARAMETER, as the registry
  // declares them (an unknown parameter is an unknown key under PREFIX.METHOD).
  for (const std::string& method : solver_names()) {
    for (const SolverParameter& p : linear_solver_parameters(method)) {
      const std::string key = method + "." + std::string(p.name);
      std::string type;
      switch (p.type) {
        case SolverParameterType::kNumber:
          type = "number in [" + format_double(p.min) + ", " + format_double(p.max) + "]";
          break;
        case SolverParameterType::kInteger:
          type = "integer in [" + std::to_string(static_cast<long long>(p.min)) + ", " +
                 std::to_string(static_cast<long long>(p.max)) + "]";
          break;
        case SolverParameterType::kBool:
          type = "true or false";
          break;
      }
      specs.push_back(
          {prefix + "." + key, type, "-",
           std::string(p.meaning) + " (" + method + " only).",
           [member, key, p, type](const Field& f, SceneConfig& c, ReadState&) {
             double v = 0.0;
             if (p.type == SolverParameterType::kBool) {
               v = read_bool(f) ? 1.0 : 0.0;
             } else if (p.type == SolverParameterType::kInteger) {
               v = static_cast<double>(read_integer(f, static_cast<std::int64_t>(p.min),
                                                    static_cast<std::int64_t>(p.max),
                                                    "an " + type));
             } else {
               v = read_number(f);
               if (!(v >= p.min && v <= p.max))
                 f.fail("got " + describe(f.node) + " (out of range)", "a " + type);
             }
             (c.step.*member).parameters[key] = v;
           },
           [member, method, p](const SceneConfig& c) {
             const double v = solver_parameter(c.step.*member, method, p);
             switch (p.type) {
               case SolverParameterType::kBool:
                 return std::string(v != 0.0 ? "true" : "false");
               case SolverParameterType::kInteger:
                 return std::to_string(static_cast<long long>(v));
               case SolverParameterType::kNumber:
                 break;
             }
             return format_double(v);
           }});
    }
  }
}

std::vector<KeySpec> build_key_specs() {
  std::vector<KeySpec> s;
  // domain
  s.push_back({"domain.size", "[number > 0, number > 0]", "m",
               "Width and height of the simulation box (origin .. origin + size).",
               [](const Field& f, SceneConfig&, ReadState& st) {
                 const Vec2 v = read_vec2(f);
                 for (int i = 0; i < 2; ++i)
                   if (!(v[i] > 0.0))
                     f.element(static_cast<std::size_t>(i))
                         .fail("got " + format_double(v[i]) + " (out of range)", "a size > 0 [m]");
                 st.size = v;
                 st.size_field = f;
               },
               [](const SceneConfig& c) {
                 const Box2& d = c.grid.domain;
                 return format_vec2(
                     Vec2(exact_extent(d.min.x(), d.max.x()), exact_extent(d.min.y(), d.max.y())));
               }});
  s.push_back({"domain.origin", "[number, number]", "m", "Lower-left corner of the simulation box.",
               [](const Field& f, SceneConfig&, ReadState& st) {
                 st.origin = read_vec2(f);
                 st.origin_field = f;
               },
               [](const SceneConfig& c) { return format_vec2(c.grid.domain.min); }});
  s.push_back({"domain.resolution", "[integer >= 1, integer >= 1]", "cells",
               "Cells along x and y (the finest level on a quadtree).",
               [](const Field& f, SceneConfig& c, ReadState& state) {
                 if (!f.node.IsSequence() || f.node.size() != 2)
                   f.fail("got " + describe(f.node), "a list of 2 integers");
                 state.resolution = f;
                 for (std::size_t i = 0; i < 2; ++i)
                   c.grid.resolution[i] = static_cast<Index>(
                       read_integer(f.element(i), 1, std::numeric_limits<Index>::max(),
                                    "an integer >= 1 (cells)"));
                 // Grid ids are 32-bit (core/types.h): the faces, the most numerous element,
                 // (nx + 1) ny + nx (ny + 1) of them, must be numbered by an Index.
                 const std::int64_t nx = c.grid.resolution[0], ny = c.grid.resolution[1];
                 if ((nx + 1) * ny + nx * (ny + 1) > std::numeric_limits<Index>::max())
                   f.fail("got " + std::to_string(nx) + " x " + std::to_string(ny) +
                              " cells (out of range: more faces than 32-bit grid ids number)",
                          "at most " + std::to_string(std::numeric_limits<Index>::max()) +
                              " faces, (nx + 1) ny + nx (ny + 1), e.g. 32767 x 32767 cells");
               },
               [](const SceneConfig& c) {
                 return "[" + std::to_string(c.grid.resolution[0]) + ", " +
                        std::to_string(c.grid.resolution[1]) + "]";
               }});
  s.push_back({"domain.grid", "one of: " + join(grid_names()), "-",
               "Grid type (names from the grid registry).",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.grid.type = grid_names()[read_choice(f, grid_names())];
                 c.grid_type_at = f.sources->where(f.mark(), f.path);
               },
               [](const SceneConfig& c) { return format_string(c.grid.type); }});
  // gravity
  s.push_back({"gravity", "[number, number]", "m/s^2", "Body acceleration.",
               [](const Field& f, SceneConfig& c, ReadState&) { c.step.gravity = read_vec2(f); },
               [](const SceneConfig& c) { return format_vec2(c.step.gravity); }});
  // fluid
  s.push_back({"fluid.density", "number > 0", "kg/m^3", "Density of the liquid.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.density = read_checked(f, positive, "a density > 0 [kg/m^3]");
               },
               [](const SceneConfig& c) { return format_double(c.step.density); }});
  s.push_back({"fluid.viscosity", "number >= 0", "Pa*s",
               "Dynamic viscosity mu; 0 skips the viscosity stage.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.viscosity = read_checked(f, non_negative, "a viscosity >= 0 [Pa*s]");
               },
               [](const SceneConfig& c) { return format_double(c.step.viscosity); }});
  s.push_back({"fluid.surface_tension", "number >= 0", "N/m",
               "Surface tension coefficient sigma (water 0.0728); 0 = none.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.surface_tension =
                     read_checked(f, non_negative, "a surface tension >= 0 [N/m]");
               },
               [](const SceneConfig& c) { return format_double(c.step.surface_tension); }});
  // time
  s.push_back({"time.fps", "number > 0", "1/s", "Output frames per simulated second.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.time.fps = read_checked(f, positive, "a frame rate > 0 [1/s]");
               },
               [](const SceneConfig& c) { return format_double(c.time.fps); }});
  s.push_back({"time.frames", "integer >= 1", "frames", "Frames simulated after the initial one.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 // A run of zero frames would write only the initial state: almost always a typo
                 // or a lost override, so it is refused (issue 6).
                 c.time.frames = read_int(f, 1, "an integer >= 1");
               },
               [](const SceneConfig& c) { return std::to_string(c.time.frames); }});
  s.push_back({"time.cfl", "number > 0", "cells",
               "Largest distance per substep of the fluid cells' centre velocity (the mean of "
               "each cell's two faces per axis, the seed's and Jet's rule), after the step's "
               "gravity; a particle beside a faster face can go somewhat further.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.time.cfl = read_checked(f, positive, "a number > 0 (cells per substep)");
               },
               [](const SceneConfig& c) { return format_double(c.time.cfl); }});
  s.push_back({"time.max_substeps", "integer >= 1", "-",
               "Substeps allowed per frame; needing more is a simulation failure.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.time.max_substeps = read_int(f, 1, "an integer >= 1");
               },
               [](const SceneConfig& c) { return std::to_string(c.time.max_substeps); }});
  // method
  s.push_back({"method.transfer", "one of: " + join(kTransferNames), "-",
               "Particle/grid transfer: pic (flip_ratio 0), flip (blended with PIC by "
               "flip_ratio) or apic (affine PIC, Jiang et al. 2015; flip_ratio 0).",
               [](const Field& f, SceneConfig& c, ReadState& st) {
                 c.step.transfer = static_cast<TransferScheme>(read_choice(f, kTransferNames));
                 st.transfer = f;
               },
               [](const SceneConfig& c) {
                 return kTransferNames[static_cast<std::size_t>(c.step.transfer)];
               }});
  s.push_back({"method.flip_ratio", "number in [0, 1]", "-",
               "FLIP share of the grid-to-particle update: 0 = PIC, 1 = pure FLIP. Must be 0 "
               "(or absent) with transfer: " + schemes_that_blend(false) +
                   ". A --set of method.transfer to another scheme than the file's drops the "
                   "file's flip_ratio, unless both schemes blend by it.",
               [](const Field& f, SceneConfig& c, ReadState& st) {
                 c.step.flip_ratio = read_checked(
                     f, [](double v) { return v >= 0.0 && v <= 1.0; }, "a number in [0, 1]");
                 st.flip_ratio = f;
               },
               [](const SceneConfig& c) { return format_double(c.step.flip_ratio); }});
  s.push_back({"method.advection_reflection", "boolean", "-",
               "Advection-reflection (Zehnder et al. 2018): each substep is a half step whose "
               "particles receive the reflection 2P - I of the projection, then an ordinary "
               "half step; time.cfl bounds each half, so the projections per simulated second "
               "stay about the same. false (default): one projection per substep.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.advection_reflection = read_bool(f);
               },
               [](const SceneConfig& c) {
                 return std::string(c.step.advection_reflection ? "true" : "false");
               }});
  // solver
  add_solver_keys(s, "solver.pressure", &StepParams::pressure_solver, "pressure");
  s.push_back({"solver.pressure.min_surface_fraction", "number in (0, 1]", "-",
               "Smallest ghost-fluid fraction theta at the free surface (clamps 1/theta).",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.min_surface_fraction = read_checked(
                     f, [](double v) { return v > 0.0 && v <= 1.0; }, "a number in (0, 1]");
               },
               [](const SceneConfig& c) { return format_double(c.step.min_surface_fraction); }});
  add_solver_keys(s, "solver.viscosity", &StepParams::viscosity_solver, "viscosity");
  s.push_back({"solver.extrapolation.layers", "integer >= 0", "faces",
               "Layers of faces the velocity is extrapolated into air; 0 = ceil(cfl) + 2.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.extrapolation_layers = read_int(f, 0, "an integer >= 0");
               },
               [](const SceneConfig& c) { return std::to_string(c.step.extrapolation_layers); },
               [](const SceneConfig& c) {
                 return c.step.extrapolation_layers > 0
                            ? std::string()
                            : std::to_string(extrapolation_layers_used(0, c.time.cfl)) +
                                  " at cfl " + format_double(c.time.cfl);
               }});
  s.push_back({"solver.surface.method", "one of: averaged, nearest", "-",
               "Liquid level set from the particles: averaged (Zhu & Bridson 2005, kernel radius "
               "2 cells) or nearest (the seed's distance to the nearest particle minus r).",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 static const std::vector<std::string> names{"averaged", "nearest"};
                 c.step.surface.method = read_choice(f, names) == 0 ? SurfaceMethod::kAveraged
                                                                    : SurfaceMethod::kNearest;
               },
               [](const SceneConfig& c) {
                 return std::string(c.step.surface.method == SurfaceMethod::kAveraged ? "averaged"
                                                                                      : "nearest");
               }});
  s.push_back({"solver.surface.radius", "0 or a number in [0.5, 2]", "cells",
               "Particle radius r of the level set phi = distance - r; 0 = the method's own (1.2 "
               "for averaged, the seed's 1.2/sqrt(2) = 0.85 for nearest).",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.surface.radius = read_checked(
                     f, [](double v) { return v == 0.0 || (v >= 0.5 && v <= 2.0); },
                     "0 or a number in [0.5, 2] (cells)");
               },
               [](const SceneConfig& c) { return format_double(c.step.surface.radius); },
               [](const SceneConfig& c) {
                 return c.step.surface.radius > 0.0
                            ? std::string()
                            : format_short(c.step.surface.radius_cells()) + " for " +
                                  (c.step.surface.method == SurfaceMethod::kAveraged ? "averaged"
                                                                                     : "nearest");
               }});
  s.push_back({"solver.density_correction.strength", "number in [0, 1]", "-",
               "Fraction of the particle density error removed once per frame by moving "
               "particles (Kugelstadt et al. 2021); 0 = off.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.density_correction = read_checked(
                     f, [](double v) { return v >= 0.0 && v <= 1.0; }, "a number in [0, 1]");
               },
               [](const SceneConfig& c) { return format_double(c.step.density_correction); }});
  // boundary
  s.push_back({"boundary.friction", "number >= 0 or .inf", "-",
               "Friction coefficient lambda on walls and colliders: 0 = free slip, .inf = no "
               "slip.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.friction =
                     read_checked(f, non_negative, "a number >= 0 or .inf", /*allow_inf=*/true);
               },
               [](const SceneConfig& c) { return format_double(c.step.friction); }});
  for (int w = 0; w < 4; ++w) {
    const std::string wall = kWallNames[static_cast<std::size_t>(w)];
    s.push_back({"boundary." + wall + ".friction", "number >= 0, .inf or ~", "-",
                 "Friction coefficient lambda of the " + wall +
                     " domain wall; ~ (or absent) = boundary.friction.",
                 [w](const Field& f, SceneConfig& c, ReadState&) {
                   c.walls[static_cast<std::size_t>(w)].friction = read_friction(f);
                 },
                 [w](const SceneConfig& c) {
                   const auto& m = c.walls[static_cast<std::size_t>(w)].friction;
                   return m ? format_double(*m) : std::string("~");
                 }});
    s.push_back({"boundary." + wall + ".slip", "one of: " + join(kSlipNames), "-",
                 "free: the friction law; no: no-slip, u = 0 on the wall (a viscous fluid: "
                 "the viscosity stage's wall stress; an inviscid one: the tangential velocity "
                 "of the faces beside the wall is removed; no friction on that wall); "
                 "wall_law: the wall stress of Spalding's law of the wall for a smooth wall "
                 "(needs fluid.viscosity > 0) at the " + wall + " wall.",
                 [w](const Field& f, SceneConfig& c, ReadState& state) {
                   c.walls[static_cast<std::size_t>(w)].slip =
                       static_cast<SlipCondition>(read_choice(f, kSlipNames));
                   state.wall_slip[static_cast<std::size_t>(w)] = f;
                 },
                 [w](const SceneConfig& c) {
                   return kSlipNames[static_cast<std::size_t>(
                       c.walls[static_cast<std::size_t>(w)].slip)];
                 }});
  }
  // particles
  s.push_back({"particles.per_cell", "integer, a perfect square >= 1", "particles",
               "Particles seeded per grid cell (1, 4, 9, 16, ...).",
               [](const Field& f, SceneConfig& c, ReadState& state) {
                 state.per_cell = f;
                 const int n = read_int(f, 1, "a positive perfect square (1, 4, 9, 16, ...)");
                 const int root = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
                 if (root * root != n)
                   f.fail("got " + describe(f.node) + " (not a perfect square)",
                          "a positive perfect square (1, 4, 9, 16, ...)");
                 c.particles.per_cell = n;
               },
               [](const SceneConfig& c) { return std::to_string(c.particles.per_cell); }});
  s.push_back({"particles.seed", "integer >= 0", "-",
               "Random seed of the jitter; the same seed gives the same particles.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.particles.seed = static_cast<std::uint64_t>(read_integer(
                     f, 0, std::numeric_limits<std::int64_t>::max(), "an integer >= 0"));
               },
               [](const SceneConfig& c) { return std::to_string(c.particles.seed); }});
  s.push_back({"particles.max_count", "integer >= 0", "particles",
               "Particle budget: sources stop emitting at this many particles (one warning); "
               "0 = no limit.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.step.sources.max_particles = static_cast<std::size_t>(read_integer(
                     f, 0, std::numeric_limits<std::int64_t>::max(), "an integer >= 0"));
               },
               [](const SceneConfig& c) { return std::to_string(c.step.sources.max_particles); }});
  s.push_back({"particles.seeding", "one of: " + join(kSeedingNames), "-",
               "jittered: one particle at a random place in each stratum; lattice: at each "
               "stratum's centre.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.particles.pattern = read_choice(f, kSeedingNames) == 0
                                           ? SeedingPattern::kJittered
                                           : SeedingPattern::kLattice;
               },
               [](const SceneConfig& c) {
                 return kSeedingNames[c.particles.pattern == SeedingPattern::kJittered ? 0 : 1];
               }});
  s.push_back({"particles.sort_by_cell", "true or false", "-",
               "Reorder the particles by grid cell once a frame (faster transfers; the "
               "particles' indices, and their order in the particle files, change).",
               [](const Field& f, SceneConfig& c, ReadState&) { c.sort_particles = read_bool(f); },
               [](const SceneConfig& c) {
                 return std::string(c.sort_particles ? "true" : "false");
               }});
  // threads
  s.push_back({"threads", "integer >= 0", "threads",
               "Worker threads; 0 = all cores, except that tide run now and then runs a few "
               "frames on one thread and goes on with one while that is measured faster (a "
               "busy machine; apps/thread_choice.h). Results do not depend on it.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.threads = read_int(f, 0, "an integer >= 0");
               },
               [](const SceneConfig& c) { return std::to_string(c.threads); }});
  // shapes
  s.push_back({"fluid_regions", "list of shapes (+ velocity)", "m, m/s",
               "Regions filled with liquid at the start, each with an optional initial velocity "
               "[u, v]; a bounded region must overlap the domain. Empty = no liquid.",
               [](const Field& f, SceneConfig& c, ReadState& st) {
                 c.fluid_regions.clear();
                 st.region_fields.clear();
                 if (f.node.IsNull()) return;
                 if (!f.node.IsSequence()) f.fail("got " + describe(f.node), "a list of shapes");
                 for (std::size_t i = 0; i < f.node.size(); ++i) {
                   EntryKeys extras;
                   FluidRegion region{read_shape_entry(f.element(i), {"velocity"}, &extras, 0, st.shape_budget)};
                   if (extras.count("velocity"))  // else the struct default
                     region.velocity = read_vec2(extras.at("velocity"));
                   c.fluid_regions.push_back(std::move(region));
                   st.region_fields.push_back(f.element(i));
                 }
               },
               [](const SceneConfig& c) {
                 if (c.fluid_regions.empty()) return std::string("[]");
                 std::string out;
                 for (const FluidRegion& r : c.fluid_regions) {
                   std::string entry = shape_yaml(r.shape);
                   entry.pop_back();  // reopen the entry's map to add the velocity
                   out += "\n- " + entry + ", velocity: " + format_vec2(r.velocity) + "}";
                 }
                 return out;
               }});
  s.push_back({"colliders", "list of shapes (+ motion, friction, slip)", "m, m/s, rad/s",
               "Solids besides the domain walls (invert: true makes a container). Static unless "
               "an entry moves: velocity [u, v] and angular_velocity w (counterclockwise) about "
               "rotation_center [x, y], plus an oscillation {amplitude, angle, period, phase}, "
               "or a keyframed path [[t, dx, dy, angle], ...]; friction "
               "(default boundary.friction) and slip: free | no per collider (slip: no takes no "
               "friction).",
               [](const Field& f, SceneConfig& c, ReadState& st) {
                 c.colliders.clear();
                 if (f.node.IsNull()) return;
                 if (!f.node.IsSequence()) f.fail("got " + describe(f.node), "a list of shapes");
                 st.collider_fields.clear();
                 for (std::size_t i = 0; i < f.node.size(); ++i) {
                   c.colliders.push_back(read_collider_entry(f.element(i), st.shape_budget));
                   st.collider_fields.push_back(f.element(i));
                 }
               },
               [](const SceneConfig& c) {
                 if (c.colliders.empty()) return std::string("[]");
                 std::string out;
                 for (const Collider& col : c.colliders) out += "\n- " + collider_yaml(col);
                 return out;
               }});
  s.push_back({"sources", "list of shapes (+ velocity, rate | keep_full)", "m, m/s, m^2/s",
               "Continuous sources of liquid: bounded shapes whose particles take `velocity` "
               "[u, v] each substep and that emit either `rate` [m^2/s] of liquid or, with "
               "keep_full: true, whatever keeps them full (jittered at particles.per_cell, "
               "seeded by particles.seed).",
               [](const Field& f, SceneConfig& c, ReadState& st) {
                 c.step.sources.sources.clear();
                 if (f.node.IsNull()) return;
                 if (!f.node.IsSequence()) f.fail("got " + describe(f.node), "a list of shapes");
                 st.source_fields.clear();
                 for (std::size_t i = 0; i < f.node.size(); ++i) {
                   c.step.sources.sources.push_back(read_source_entry(f.element(i), st.shape_budget));
                   st.source_fields.push_back(f.element(i));
                 }
               },
               [](const SceneConfig& c) {
                 if (c.step.sources.sources.empty()) return std::string("[]");
                 std::string out;
                 for (const FluidSource& src : c.step.sources.sources) {
                   std::string entry = shape_yaml(src.shape);
                   entry.pop_back();
                   entry += ", velocity: " + format_vec2(src.velocity);
                   entry += src.keep_full ? std::string(", keep_full: true")
                                          : ", rate: " + format_double(src.rate);
                   out += "\n- " + entry + "}";
                 }
                 return out;
               }});
  s.push_back({"drains", "list of shapes", "m",
               "Regions that remove every particle entering them (after each substep's "
               "advection).",
               [](const Field& f, SceneConfig& c, ReadState& st) {
                 c.step.sources.drains.clear();
                 if (f.node.IsNull()) return;
                 if (!f.node.IsSequence()) f.fail("got " + describe(f.node), "a list of shapes");
                 st.drain_fields.clear();
                 for (std::size_t i = 0; i < f.node.size(); ++i) {
                   c.step.sources.drains.push_back(read_shape_entry(f.element(i), {}, nullptr, 0, st.shape_budget));
                   st.drain_fields.push_back(f.element(i));
                 }
               },
               [](const SceneConfig& c) {
                 if (c.step.sources.drains.empty()) return std::string("[]");
                 std::string out;
                 for (const Shape& d : c.step.sources.drains) out += "\n- " + shape_yaml(d);
                 return out;
               }});
  // output
  s.push_back({"output.dir", "string (path)", "-",
               "Output directory; relative paths are relative to the working directory.",
               [](const Field& f, SceneConfig& c, ReadState&) { c.output.dir = read_string(f); },
               [](const SceneConfig& c) { return format_string(c.output.dir.string()); }});
  s.push_back({"output.every", "integer >= 1", "frames",
               "Write particles every N frames (stats.csv gets every frame).",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.output.every = read_int(f, 1, "an integer >= 1");
               },
               [](const SceneConfig& c) { return std::to_string(c.output.every); }});
  s.push_back({"output.checkpoint_every", "integer >= 0", "frames",
               "Write the whole simulation state to DIR/checkpoints/NNNNN.ckpt every N frames "
               "(the newest two are kept), for tide run --resume DIR; 0 = none (an interrupted "
               "run still writes one).",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.output.checkpoint_every = read_int(f, 0, "an integer >= 0");
               },
               [](const SceneConfig& c) { return std::to_string(c.output.checkpoint_every); }});
  s.push_back({"output.particle_format", "one of: " + join(kFormatNames), "-",
               "Particle files: vtp (VTK PolyData), csv (x,y,u,v) or none.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 const std::size_t i = read_choice(f, kFormatNames);
                 c.output.particle_format = i == 0   ? ParticleFormat::kVtp
                                            : i == 1 ? ParticleFormat::kCsv
                                                     : ParticleFormat::kNone;
               },
               [](const SceneConfig& c) {
                 switch (c.output.particle_format) {
                   case ParticleFormat::kVtp:
                     return kFormatNames[0];
                   case ParticleFormat::kCsv:
                     return kFormatNames[1];
                   case ParticleFormat::kNone:
                     return kFormatNames[2];
                 }
                 return kFormatNames[0];
               }});
  s.push_back({"output.render", "one of: " + join(kRenderNames), "-",
               "Rendered pictures: png writes DIR/frames/NNNNN.png every output.every frames "
               "(particles coloured by output.render_field, colour bar, solids, time).",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.output.render =
                     read_choice(f, kRenderNames) == 0 ? RenderFormat::kNone : RenderFormat::kPng;
               },
               [](const SceneConfig& c) {
                 return kRenderNames[c.output.render == RenderFormat::kNone ? 0 : 1];
               }});
  // At least 240 px: the colour bar's column takes about 80 px, and the time label about 130
  // px of the domain's width; below that they overlapped the picture (a new-user trial).
  s.push_back({"output.render_width", "integer in [240, 8192]", "px",
               "Width of rendered pictures; the height follows the domain's aspect ratio.",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.output.render_width = static_cast<int>(
                     read_integer(f, 240, 8192, "an integer in [240, 8192] (pixels)"));
               },
               [](const SceneConfig& c) { return std::to_string(c.output.render_width); }});
  s.push_back({"output.render_field", "one of: " + join(kColourFieldNames), "-",
               "What rendered particles are coloured by: speed [m/s], pressure [Pa] or "
               "vorticity [1/s].",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.output.render_field =
                     static_cast<ColourField>(read_choice(f, kColourFieldNames));
               },
               [](const SceneConfig& c) {
                 return kColourFieldNames[static_cast<std::size_t>(c.output.render_field)];
               }});
  s.push_back({"output.render_range", "number >= 0", "m/s, Pa or 1/s",
               "Top of the colour scale in the unit of output.render_field (vorticity: "
               "-range..range); 0 = automatic from the initial state (the free-fall speed from "
               "the highest particle, its hydrostatic pressure).",
               [](const Field& f, SceneConfig& c, ReadState&) {
                 c.output.render_range = read_checked(f, non_negative, "a number >= 0");
               },
               [](const SceneConfig& c) { return format_double(c.output.render_range); }});
  return s;
}

const std::vector<KeySpec>& key_specs() {
  static const std::vector<KeySpec> specs = build_key_specs();
  return specs;
}

const KeySpec* find_spec(const std::string& path) {
  for (const KeySpec& spec : key_specs())
    if (spec.path == path) return &spec;
  return nullptr;
}

// The key names valid directly under `prefix` ("" = top level), in table order.
std::vector<std::string> child_keys(const std::string& prefix) {
  std::vector<std::string> out;
  const std::string start = prefix.empty() ? "" : prefix + ".";
  for (const KeySpec& spec : key_specs()) {
    if (spec.path.compare(0, start.size(), start) != 0 || spec.path.size() == start.size())
      continue;
    const std::string rest = spec.path.substr(start.size());
    const std::string name = rest.substr(0, rest.find('.'));
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  }
  return out;
}

bool is_section(const std::string& path) { return !find_spec(path) && !child_keys(path).empty(); }

// ---------------------------------------------------------------------------------------------
// Reading the tree

void read_section(const Field& f, SceneConfig& config, ReadState& state) {
  const std::vector<std::string> valid = child_keys(f.path);
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    if (!it->first.IsScalar()) {
      Field{it->first, f.mark(), f.path, f.sources}.fail("got a non-scalar key", "key names");
    }
    const std::string key = it->first.Scalar();
    const std::string path = f.path.empty() ? key : f.path + "." + key;
    const Field child{it->second, it->first.Mark(), path, f.sources};
    const Field key_field{it->first, it->first.Mark(), path, f.sources};
    // Duplicates: yaml-cpp keeps both entries; the later would silently win.
    std::size_t count = 0;
    for (auto jt = f.node.begin(); jt != it; ++jt)
      if (jt->first.IsScalar() && jt->first.Scalar() == key) ++count;
    if (count > 0) key_field.fail("duplicate key", "each key once");

    if (const KeySpec* spec = find_spec(path)) {
      spec->read(child, config, state);
    } else if (is_section(path)) {
      if (child.node.IsNull()) continue;  // "solver:" with nothing under it
      if (!child.node.IsMap())
        child.fail("got " + describe(child.node), "a map of: " + join(child_keys(path)));
      read_section(child, config, state);
    } else {
      key_field.fail(unknown_key_message(key, valid));
    }
  }
}

// A scene whose grid and seeded particles cannot fit in this machine's memory is refused before
// anything is allocated (apps/memory_estimate.h), naming the key that makes it so large.
void check_fits_in_memory(const SceneConfig& config, const ReadState& state) {
  const double physical = physical_memory_bytes();
  if (!(physical > 0.0) || estimate_memory(config, /*cheap_bound=*/true).bytes <= physical) return;
  const MemoryEstimate need = estimate_memory(config);
  if (need.bytes <= physical) return;
  const auto count = [](double n) {
    char text[32];
    std::snprintf(text, sizeof(text), n < 1e7 ? "%.0f" : "%.3g", n);
    return std::string(text);
  };
  const std::string counts = count(need.cells) + " cells at about " + count(kBytesPerCell) +
                             " bytes each, " + count(need.particles) + " particles at about " +
                             count(bytes_per_particle(config)) + " bytes each";
  const std::string what = "the scene needs about " + format_bytes(need.bytes) +
                           " of memory at the start (" + counts + "), more than the " +
                           format_bytes(physical) +
                           " this machine has (its memory, or its container's limit)";
  // The grid alone too large, or already one particle a cell: only the resolution can give.
  const bool resolution_only =
      need.cells * kBytesPerCell > physical || config.particles.per_cell == 1;
  const std::optional<Field>& at =
      resolution_only || !state.per_cell ? state.resolution : state.per_cell;
  const std::string expected = resolution_only
                                   ? "a coarser domain.resolution"
                                   : "fewer particles.per_cell or a coarser domain.resolution";
  if (at) at->fail(what, expected);
  throw InputError(config.source.string() + ": " + what + "; expected " + expected);
}

// Checks that span keys, after the whole tree is read.
void finish(SceneConfig& config, const ReadState& state) {
  const GridConfig defaults;
  const Vec2 origin = state.origin.value_or(defaults.domain.min);
  const Vec2 size = state.size.value_or(defaults.domain.max - defaults.domain.min);
  config.grid.domain = Box2{origin, origin + size};
  // The box and its cells must be finite numbers a simulation can compute with: origin + size
  // must not overflow, and the cell size h and 1 / h must be finite and positive.
  for (int a = 0; a < 2; ++a) {
    const double lo = config.grid.domain.min[a], hi = config.grid.domain.max[a];
    const double h = (hi - lo) / static_cast<double>(config.grid.resolution[a]);
    if (std::isfinite(hi) && hi > lo && h > 0.0 && std::isfinite(1.0 / h)) continue;
    const std::optional<Field>& at = state.size_field ? state.size_field : state.origin_field;
    const std::string axis = a == 0 ? "x" : "y";
    const std::string what = "the domain " + format_vec2(config.grid.domain.min) + " .. " +
                             format_vec2(config.grid.domain.max) + " at " +
                             std::to_string(config.grid.resolution[a]) + " cells along " + axis +
                             " has no finite positive cell size";
    const std::string expected = "origin + size finite and size / resolution a normal number";
    if (at) at->fail(what, expected);
    throw InputError(config.source.string() + ": domain: " + what + "; expected " + expected);
  }
  // The sources seed like the initial fill.
  config.step.sources.per_cell = config.particles.per_cell;
  config.step.sources.seed = config.particles.seed;
  config.step.sources.cell_size =
      size.cwiseQuotient(Vec2(config.grid.resolution[0], config.grid.resolution[1]));

  if (!uses_flip_ratio(config.step.transfer)) {
    const std::string scheme(transfer_scheme_name(config.step.transfer));
    if (state.flip_ratio && config.step.flip_ratio != 0.0) {
      state.flip_ratio->fail("flip_ratio " + format_double(config.step.flip_ratio) +
                                 " contradicts method.transfer: " + scheme + " (" + scheme +
                                 " has no FLIP share: flip_ratio 0)",
                             "flip_ratio 0 (or absent) with " + scheme +
                                 ", or method.transfer: " + schemes_that_blend(true));
    }
    config.step.flip_ratio = 0.0;
  }

  // The law of the wall reads the fluid's kinematic viscosity and replaces the friction law on
  // its wall; with boundary.friction .inf the viscosity solve makes every wall no-slip, which
  // would count the wall's stress twice.
  for (std::size_t w = 0; w < 4; ++w) {
    if (config.walls[w].slip == SlipCondition::kNo && config.walls[w].friction)
      state.wall_slip[w]->fail(
          "slip no with boundary." + kWallNames[w] + ".friction " +
              format_double(*config.walls[w].friction) +
              " (a no-slip wall has no friction law: the friction would be ignored)",
          "either slip no or a friction on that wall (with slip free)");
    if (config.walls[w].slip != SlipCondition::kWallLaw) continue;
    const Field& at = *state.wall_slip[w];
    if (!(config.step.viscosity > 0.0))
      at.fail("wall_law with fluid.viscosity 0 (the law of the wall needs the fluid's viscosity)",
              "fluid.viscosity > 0 (water: 1.0e-3 Pa s) with wall_law, or slip free or no");
    if (config.walls[w].friction)
      at.fail("wall_law with boundary." + kWallNames[w] + ".friction " +
                  format_double(*config.walls[w].friction) +
                  " (the law of the wall replaces the friction law on its wall)",
              "no friction on a wall_law wall, or slip free");
    if (std::isinf(config.step.friction))
      at.fail("wall_law with boundary.friction .inf (every wall is then no-slip in the viscosity "
              "solve, which would count this wall's stress twice)",
              "a finite boundary.friction with wall_law");
  }
  const Box2& d = config.grid.domain;
  // A bounded shape entirely outside the domain does nothing: a mistake in its numbers.
  // (Unbounded, inverted shapes always reach the domain.)
  const auto require_overlap = [&](const Shape& shape, const Field& at, const std::string& what) {
    const std::optional<Box2> b = shape.bounds();
    if (!b) return;
    const bool overlaps = b->max.x() > d.min.x() && b->min.x() < d.max.x() &&
                          b->max.y() > d.min.y() && b->min.y() < d.max.y();
    if (!overlaps)
      at.fail("the " + what + " (bounds " + format_vec2(b->min) + " .. " + format_vec2(b->max) +
                  ") lies outside the domain " + format_vec2(d.min) + " .. " + format_vec2(d.max),
              "a " + what + " that overlaps the domain");
  };
  for (std::size_t i = 0; i < config.fluid_regions.size(); ++i)
    require_overlap(config.fluid_regions[i].shape, state.region_fields[i], "region");
  for (std::size_t i = 0; i < config.colliders.size(); ++i)
    require_overlap(collider_shape_at(config.colliders[i], 0.0), state.collider_fields[i], "collider");
  for (std::size_t i = 0; i < config.step.sources.sources.size(); ++i)
    require_overlap(config.step.sources.sources[i].shape, state.source_fields[i], "source");
  for (std::size_t i = 0; i < config.step.sources.drains.size(); ++i)
    require_overlap(config.step.sources.drains[i], state.drain_fields[i], "drain");
  // A region that would seed no particle: covered by colliders, or too thin for the particle
  // spacing. Walks the seeder's own candidate points, stopping at the first that seeds.
  const Vec2 h = d.size().cwiseQuotient(Vec2(static_cast<double>(config.grid.resolution[0]),
                                             static_cast<double>(config.grid.resolution[1])));
  std::vector<Shape> colliders_at_start;  // where the fill is seeded, at t = 0
  for (const Collider& c : config.colliders) colliders_at_start.push_back(collider_shape_at(c, 0.0));
  for (std::size_t i = 0; i < config.fluid_regions.size(); ++i) {
    const RegionSeeding seeding = probe_region_seeding(d, h, config.fluid_regions[i],
                                                       colliders_at_start, config.particles);
    if (seeding == RegionSeeding::kAllInColliders) {
      state.region_fields[i].fail(
          "the region lies entirely inside colliders, so no particle would be seeded",
          "a region with some liquid outside every collider");
    }
    if (seeding == RegionSeeding::kNoCandidate) {
      const double spacing = h.minCoeff() / std::sqrt(static_cast<double>(config.particles.per_cell));
      state.region_fields[i].fail(
          "the region holds none of the seeding points (spaced " + format_double(spacing) +
              " m at " + std::to_string(config.grid.resolution[0]) + " x " +
              std::to_string(config.grid.resolution[1]) + " cells, " +
              std::to_string(config.particles.per_cell) + " per cell), so no particle would be "
              "seeded",
          "a region at least one particle spacing across, or a finer resolution");
    }
  }
  // A source inside colliders that never move would never emit (one a moving collider covers
  // at the start may be uncovered later).
  std::vector<Shape> static_colliders;
  for (const Collider& c : config.colliders)
    if (c.motion.is_static()) static_colliders.push_back(c.shape);
  if (!static_colliders.empty())
    for (std::size_t i = 0; i < config.step.sources.sources.size(); ++i)
      if (probe_region_seeding(d, h, FluidRegion{config.step.sources.sources[i].shape, Vec2::Zero()},
                               static_colliders, config.particles) ==
          RegionSeeding::kAllInColliders)
        state.source_fields[i].fail(
            "the source lies entirely inside colliders that do not move, so it would never emit",
            "a source with some room outside every collider");
  check_fits_in_memory(config, state);
}

std::string read_file_text(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file.string() + ": cannot open scene file: is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open scene file: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file.string() + ": cannot open scene file: read error");
  return text.str();
}

// method.transfer as the tree spells it, or the default scheme's name when it is absent (any
// other node as its YAML text, so that a change of it is seen; the reader reports its type).
std::string transfer_text(const YAML::Node& root) {
  const SceneConfig defaults;
  const std::string fallback = kTransferNames[static_cast<std::size_t>(defaults.step.transfer)];
  if (!root.IsMap()) return fallback;
  const YAML::Node method = root["method"];  // const: a missing key is undefined, not added
  if (!method.IsDefined() || !method.IsMap()) return fallback;
  const YAML::Node transfer = method["transfer"];
  if (!transfer.IsDefined() || transfer.IsNull()) return fallback;
  if (transfer.IsScalar()) return transfer.Scalar();
  return YAML::Dump(transfer);
}

// Applies "dotted.key=VALUE" to the tree, creating intermediate maps; records the origin
// (`where`, the text messages name the override by).
void apply_override(const std::string& text, const std::string& where, YAML::Node& root,
                    Sources& sources) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(where +
                     ": malformed override; expected KEY=VALUE, e.g. "
                     "domain.resolution=[128,128]");
  const std::string key(trim(std::string_view(text).substr(0, eq)));
  const std::string value = text.substr(eq + 1);

  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  std::string path;
  for (const std::string& part : parts) {
    const std::vector<std::string> valid = child_keys(path);
    const std::string next = path.empty() ? part : path + "." + part;
    // fluid_regions[0].box: an element of a key's value cannot be overridden alone, only the
    // whole value; a section has no elements at all.
    if (const std::size_t bracket = part.find('['); bracket != std::string::npos && bracket > 0) {
      const std::string base = (path.empty() ? "" : path + ".") + part.substr(0, bracket);
      if (const KeySpec* spec = find_spec(base))
        throw InputError(where + ": " + key + ": an override sets a whole key, not one element " +
                         "of its value; expected " + base + "=VALUE with the whole value" +
                         (spec->type.rfind("list", 0) == 0 ? " (every element)" : ""));
      if (is_section(base))
        throw InputError(where + ": " + key + ": " + base + " is a section, not a list; " +
                         "expected " + base + ".KEY=VALUE");
    }
    if (part.empty() || (!find_spec(next) && !is_section(next))) {
      throw InputError(where + ": " + (key.empty() ? "(empty key)" : key) + ": " +
                       (part.empty() ? "malformed key; expected KEY=VALUE with a dotted key path"
                                     : unknown_key_message(part, valid)));
    }
    if (find_spec(next) && &part != &parts.back())
      throw InputError(where + ": " + key + ": '" + next + "' has no sub-keys; expected " + next +
                       "=VALUE");
    path = next;
  }

  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError(where + ": " + key + ": malformed value (" + e.msg +
                     "); expected a YAML value, e.g. 0.05, pic or [128, 128]");
  }

  YAML::Node cur = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!cur[parts[i]].IsMap()) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
    cur.reset(cur[parts[i]]);
  }
  cur[parts.back()] = parsed;

  // This override replaces everything earlier at or below its key.
  std::erase_if(sources.overrides, [&](const auto& o) {
    const std::string& k = o.first;
    return k.compare(0, key.size(), key) == 0 && (k.size() == key.size() || k[key.size()] == '.');
  });
  sources.overrides.emplace_back(key, where);
}

// YAML indents with spaces only, and yaml-cpp's message for a tab there ("end of map not
// found") does not say so. It marks the tab's own line: the hint names that line when it
// indents with a tab (before content: a tab before a comment or on a blank line is legal);
// with no mark, the first such line in the file.
std::string tab_indent_hint(const std::string& text, const YAML::Mark& mark) {
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    lines.push_back(std::string_view(text).substr(start, end - start));
    start = end + 1;
  }
  const auto tab_before_content = [](std::string_view line) {
    const std::size_t indent_end = line.find_first_not_of(' ');
    const std::size_t content = line.find_first_not_of(" \t\r");
    return indent_end != std::string_view::npos && line[indent_end] == '\t' &&
           content != std::string_view::npos && line[content] != '#';
  };
  const auto hint = [](std::size_t index) {
    return " (line " + std::to_string(index + 1) +
           " indents with a tab; YAML indents with spaces only)";
  };
  if (mark.is_null() || mark.line < 0) {
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (tab_before_content(lines[i])) return hint(i);
    return "";
  }
  const std::size_t at = static_cast<std::size_t>(mark.line);
  return at < lines.size() && tab_before_content(lines[at]) ? hint(at) : "";
}

}  // namespace

SceneConfig load_scene_config(const std::filesystem::path& file,
                              const std::vector<std::string>& overrides,
                              const std::vector<std::string>& override_origins) {
  return parse_scene_config(read_file_text(file), file, overrides, override_origins);
}

SceneConfig parse_scene_config(const std::string& text, const std::filesystem::path& file,
                               const std::vector<std::string>& overrides,
                               const std::vector<std::string>& override_origins) {
  Sources sources{file.string(), {}};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    sources.fail(e.mark, "", "malformed YAML: " + e.msg + tab_indent_hint(text, e.mark));
  }
  const Field root_field{root, root.Mark(), "(top level)", &sources};
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);  // an empty file: all defaults
  if (!root.IsMap()) root_field.fail("got " + describe(root), "a map of: " + join(child_keys("")));

  const std::string file_transfer = transfer_text(root);
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const bool named = i < override_origins.size() && !override_origins[i].empty();
    apply_override(overrides[i], named ? override_origins[i] : "--set " + overrides[i], root,
                   sources);
  }
  // The file's flip_ratio is a setting of the file's scheme: an override that switches to
  // another scheme drops it (a FLIP run's scene.yaml, flip_ratio 1, run with --set
  // method.transfer=pic; or a PIC run's, flip_ratio 0, with =flip, which would otherwise still
  // be PIC), unless both schemes blend by it (uses_flip_ratio). A flip_ratio given by an
  // override as well is kept, and checked against the scheme.
  const std::string run_transfer = transfer_text(root);
  const std::optional<TransferScheme> from = transfer_scheme_named(file_transfer);
  const std::optional<TransferScheme> to = transfer_scheme_named(run_transfer);
  const bool both_blend = from && to && uses_flip_ratio(*from) && uses_flip_ratio(*to);
  if (sources.override_for("method.transfer") && !sources.override_for("method.flip_ratio") &&
      run_transfer != file_transfer && !both_blend)
    root["method"].remove("flip_ratio");

  SceneConfig config;
  config.source = file;
  config.grid_type_at = file.string();
  ReadState state;
  read_section(Field{root, YAML::Mark(), "", &sources}, config, state);
  finish(config, state);
  return config;
}

std::string resolved_scene_yaml(const SceneConfig& config, bool notes) {
  std::string out = "# Tide scene, fully resolved (defaults and overrides applied)";
  if (!config.source.empty()) out += "; read from " + config.source.string();
  out += "\n";
  std::vector<std::string> open;  // the sections currently open
  for (const KeySpec& spec : key_specs()) {
    std::vector<std::string> parts;
    for (std::size_t start = 0;;) {
      const std::size_t dot = spec.path.find('.', start);
      parts.push_back(spec.path.substr(start, dot == std::string::npos ? dot : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common])
      ++common;
    open.resize(common);
    for (std::size_t i = common; i + 1 < parts.size(); ++i) {
      out += std::string(2 * i, ' ') + parts[i] + ":\n";
      open.push_back(parts[i]);
    }
    const std::string indent(2 * (parts.size() - 1), ' ');
    std::string value = spec.write(config);
    if (!value.empty() && value.front() == '\n') {  // a block list: indent each line
      std::string indented;
      for (char ch : value) indented += ch == '\n' ? "\n" + indent + "  " : std::string(1, ch);
      value = indented;
    } else {
      value = " " + value;
    }
    out += indent + parts.back() + ":" + value;
    if (notes && spec.used) {
      const std::string used = spec.used(config);
      if (!used.empty()) out += "  # used: " + used;
    }
    out += "\n";
  }
  return out;
}

std::string scene_schema_text() {
  const SceneConfig defaults;
  std::ostringstream out;
  out << "Tide scene file (YAML). Every key is optional; an absent key keeps its default.\n"
         "Unknown keys are errors. Units are SI. Override any key from the command line with\n"
         "--set dotted.key=VALUE (VALUE in YAML syntax, e.g. --set "
         "domain.resolution=[128,128]).\n\n";
  std::size_t w_path = 4, w_type = 4, w_default = 7;
  std::vector<std::string> default_texts;
  for (const KeySpec& spec : key_specs()) {
    std::string d = spec.write(defaults);
    if (!d.empty() && d.front() == '\n') d = "(see below)";
    default_texts.push_back(d);
    w_path = std::max(w_path, spec.path.size());
    w_type = std::max(w_type, spec.type.size());
    w_default = std::max(w_default, d.size());
  }
  const auto pad = [](const std::string& s, std::size_t w) {
    return s + std::string(w > s.size() ? w - s.size() : 0, ' ');
  };
  out << pad("KEY", w_path) << "  " << pad("TYPE", w_type) << "  " << pad("DEFAULT", w_default)
      << "  UNIT\n";
  for (std::size_t i = 0; i < key_specs().size(); ++i) {
    const KeySpec& spec = key_specs()[i];
    out << pad(spec.path, w_path) << "  " << pad(spec.type, w_type) << "  "
        << pad(default_texts[i], w_default) << "  " << spec.unit << "\n"
        << "    " << spec.doc << "\n";
  }
  out << "\nShapes (fluid_regions and colliders; lengths in m):\n"
         "  Each list entry is a map with exactly one shape key and optional modifiers:\n"
         "    {box: {min: [x, y], max: [x, y]}}                     min < max in x and y\n"
         "    {circle: {center: [x, y], radius: r}}                 r > 0\n"
         "    {polygon: {vertices: [[x, y], [x, y], [x, y], ...]}}  simple, >= 3 vertices\n"
         "    {union: [shape, shape, ...]}                          >= 1 shape\n"
         "    {intersection: [shape, shape, ...]}                   >= 1 shape\n"
         "    {difference: [shape, shape, ...]}                     the first minus the rest, >= "
         "2\n"
         "  Combinations nest; their parts are entries of the same syntax.\n"
         "  Modifiers beside the shape key:\n"
         "    invert: true       swap inside and outside (a container), default false\n"
         "    velocity: [u, v]   fluid_regions: initial velocity [m/s], default "
      << format_vec2(FluidRegion{Shape::box(Vec2(0, 0), Vec2(1, 1))}.velocity) << "\n"
      << "  Beside the shape key of a colliders entry (whole entries only, not parts):\n"
         "    velocity: [u, v]          linear velocity [m/s], default [0, 0] (static)\n"
         "    angular_velocity: w       [rad/s], counterclockwise, about rotation_center\n"
         "    rotation_center: [x, y]   [m], where the shape is written; moves with it;\n"
         "                              required when the collider turns\n"
         "    oscillation: {amplitude: [ax, ay], angle: a, period: T, phase: p}\n"
         "                              (m, rad, s, rad) adds offset A sin(2 pi t / T + p)\n"
         "                              and angle a sin(2 pi t / T + p); T required, the\n"
         "                              others 0 by default\n"
         "    path: [[t, dx, dy, angle], ...]  keyframes (s, m, m, rad), t increasing, >= 2:\n"
         "                              offset and angle linear in between, held outside;\n"
         "                              instead of velocity / angular_velocity / oscillation\n"
         "    friction: lambda          >= 0 or .inf; ~ (default) = boundary.friction\n"
         "    slip: free | no           free: the friction law; no: no-slip, without a\n"
         "                              friction (default free)\n"
         "  Beside the shape key of a sources entry (bounded shapes):\n"
         "    velocity: [u, v]          given to the particles inside every substep [m/s]\n"
         "    rate: q                   liquid volume emitted per second [m^2/s], or\n"
         "    keep_full: true           fill every empty stratum each substep\n"
         "  drains entries are plain shapes.\n"
      << "  Example:\n"
         "    fluid_regions: [ {box: {min: [0.0, 0.0], max: [0.5, 0.5]}, velocity: [1.0, 0.0]} ]\n"
         "    colliders: [ {difference: [{box: {min: [0, 0], max: [2, 2]}},\n"
         "                               {circle: {center: [1, 1], radius: 0.9}}]} ]\n";
  return out.str();
}

}  // namespace tide
