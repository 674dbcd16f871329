// scheme.*: loading and validation of ordering schemes (generator/scheme.hpp, docs/ordering.md).
//
// Bad files live in tests/bad_schemes/, one per failure class; each test pins the complete one-line message,
// line number included, because that line is the user interface of a typo.
#include "scheme.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using rotorgen::Equation;
using rotorgen::Order;
using rotorgen::Rule;
using rotorgen::Scheme;
using rotorgen::SchemeError;
using rotorgen::Source;

// A small stand-in for the generator's symbol table: enough to exercise every check.
const std::vector<std::string> kOrderable = {"v", "w", "phi", "mu"};
const std::vector<std::string> kArguments = {"v_t", "w_x"};

std::string bad_file(const std::string& name) {
  return std::string(ROTOR_SOURCE_DIR) + "/tests/bad_schemes/" + name + ".yaml";
}

// Writes `text` to a fresh file STEM.yaml in its own temporary folder and returns its path.
class TempScheme {
 public:
  TempScheme(const std::string& stem, const std::string& text) {
    static std::atomic<int> counter{0};
    dir_ = std::filesystem::temp_directory_path() /
           ("rotorgen_test_scheme_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / (stem + ".yaml")).string();
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~TempScheme() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempScheme(const TempScheme&) = delete;
  TempScheme& operator=(const TempScheme&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::filesystem::path dir_;
  std::string path_;
};

// The message load_scheme throws for `path`, or "" if it loads.
std::string error_of(const std::string& path) {
  try {
    rotorgen::load_scheme(path, kOrderable, kArguments);
  } catch (const SchemeError& e) {
    return e.what();
  }
  return "";
}

const char* const kValid = R"(# A complete scheme using every key.
name: full
description: >
  Test scheme: every key, rationals,
  signed and zero orders.
orders:
  v: 1
  w: 1
  phi: 1/2
  mu: +3/2
truncation:
  flap: 2
  lag: 5/2
  torsion: 3
  axial: 0
  hub: 2
max_field_degree: 3
modal_harmonics: 2
rules:
  - action: keep
    equations: [lag, torsion]
    sources: [aero, inertial]
    has_all: [v_t, w_x]
    has_any: [mu]
    min_degree: 2
    max_degree: 3
    from: 3
    through: 7/2
    why: "lag damping from aerodynamic rate products"
  - action: drop
    sources: [tension]
accept_inconsistency: true
)";

}  // namespace

TEST(scheme, order_arithmetic) {
  EXPECT_EQ(to_string(Order{3, 2}), "3/2");
  EXPECT_EQ(to_string(Order{-1, 2}), "-1/2");
  EXPECT_EQ(to_string(Order{2, 1}), "2");
  EXPECT_EQ(to_string(Order{4, -8}), "-1/2");  // normalised on output too
  EXPECT_EQ(to_string(Order{0, 5}), "0");
  EXPECT_EQ((Order{1, 2} + Order{1, 3}), (Order{5, 6}));
  EXPECT_EQ((Order{1, 2} + Order{1, 2}), (Order{1, 1}));
  EXPECT_EQ((Order{1, 2} - Order{3, 2}), (Order{-1, 1}));
  EXPECT_EQ((Order{2, 1} - Order{2, 1}), (Order{0, 1}));
  EXPECT_TRUE((Order{1, 3} < Order{1, 2}));
  EXPECT_FALSE((Order{1, 2} < Order{1, 2}));
  EXPECT_TRUE((Order{1, 2} <= Order{2, 4}));
  EXPECT_TRUE((Order{-1, 2} < Order{0, 1}));
  EXPECT_TRUE((Order{1, -2} < Order{1, 3}));  // an unnormalised operand still compares by value
  const long big = std::numeric_limits<long>::max();
  EXPECT_TRUE((Order{big - 1, big} < Order{big, big - 1}));  // exact: no overflow in the cross products
  EXPECT_THROW((Order{big, 1} + Order{1, 1}), std::overflow_error);
}

TEST(scheme, names) {
  std::vector<std::string> equations;
  for (Equation e : rotorgen::kAllEquations) equations.emplace_back(to_string(e));
  EXPECT_EQ(equations, (std::vector<std::string>{"flap", "lag", "torsion", "axial", "hub"}));
  std::vector<std::string> sources;
  for (Source s : rotorgen::kAllSources) sources.emplace_back(to_string(s));
  EXPECT_EQ(sources, (std::vector<std::string>{"inertial", "elastic", "tension", "aero"}));
}

TEST(scheme, near_match) {
  using rotorgen::near_match;
  EXPECT_EQ(near_match("phii", kOrderable), "phi");
  EXPECT_EQ(near_match("PHI", kOrderable), "phi");  // case-insensitive
  EXPECT_EQ(near_match("trucation", {"name", "truncation", "rules"}), "truncation");
  EXPECT_EQ(near_match("aerodynamic", {"inertial", "aero"}), "aero");  // prefix, beyond distance 2
  EXPECT_EQ(near_match("theta", {"theta_0", "theta_1c", "theta_1s"}), "theta_0");  // tie: alphabetical
  EXPECT_EQ(near_match("theta_1", {"theta_1s", "theta_1c"}), "theta_1c");
  EXPECT_EQ(near_match("lamda", {"lambda_i", "lambda"}), "lambda");  // smallest distance wins
  EXPECT_EQ(near_match("chord", {"omega", "sigma"}), "");
  EXPECT_EQ(near_match("", kOrderable), "");
  EXPECT_EQ(near_match("x", {}), "");
}

TEST(scheme, loads_valid) {
  const TempScheme file("full", kValid);
  const Scheme s = rotorgen::load_scheme(file.path(), kOrderable, kArguments);
  EXPECT_EQ(s.path, file.path());
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.description, "Test scheme: every key, rationals, signed and zero orders.");
  EXPECT_EQ(s.bytes, kValid);
  EXPECT_EQ(s.orders.size(), 4u);
  EXPECT_EQ(s.orders.at("v"), (Order{1, 1}));
  EXPECT_EQ(s.orders.at("phi"), (Order{1, 2}));
  EXPECT_EQ(s.orders.at("mu"), (Order{3, 2}));
  EXPECT_EQ(s.truncation.size(), 5u);
  EXPECT_EQ(s.truncation.at(Equation::flap), (Order{2, 1}));
  EXPECT_EQ(s.truncation.at(Equation::lag), (Order{5, 2}));
  EXPECT_EQ(s.truncation.at(Equation::axial), (Order{0, 1}));
  EXPECT_EQ(s.max_field_degree, 3);
  EXPECT_EQ(s.modal_harmonics, 2);
  EXPECT_TRUE(s.multiblade.enabled);
  EXPECT_EQ(s.multiblade.harmonics, 2);  // from modal_harmonics
  EXPECT_EQ(s.multiblade.blades, (std::vector<int>{3, 4, 5}));
  ASSERT_EQ(s.rules.size(), 2u);

  const Rule& keep = s.rules[0];
  EXPECT_EQ(keep.action, Rule::Action::keep);
  EXPECT_EQ(keep.equations, (std::vector<Equation>{Equation::lag, Equation::torsion}));
  EXPECT_EQ(keep.sources, (std::vector<Source>{Source::aero, Source::inertial}));
  EXPECT_EQ(keep.has_all, (std::vector<std::string>{"v_t", "w_x"}));
  EXPECT_EQ(keep.has_any, (std::vector<std::string>{"mu"}));
  EXPECT_EQ(keep.min_degree, 2);
  EXPECT_EQ(keep.max_degree, 3);
  EXPECT_EQ(keep.from, (Order{3, 1}));
  EXPECT_EQ(keep.through, (Order{7, 2}));
  EXPECT_EQ(keep.why, "lag damping from aerodynamic rate products");
  EXPECT_EQ(keep.line, 20);

  const Rule& drop = s.rules[1];
  EXPECT_EQ(drop.action, Rule::Action::drop);
  EXPECT_TRUE(drop.equations.empty());
  EXPECT_EQ(drop.sources, (std::vector<Source>{Source::tension}));
  EXPECT_FALSE(drop.min_degree || drop.max_degree || drop.from || drop.through);
  EXPECT_EQ(drop.line, 30);
  EXPECT_EQ(s.truncation_line, 11);
  EXPECT_TRUE(s.accept_inconsistency);
  EXPECT_EQ(s.accept_inconsistency_line, 32);
}

TEST(scheme, loads_minimal_with_defaults) {
  const TempScheme file("minimal", R"(name: minimal
description: only the required keys
orders: {v: 1, w: 1, phi: 0, mu: "2/4"}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
)");
  const Scheme s = rotorgen::load_scheme(file.path(), kOrderable, kArguments);
  EXPECT_EQ(s.orders.at("mu"), (Order{1, 2}));  // normalised
  EXPECT_EQ(s.orders.at("phi"), (Order{0, 1}));
  EXPECT_FALSE(s.max_field_degree);
  EXPECT_EQ(s.modal_harmonics, 1);
  EXPECT_TRUE(s.multiblade.enabled);
  EXPECT_EQ(s.multiblade.harmonics, 1);
  EXPECT_EQ(s.multiblade.blades, (std::vector<int>{3, 4, 5}));
  EXPECT_TRUE(s.rules.empty());
  EXPECT_FALSE(s.accept_inconsistency);
}

TEST(scheme, multiblade_key) {
  const std::string base = "name: mb\ndescription: d\norders: {v: 1, w: 1, phi: 0, mu: 1}\n"
                           "truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}\n";
  {
    const TempScheme file("mb", base + "modal_harmonics: 3\nmultiblade:\n  harmonics: 2\n  blades: [5, 2, 4]\n");
    const Scheme s = rotorgen::load_scheme(file.path(), kOrderable, kArguments);
    EXPECT_TRUE(s.multiblade.enabled);
    EXPECT_EQ(s.multiblade.harmonics, 2);  // the explicit value wins over modal_harmonics
    EXPECT_EQ(s.multiblade.blades, (std::vector<int>{2, 4, 5}));  // sorted
  }
  {
    const TempScheme file("mb", base + "modal_harmonics: 7\nmultiblade: none\n");
    const Scheme s = rotorgen::load_scheme(file.path(), kOrderable, kArguments);
    EXPECT_FALSE(s.multiblade.enabled);
  }
}

TEST(scheme, bad_files) {
  struct Case {
    const char* file;
    const char* expected;  // after "PATH:"
  };
  const Case cases[] = {
      {"unknown_symbol", "7: key 'orders.phii': unknown symbol 'phii' (did you mean 'phi'?)"},
      {"missing_order", "4: key 'orders': missing order for symbol 'phi'"},
      {"malformed", "9: key '': malformed YAML: end of sequence flow not found"},
      {"negative_truncation", "6: key 'truncation.flap': must be >= 0, got '-1'"},
      {"unknown_key", "5: key 'trucation': unknown key 'trucation' (did you mean 'truncation'?)"},
      {"unknown_rule_key", "10: key 'rules[1].equation': unknown key 'equation' (did you mean 'equations'?)"},
      {"keep_without_through",
       "9: key 'rules[1]': a keep rule requires 'through' (the highest order it re-admits)"},
      {"bad_rational", "8: key 'orders.mu': expected an integer or a rational p/q, got 'abc'"},
      {"zero_denominator", "8: key 'orders.mu': zero denominator in '1/0'"},
      {"empty", "1: key '': empty file (expected a mapping with keys name, description, orders, truncation)"},
      {"not_mapping", "2: key '': top level must be a mapping, got a list"},
      {"name_mismatch", "2: key 'name': name 'hodges_dowell' does not match the file stem 'name_mismatch'"},
      {"duplicate_key", "8: key 'orders.w': duplicate key 'w' (first given on line 6)"},
      {"missing_truncation", "5: key 'truncation': missing truncation for equation 'hub'"},
      {"bad_action", "7: key 'rules[0].action': unknown action 'kep' (did you mean 'keep'?)"},
      {"bad_equation",
       "8: key 'rules[0].equations[1]': unknown equation 'torsional' (did you mean 'torsion'?)"},
      {"bad_source",
       "10: key 'rules[0].sources[1]': unknown source 'gravity' (expected one of inertial, elastic, tension, "
       "aero)"},
      {"unknown_rule_symbol", "8: key 'rules[0].has_all[0]': unknown symbol 'v_tt' (did you mean 'v_t'?)"},
  };
  for (const Case& c : cases) {
    const std::string path = bad_file(c.file);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const std::string message = error_of(path);
    EXPECT_EQ(message, path + ":" + c.expected) << c.file;
    EXPECT_EQ(message.find('\n'), std::string::npos) << c.file;
  }
}

TEST(scheme, unreadable_file) {
  const std::string missing = bad_file("does_not_exist");
  EXPECT_EQ(error_of(missing), missing + ":0: key '': cannot read file");
  const std::string dir = std::string(ROTOR_SOURCE_DIR) + "/tests/bad_schemes";
  EXPECT_EQ(error_of(dir), dir + ":0: key '': cannot read file");
}

// Further messages, one small file each, so every branch of the validator has a pinned wording.
TEST(scheme, bad_values) {
  const std::string head = "name: x\ndescription: d\norders: {v: 1, w: 1, phi: 1, mu: 1/2}\n";
  const std::string trunc = "truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}\n";
  struct Case {
    std::string text;
    std::string expected;
  };
  const Case cases[] = {
      {head + trunc + "max_field_degree: 0\n",
       "5: key 'max_field_degree': expected a positive integer, got '0'"},
      {head + trunc + "modal_harmonics: two\n",
       "5: key 'modal_harmonics': expected an integer >= 1, got 'two'"},
      {head + "truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2, flop: 1}\n",
       "4: key 'truncation.flop': unknown equation 'flop' (did you mean 'flap'?)"},
      {head + "truncation: {flap: 1.5, lag: 2, torsion: 3, axial: 1, hub: 2}\n",
       "4: key 'truncation.flap': expected an integer or a rational p/q, got '1.5'"},
      {head + "truncation: {flap: -1/2, lag: 2, torsion: 3, axial: 1, hub: 2}\n",
       "4: key 'truncation.flap': must be >= 0, got '-1/2'"},
      {head + trunc + "rules:\n  - action: drop\n    min_degree: 3\n    max_degree: 2\n",
       "8: key 'rules[0].max_degree': max_degree 2 is below min_degree 3"},
      {head + trunc + "rules:\n  - action: keep\n    from: 3\n    through: 5/2\n",
       "8: key 'rules[0].through': through 5/2 is below from 3"},
      {head + trunc + "rules:\n  - action: drop\n    min_degree: -1\n",
       "7: key 'rules[0].min_degree': expected an integer >= 0, got '-1'"},
      {head + trunc + "rules:\n  - equations: [flap]\n",
       "6: key 'rules[0]': missing required key 'action' (keep or drop)"},
      {head + trunc + "rules:\n  - action: drop\n    equations: flap\n",
       "7: key 'rules[0].equations': expected a list of equation names, got 'flap'"},
      {head + trunc + "rules:\n  - action: drop\n    equations: [lag, lag]\n",
       "7: key 'rules[0].equations[1]': duplicate equation 'lag'"},
      {head + trunc + "rules:\n  - action: remove\n",
       "6: key 'rules[0].action': unknown action 'remove' (expected keep or drop)"},
      {head + trunc + "rules: {action: drop}\n", "5: key 'rules': expected a list of rules, got a mapping"},
      {head + trunc + "rules:\n  - action: drop\n    action: keep\n",
       "7: key 'rules[0].action': duplicate key 'action' (first given on line 6)"},
      {head + trunc + "chord: 1\n",
       "5: key 'chord': unknown key 'chord' (expected one of name, description, orders, truncation, "
       "max_field_degree, modal_harmonics, multiblade, rules, accept_inconsistency)"},
      {head + trunc + "accept_inconsistency: yes\n",
       "5: key 'accept_inconsistency': expected true or false, got 'yes'"},
      {head + trunc + "accept_inconsistency: [true]\n",
       "5: key 'accept_inconsistency': expected true or false, got a list"},
      {head + trunc + "accept_inconsistency:\n",
       "5: key 'accept_inconsistency': expected true or false, got nothing"},
      {head + trunc + "multiblade: {harmonics: 0}\n",
       "5: key 'multiblade.harmonics': expected an integer >= 1, got '0'"},
      {head + trunc + "multiblade: {harmonics: 5}\n", "5: key 'multiblade.harmonics': at most 4 harmonics, got '5'"},
      {head + trunc + "multiblade:\n  blades: [3, 1]\n",
       "6: key 'multiblade.blades[1]': expected a blade count from 2 to 12, got '1'"},
      {head + trunc + "multiblade:\n  blades: [3, 13]\n",
       "6: key 'multiblade.blades[1]': expected a blade count from 2 to 12, got '13'"},
      {head + trunc + "multiblade:\n  blades: [4, 4]\n", "6: key 'multiblade.blades[1]': duplicate blade count '4'"},
      {head + trunc + "multiblade:\n  blades: []\n",
       "6: key 'multiblade.blades': expected a non-empty list of blade counts, got a list"},
      {head + trunc + "multiblade:\n  blade: [3]\n",
       "6: key 'multiblade.blade': unknown key 'blade' (did you mean 'blades'?)"},
      {head + trunc + "multiblade: yes\n",
       "5: key 'multiblade': expected a mapping with harmonics and blades, or none, got 'yes'"},
      {head + trunc + "modal_harmonics: 6\n",
       "5: key 'modal_harmonics': at most 4 harmonics for the multiblade equations (set multiblade.harmonics or "
       "multiblade: none), got '6'"},
      {head, "1: key 'truncation': missing required key"},
      {"name: x\ndescription: \"  \"\n" + std::string("orders: {v: 1, w: 1, phi: 1, mu: 1/2}\n") + trunc,
       "2: key 'description': must not be empty"},
      {"name: x\ndescription: d\norders: {v: 1, w: 1, phi: 1, mu: 1/2/3}\n" + trunc,
       "3: key 'orders.mu': expected an integer or a rational p/q, got '1/2/3'"},
      {"name: x\ndescription: d\norders: {v: 1, w: 1, phi: 99999999999999999999, mu: 1}\n" + trunc,
       "3: key 'orders.phi': number out of range in '99999999999999999999'"},
      {"name: x\ndescription: d\norders: {v: 1, w: 1, phi: [1], mu: 1}\n" + trunc,
       "3: key 'orders.phi': expected an integer or a rational p/q, got a list"},
      {"name: x\ndescription: d\norders:\n  v: 1\n  w: 1\n  phi:\n  mu: 1\n" + trunc,
       "6: key 'orders.phi': expected an integer or a rational p/q, got nothing"},
      {"name: x\ndescription:\norders: {v: 1, w: 1, phi: 1, mu: 1/2}\n" + trunc,
       "2: key 'description': must not be empty"},
      {"name: x\ndescription: d\norders:\n" + trunc,
       "3: key 'orders': expected a mapping symbol: order, got nothing"},
      {head + trunc + "---\nname: y\n", "6: key '': expected one YAML document, got 2"},
      {"name: x\n\tdescription: d\n", "2: key '': malformed YAML: illegal tab when looking for indentation"},
  };
  for (const Case& c : cases) {
    const TempScheme file("x", c.text);
    const std::string message = error_of(file.path());
    EXPECT_EQ(message, file.path() + ":" + c.expected) << c.text;
  }
}
