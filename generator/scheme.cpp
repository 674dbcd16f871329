// Ordering schemes as data: loading and validation of models/orderings/NAME.yaml (docs/ordering.md).
//
// Every failure is a SchemeError whose what() is one line "FILE:LINE: key 'KEY': MESSAGE", so editors and CI
// logs can jump to the offending line. yaml-cpp is used only as a parser: values are read as scalars and
// converted here, because yaml-cpp's own conversions neither know rationals nor report where they failed.
#include "scheme.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include "rotor/text.hpp"
#include "rotor/yaml_documents.hpp"
#include <yaml-cpp/yaml.h>

namespace rotorgen {

// ---------------------------------------------------------------------------------------------------------
// Order arithmetic. Products of two longs are formed in 128 bits so comparisons are exact and sums cannot
// overflow silently; a result that does not fit in a long is an error, not a wrap-around.

namespace {

__extension__ typedef __int128 Wide;

Order make_order(Wide num, Wide den) {
  if (den == 0) throw std::domain_error("rotorgen::Order: zero denominator");
  if (den < 0) {
    num = -num;
    den = -den;
  }
  Wide a = num < 0 ? -num : num;
  Wide b = den;
  while (b != 0) {
    const Wide t = a % b;
    a = b;
    b = t;
  }
  if (a > 1) {
    num /= a;
    den /= a;
  }
  constexpr Wide kMax = std::numeric_limits<long>::max();
  constexpr Wide kMin = std::numeric_limits<long>::min();
  if (num > kMax || num < kMin || den > kMax) throw std::overflow_error("rotorgen::Order: overflow");
  return Order{static_cast<long>(num), static_cast<long>(den)};
}

Order normalised(const Order& o) { return make_order(o.num, o.den); }

// Sign of a - b.
int compare(const Order& a, const Order& b) {
  const Order x = normalised(a);
  const Order y = normalised(b);
  const Wide lhs = static_cast<Wide>(x.num) * y.den;
  const Wide rhs = static_cast<Wide>(y.num) * x.den;
  return lhs < rhs ? -1 : (lhs > rhs ? 1 : 0);
}

}  // namespace

bool operator<(const Order& a, const Order& b) { return compare(a, b) < 0; }
bool operator<=(const Order& a, const Order& b) { return compare(a, b) <= 0; }

Order operator+(const Order& a, const Order& b) {
  const Order x = normalised(a);
  const Order y = normalised(b);
  return make_order(static_cast<Wide>(x.num) * y.den + static_cast<Wide>(y.num) * x.den,
                    static_cast<Wide>(x.den) * y.den);
}

Order operator-(const Order& a, const Order& b) {
  const Order x = normalised(a);
  const Order y = normalised(b);
  return make_order(static_cast<Wide>(x.num) * y.den - static_cast<Wide>(y.num) * x.den,
                    static_cast<Wide>(x.den) * y.den);
}

std::string to_string(const Order& o) {
  const Order n = normalised(o);
  if (n.den == 1) return std::to_string(n.num);
  return std::to_string(n.num) + "/" + std::to_string(n.den);
}

const char* to_string(Equation e) {
  switch (e) {
    case Equation::flap: return "flap";
    case Equation::lag: return "lag";
    case Equation::torsion: return "torsion";
    case Equation::axial: return "axial";
    case Equation::hub: return "hub";
  }
  return "?";
}

const char* to_string(Source s) {
  switch (s) {
    case Source::inertial: return "inertial";
    case Source::elastic: return "elastic";
    case Source::tension: return "tension";
    case Source::aero: return "aero";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------------------
// Loading.

namespace {

constexpr const char* kTopKeys[] = {
    "name", "description", "orders", "truncation", "max_field_degree", "modal_harmonics", "multiblade", "rules",
    "accept_inconsistency"};
constexpr const char* kMultibladeKeys[] = {"harmonics", "blades"};
// Blade counts the symbolic multiblade step accepts: the Coleman transformation needs b >= 2; the upper bound
// only keeps generation time and file sizes bounded.
constexpr int kMinBlades = 2, kMaxBlades = 12;
constexpr int kMaxMultibladeHarmonics = 4;
constexpr const char* kRuleKeys[] = {"action",     "equations",  "sources", "has_all", "has_any",
                                     "min_degree", "max_degree", "from",    "through", "why"};

template <std::size_t N>
std::vector<std::string> names(const char* const (&list)[N]) {
  return std::vector<std::string>(std::begin(list), std::end(list));
}

std::vector<std::string> equation_names() {
  std::vector<std::string> out;
  for (Equation e : kAllEquations) out.emplace_back(to_string(e));
  return out;
}

std::vector<std::string> source_names() {
  std::vector<std::string> out;
  for (Source s : kAllSources) out.emplace_back(to_string(s));
  return out;
}

using rotor::text::did_you_mean;
using rotor::text::join;
using rotor::text::trim;

// Builds and throws the one-line messages; knows the file being read.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(int line, const std::string& key, const std::string& message) const {
    throw SchemeError(rotor::text::one_line(path_ + ":" + std::to_string(line) + ": key '" + key + "': " + message));
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& message) const {
    fail(line_of(at), key, message);
  }

  static int line_of(const YAML::Node& node) { return rotor::yaml::line_of(node); }
  static std::string describe(const YAML::Node& node) { return rotor::yaml::describe(node); }

  // Name of a mapping key; keys must be plain scalars.
  std::string key_name(const YAML::Node& key, const std::string& parent) const {
    if (!key.IsScalar()) fail(key, parent, "keys must be plain names, got " + describe(key));
    return key.Scalar();
  }

  // One key: value pair. `line` locates the value, or the key when the value is empty: yaml-cpp marks an
  // empty value at the start of whatever follows it, which may be several lines further down.
  struct Entry {
    YAML::Node key;
    YAML::Node value;
    std::string name;
    int line;
  };

  // Entries of a mapping in file order, rejecting duplicate keys (yaml-cpp keeps them silently).
  std::vector<Entry> entries(const YAML::Node& map, const std::string& parent) const {
    std::vector<Entry> out;
    std::map<std::string, int> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string name = key_name(it->first, parent);
      const int line = line_of(it->first);
      const auto [where, fresh] = seen.emplace(name, line);
      if (!fresh) {
        fail(line, dotted(parent, name),
             "duplicate key '" + name + "' (first given on line " + std::to_string(where->second) + ")");
      }
      out.push_back(Entry{it->first, it->second, name, it->second.IsNull() ? line : line_of(it->second)});
    }
    return out;
  }

  static std::string dotted(const std::string& parent, const std::string& name) {
    return parent.empty() ? name : parent + "." + name;
  }

  std::string scalar(const YAML::Node& value, int line, const std::string& key,
                     const std::string& expected) const {
    if (!value.IsScalar()) fail(line, key, "expected " + expected + ", got " + describe(value));
    return value.Scalar();
  }

  Order order(const YAML::Node& value, int line, const std::string& key) const {
    const std::string kExpected = "an integer or a rational p/q";
    const std::string text = trim(scalar(value, line, key, kExpected));
    const auto slash = text.find('/');
    long num = 0;
    long den = 1;
    const auto parse = [&](std::string_view part, long& out) {
      if (!part.empty() && part.front() == '+') part.remove_prefix(1);
      if (part.empty() || part.front() == '+') return false;
      const char* end = part.data() + part.size();
      const auto [ptr, ec] = std::from_chars(part.data(), end, out);
      if (ec == std::errc::result_out_of_range) fail(line, key, "number out of range in '" + text + "'");
      return ec == std::errc() && ptr == end;
    };
    const std::string_view all(text);
    const bool ok = slash == std::string::npos
                        ? parse(all, num)
                        : parse(all.substr(0, slash), num) && parse(all.substr(slash + 1), den);
    if (!ok) fail(line, key, "expected " + kExpected + ", got '" + text + "'");
    if (den == 0) fail(line, key, "zero denominator in '" + text + "'");
    Order o;
    try {
      o = make_order(num, den);
    } catch (const std::overflow_error&) {
      fail(line, key, "number out of range in '" + text + "'");
    }
    // Orders are powers of a small parameter; the derivation works in units of 1/(common denominator) and
    // could not finish for huge values (it also bounds the combination, see weights_for in derive.cpp).
    constexpr long kMax = 1000;
    if (o.num > kMax || o.num < -kMax || o.den > kMax)
      fail(line, key, "order '" + text + "' is out of range (numerator and denominator at most " +
                          std::to_string(kMax) + ")");
    return o;
  }

  int integer(const YAML::Node& value, int line, const std::string& key, int minimum,
              const std::string& expected) const {
    const std::string text = trim(scalar(value, line, key, expected));
    int out = 0;
    if (!rotor::text::parse_integer(text, out) || out < minimum) {
      fail(line, key, "expected " + expected + ", got '" + text + "'");
    }
    return out;
  }

  // A list of names drawn from `allowed`; `what` names an element in messages ("equation", "symbol").
  std::vector<std::string> name_list(const YAML::Node& value, int line, const std::string& key,
                                     const std::string& what, const std::vector<std::string>& allowed,
                                     bool list_allowed) const {
    if (!value.IsSequence()) fail(line, key, "expected a list of " + what + " names, got " + describe(value));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < value.size(); ++i) {
      const YAML::Node item = value[i];
      const std::string item_key = key + "[" + std::to_string(i) + "]";
      const std::string name = scalar(item, line_of(item), item_key, "a " + what + " name");
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        std::string hint = did_you_mean(name, allowed);
        if (hint.empty() && list_allowed) hint = " (expected one of " + join(allowed, ", ") + ")";
        fail(item, item_key, "unknown " + what + " '" + name + "'" + hint);
      }
      if (std::find(out.begin(), out.end(), name) != out.end()) {
        fail(item, item_key, "duplicate " + what + " '" + name + "'");
      }
      out.push_back(name);
    }
    return out;
  }

  [[noreturn]] void unknown_key(const YAML::Node& key_node, const std::string& key, const std::string& name,
                                const std::vector<std::string>& allowed) const {
    std::string hint = did_you_mean(name, allowed);
    if (hint.empty()) hint = " (expected one of " + join(allowed, ", ") + ")";
    fail(key_node, key, "unknown key '" + name + "'" + hint);
  }

 private:
  std::string path_;
};

Equation equation_from(const std::string& name) {
  for (Equation e : kAllEquations) {
    if (name == to_string(e)) return e;
  }
  return Equation::flap;  // unreachable: names are validated against equation_names() first
}

Source source_from(const std::string& name) {
  for (Source s : kAllSources) {
    if (name == to_string(s)) return s;
  }
  return Source::inertial;  // unreachable: names are validated against source_names() first
}

Rule read_rule(const Reader& in, const YAML::Node& node, const std::string& key,
               const std::vector<std::string>& mentionable) {
  if (!node.IsMap()) in.fail(node, key, "expected a mapping (a rule), got " + Reader::describe(node));
  Rule rule;
  rule.line = Reader::line_of(node);
  bool has_action = false;
  int through_line = 0;
  int max_degree_line = 0;
  for (const Reader::Entry& entry : in.entries(node, key)) {
    const YAML::Node& value = entry.value;
    const std::string& name = entry.name;
    const int line = entry.line;
    const std::string k = key + "." + name;
    if (name == "action") {
      const std::string action = trim(in.scalar(value, line, k, "keep or drop"));
      if (action == "keep") {
        rule.action = Rule::Action::keep;
      } else if (action == "drop") {
        rule.action = Rule::Action::drop;
      } else {
        std::string hint = did_you_mean(action, {"drop", "keep"});
        if (hint.empty()) hint = " (expected keep or drop)";
        in.fail(line, k, "unknown action '" + action + "'" + hint);
      }
      has_action = true;
    } else if (name == "equations") {
      for (const std::string& e : in.name_list(value, line, k, "equation", equation_names(), true)) {
        rule.equations.push_back(equation_from(e));
      }
    } else if (name == "sources") {
      for (const std::string& s : in.name_list(value, line, k, "source", source_names(), true)) {
        rule.sources.push_back(source_from(s));
      }
    } else if (name == "has_all") {
      rule.has_all = in.name_list(value, line, k, "symbol", mentionable, false);
    } else if (name == "has_any") {
      rule.has_any = in.name_list(value, line, k, "symbol", mentionable, false);
    } else if (name == "min_degree") {
      rule.min_degree = in.integer(value, line, k, 0, "an integer >= 0");
    } else if (name == "max_degree") {
      rule.max_degree = in.integer(value, line, k, 0, "an integer >= 0");
      max_degree_line = line;
    } else if (name == "from") {
      rule.from = in.order(value, line, k);
    } else if (name == "through") {
      rule.through = in.order(value, line, k);
      through_line = line;
    } else if (name == "why") {
      rule.why = trim(in.scalar(value, line, k, "a string"));
    } else {
      in.unknown_key(entry.key, k, name, names(kRuleKeys));
    }
  }
  if (!has_action) in.fail(node, key, "missing required key 'action' (keep or drop)");
  if (rule.action == Rule::Action::keep && !rule.through) {
    in.fail(node, key, "a keep rule requires 'through' (the highest order it re-admits)");
  }
  if (rule.min_degree && rule.max_degree && *rule.max_degree < *rule.min_degree) {
    in.fail(max_degree_line, key + ".max_degree",
            "max_degree " + std::to_string(*rule.max_degree) + " is below min_degree " +
                std::to_string(*rule.min_degree));
  }
  if (rule.from && rule.through && *rule.through < *rule.from) {
    in.fail(through_line, key + ".through",
            "through " + to_string(*rule.through) + " is below from " + to_string(*rule.from));
  }
  return rule;
}

// The YAML documents of a file: common/rotor/yaml_documents.hpp (yaml-cpp 0.7 loops forever on a stray ',').
using rotor::yaml::Documents;
using rotor::yaml::read_documents;

std::string read_file(const std::string& path, const Reader& in) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) in.fail(0, "", "cannot read file");
  std::ifstream file(path, std::ios::binary);
  if (!file) in.fail(0, "", "cannot read file");
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) in.fail(0, "", "cannot read file");
  return bytes;
}

}  // namespace

Scheme load_scheme(const std::string& path, const std::vector<std::string>& orderable,
                   const std::vector<std::string>& arguments) {
  return parse_scheme(read_file(path, Reader(path)), path, orderable, arguments);
}

Scheme parse_scheme(const std::string& bytes, const std::string& path, const std::vector<std::string>& orderable,
                    const std::vector<std::string>& arguments) {
  const Reader in(path);
  Scheme scheme;
  scheme.path = path;
  scheme.bytes = bytes;

  Documents documents;
  try {
    documents = read_documents(scheme.bytes);
  } catch (const YAML::Exception& e) {
    in.fail(e.mark.is_null() ? 1 : e.mark.line + 1, "", "malformed YAML: " + e.msg);
  }
  if (documents.stuck) {
    const YAML::Mark& at = documents.stuck_at;
    const std::size_t pos = static_cast<std::size_t>(std::max(at.pos, 0));
    const std::string what = pos < bytes.size() ? "'" + bytes.substr(pos, 1) + "'" : "end of file";
    in.fail(at.line + 1, "", "malformed YAML: unexpected " + what + " at column " + std::to_string(at.column + 1));
  }
  if (documents.count == 0 || documents.first.IsNull()) {
    in.fail(1, "", "empty file (expected a mapping with keys name, description, orders, truncation)");
  }
  if (documents.count > 1) {
    in.fail(documents.second_root.is_null() ? 1 : documents.second_root.line + 1, "",
            "expected one YAML document, got " + std::to_string(documents.count));
  }
  const YAML::Node root = documents.first;
  if (!root.IsMap()) in.fail(root, "", "top level must be a mapping, got " + Reader::describe(root));

  std::vector<std::string> mentionable = orderable;
  mentionable.insert(mentionable.end(), arguments.begin(), arguments.end());
  const std::string stem = std::filesystem::path(path).stem().string();

  bool has_name = false;
  bool has_description = false;
  bool has_orders = false;
  bool has_truncation = false;
  std::optional<int> multiblade_harmonics;
  int modal_harmonics_line = 0;
  for (const Reader::Entry& entry : in.entries(root, "")) {
    const YAML::Node& value = entry.value;
    const std::string& key = entry.name;
    const int line = entry.line;
    if (key == "name") {
      scheme.name = trim(in.scalar(value, line, key, "the scheme name"));
      if (scheme.name != stem) {
        in.fail(line, key, "name '" + scheme.name + "' does not match the file stem '" + stem + "'");
      }
      has_name = true;
    } else if (key == "description") {
      scheme.description =
          value.IsNull() ? std::string() : trim(in.scalar(value, line, key, "a non-empty string"));
      if (scheme.description.empty()) in.fail(line, key, "must not be empty");
      has_description = true;
    } else if (key == "orders") {
      if (!value.IsMap())
        in.fail(line, key, "expected a mapping symbol: order, got " + Reader::describe(value));
      std::map<std::string, int> order_line;
      for (const Reader::Entry& item : in.entries(value, key)) {
        const std::string k = key + "." + item.name;
        if (std::find(orderable.begin(), orderable.end(), item.name) == orderable.end()) {
          in.fail(item.key, k, "unknown symbol '" + item.name + "'" + did_you_mean(item.name, orderable));
        }
        const Order o = in.order(item.value, item.line, k);
        if (o.num < 0) in.fail(item.line, k, "negative orders are not supported (expected an order >= 0)");
        scheme.orders[item.name] = o;
        order_line[item.name] = item.line;
      }
      // theta' = d(theta)/dx carries the order of `twist`: it cannot be smaller than the order of theta, or the
      // x-derivative of a kept term could not be truncated consistently.
      if (scheme.orders.count("twist") && scheme.orders.count("theta") &&
          scheme.orders.at("twist") < scheme.orders.at("theta"))
        in.fail(order_line.at("twist"), key + ".twist",
                "the order of twist (theta') must be >= the order of theta (" + to_string(scheme.orders.at("theta")) +
                    ")");
      for (const std::string& symbol : orderable) {
        if (!scheme.orders.count(symbol))
          in.fail(entry.key, key, "missing order for symbol '" + symbol + "'");
      }
      has_orders = true;
    } else if (key == "truncation") {
      if (!value.IsMap()) {
        in.fail(line, key, "expected a mapping equation: order, got " + Reader::describe(value));
      }
      const std::vector<std::string> allowed = equation_names();
      for (const Reader::Entry& item : in.entries(value, key)) {
        const std::string k = key + "." + item.name;
        if (std::find(allowed.begin(), allowed.end(), item.name) == allowed.end()) {
          std::string hint = did_you_mean(item.name, allowed);
          if (hint.empty()) hint = " (expected one of " + join(allowed, ", ") + ")";
          in.fail(item.key, k, "unknown equation '" + item.name + "'" + hint);
        }
        const Order o = in.order(item.value, item.line, k);
        if (o < Order{}) in.fail(item.line, k, "must be >= 0, got '" + to_string(o) + "'");
        scheme.truncation[equation_from(item.name)] = o;
      }
      scheme.truncation_line = Reader::line_of(entry.key);
      for (Equation e : kAllEquations) {
        if (!scheme.truncation.count(e)) {
          in.fail(entry.key, key, std::string("missing truncation for equation '") + to_string(e) + "'");
        }
      }
      has_truncation = true;
    } else if (key == "max_field_degree") {
      scheme.max_field_degree = in.integer(value, line, key, 1, "a positive integer");
    } else if (key == "modal_harmonics") {
      scheme.modal_harmonics = in.integer(value, line, key, 1, "an integer >= 1");
      modal_harmonics_line = line;
    } else if (key == "multiblade") {
      if (value.IsScalar() && trim(value.Scalar()) == "none") {
        scheme.multiblade.enabled = false;
        continue;
      }
      if (!value.IsMap())
        in.fail(line, key, "expected a mapping with harmonics and blades, or none, got " + Reader::describe(value));
      for (const Reader::Entry& item : in.entries(value, key)) {
        const std::string k = key + "." + item.name;
        if (item.name == "harmonics") {
          multiblade_harmonics = in.integer(item.value, item.line, k, 1, "an integer >= 1");
          if (*multiblade_harmonics > kMaxMultibladeHarmonics)
            in.fail(item.line, k, "at most " + std::to_string(kMaxMultibladeHarmonics) + " harmonics, got '" +
                                      std::to_string(*multiblade_harmonics) + "'");
        } else if (item.name == "blades") {
          if (!item.value.IsSequence() || item.value.size() == 0)
            in.fail(item.line, k, "expected a non-empty list of blade counts, got " + Reader::describe(item.value));
          scheme.multiblade.blades.clear();
          for (std::size_t i = 0; i < item.value.size(); ++i) {
            const YAML::Node b = item.value[i];
            const std::string bk = k + "[" + std::to_string(i) + "]";
            const int n = in.integer(b, Reader::line_of(b), bk, kMinBlades,
                                     "a blade count from " + std::to_string(kMinBlades) + " to " +
                                         std::to_string(kMaxBlades));
            if (n > kMaxBlades)
              in.fail(b, bk, "expected a blade count from " + std::to_string(kMinBlades) + " to " +
                                 std::to_string(kMaxBlades) + ", got '" + std::to_string(n) + "'");
            if (std::find(scheme.multiblade.blades.begin(), scheme.multiblade.blades.end(), n) !=
                scheme.multiblade.blades.end())
              in.fail(b, bk, "duplicate blade count '" + std::to_string(n) + "'");
            scheme.multiblade.blades.push_back(n);
          }
          std::sort(scheme.multiblade.blades.begin(), scheme.multiblade.blades.end());
        } else {
          in.unknown_key(item.key, k, item.name, names(kMultibladeKeys));
        }
      }
    } else if (key == "accept_inconsistency") {
      const std::string text = trim(in.scalar(value, line, key, "true or false"));
      if (text != "true" && text != "false") in.fail(line, key, "expected true or false, got '" + text + "'");
      scheme.accept_inconsistency = text == "true";
      scheme.accept_inconsistency_line = line;
    } else if (key == "rules") {
      if (value.IsNull()) continue;  // `rules:` with nothing under it means no rules
      if (!value.IsSequence()) in.fail(line, key, "expected a list of rules, got " + Reader::describe(value));
      for (std::size_t i = 0; i < value.size(); ++i) {
        scheme.rules.push_back(read_rule(in, value[i], key + "[" + std::to_string(i) + "]", mentionable));
      }
    } else {
      in.unknown_key(entry.key, key, key, names(kTopKeys));
    }
  }

  const auto require = [&](bool present, const char* key) {
    if (!present) in.fail(root, key, "missing required key");
  };
  require(has_name, "name");
  require(has_description, "description");
  require(has_orders, "orders");
  require(has_truncation, "truncation");
  scheme.multiblade.harmonics = multiblade_harmonics.value_or(scheme.modal_harmonics);
  if (scheme.multiblade.enabled && !multiblade_harmonics && scheme.multiblade.harmonics > kMaxMultibladeHarmonics)
    in.fail(modal_harmonics_line, "modal_harmonics",
            "at most " + std::to_string(kMaxMultibladeHarmonics) +
                " harmonics for the multiblade equations (set multiblade.harmonics or multiblade: none), got '" +
                std::to_string(scheme.modal_harmonics) + "'");
  return scheme;
}

}  // namespace rotorgen
