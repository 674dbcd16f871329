// The C++ code emitter: GiNaC expressions -> reviewable, deterministic C++ function bodies.
//
// The emitted text never depends on GiNaC's internal (hash/serial based) term order: every expression is
// first converted to an interned graph whose nodes are ranked by a canonical order (see detail::Graph), and
// sums and products are printed in that order. Rules (docs/generated_code.md, STYLE.md "Generated files"):
//   - integer powers 2..4 as products of a symbol or temporary (`x*x*x`), negative integer powers as
//     division (`1.0/(x*x)`, `y/x`), other integer powers `std::pow(x, 7)`; exponent 1/2 -> `std::sqrt(x)`,
//     -1/2 -> `1.0/std::sqrt(x)`, other half-integers `x*std::sqrt(x)`; other rationals
//     `std::pow(x, (1.0/3.0))`. A floating-point or symbolic exponent throws std::invalid_argument.
//   - numbers: `3.0`, `(1.0/3.0)`, `(-2.0/3.0)`, floats with 17 significant digits; complex numbers throw.
//   - functions sin cos tan exp log sqrt abs -> std::NAME; any other function throws.
//   - sums: terms ordered by the canonical rank of the term without its numeric coefficient, the numeric
//     constant last, `a + b - 2.0*c`; products: coefficient first, then factors ordered by the canonical
//     rank of their base (then of the factor), then the denominator (`-2.0*x*x*y/(z*z)`).
// The canonical rank orders nodes by height in the expression tree, then by kind
// (number < constant < symbol < power < product < sum < function), then by content: symbols by name,
// powers by base then exponent, products and sums by the sorted ranks of their operands, functions by name
// then argument. So `y + x*x`, `2.0*x + y`, `x*x + x*y`, `x*t0`.
#pragma once

#include <ginac/ginac.h>

#include <cstddef>
#include <map>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

namespace rotorgen::emit {

/// One scalar result of an emitted function.
struct Output {
  std::string name;
  GiNaC::ex value;
};

/// Everything needed to emit one `void NAME(ARGS) noexcept` function.
struct FunctionSpec {
  std::string name;            ///< C++ function name, e.g. "flap_density"
  std::string doc;             ///< one line, emitted as a /// comment above the function
  std::string signature_args;  ///< parameter list text, e.g. "const StationArgs& a, double* out"
  /// symbol -> C++ expression that reads it, e.g. {v_x, "a.v_x"}. Only inputs actually used are emitted.
  std::vector<std::pair<GiNaC::symbol, std::string>> inputs;
  std::string out_name = "out";  ///< outputs are written as out[i] = ...;
  std::vector<Output> outputs;
};

/// Size of an emitted body. `operations` = adds + muls + divs + calls, counted on the emitted text
/// (subtractions count as adds; unary minus and constant literals such as `(1.0/3.0)` count as nothing).
struct EmitStats {
  std::size_t temporaries = 0;
  std::size_t operations = 0;
  std::size_t adds = 0;
  std::size_t muls = 0;
  std::size_t divs = 0;
  std::size_t calls = 0;
};

/// Full definition:
///   /// doc
///   void NAME(ARGS) noexcept {
///     // operations: N (adds A, muls M, divs D, calls C)
///     // inputs
///     const double v_x = a.v_x;
///     // common subexpressions
///     const double t0 = ...;
///     // outputs
///     out[0] = ...;  // name
///   }
/// Common subexpressions are shared across all outputs: every sum, product (without its numeric
/// coefficient), power or function occurring at least twice, every function call, and every compound base
/// of an unrolled power gets a temporary t0, t1, ... numbered in first-use order of the printing traversal
/// (outputs in order, operands in canonical order, a temporary's own operands before it). Parameters of
/// `signature_args` that the body does not read are marked `static_cast<void>(p);` so that generated code
/// builds with -Wall -Wextra -Werror.
/// Throws std::invalid_argument for: unsupported functions/objects, floating or symbolic exponents,
/// complex numbers, symbols that are not inputs, input names that are not identifiers or clash with
/// t<N>, the output array or a parameter, and distinct symbols sharing a name.
std::string emit_function(const FunctionSpec& spec);
std::string emit_function(const FunctionSpec& spec, EmitStats* stats);

/// "/// doc\nvoid NAME(ARGS) noexcept;"
std::string emit_declaration(const FunctionSpec& spec);

/// A single C++ expression without common-subexpression elimination (tests, reports). `names` maps a
/// symbol name to the C++ text that reads it (a primary expression such as `a.v_x`); symbols not in the
/// map print as their name. Same printing rules and errors as emit_function.
std::string cpp_expr(const GiNaC::ex& e, const std::map<std::string, std::string>& names = {});

/// A real number as a C++ double literal: `3.0`, `-3.0`, `(1.0/3.0)`, `(-2.0/3.0)`, `0.10000000000000001`.
std::string cpp_number(const GiNaC::numeric& x);

namespace detail {

// Shared by the C++ and LaTeX printers: an interned expression graph with a canonical node order.
enum class Tag : int { Num, Const, Sym, Other, Pow, Mul, Scaled, Add, Func };

struct Node {
  Tag tag = Tag::Num;
  std::string text;        // Sym: name; Func: function name; Num/Const/Other: printed form; Scaled/Add: num
  GiNaC::numeric num;      // Num: value; Scaled: coefficient (!= 1); Add: numeric constant (may be 0)
  GiNaC::ex obj;           // Sym/Const/Other: the original object
  std::vector<int> kids;   // Pow: {base, exponent}; Mul: factors; Scaled: {core}; Add: terms; Func: args
  int height = 0;
  int rank = 0;            // canonical position, valid after Graph::finalize()
};

/// Interned graph of expressions. add() every root, then finalize() once: that assigns canonical ranks
/// and sorts the operands of Mul (by rank of the base, then rank) and Add (by rank of the term without
/// coefficient, then coefficient). A product c*f1*f2 is a Scaled node {c} over the Mul node f1*f2, so it
/// shares the coefficient-free product with other occurrences. Signs that GiNaC picks by its internal
/// order are normalised: an integer power of a sum, and the argument of an odd or even function, get the
/// sign that makes the canonically first term positive ((c - a)^3 -> -(a - c)^3, cos(c - a) -> cos(a - c)).
class Graph {
 public:
  int add(const GiNaC::ex& e);
  void finalize();
  const Node& operator[](int id) const { return nodes_[static_cast<std::size_t>(id)]; }
  std::size_t size() const { return nodes_.size(); }
  /// For Scaled nodes: (coefficient, core); for anything else (1, id).
  std::pair<GiNaC::numeric, int> split_coefficient(int id) const;
  /// Canonical three-way comparison (valid before finalize()).
  int compare(int a, int b) const;

 private:
  int build(const GiNaC::ex& e);
  int intern(Node n, const std::string& numtext);
  int make_num(const GiNaC::numeric& v);
  int make_scaled(const GiNaC::numeric& c, int core);
  int make_mul(GiNaC::numeric c, const std::vector<int>& factors);
  int make_add(const std::vector<int>& terms, GiNaC::numeric constant);
  int make_pow(int base, int exponent);
  int make_func(const std::string& name, std::vector<int> args);
  bool negative_leading(int id) const;
  int negate(int id);
  bool less(int a, int b) const;

  // Look-up tables only: node ids are assigned in insertion order and nothing is ever printed in the
  // iteration order of these hash maps, so the output stays deterministic.
  struct KeyHash {
    std::size_t operator()(const std::tuple<int, std::string, std::string, std::vector<int>>& k) const;
  };
  struct PairHash {
    std::size_t operator()(const std::pair<int, int>& p) const {
      return std::hash<long long>()((static_cast<long long>(p.first) << 32) ^ static_cast<unsigned>(p.second));
    }
  };
  std::vector<Node> nodes_;
  std::unordered_map<GiNaC::ex, int, std::hash<GiNaC::ex>, GiNaC::ex_is_equal> memo_;
  std::unordered_map<std::tuple<int, std::string, std::string, std::vector<int>>, int, KeyHash> interned_;
  std::map<std::string, GiNaC::ex> symbols_;  // name -> symbol, to reject distinct symbols of one name
  mutable std::unordered_map<std::pair<int, int>, int, PairHash> compare_memo_;
  bool finalized_ = false;
};

}  // namespace detail
}  // namespace rotorgen::emit
