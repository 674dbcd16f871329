// Ordering schemes as data: models/orderings/NAME.yaml (format documented in docs/ordering.md).
//
// A scheme assigns every orderable symbol a power of the bookkeeping parameter epsilon (rationals allowed),
// fixes the highest power kept in each residual density, and lists explicit keep/drop rules.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rotor/text.hpp"

namespace rotorgen {

/// A rational power of epsilon, always normalised (den > 0, gcd(num, den) = 1).
struct Order {
  long num = 0;
  long den = 1;
  friend bool operator==(const Order&, const Order&) = default;
};
bool operator<(const Order& a, const Order& b);
bool operator<=(const Order& a, const Order& b);
Order operator+(const Order& a, const Order& b);
Order operator-(const Order& a, const Order& b);
std::string to_string(const Order& o);  // "2", "3/2", "-1/2"

/// The residual densities a scheme truncates. `hub` covers the root force and moment densities.
enum class Equation { flap, lag, torsion, axial, hub };
inline constexpr Equation kAllEquations[] = {Equation::flap, Equation::lag, Equation::torsion, Equation::axial,
                                             Equation::hub};
const char* to_string(Equation e);  // "flap", "lag", ...

/// Where a term comes from; rules may select by it.
enum class Source { inertial, elastic, tension, aero };
inline constexpr Source kAllSources[] = {Source::inertial, Source::elastic, Source::tension, Source::aero};
const char* to_string(Source s);  // "inertial", "elastic", "tension", "aero"

/// An explicit keep/drop rule. A term matches when it belongs to one of `equations` (empty: all), comes
/// from one of `sources` (empty: any), contains every symbol of `has_all`, at least one of `has_any`
/// (if given), has a field degree within [min_degree, max_degree] (if given) and its epsilon order lies in
/// [from, through] (if given). Rules are applied in file order after truncation; the last matching rule
/// wins. `keep` re-admits terms that truncation dropped (only up to `through`, which keep requires);
/// `drop` removes terms that truncation kept.
struct Rule {
  enum class Action { keep, drop };
  Action action = Action::keep;
  std::vector<Equation> equations;
  std::vector<Source> sources;
  std::vector<std::string> has_all;  // names of argument symbols (e.g. "v_t", "w_x") or orderable symbols
  std::vector<std::string> has_any;
  std::optional<int> min_degree;
  std::optional<int> max_degree;
  std::optional<Order> from;
  std::optional<Order> through;
  std::string why;  // free text, printed in the report
  int line = 0;     // 1-based line of the rule in the scheme file
};

/// A loaded, validated ordering scheme.
struct Scheme {
  std::string path;         // as given on the command line (used in messages and the banner)
  std::string name;         // `name:` key; must equal the file stem
  std::string description;  // `description:` key (free text)
  std::string bytes;        // raw file contents, for the input hash
  std::map<std::string, Order> orders;      // every orderable symbol, exactly once
  std::map<Equation, Order> truncation;     // every Equation, highest epsilon power kept (>= 0)
  int truncation_line = 0;                  // 1-based line of `truncation:` (for the inconsistency error)
  std::optional<int> max_field_degree;      // drop terms of higher polynomial degree in the fields
  int modal_harmonics = 1;                  // harmonics of the trim state kept in the symbolic modal/multiblade output
  /// `multiblade:` the symbolic multiblade equations (generated/<scheme>/multiblade_equations.*). `none` turns
  /// them off; `harmonics` defaults to modal_harmonics, `blades` to [3, 4, 5].
  struct Multiblade {
    bool enabled = true;
    int harmonics = 1;
    std::vector<int> blades{3, 4, 5};
  } multiblade;
  std::vector<Rule> rules;
  /// `accept_inconsistency: true`: generate although the conservative equations are not symmetric (docs/ordering.md,
  /// "Consistency"); without it an inconsistent scheme is an error, and with it a consistent one is.
  bool accept_inconsistency = false;
  int accept_inconsistency_line = 0;  // 1-based line of the key, 0 if absent
};

/// Thrown for any bad scheme file. what() is one line: "FILE:LINE: key 'KEY': MESSAGE".
class SchemeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Load and validate a scheme. `orderable` lists the symbols that must each have an order; `arguments`
/// lists the further names that rules may mention (argument symbols such as "v_t"). Unknown keys, unknown
/// symbols (with a near-match suggestion), missing orders, malformed values, negative truncation, a
/// `name` that differs from the file stem, malformed YAML and unreadable files all throw SchemeError.
Scheme load_scheme(const std::string& path, const std::vector<std::string>& orderable,
                   const std::vector<std::string>& arguments);

/// As load_scheme, from the file's contents `bytes`; `path` stands for the file in messages and gives the stem
/// that `name:` must match (the fuzz target fuzz/fuzz_scheme.cpp calls this).
Scheme parse_scheme(const std::string& bytes, const std::string& path, const std::vector<std::string>& orderable,
                    const std::vector<std::string>& arguments);

/// The closest name in `candidates` to `word`, or "": common/rotor/text.hpp states the rule (shared with the
/// model loader).
using rotor::text::near_match;

}  // namespace rotorgen
