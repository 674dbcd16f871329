// The C++ code emitter: GiNaC expressions -> reviewable, deterministic C++ function bodies.
//
// The emitted text never depends on GiNaC's internal (hash/serial based) term order: every expression is
// first converted to an interned graph whose nodes are ranked by a canonical order (see detail::Graph), and
// sums and products are printed in that order. Rules (docs/generated_code.md, docs/architecture.md §4):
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
#include <cstdint>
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

/// One parameter of an emitted function: its C++ declaration and the name it declares, e.g.
/// {"const StationArgs& a", "a"} or {"double (&res)[1]", "res"}. The name is data, never parsed back out of
/// the declaration (emit_function only checks that the declaration contains it).
struct Parameter {
  std::string declaration;
  std::string name;
};

/// Everything needed to emit one `void NAME(ARGS) noexcept` function.
struct FunctionSpec {
  std::string name;                   ///< C++ function name, e.g. "flap_density"
  std::string doc;                    ///< one line, emitted as a /// comment above the function
  std::vector<Parameter> parameters;  ///< e.g. {{"const StationArgs& a", "a"}, {"double* out", "out"}}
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
/// of an unrolled power gets a temporary. Its name is `t_` and the first 6 hex digits of a 64-bit FNV-1a hash
/// of the subexpression's canonical form (Graph::content_hash()), so that it does not depend on which other
/// subexpressions the function has: a local change to the equations renames only the temporaries whose
/// content changed. Two temporaries of one function sharing 6 digits both get 16. The definitions are listed
/// in first-use order of the printing traversal (outputs in order, operands in canonical order, a
/// temporary's own operands before it), which also only changes locally. A statement longer than
/// kStatementColumns is written one term per line (format_assignment()). Parameters that the body does not
/// read are marked `static_cast<void>(p);` so that generated code builds with -Wall -Wextra -Werror.
/// Throws std::invalid_argument for: unsupported functions/objects, floating or symbolic exponents,
/// complex numbers, symbols that are not inputs, input names that are not identifiers or clash with
/// t<N> (the former temporary names, still reserved) or t_<hex>, the output array or a
/// parameter, parameter names that are not identifiers of their declaration, and distinct symbols sharing a name.
std::string emit_function(const FunctionSpec& spec);
std::string emit_function(const FunctionSpec& spec, EmitStats* stats);

/// "/// doc\nvoid NAME(ARGS) noexcept;"
std::string emit_declaration(const FunctionSpec& spec);

/// Statements of generated code that fit in this many columns stay on one line; longer ones are broken at
/// term boundaries (one term per line), so that a diff shows which terms changed.
inline constexpr std::size_t kStatementColumns = 100;

/// `INDENT LHS = RHS;  // COMMENT`, broken one top-level term per line (`+ term`/`- term`, indented 4 more)
/// when longer than kStatementColumns; a single term longer than that is broken inside its largest
/// parenthesised operand, recursively. Only whitespace is added: the expression and its evaluation order are
/// unchanged. The comment (if any) goes on the first line.
std::string format_assignment(const std::string& indent, const std::string& lhs, const std::string& rhs,
                              const std::string& comment = "");

/// A single C++ expression without common-subexpression elimination (tests, reports). `names` maps a
/// symbol name to the C++ text that reads it (a primary expression such as `a.v_x`); symbols not in the
/// map print as their name. Same printing rules and errors as emit_function.
std::string cpp_expr(const GiNaC::ex& e, const std::map<std::string, std::string>& names = {});

/// pi prints as this named constant (the same double as the literal 3.1415926535897931); files that use
/// it include <numbers>.
inline constexpr const char* kPiName = "std::numbers::pi";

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
  std::uint64_t hash = 0;  // content hash, valid after Graph::finalize() (Graph::content_hash)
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
  /// 64-bit FNV-1a hash of the node's canonical form: kind, text (symbol/function name, exact number) and the
  /// hashes of its operands in canonical order. Depends only on the subexpression, never on node ids,
  /// GiNaC's hashes or what else the graph holds, so it is the same in every process and every function.
  std::uint64_t content_hash(int id) const { return (*this)[id].hash; }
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
