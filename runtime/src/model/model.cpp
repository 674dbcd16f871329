// Model files: YAML -> validated rotor::Model (docs/model_format.md).
//
// Every failure is a ModelError whose what() is one line, "FILE:LINE: key 'KEY': MESSAGE" (the house style of
// generator/scheme.cpp), or "--set KEY=VALUE: key 'KEY': MESSAGE" when the offending value came from an
// override. yaml-cpp is used only as a parser: values are read as scalars and converted here, so that every
// conversion failure can name its line and key.
#include "rotor/model/model.hpp"

#include "rotor/text.hpp"
#include "rotor/yaml_documents.hpp"
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <sstream>
#include <string_view>
#include <utility>

#include "rotor/scheme_registry.hpp"

namespace rotor {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = 0.5 * kPi;
// Mapping stations closer than this are the same station (the root and tip checks of blade.sections).
constexpr double kStationTolerance = 1e-12;

// ---------------------------------------------------------------------------------------------------------
// Text helpers: common/rotor/text.hpp (shared with the scheme loader, generator/scheme.cpp).
using rotor::text::format_number;
using rotor::text::join;
using rotor::text::lower;
using rotor::text::near_match;
using rotor::text::one_line;
using rotor::text::trim;

// True when `key` is `path` or lies below it ("a.b" covers "a.b", "a.b.c" and "a.b[0]").
bool covers(const std::string& path, const std::string& key) {
  if (key.size() < path.size() || key.compare(0, path.size(), path) != 0) return false;
  return key.size() == path.size() || key[path.size()] == '.' || key[path.size()] == '[';
}

// ---------------------------------------------------------------------------------------------------------
// The YAML documents of a file: common/rotor/yaml_documents.hpp (yaml-cpp 0.7 loops forever on a stray ',').
using rotor::yaml::Documents;
using rotor::yaml::read_documents;

// ---------------------------------------------------------------------------------------------------------
// The known keys, per section, for messages and suggestions.

const std::vector<std::string> kTopKeys = {"description", "rotor", "blade", "flight", "aero", "analysis"};
const std::vector<std::string> kRotorKeys = {"blades",       "lock_number", "solidity",  "lift_slope",
                                             "profile_drag", "precone",     "hub_radius"};
const std::vector<std::string> kBladeCommonKeys = {
    "structure", "chord",          "mass_radius_of_gyration", "inertia_ratio", "tension_torsion",
    "twist",     "flap_frequency", "lag_frequency",           "modes",         "coupling"};
const std::vector<std::string> kBladeElasticKeys = {"flap_stiffness",
                                                    "lag_stiffness",
                                                    "torsion_stiffness",
                                                    "torsion_frequency",
                                                    "nonrotating_flap_frequency",
                                                    "nonrotating_lag_frequency",
                                                    "nonrotating_torsion_frequency",
                                                    "sections",
                                                    "root_torsion_stiffness"};
const std::vector<std::string> kBladeRigidKeys = {"hinge_offset", "torsion"};
const std::vector<std::string> kModesKeys = {"flap", "lag", "torsion"};
const std::vector<std::string> kSectionKeys = {
    "x", "mass", "flap_stiffness", "lag_stiffness", "torsion_stiffness", "mass_radius_of_gyration"};
const std::vector<std::string> kFlightKeys = {"collective",      "thrust_coefficient", "advance_ratio",
                                              "shaft_angle",     "trim",               "weight_coefficient",
                                              "flat_plate_area", "theta_1c",           "theta_1s",
                                              "moment_target",   "trim_fields"};
const std::vector<std::string> kAeroKeys = {"reversed_flow", "inflow", "inflow_ratio"};
const std::vector<std::string> kAnalysisKeys = {"scheme", "harmonics", "frame", "floquet_method"};

std::vector<std::string> prefixed(const std::string& parent, const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& n : names) out.push_back(parent.empty() ? n : parent + "." + n);
  return out;
}

// Every dotted key of the format (for "did you mean" across sections: rotor.lag_frequency -> blade.*).
std::vector<std::string> all_dotted_keys() {
  std::vector<std::string> out = kTopKeys;
  const auto add = [&](const std::string& parent, const std::vector<std::string>& names) {
    for (const std::string& n : prefixed(parent, names)) out.push_back(n);
  };
  add("rotor", kRotorKeys);
  add("blade", kBladeCommonKeys);
  add("blade", kBladeElasticKeys);
  add("blade", kBladeRigidKeys);
  add("blade.modes", kModesKeys);
  add("flight", kFlightKeys);
  add("aero", kAeroKeys);
  add("analysis", kAnalysisKeys);
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Reader: builds and throws the one-line messages; knows the file and which keys came from overrides.

struct Origin {
  std::string path;  // dotted key the override set
  std::string text;  // the override as typed
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  void add_origin(Origin origin) { origins_.push_back(std::move(origin)); }

  [[noreturn]] void fail(int line, const std::string& key, const std::string& message) const {
    // Blame the latest override that set this key or a mapping above it; failing that, one that set something
    // inside it (e.g. blade.modes all zero after --set blade.modes.lag=0).
    std::string where = file_ + ":" + std::to_string(line);
    const Origin* blamed = nullptr;
    for (auto it = origins_.rbegin(); it != origins_.rend() && blamed == nullptr && !key.empty(); ++it) {
      if (covers(it->path, key)) blamed = &*it;
    }
    for (auto it = origins_.rbegin(); it != origins_.rend() && blamed == nullptr && !key.empty(); ++it) {
      if (covers(key, it->path)) blamed = &*it;
    }
    if (blamed != nullptr) where = "--set " + blamed->text;
    throw ModelError(one_line(where + ": key '" + key + "': " + message));
  }

  static int line_of(const YAML::Node& node) {
    const YAML::Mark mark = node.Mark();
    return mark.is_null() ? 1 : mark.line + 1;
  }

  static std::string describe(const YAML::Node& node) {
    switch (node.Type()) {
      case YAML::NodeType::Null: return "nothing";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Map: return "a mapping";
      default: return "'" + node.Scalar() + "'";
    }
  }

 private:
  std::string file_;
  std::vector<Origin> origins_;
};

// One key: value pair of a mapping, located. `line` is the value's line, or the key's when the value is
// empty (yaml-cpp marks an empty value at whatever follows it).
struct Entry {
  YAML::Node value;
  std::string name;  // the key as written
  std::string key;   // the dotted key
  int key_line = 1;
  int line = 1;
  std::size_t index = 0;  // position in the mapping (overrides that add a key append it at the end)
};

// The entries of one mapping, in file order, with lookup by name.
class Mapping {
 public:
  Mapping(const Reader& in, const YAML::Node& map, std::string path, int line)
      : in_(&in), path_(std::move(path)), line_(line) {
    std::map<std::string, int> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node k = it->first;  // by value: the iterator hands out a temporary pair
      const YAML::Node v = it->second;
      const int key_line = Reader::line_of(k);
      if (!k.IsScalar()) in.fail(key_line, path_, "expected plain key names, got " + Reader::describe(k));
      Entry e;
      e.name = k.Scalar();
      e.key = path_.empty() ? e.name : path_ + "." + e.name;
      e.value = v;
      e.key_line = key_line;
      e.line = v.IsNull() ? key_line : Reader::line_of(v);
      e.index = entries_.size();
      const auto [where, fresh] = seen.emplace(e.name, key_line);
      if (!fresh) {
        in.fail(key_line, e.key,
                "duplicate key '" + e.name + "' (first given on line " + std::to_string(where->second) + ")");
      }
      entries_.push_back(std::move(e));
    }
  }

  const std::string& path() const { return path_; }
  int line() const { return line_; }
  const std::vector<Entry>& entries() const { return entries_; }
  std::string dotted(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }

  const Entry* find(const std::string& name) const {
    for (const Entry& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }

  const Entry& require(const std::string& name, const std::string& what) const {
    const Entry* e = find(name);
    if (e == nullptr) in_->fail(line_, dotted(name), "missing required key; expected " + what);
    return *e;
  }

  // Rejects the first key (in file order) that is not in `allowed`. Keys in `elsewhere` get `why` instead of
  // a suggestion (e.g. an elastic-only key in a rigid blade).
  void check_keys(const std::vector<std::string>& allowed, const std::vector<std::string>& elsewhere = {},
                  const std::string& why = "") const {
    for (const Entry& e : entries_) {
      if (std::find(allowed.begin(), allowed.end(), e.name) != allowed.end()) continue;
      if (std::find(elsewhere.begin(), elsewhere.end(), e.name) != elsewhere.end()) {
        in_->fail(e.key_line, e.key, why);
      }
      std::string hint;
      std::string m = near_match(e.name, allowed);
      if (!m.empty()) {
        hint = " (did you mean '" + dotted(m) + "'?)";
      } else {
        // The right name under the wrong heading: suggest the section it belongs to.
        for (const std::string& k : all_dotted_keys()) {
          const auto dot = k.rfind('.');
          if (dot != std::string::npos && k.compare(dot + 1, std::string::npos, e.name) == 0 && k != e.key) {
            hint = " (did you mean '" + k + "'?)";
            break;
          }
        }
      }
      if (hint.empty()) {
        hint = allowed.size() <= 8 ? " (expected one of " + join(prefixed(path_, allowed), ", ") + ")"
                                   : " (see docs/model_format.md for the keys of '" + path_ + "')";
      }
      in_->fail(e.key_line, e.key, "unknown key '" + e.name + "'" + hint);
    }
  }

 private:
  const Reader* in_;
  std::string path_;
  int line_;
  std::vector<Entry> entries_;
};

// ---------------------------------------------------------------------------------------------------------
// Value conversions. Each names what it expected and what it got.

std::string scalar_text(const Reader& in, const Entry& e, const std::string& expected) {
  if (!e.value.IsScalar()) in.fail(e.line, e.key, "expected " + expected + ", got " + Reader::describe(e.value));
  return trim(e.value.Scalar());
}

// Strict decimal number: the whole text, finite. Returns false if it is not one.
bool parse_number(std::string_view text, double& out) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

double number(const Reader& in, const Entry& e) {
  const std::string text = scalar_text(in, e, "a number");
  double v = 0.0;
  if (!parse_number(text, v)) in.fail(e.line, e.key, "expected a number, got '" + text + "'");
  return v;
}

// A number in [lo, hi] (or open at either end): `range` is how the message states it ("> 0", ">= 0 and < 1").
struct Range {
  double lo = -HUGE_VAL;
  bool lo_open = false;
  double hi = HUGE_VAL;
  bool hi_open = false;
  std::string text;
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
};

const Range kPositive{0.0, true, HUGE_VAL, false, "> 0"};
const Range kNonNegative{0.0, false, HUGE_VAL, false, ">= 0"};
const Range kUnit{0.0, false, 1.0, true, ">= 0 and < 1"};
const Range kClosedUnit{0.0, false, 1.0, false, ">= 0 and <= 1"};
const Range kAnyNumber{};

double number_in(const Reader& in, const Entry& e, const Range& range) {
  const double v = number(in, e);
  if (!range.contains(v)) {
    in.fail(e.line, e.key, "expected a number " + range.text + ", got '" + trim(e.value.Scalar()) + "'");
  }
  return v;
}

// An angle: a number (radians) or a string "<number> deg" / "<number> rad". Returns radians.
double angle(const Reader& in, const Entry& e, double max_abs) {
  const std::string kExpected = "an angle (a number in radians, or a string like \"5 deg\")";
  const std::string text = scalar_text(in, e, kExpected);
  double v = 0.0;
  bool ok = parse_number(text, v);
  if (!ok) {
    const std::string l = lower(text);
    for (const auto& [suffix, factor] : {std::pair<std::string, double>{"deg", kPi / 180.0}, {"rad", 1.0}}) {
      if (l.size() > suffix.size() && l.compare(l.size() - suffix.size(), suffix.size(), suffix) == 0) {
        ok = parse_number(trim(std::string_view(text).substr(0, text.size() - suffix.size())), v);
        v *= factor;
        break;
      }
    }
  }
  if (!ok) in.fail(e.line, e.key, "expected " + kExpected + ", got '" + text + "'");
  if (!(std::abs(v) < max_abs)) {
    in.fail(e.line, e.key, "expected an angle of magnitude < " + format_number(max_abs) + " rad, got '" + text + "'");
  }
  return v;
}

int integer(const Reader& in, const Entry& e, int minimum, int maximum) {
  const std::string expected = maximum == minimum + 1 ? std::to_string(minimum) + " or " + std::to_string(maximum)
                                                      : "an integer >= " + std::to_string(minimum);
  const std::string text = scalar_text(in, e, expected);
  std::string_view digits(text);
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  int out = 0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, out);
  if (digits.empty() || digits.front() == '+' || ec != std::errc() || ptr != end || out < minimum || out > maximum) {
    in.fail(e.line, e.key, "expected " + expected + ", got '" + text + "'");
  }
  return out;
}

bool boolean(const Reader& in, const Entry& e) {
  const std::string text = scalar_text(in, e, "true or false");
  if (text == "true") return true;
  if (text == "false") return false;
  in.fail(e.line, e.key, "expected true or false, got '" + text + "'");
}

// One of `options`, with a near-match hint.
std::string choice(const Reader& in, const Entry& e, const std::vector<std::string>& options) {
  std::vector<std::string> quoted;
  for (const std::string& o : options) quoted.push_back(o);
  const std::string expected = options.size() == 2 ? options[0] + " or " + options[1] : "one of " + join(quoted, ", ");
  const std::string text = scalar_text(in, e, expected);
  if (std::find(options.begin(), options.end(), text) != options.end()) return text;
  const std::string m = near_match(text, options);
  in.fail(e.line, e.key,
          "expected " + expected + ", got '" + text + "'" + (m.empty() ? "" : " (did you mean '" + m + "'?)"));
}

Mapping subsection(const Reader& in, const Entry& e, const std::string& what) {
  if (!e.value.IsMap()) in.fail(e.line, e.key, "expected " + what + ", got " + Reader::describe(e.value));
  return Mapping(in, e.value, e.key, e.key_line);
}

std::optional<double> optional_number(const Reader& in, const Mapping& s, const std::string& name, const Range& range) {
  if (const Entry* e = s.find(name)) return number_in(in, *e, range);
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------------------
// Overrides.

// Splits "a.b[2].c" into tokens; numeric tokens are list indices. Returns false if malformed.
struct PathToken {
  std::string name;
  long index = -1;  // >= 0 for a list index
};

bool split_path(const std::string& key, std::vector<PathToken>& tokens) {
  std::size_t i = 0;
  bool expect_name = true;
  while (i < key.size()) {
    if (key[i] == '[') {
      const auto close = key.find(']', i);
      if (close == std::string::npos || close == i + 1) return false;
      long index = 0;
      const auto [ptr, ec] = std::from_chars(key.data() + i + 1, key.data() + close, index);
      if (ec != std::errc() || ptr != key.data() + close || index < 0) return false;
      if (tokens.empty()) return false;
      tokens.push_back(PathToken{"", index});
      i = close + 1;
      expect_name = false;
      if (i < key.size() && key[i] != '.' && key[i] != '[') return false;
      continue;
    }
    if (key[i] == '.') {
      if (expect_name) return false;
      ++i;
      expect_name = true;
      continue;
    }
    if (!expect_name) return false;
    std::size_t j = i;
    while (j < key.size() && key[j] != '.' && key[j] != '[') {
      const unsigned char c = static_cast<unsigned char>(key[j]);
      if (!(std::isalnum(c) || c == '_' || c == '-')) return false;
      ++j;
    }
    tokens.push_back(PathToken{key.substr(i, j - i), -1});
    i = j;
    expect_name = false;
  }
  return !tokens.empty() && !expect_name;
}

std::string path_text(const std::vector<PathToken>& tokens, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) {
    if (tokens[i].index >= 0) {
      out += "[" + std::to_string(tokens[i].index) + "]";
    } else {
      if (!out.empty()) out += ".";
      out += tokens[i].name;
    }
  }
  return out;
}

[[noreturn]] void override_fail(const std::string& text, const std::string& key, const std::string& message) {
  throw ModelError(one_line("--set " + text + ": key '" + key + "': " + message));
}

// Sets the node at `o.key` (creating missing mappings on the way) to the parsed value. yaml-cpp's Node
// assignment rebinds the referenced node, so walking uses reset() and only the final step assigns.
void apply_override(YAML::Node& root, const Override& o) {
  std::vector<PathToken> tokens;
  split_path(o.key, tokens);  // syntax was checked by parse_override
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& ex) {
    override_fail(o.text, o.key, "malformed YAML value: " + ex.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const bool last = i + 1 == tokens.size();
    const PathToken& t = tokens[i];
    const std::string here = path_text(tokens, i);
    if (t.index >= 0) {
      if (!cur.IsSequence()) override_fail(o.text, o.key, "'" + here + "' is not a list");
      if (static_cast<std::size_t>(t.index) >= cur.size()) {
        override_fail(o.text, o.key,
                      "index " + std::to_string(t.index) + " is out of range ('" + here + "' has " +
                          std::to_string(cur.size()) + " entries)");
      }
      if (last) {
        cur[static_cast<std::size_t>(t.index)] = value;
        return;
      }
      YAML::Node child = cur[static_cast<std::size_t>(t.index)];
      cur.reset(child);
    } else {
      if (cur.IsNull()) cur = YAML::Node(YAML::NodeType::Map);
      if (!cur.IsMap()) {
        override_fail(o.text, o.key,
                      here.empty() ? "the top level is not a mapping" : "'" + here + "' is not a mapping");
      }
      if (last) {
        cur[t.name] = value;
        return;
      }
      YAML::Node child = cur[t.name];
      if (!child.IsDefined() || child.IsNull()) {
        cur[t.name] = YAML::Node(YAML::NodeType::Map);
        child.reset(cur[t.name]);
      }
      cur.reset(child);
    }
  }
}

// ---------------------------------------------------------------------------------------------------------
// Validation, section by section.

void read_rotor(const Reader& in, const Mapping& s, Structure structure, Rotor& r) {
  s.check_keys(kRotorKeys);
  r.blades = integer(in, s.require("blades", "the number of blades, an integer >= 1"), 1, 1000);
  r.lock_number = number_in(in, s.require("lock_number", "the Lock number gamma > 0"), kPositive);
  r.solidity = number_in(in, s.require("solidity", "the solidity sigma, > 0 and <= 1"),
                         Range{0.0, true, 1.0, false, "> 0 and <= 1"});
  r.lift_slope = number_in(in, s.require("lift_slope", "the lift-curve slope a > 0, per rad"), kPositive);
  r.profile_drag = number_in(in, s.require("profile_drag", "the profile drag coefficient Cd0 >= 0"), kNonNegative);
  r.precone = angle(in, s.require("precone", "the precone angle, rad"), kHalfPi);
  if (structure == Structure::elastic) {
    r.hub_radius = number_in(in, s.require("hub_radius", "the blade root station e/R, >= 0 and < 1"), kUnit);
  } else if (const Entry* e = s.find("hub_radius")) {
    in.fail(e->key_line, e->key,
            "not used by a rigid blade (blade.structure is rigid: its root station is blade.hinge_offset)");
  }
}

// The stiffness of one elastic field: exactly one of its four ways. `column` is true if blade.sections
// carries the <field>_stiffness column.
void read_stiffness(const Reader& in, const Mapping& s, const std::string& field, int modes, const Entry* column,
                    std::optional<double>& stiffness, std::optional<double>& rotating,
                    std::optional<double>& nonrotating, StiffnessSource& source) {
  struct Way {
    std::string name;
    StiffnessSource source;
  };
  const std::vector<Way> ways = {{field + "_stiffness", StiffnessSource::stiffness},
                                 {field + "_frequency", StiffnessSource::rotating_frequency},
                                 {"nonrotating_" + field + "_frequency", StiffnessSource::nonrotating_frequency}};
  // Given ways in file order (the sections column counts at the line of blade.sections).
  std::vector<std::pair<const Entry*, StiffnessSource>> given;
  for (const Entry& e : s.entries()) {
    for (const Way& w : ways)
      if (e.name == w.name) given.emplace_back(&e, w.source);
    if (column != nullptr && &e == column) given.emplace_back(&e, StiffnessSource::table);
  }
  const auto key_of = [&](const std::pair<const Entry*, StiffnessSource>& g) {
    return g.second == StiffnessSource::table ? s.dotted("sections[]." + field + "_stiffness") : g.first->key;
  };
  if (given.size() > 1) {
    in.fail(given[1].first->key_line, key_of(given[1]),
            "conflicts with '" + key_of(given[0]) + "' (give the " + field + " stiffness one way only)");
  }
  if (given.empty()) {
    if (modes > 0) {
      in.fail(s.line(), s.dotted(field + "_stiffness"),
              "missing required key; expected one of " + s.dotted(ways[0].name) + ", " + s.dotted(ways[1].name) + ", " +
                  s.dotted(ways[2].name) + " or " + s.dotted("sections[]." + field + "_stiffness") + " (blade.modes." +
                  field + " is " + std::to_string(modes) + ")");
    }
    source = StiffnessSource::none;
    return;
  }
  const Entry& e = *given[0].first;
  source = given[0].second;
  switch (source) {
    case StiffnessSource::stiffness: stiffness = number_in(in, e, kPositive); break;
    case StiffnessSource::rotating_frequency: rotating = number_in(in, e, kPositive); break;
    case StiffnessSource::nonrotating_frequency: nonrotating = number_in(in, e, kPositive); break;
    default: break;
  }
}

std::vector<Mapping> read_sections_list(const Reader& in, const Entry& e) {
  if (!e.value.IsSequence()) {
    in.fail(e.line, e.key, "expected a list of stations {x: ..., mass: ..., ...}, got " + Reader::describe(e.value));
  }
  std::vector<Mapping> out;
  for (std::size_t i = 0; i < e.value.size(); ++i) {
    const YAML::Node item = e.value[i];
    const std::string key = e.key + "[" + std::to_string(i) + "]";
    if (!item.IsMap())
      in.fail(Reader::line_of(item), key, "expected a mapping {x: ..., ...}, got " + Reader::describe(item));
    out.emplace_back(in, item, key, Reader::line_of(item));
  }
  return out;
}

// blade.sections: stations from e to 1, columns given at every station or none.
std::vector<rotor::Section> read_sections(const Reader& in, const Entry& e, double root) {
  const std::vector<Mapping> stations = read_sections_list(in, e);
  if (stations.size() < 2) in.fail(e.line, e.key, "expected at least two stations (root and tip)");
  const std::vector<std::string> columns(kSectionKeys.begin() + 1, kSectionKeys.end());
  std::vector<rotor::Section> out;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const Mapping& st = stations[i];
    st.check_keys(kSectionKeys);
    rotor::Section sec;
    const Entry& x = st.require("x", "the station x/R");
    sec.x = number_in(in, x, kClosedUnit);
    if (i == 0 && std::abs(sec.x - root) > kStationTolerance) {
      in.fail(x.line, x.key,
              "expected the first station at the blade root x = " + format_number(root) + ", got '" +
                  trim(x.value.Scalar()) + "'");
    }
    if (i > 0) {
      const double prev = out.back().x;
      if (sec.x < prev) {
        in.fail(x.line, x.key,
                "expected stations in increasing x, got '" + trim(x.value.Scalar()) + "' after " + format_number(prev));
      }
      if (i > 1 && sec.x == prev && out[i - 2].x == prev) {
        in.fail(x.line, x.key,
                "expected at most two stations at one x (a jump), got a third at " + format_number(prev));
      }
    }
    if (i + 1 == stations.size() && std::abs(sec.x - 1.0) > kStationTolerance) {
      in.fail(x.line, x.key, "expected the last station at the tip x = 1, got '" + trim(x.value.Scalar()) + "'");
    }
    for (const std::string& c : columns) {
      const Entry* v = st.find(c);
      const bool in_first = stations[0].find(c) != nullptr;
      if (v == nullptr && in_first) {
        in.fail(st.line(), st.dotted(c),
                "missing required key; expected a value at every station, since station 0 gives this column");
      }
      if (v != nullptr && !in_first) {
        in.fail(v->key_line, v->key,
                "unexpected column; station 0 does not give it (a column is given at every station or at none)");
      }
      if (v == nullptr) continue;
      const Range& range = c == "mass_radius_of_gyration" ? kNonNegative : kPositive;
      const double value = number_in(in, *v, range);
      if (c == "mass") sec.mass = value;
      if (c == "flap_stiffness") sec.flap_stiffness = value;
      if (c == "lag_stiffness") sec.lag_stiffness = value;
      if (c == "torsion_stiffness") sec.torsion_stiffness = value;
      if (c == "mass_radius_of_gyration") sec.mass_radius_of_gyration = value;
    }
    out.push_back(sec);
  }
  return out;
}

void read_elastic_blade(const Reader& in, const Mapping& s, double root, Blade& b) {
  // Modes first: they decide which stiffnesses are required.
  const Mapping modes = subsection(in, s.require("modes", "a mapping {flap: N, lag: N, torsion: N}"),
                                   "a mapping {flap: N, lag: N, torsion: N}");
  modes.check_keys(kModesKeys);
  constexpr int kMaxModes = 1000;
  b.modes.flap = integer(in, modes.require("flap", "the number of flap modes, an integer >= 0"), 0, kMaxModes);
  b.modes.lag = integer(in, modes.require("lag", "the number of lag modes, an integer >= 0"), 0, kMaxModes);
  b.modes.torsion = integer(in, modes.require("torsion", "the number of torsion modes, an integer >= 0"), 0, kMaxModes);
  if (b.modes.flap + b.modes.lag + b.modes.torsion == 0) {
    in.fail(modes.line(), modes.path(), "expected at least one field with modes > 0, got all zero");
  }

  const Entry* sections = s.find("sections");
  if (sections != nullptr) b.sections = read_sections(in, *sections, root);
  const auto column = [&](auto member) -> const Entry* {
    if (sections == nullptr || !(b.sections.front().*member)) return nullptr;
    return sections;
  };
  read_stiffness(in, s, "flap", b.modes.flap, column(&rotor::Section::flap_stiffness), b.flap_stiffness,
                 b.flap_frequency, b.nonrotating_flap_frequency, b.flap_source);
  read_stiffness(in, s, "lag", b.modes.lag, column(&rotor::Section::lag_stiffness), b.lag_stiffness, b.lag_frequency,
                 b.nonrotating_lag_frequency, b.lag_source);
  read_stiffness(in, s, "torsion", b.modes.torsion, column(&rotor::Section::torsion_stiffness), b.torsion_stiffness,
                 b.torsion_frequency, b.nonrotating_torsion_frequency, b.torsion_source);

  // Mass radius of gyration: uniform or a sections column, not both.
  const Entry* km = s.find("mass_radius_of_gyration");
  const bool km_column = column(&rotor::Section::mass_radius_of_gyration) != nullptr;
  if (km != nullptr && km_column) {
    const bool km_first = km->index < sections->index;
    const std::string other = s.dotted("sections[].mass_radius_of_gyration");
    if (km_first) in.fail(sections->key_line, other, "conflicts with '" + km->key + "' (give k_m one way only)");
    in.fail(km->key_line, km->key, "conflicts with '" + other + "' (give k_m one way only)");
  }
  if (km != nullptr) {
    b.mass_radius_of_gyration = number_in(in, *km, b.modes.torsion > 0 ? kPositive : kNonNegative);
  } else if (!km_column) {
    s.require("mass_radius_of_gyration", "the mass radius of gyration k_m/R");
  } else if (b.modes.torsion > 0) {
    for (std::size_t i = 0; i < b.sections.size(); ++i) {
      if (*b.sections[i].mass_radius_of_gyration <= 0.0) {
        in.fail(sections->line, s.dotted("sections[" + std::to_string(i) + "].mass_radius_of_gyration"),
                "expected a number > 0 (the blade has torsion modes)");
      }
    }
  }
  b.inertia_ratio = number_in(in, s.require("inertia_ratio", "the inertia ratio k_m1/k_m2 >= 0"), kNonNegative);
  if (b.modes.torsion > 0) {
    b.tension_torsion =
        number_in(in, s.require("tension_torsion", "the tension-torsion parameter (k_A/k_m)^2 >= 0"), kNonNegative);
  } else {
    b.tension_torsion = optional_number(in, s, "tension_torsion", kNonNegative);
  }
  b.root_torsion_stiffness = optional_number(in, s, "root_torsion_stiffness", kNonNegative);
}

void read_rigid_blade(const Reader& in, const Mapping& s, Blade& b) {
  b.hinge_offset = number_in(in, s.require("hinge_offset", "the hinge offset e/R, >= 0 and < 1"), kUnit);
  const Entry& torsion = s.require("torsion", "rigid, or the root-torsion frequency per rev");
  if (torsion.value.IsScalar() && trim(torsion.value.Scalar()) == "rigid") {
    b.rigid_torsion_frequency.reset();
  } else {
    const std::string text = scalar_text(in, torsion, "rigid or a root-torsion frequency > 0");
    double v = 0.0;
    if (!parse_number(text, v) || !(v > 0.0)) {
      const std::string m = near_match(text, {"rigid"});
      in.fail(torsion.line, torsion.key,
              "expected rigid or a root-torsion frequency > 0, got '" + text + "'" +
                  (m.empty() ? "" : " (did you mean 'rigid'?)"));
    }
    b.rigid_torsion_frequency = v;
  }

  // Modes: at most one per field, defaults flap 1, lag 1, torsion 1 iff a torsion frequency is given.
  b.modes = Modes{1, 1, b.rigid_torsion_frequency ? 1 : 0};
  if (const Entry* m = s.find("modes")) {
    const Mapping modes = subsection(in, *m, "a mapping {flap: 0|1, lag: 0|1, torsion: 0|1}");
    modes.check_keys(kModesKeys);
    if (const Entry* e = modes.find("flap")) b.modes.flap = integer(in, *e, 0, 1);
    if (const Entry* e = modes.find("lag")) b.modes.lag = integer(in, *e, 0, 1);
    if (const Entry* e = modes.find("torsion")) {
      b.modes.torsion = integer(in, *e, 0, 1);
      if (b.modes.torsion == 1 && !b.rigid_torsion_frequency) {
        in.fail(e->line, e->key, "expected 0: blade.torsion is rigid, so there is no torsion degree of freedom");
      }
    }
    if (b.modes.flap + b.modes.lag + b.modes.torsion == 0) {
      in.fail(modes.line(), modes.path(), "expected at least one field with modes > 0, got all zero");
    }
  }

  // nu_beta^2 = 1 + (3/2) e/(1-e) + K_beta/(I_beta Omega^2), nu_zeta^2 = (3/2) e/(1-e) + K_zeta/(...), uniform
  // mass: a non-negative spring bounds each frequency from below.
  const double e = *b.hinge_offset;
  const double offset_term = 1.5 * e / (1.0 - e);
  const auto frequency = [&](const char* name, int modes, double floor_sq, const char* formula) {
    std::optional<double> out;
    const Entry* f = s.find(name);
    if (modes > 0 && f == nullptr) {
      s.require(name, "the rotating frequency per rev from hinge offset and root spring");
    }
    if (f == nullptr) return out;
    const double v = number_in(in, *f, kNonNegative);
    const double floor = std::sqrt(floor_sq);
    if (v < floor * (1.0 - 1e-12)) {
      in.fail(f->line, f->key,
              "expected a number >= " + format_number(floor) + " (the zero-spring value " + formula +
                  " for hinge offset e = " + format_number(e) + "), got '" + trim(f->value.Scalar()) + "'");
    }
    out = v;
    return out;
  };
  b.flap_frequency = frequency("flap_frequency", b.modes.flap, 1.0 + offset_term, "sqrt(1 + 1.5 e/(1 - e))");
  b.lag_frequency = frequency("lag_frequency", b.modes.lag, offset_term, "sqrt(1.5 e/(1 - e))");

  if (b.rigid_torsion_frequency) {
    b.mass_radius_of_gyration =
        number_in(in,
                  s.require("mass_radius_of_gyration",
                            "the mass radius of gyration k_m/R > 0, since blade.torsion is a frequency"),
                  kPositive);
    b.inertia_ratio = number_in(in, s.require("inertia_ratio", "the inertia ratio k_m1/k_m2 >= 0"), kNonNegative);
  } else {
    b.mass_radius_of_gyration = optional_number(in, s, "mass_radius_of_gyration", kNonNegative);
    b.inertia_ratio = optional_number(in, s, "inertia_ratio", kNonNegative);
  }
  b.tension_torsion = optional_number(in, s, "tension_torsion", kNonNegative);
}

void read_blade(const Reader& in, const Mapping& s, std::optional<double> hub_radius, Blade& b) {
  if (b.structure == Structure::elastic) {
    s.check_keys(
        [] {
          std::vector<std::string> k = kBladeCommonKeys;
          k.insert(k.end(), kBladeElasticKeys.begin(), kBladeElasticKeys.end());
          return k;
        }(),
        kBladeRigidKeys, "only for a rigid blade (blade.structure is elastic)");
  } else {
    s.check_keys(
        [] {
          std::vector<std::string> k = kBladeCommonKeys;
          k.insert(k.end(), kBladeRigidKeys.begin(), kBladeRigidKeys.end());
          return k;
        }(),
        kBladeElasticKeys, "only for an elastic blade (blade.structure is rigid)");
  }
  b.chord = number_in(in, s.require("chord", "the chord c/R > 0"), kPositive);
  b.twist = angle(in, s.require("twist", "the linear pretwist theta_tw, rad (0 for an untwisted blade)"), kPi);
  if (b.structure == Structure::elastic) {
    read_elastic_blade(in, s, hub_radius.value_or(0.0), b);
  } else {
    read_rigid_blade(in, s, b);
  }
  // The coupling parameter matters whenever flap and lag bend together.
  if (b.modes.flap > 0 && b.modes.lag > 0) {
    b.coupling = number_in(in, s.require("coupling", "the elastic coupling parameter R, >= 0 and <= 1"), kClosedUnit);
  } else {
    b.coupling = optional_number(in, s, "coupling", kClosedUnit);
  }
}

void read_flight(const Reader& in, const Mapping& s, Flight& f) {
  s.check_keys(kFlightKeys);
  const Entry* collective = s.find("collective");
  const Entry* thrust = s.find("thrust_coefficient");
  if (collective && thrust) {
    const bool c_first = collective->index < thrust->index;
    const Entry& second = c_first ? *thrust : *collective;
    const Entry& first = c_first ? *collective : *thrust;
    in.fail(second.key_line, second.key,
            "conflicts with '" + first.key + "' (give the collective or the thrust, not both)");
  }
  if (const Entry* t = s.find("trim")) {
    const std::string v = choice(in, *t, {"none", "fixed", "propulsive", "wind_tunnel"});
    f.trim = v == "propulsive" ? Trim::propulsive : (v == "wind_tunnel" ? Trim::wind_tunnel : Trim::none);
  }
  if (const Entry* a = s.find("theta_1c")) f.theta_1c = angle(in, *a, kHalfPi);
  if (const Entry* a = s.find("theta_1s")) f.theta_1s = angle(in, *a, kHalfPi);
  if (const Entry* t = s.find("moment_target")) {
    f.moment_target = choice(in, *t, {"zero_hub_moments", "zero_flapping"}) == "zero_flapping"
                          ? MomentTarget::zero_flapping
                          : MomentTarget::zero_hub_moments;
  }
  if (const Entry* t = s.find("trim_fields"))
    f.trim_fields = choice(in, *t, {"all", "flap"}) == "flap" ? TrimFields::flap : TrimFields::all;
  if (collective) f.collective = angle(in, *collective, kHalfPi);
  if (thrust) f.thrust_coefficient = number_in(in, *thrust, kAnyNumber);
  f.advance_ratio = number_in(in, s.require("advance_ratio", "the advance ratio mu >= 0 (0 for hover)"), kNonNegative);
  if (const Entry* a = s.find("shaft_angle")) f.shaft_angle = angle(in, *a, kHalfPi);
  f.weight_coefficient = optional_number(in, s, "weight_coefficient", kPositive);
  f.flat_plate_area = optional_number(in, s, "flat_plate_area", kNonNegative);

  switch (f.trim) {
    case Trim::none:
      if (!collective && !thrust) {
        in.fail(s.line(), s.dotted("collective"),
                "missing required key; expected flight.collective or flight.thrust_coefficient");
      }
      if (f.advance_ratio > 0.0 && !f.shaft_angle) {
        s.require("shaft_angle", "the shaft angle, rad, in forward flight (flight.advance_ratio > 0)");
      }
      break;
    case Trim::wind_tunnel:
      if (!thrust) s.require("thrust_coefficient", "the target thrust coefficient, since flight.trim is wind_tunnel");
      s.require("shaft_angle", "the shaft angle, rad, since flight.trim is wind_tunnel");
      break;
    case Trim::propulsive:
      if (thrust) {
        in.fail(thrust->key_line, thrust->key,
                "not used with flight.trim: propulsive (the thrust follows from flight.weight_coefficient)");
      }
      s.require("weight_coefficient", "C_W/sigma > 0, since flight.trim is propulsive");
      s.require("flat_plate_area", "f/(pi R^2) >= 0, since flight.trim is propulsive");
      break;
  }
}

void read_aero(const Reader& in, const Mapping& s, Aero& a) {
  s.check_keys(kAeroKeys);
  if (const Entry* e = s.find("reversed_flow")) a.reversed_flow = boolean(in, *e);
  if (const Entry* e = s.find("inflow")) {
    const std::string v = choice(in, *e, {"uniform", "dynamic", "prescribed", "none", "pitt_peters", "actuator_disk"});
    a.inflow = v == "dynamic"         ? Inflow::dynamic
               : v == "prescribed"    ? Inflow::prescribed
               : v == "none"          ? Inflow::none
               : v == "pitt_peters"   ? Inflow::pitt_peters
               : v == "actuator_disk" ? Inflow::actuator_disk
                                      : Inflow::uniform;
  }
  const Entry* ratio = s.find("inflow_ratio");
  if (a.inflow == Inflow::prescribed) {
    a.inflow_ratio = number_in(in, s.require("inflow_ratio", "the inflow ratio lambda, since aero.inflow is prescribed"),
                               kAnyNumber);
  } else if (ratio != nullptr) {
    in.fail(ratio->key_line, ratio->key,
            std::string("only with aero.inflow: prescribed (aero.inflow is ") + to_string(a.inflow) + ")");
  }
}

void read_analysis(const Reader& in, const Mapping& s, Analysis& a) {
  s.check_keys(kAnalysisKeys);
  if (const Entry* e = s.find("scheme")) {
    const std::string name = scalar_text(in, *e, "the name of a compiled ordering scheme");
    std::vector<std::string> known;
    for (const gen::SchemeEquations* scheme : gen::all_schemes()) known.emplace_back(scheme->name);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      const std::string m = near_match(name, known);
      in.fail(e->line, e->key,
              "unknown ordering scheme '" + name + "'" +
                  (m.empty() ? " (compiled in: " + join(known, ", ") + ")" : " (did you mean '" + m + "'?)"));
    }
    a.scheme = name;
  }
  if (const Entry* e = s.find("harmonics")) a.harmonics = integer(in, *e, 0, 64);
  if (const Entry* e = s.find("frame"))
    a.frame = choice(in, *e, {"single_blade", "multiblade"}) == "multiblade" ? Frame::multiblade : Frame::single_blade;
  if (const Entry* e = s.find("floquet_method"))
    a.floquet_method = choice(in, *e, {"floquet", "constant_coefficient"}) == "constant_coefficient"
                           ? FloquetMethod::constant_coefficient
                           : FloquetMethod::floquet;
}

// Cross-section checks of the analysis keys: the multiblade transformation needs b >= 2 blades, and the
// constant-coefficient approximation and the dynamic inflow models live in the fixed frame.
void check_analysis(const Reader& in, const Mapping& s, const Model& m) {
  if (m.analysis.frame == Frame::multiblade && m.rotor.blades < 2) {
    const Entry* e = s.find("frame");
    in.fail(e->line, e->key,
            "multiblade needs rotor.blades >= 2 (the Coleman transformation of " + std::to_string(m.rotor.blades) +
                " blade is the blade itself; use single_blade)");
  }
  if (m.analysis.floquet_method == FloquetMethod::constant_coefficient && m.analysis.frame != Frame::multiblade) {
    const Entry* e = s.find("floquet_method");
    in.fail(e->line, e->key, "constant_coefficient needs analysis.frame: multiblade (the rotating-frame coefficients "
                             "are periodic; their average is not a fixed-frame system)");
  }
}

Model validate(const Reader& in, const YAML::Node& root_node, const std::string& source) {
  if (!root_node.IsMap())
    in.fail(Reader::line_of(root_node), "", "top level must be a mapping, got " + Reader::describe(root_node));
  const Mapping top(in, root_node, "", 1);
  top.check_keys(kTopKeys);
  Model m;
  m.source = source;
  if (const Entry* d = top.find("description")) m.description = scalar_text(in, *d, "a string");

  const std::string kBlade = "a mapping with keys structure, chord, twist, ...";
  const Mapping blade = subsection(in, top.require("blade", kBlade), kBlade);
  m.blade.structure = choice(in, blade.require("structure", "elastic or rigid"), {"elastic", "rigid"}) == "rigid"
                          ? Structure::rigid
                          : Structure::elastic;

  const std::string kRotor = "a mapping with keys blades, lock_number, solidity, ...";
  const Mapping rotor_map = subsection(in, top.require("rotor", kRotor), kRotor);
  read_rotor(in, rotor_map, m.blade.structure, m.rotor);
  read_blade(in, blade, m.rotor.hub_radius, m.blade);

  const std::string kFlight = "a mapping with keys collective or thrust_coefficient, advance_ratio, ...";
  read_flight(in, subsection(in, top.require("flight", kFlight), kFlight), m.flight);
  if (const Entry* e = top.find("aero")) read_aero(in, subsection(in, *e, "a mapping"), m.aero);
  if (const Entry* e = top.find("analysis")) {
    const Mapping analysis = subsection(in, *e, "a mapping");
    read_analysis(in, analysis, m.analysis);
    check_analysis(in, analysis, m);
  }
  return m;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Public interface.

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) override_fail(text, trim(text), "expected dotted.key=value");
  Override o;
  o.text = text;
  o.key = trim(std::string_view(text).substr(0, eq));
  o.value = text.substr(eq + 1);
  std::vector<PathToken> tokens;
  if (o.key.empty() || !split_path(o.key, tokens)) {
    override_fail(text, o.key, "expected a dotted key like blade.lag_frequency (list items as sections[2].x)");
  }
  o.key = path_text(tokens, tokens.size());
  if (trim(o.value).empty()) override_fail(text, o.key, "expected a value after '='");
  return o;
}

double root_station(const Model& model) {
  if (model.blade.structure == Structure::rigid) return model.blade.hinge_offset.value_or(0.0);
  return model.rotor.hub_radius.value_or(0.0);
}

Model parse_model(const std::string& yaml_text, const std::string& name_for_errors,
                  const std::vector<std::string>& overrides) {
  Reader in(name_for_errors);
  std::vector<Override> parsed;
  for (const std::string& text : overrides) parsed.push_back(parse_override(text));

  Documents documents;
  try {
    documents = read_documents(yaml_text);
  } catch (const YAML::Exception& e) {
    in.fail(e.mark.is_null() ? 1 : e.mark.line + 1, "", "malformed YAML: " + e.msg);
  }
  if (documents.stuck) {
    const YAML::Mark& at = documents.stuck_at;
    const std::size_t pos = static_cast<std::size_t>(std::max(at.pos, 0));
    const std::string what = pos < yaml_text.size() ? "'" + yaml_text.substr(pos, 1) + "'" : "end of file";
    in.fail(at.line + 1, "", "malformed YAML: unexpected " + what + " at column " + std::to_string(at.column + 1));
  }
  if (documents.count > 1) {
    in.fail(documents.second_root.is_null() ? 1 : documents.second_root.line + 1, "",
            "expected one YAML document, got " + std::to_string(documents.count));
  }
  YAML::Node root = documents.count == 0 ? YAML::Node() : documents.first;
  if ((!root.IsDefined() || root.IsNull()) && parsed.empty()) {
    in.fail(1, "", "empty file (expected a mapping with keys rotor, blade, flight)");
  }
  for (const Override& o : parsed) {
    apply_override(root, o);
    in.add_origin(Origin{o.key, o.text});
  }
  return validate(in, root, name_for_errors);
}

Model load_model(const std::string& path, const std::vector<std::string>& overrides) {
  const auto unreadable = [&] { throw ModelError(path + ":0: key '': cannot read file"); };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) unreadable();
  std::ifstream file(path, std::ios::binary);
  if (!file) unreadable();
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) unreadable();
  return parse_model(bytes, path, overrides);
}

const char* to_string(Structure s) {
  switch (s) {
    case Structure::elastic: return "elastic";
    case Structure::rigid: return "rigid";
  }
  return "?";
}

const char* to_string(StiffnessSource s) {
  switch (s) {
    case StiffnessSource::none: return "none";
    case StiffnessSource::stiffness: return "stiffness";
    case StiffnessSource::rotating_frequency: return "rotating_frequency";
    case StiffnessSource::nonrotating_frequency: return "nonrotating_frequency";
    case StiffnessSource::table: return "table";
  }
  return "?";
}

const char* to_string(Trim t) {
  switch (t) {
    case Trim::none: return "none";
    case Trim::propulsive: return "propulsive";
    case Trim::wind_tunnel: return "wind_tunnel";
  }
  return "?";
}

const char* to_string(Inflow i) {
  switch (i) {
    case Inflow::uniform: return "uniform";
    case Inflow::dynamic: return "dynamic";
    case Inflow::prescribed: return "prescribed";
    case Inflow::none: return "none";
    case Inflow::pitt_peters: return "pitt_peters";
    case Inflow::actuator_disk: return "actuator_disk";
  }
  return "?";
}

const char* to_string(Frame f) {
  switch (f) {
    case Frame::single_blade: return "single_blade";
    case Frame::multiblade: return "multiblade";
  }
  return "?";
}

const char* to_string(FloquetMethod m) {
  switch (m) {
    case FloquetMethod::floquet: return "floquet";
    case FloquetMethod::constant_coefficient: return "constant_coefficient";
  }
  return "?";
}

const char* to_string(TrimFields t) { return t == TrimFields::flap ? "flap" : "all"; }

const char* to_string(MomentTarget t) {
  switch (t) {
    case MomentTarget::zero_hub_moments: return "zero_hub_moments";
    case MomentTarget::zero_flapping: return "zero_flapping";
  }
  return "?";
}

}  // namespace rotor
