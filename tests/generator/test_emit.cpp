// Tests of the C++ and LaTeX emitters (generator/emit/). Expected strings are worked out by hand from the
// rules in generator/emit/cpp_emitter.hpp: canonical rank = height, then kind, then content.
#include <gtest/gtest.h>

#include <ginac/ginac.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "emit/cpp_emitter.hpp"
#include "emit/latex.hpp"

namespace {

using GiNaC::ex;
using GiNaC::numeric;
using GiNaC::symbol;
using rotorgen::emit::cpp_expr;
using rotorgen::emit::cpp_number;
using rotorgen::emit::EmitStats;
using rotorgen::emit::emit_declaration;
using rotorgen::emit::emit_function;
using rotorgen::emit::format_assignment;
using rotorgen::emit::FunctionSpec;
using rotorgen::emit::kStatementColumns;
using rotorgen::emit::latex;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(emit, integer_powers_unrolled) {
  symbol x("x"), y("y"), z("z");
  EXPECT_EQ(cpp_expr(pow(x, 2)), "x*x");
  EXPECT_EQ(cpp_expr(pow(x, 3)), "x*x*x");
  EXPECT_EQ(cpp_expr(pow(x, 4)), "x*x*x*x");
  EXPECT_EQ(cpp_expr(pow(x, 5)), "std::pow(x, 5)");
  EXPECT_EQ(cpp_expr(pow(x, 7)), "std::pow(x, 7)");
  EXPECT_EQ(cpp_expr(pow(x, -1)), "1.0/x");
  EXPECT_EQ(cpp_expr(pow(x, -2)), "1.0/(x*x)");
  EXPECT_EQ(cpp_expr(pow(x, -7)), "1.0/std::pow(x, 7)");
  // Products: coefficient, numerator factors (by base), then one division.
  EXPECT_EQ(cpp_expr(y * pow(x, 2)), "x*x*y");
  EXPECT_EQ(cpp_expr(y / pow(x, 2)), "y/(x*x)");
  EXPECT_EQ(cpp_expr(2 * y / x), "2.0*y/x");
  EXPECT_EQ(cpp_expr(x / (y * z)), "x/(y*z)");
  EXPECT_EQ(cpp_expr(-2 * x * y / pow(z, 2)), "-2.0*x*y/(z*z)");
  EXPECT_EQ(cpp_expr(-1 / x), "-1.0/x");
  // Without CSE a compound base is repeated in parentheses.
  EXPECT_EQ(cpp_expr(pow(x + y, 2)), "(x + y)*(x + y)");
  EXPECT_EQ(cpp_expr(pow(x, 2), {{"x", "a.x"}}), "a.x*a.x");
}

TEST(emit, fractional_powers) {
  symbol x("x");
  EXPECT_EQ(cpp_expr(sqrt(x)), "std::sqrt(x)");
  EXPECT_EQ(cpp_expr(pow(x, numeric(-1, 2))), "1.0/std::sqrt(x)");
  EXPECT_EQ(cpp_expr(pow(x, numeric(3, 2))), "x*std::sqrt(x)");
  EXPECT_EQ(cpp_expr(pow(x, numeric(5, 2))), "x*x*std::sqrt(x)");
  EXPECT_EQ(cpp_expr(pow(x, numeric(-3, 2))), "1.0/(x*std::sqrt(x))");
  EXPECT_EQ(cpp_expr(pow(x, numeric(11, 2))), "std::pow(x, 5)*std::sqrt(x)");
  EXPECT_EQ(cpp_expr(pow(x, numeric(1, 3))), "std::pow(x, (1.0/3.0))");
  EXPECT_EQ(cpp_expr(pow(x, numeric(-2, 3))), "std::pow(x, (-2.0/3.0))");
}

TEST(emit, compound_power_base_gets_a_temporary) {
  symbol x("x"), y("y");
  FunctionSpec spec{"sq", "Square of a sum.", {{"const A& a", "a"}, {"double* out", "out"}}, {{x, "a.x"}, {y, "a.y"}}, "out",
                    {{"s", pow(x + y, 3)}, {"r", pow(x - y, numeric(3, 2))}}};
  EXPECT_EQ(emit_function(spec),
            "/// Square of a sum.\n"
            "void sq(const A& a, double* out) noexcept {\n"
            "  // operations: 6 (adds 2, muls 3, divs 0, calls 1)\n"
            "  // inputs\n"
            "  const double x = a.x;\n"
            "  const double y = a.y;\n"
            "  // common subexpressions\n"
            "  const double t_25741a = x + y;\n"
            "  const double t_670b6d = x - y;\n"
            "  // outputs\n"
            "  out[0] = t_25741a*t_25741a*t_25741a;  // s\n"
            "  out[1] = t_670b6d*std::sqrt(t_670b6d);  // r\n"
            "}\n");
}

TEST(emit, numbers) {
  symbol x("x"), y("y");
  EXPECT_EQ(cpp_expr(ex(3)), "3.0");
  EXPECT_EQ(cpp_expr(ex(-3)), "-3.0");
  EXPECT_EQ(cpp_expr(ex(0)), "0.0");
  EXPECT_EQ(cpp_expr(numeric(1, 3)), "(1.0/3.0)");
  EXPECT_EQ(cpp_expr(numeric(-2, 3)), "(-2.0/3.0)");
  EXPECT_EQ(cpp_expr(x / 3), "(1.0/3.0)*x");
  EXPECT_EQ(cpp_expr(x - numeric(2, 3) * y), "x - (2.0/3.0)*y");
  EXPECT_EQ(cpp_expr(x - numeric(1, 2)), "x - (1.0/2.0)");
  EXPECT_EQ(cpp_expr(x + 2), "x + 2.0");
  EXPECT_EQ(cpp_expr(-x + y), "-x + y");
  EXPECT_EQ(cpp_expr(x - y), "x - y");
  EXPECT_EQ(cpp_expr(-x * y), "-x*y");
}

TEST(emit, floats_with_17_digits) {
  symbol x("x");
  EXPECT_EQ(cpp_number(numeric(0.1)), "0.10000000000000001");
  EXPECT_EQ(cpp_number(numeric(1.0 / 3.0)), "0.33333333333333331");
  EXPECT_EQ(cpp_number(numeric(2.5e-7)), "2.4999999999999999e-07");
  EXPECT_EQ(cpp_number(numeric(2.0)), "2.0");  // a decimal point is always present
  EXPECT_EQ(cpp_number(numeric(1e20)), "1e+20");
  EXPECT_EQ(cpp_number(numeric(-0.25)), "-0.25");
  EXPECT_EQ(cpp_expr(numeric(0.5) * x), "0.5*x");
  EXPECT_EQ(cpp_expr(x - numeric(0.25)), "x - 0.25");
  EXPECT_EQ(cpp_expr(GiNaC::Pi), "std::numbers::pi");  // the same double, named (kPiName)
}

TEST(emit, functions) {
  symbol x("x"), y("y");
  EXPECT_EQ(cpp_expr(sin(x) * cos(y)), "std::cos(y)*std::sin(x)");  // by function name
  EXPECT_EQ(cpp_expr(cos(x) * sin(x)), "std::cos(x)*std::sin(x)");
  EXPECT_EQ(cpp_expr(exp(x) + log(y) + tan(x) + abs(x)),
            "std::abs(x) + std::exp(x) + std::log(y) + std::tan(x)");
}

// Temporaries: each function call, the shared product x*y (with and without coefficient), and the sum that
// is both an argument and a squared base. Defined as first needed while printing out[0], out[1], ...; named
// by content (t_ + 6 hex digits of Graph::content_hash).
TEST(emit, cse_numbering_in_first_use_order) {
  symbol x("x"), y("y"), z("z"), w("w");
  FunctionSpec spec;
  spec.name = "cse_demo";
  spec.doc = "Test block.";
  spec.parameters = {{"const Args& a", "a"}, {"double* out", "out"}};
  spec.inputs = {{z, "a.z"}, {w, "a.w"}, {y, "a.y"}, {x, "a.x"}};
  spec.outputs = {{"sc", sin(x) * cos(x)}, {"e", exp(x * y + z) + 3 * x * y}, {"sq", pow(x * y + z, 2)}};
  EmitStats st;
  EXPECT_EQ(emit_function(spec, &st),
            "/// Test block.\n"
            "void cse_demo(const Args& a, double* out) noexcept {\n"
            "  // operations: 9 (adds 2, muls 4, divs 0, calls 3)\n"
            "  // inputs\n"
            "  const double z = a.z;\n"
            "  const double y = a.y;\n"
            "  const double x = a.x;\n"
            "  // common subexpressions\n"
            "  const double t_39aa38 = std::cos(x);\n"
            "  const double t_55cfb9 = std::sin(x);\n"
            "  const double t_449c4f = x*y;\n"
            "  const double t_fade2f = z + t_449c4f;\n"
            "  const double t_187bb5 = std::exp(t_fade2f);\n"
            "  // outputs\n"
            "  out[0] = t_39aa38*t_55cfb9;  // sc\n"
            "  out[1] = 3.0*t_449c4f + t_187bb5;  // e\n"
            "  out[2] = t_fade2f*t_fade2f;  // sq\n"
            "}\n");
  EXPECT_EQ(st.temporaries, 5u);
  EXPECT_EQ(st.operations, 9u);
  EXPECT_EQ(st.adds, 2u);
  EXPECT_EQ(st.muls, 4u);
  EXPECT_EQ(st.divs, 0u);
  EXPECT_EQ(st.calls, 3u);
}

TEST(emit, shared_product_and_repeated_output) {
  symbol x("x"), y("y"), z("z");
  FunctionSpec spec{"rep", "", {{"const A& a", "a"}, {"double* res", "res"}}, {{x, "a[0]"}, {y, "a[1]"}, {z, "a[2]"}}, "res",
                    {{"p", 2 * x * y * z + 1}, {"m", -x * y * z}, {"q", y / pow(x, 2)}, {"q2", y / pow(x, 2)}}};
  EmitStats st;
  EXPECT_EQ(emit_function(spec, &st),
            "void rep(const A& a, double* res) noexcept {\n"
            "  // operations: 6 (adds 1, muls 4, divs 1, calls 0)\n"
            "  // inputs\n"
            "  const double x = a[0];\n"
            "  const double y = a[1];\n"
            "  const double z = a[2];\n"
            "  // common subexpressions\n"
            "  const double t_8a383d = x*y*z;\n"
            "  const double t_21d069 = y/(x*x);\n"
            "  // outputs\n"
            "  res[0] = 2.0*t_8a383d + 1.0;  // p\n"
            "  res[1] = -t_8a383d;  // m\n"
            "  res[2] = t_21d069;  // q\n"
            "  res[3] = t_21d069;  // q2\n"
            "}\n");
  EXPECT_EQ(st.temporaries, 2u);
}

// The same equations built from symbols created in a different order (so with different GiNaC serials
// and internal term order) print identically, and as worked out by hand (so also across processes).
TEST(emit, deterministic_under_symbol_creation_order) {
  auto build = [](bool reversed) {
    symbol filler1("q1");
    symbol* a = nullptr;
    symbol* b = nullptr;
    symbol* c = nullptr;
    symbol s1(reversed ? "c" : "a");
    symbol filler2("q2");
    symbol s2("b");
    symbol s3(reversed ? "a" : "c");
    a = reversed ? &s3 : &s1;
    b = &s2;
    c = reversed ? &s1 : &s3;
    FunctionSpec spec;
    spec.name = "det";
    spec.doc = "Determinism probe.";
    spec.parameters = {{"const Args& p", "p"}, {"double* out", "out"}};
    spec.inputs = {{*a, "p.a"}, {*b, "p.b"}, {*c, "p.c"}};
    ex A = *a, B = *b, C = *c;
    spec.outputs = {{"d0", C * A + B * C + A * B - 2 * A * B * C},
                    {"d1", sin(A - C) * cos(B) + pow(A - C, 2)},
                    // GiNaC stores (c - a)^n or (a - c)^n depending on its internal order: normalised.
                    {"d2", pow(C - A, 3) * B + cos(C - A) + 1 / (A - C)}};
    return emit_function(spec);
  };
  const std::string expected =
      "/// Determinism probe.\n"
      "void det(const Args& p, double* out) noexcept {\n"
      "  // operations: 22 (adds 7, muls 11, divs 1, calls 3)\n"
      "  // inputs\n"
      "  const double a = p.a;\n"
      "  const double b = p.b;\n"
      "  const double c = p.c;\n"
      "  // common subexpressions\n"
      "  const double t_c1ee20 = a - c;\n"
      "  const double t_7d39f2 = std::cos(b);\n"
      "  const double t_b23199 = std::sin(t_c1ee20);\n"
      "  const double t_95262d = std::cos(t_c1ee20);\n"
      "  // outputs\n"
      "  out[0] = a*b - 2.0*a*b*c + a*c + b*c;  // d0\n"
      "  out[1] = t_c1ee20*t_c1ee20 + t_7d39f2*t_b23199;  // d1\n"
      "  out[2] = 1.0/t_c1ee20 + t_95262d - b*t_c1ee20*t_c1ee20*t_c1ee20;  // d2\n"
      "}\n";
  EXPECT_EQ(build(false), expected);
  EXPECT_EQ(build(true), expected);
  EXPECT_EQ(build(false), build(true));
}

// Signs GiNaC picks by its internal order are normalised so that the canonically first term is positive.
TEST(emit, sign_normalisation) {
  symbol a("a"), c("c"), x("x");
  EXPECT_EQ(cpp_expr(pow(c - a, 3)), "-(a - c)*(a - c)*(a - c)");
  EXPECT_EQ(cpp_expr(pow(c - a, 2)), "(a - c)*(a - c)");
  EXPECT_EQ(cpp_expr(1 / (c - a)), "-1.0/(a - c)");
  EXPECT_EQ(cpp_expr(cos(c - a)), "std::cos(a - c)");
  EXPECT_EQ(cpp_expr(sin(c - a)), "-std::sin(a - c)");
  EXPECT_EQ(cpp_expr(x * (c - a)), "-x*(a - c)");
  EXPECT_EQ(cpp_expr(sqrt(c - a)), "std::sqrt(-a + c)");  // not an integer power: the sign stays inside
  // sin(c - a)*sin(a - c)^2 == -sin(a - c)^3: one base after normalisation.
  EXPECT_EQ(cpp_expr(sin(c - a) * pow(sin(a - c), 2)), "-std::sin(a - c)*std::sin(a - c)*std::sin(a - c)");
}

TEST(emit, zero_outputs_are_written) {
  symbol x("x");
  FunctionSpec spec{"zeros", "All zero.", {{"const Args& a", "a"}, {"double* out", "out"}}, {{x, "a.x"}}, "out",
                    {{"f0", ex(0)}, {"f1", x - x}}};
  EXPECT_EQ(emit_function(spec),
            "/// All zero.\n"
            "void zeros(const Args& a, double* out) noexcept {\n"
            "  // operations: 0 (adds 0, muls 0, divs 0, calls 0)\n"
            "  // inputs\n"
            "  static_cast<void>(a);\n"
            "  // common subexpressions\n"
            "  // outputs\n"
            "  out[0] = 0.0;  // f0\n"
            "  out[1] = 0.0;  // f1\n"
            "}\n");
  spec.outputs.push_back({"f2", 2 * x});
  EXPECT_EQ(emit_function(spec),
            "/// All zero.\n"
            "void zeros(const Args& a, double* out) noexcept {\n"
            "  // operations: 1 (adds 0, muls 1, divs 0, calls 0)\n"
            "  // inputs\n"
            "  const double x = a.x;\n"
            "  // common subexpressions\n"
            "  // outputs\n"
            "  out[0] = 0.0;  // f0\n"
            "  out[1] = 0.0;  // f1\n"
            "  out[2] = 2.0*x;  // f2\n"
            "}\n");
}

// A temporary's name depends only on its own subexpression: dropping another output (and with it other
// temporaries) leaves every remaining line as it was, which is what keeps a diff of the generated code local.
TEST(emit, temporary_names_do_not_depend_on_other_outputs) {
  symbol x("x"), y("y"), z("z");
  auto body = [&](bool with_first) {
    FunctionSpec spec{"loc", "", {{"const A& a", "a"}, {"double* out", "out"}}, {{x, "a.x"}, {y, "a.y"}, {z, "a.z"}},
                      "out", {}};
    if (with_first) spec.outputs.push_back({"first", sin(x) * cos(x) + pow(x + z, 2)});
    spec.outputs.push_back({"second", exp(y * z) + 3 * y * z + pow(x + y, 3)});
    return emit_function(spec);
  };
  const std::string both = body(true), one = body(false);
  for (const std::string line : {"  const double t_96ed54 = y*z;\n", "  const double t_25741a = x + y;\n",
                                 "t_25741a*t_25741a*t_25741a"}) {
    EXPECT_NE(both.find(line), std::string::npos) << line << "\n" << both;
    EXPECT_NE(one.find(line), std::string::npos) << line << "\n" << one;
  }
  EXPECT_NE(both.find("std::sin(x)"), std::string::npos);
  EXPECT_EQ(one.find("std::sin(x)"), std::string::npos);
}

// Statements longer than kStatementColumns: one top-level term per line, the comment on the first line; a
// single long term breaks inside its parentheses. Only whitespace is added.
TEST(emit, long_statements_break_at_terms) {
  EXPECT_EQ(format_assignment("  ", "out[0]", "a + b", "x"), "  out[0] = a + b;  // x\n");
  std::string rhs;
  for (int i = 0; i < 12; ++i) rhs += (i ? (i % 3 ? " + " : " - ") : "") + std::string("coefficient_") + std::to_string(i);
  std::string expected = "  out[1] =  // long\n      coefficient_0\n";
  for (int i = 1; i < 12; ++i) expected += std::string("      ") + (i % 3 ? "+ " : "- ") + "coefficient_" + std::to_string(i) + "\n";
  expected.back() = ';';
  expected += "\n";
  EXPECT_EQ(format_assignment("  ", "out[1]", rhs, "long"), expected);
  const std::string product = "2.0*x*(" + rhs + ")";
  const std::string broken = format_assignment("  ", "const double t_000001", product);
  EXPECT_EQ(broken.rfind("  const double t_000001 =\n      2.0*x*(\n          coefficient_0\n          + coefficient_1\n", 0),
            0u)
      << broken;
  EXPECT_NE(broken.find("\n          - coefficient_9\n"), std::string::npos) << broken;
  EXPECT_EQ(broken.substr(broken.size() - 10), "\n      );\n") << broken;
  std::string squeezed;
  for (char c : broken)
    if (c != ' ' && c != '\n') squeezed += c;
  std::string plain;
  for (char c : "const double t_000001 = " + product + ";")
    if (c != ' ') plain += c;
  EXPECT_EQ(squeezed, plain);
  for (std::size_t a = 0, b = broken.find('\n'); b != std::string::npos; a = b + 1, b = broken.find('\n', a))
    EXPECT_LE(b - a, kStatementColumns) << broken.substr(a, b - a);
}

TEST(emit, long_equations_become_aligned) {
  EXPECT_EQ(rotorgen::emit::display_body("a + b"), "a + b");
  std::string s;
  for (int i = 0; i < 30; ++i) s += (i ? " + " : "") + std::string("x_{") + std::to_string(i) + "}";
  const std::string b = rotorgen::emit::display_body(s);
  EXPECT_EQ(b.rfind("\\begin{aligned}\n&x_{0} + x_{1}", 0), 0u) << b;
  EXPECT_NE(b.find(" \\\\\n&+ x_{"), std::string::npos) << b;
  EXPECT_EQ(b.substr(b.size() - 13), "\\end{aligned}");
  // A long parenthesised factor continues over rows in \bigl( ... \bigr).
  const std::string f = rotorgen::emit::display_body("y + U_{1}\\,\\left(" + s + "\\right)");
  EXPECT_NE(f.find("\n&+ U_{1}\\,\\bigl( \\\\\n&\\quad x_{0} + x_{1}"), std::string::npos) << f;
  EXPECT_NE(f.find("\\bigr)\n\\end{aligned}"), std::string::npos) << f;
}

TEST(emit, prose_wraps_outside_math) {
  const std::string para = "Words and $a + b + c + d$ more words, " + std::string(80, 'x') + " and `code span here` end.\n";
  const std::string w = rotorgen::emit::wrap_prose(para);
  EXPECT_NE(w, para);
  EXPECT_EQ(w.find("$a +\n"), std::string::npos);
  std::string joined = w;
  std::replace(joined.begin(), joined.end(), '\n', ' ');
  EXPECT_EQ(joined.substr(0, joined.size() - 1), para.substr(0, para.size() - 1));
  const std::string table = "| " + std::string(150, 'y') + " |\n";
  EXPECT_EQ(rotorgen::emit::wrap_prose(table), table);
}

TEST(emit, unused_parameters_are_voided) {
  symbol x("x");
  FunctionSpec spec{"k", "Constant.",
                    {{"const std::array<double, 3>& q", "q"}, {"const Args& a", "a"}, {"double (&res)[1]", "res"}},
                    {{x, "a.x"}}, "res", {{"c", ex(numeric(1, 3))}}};
  EXPECT_EQ(emit_function(spec),
            "/// Constant.\n"
            "void k(const std::array<double, 3>& q, const Args& a, double (&res)[1]) noexcept {\n"
            "  // operations: 0 (adds 0, muls 0, divs 0, calls 0)\n"
            "  // inputs\n"
            "  static_cast<void>(q);\n"
            "  static_cast<void>(a);\n"
            "  // common subexpressions\n"
            "  // outputs\n"
            "  res[0] = (1.0/3.0);  // c\n"
            "}\n");
}

TEST(emit, declaration) {
  FunctionSpec spec{"flap_density", "Flap weak-form density.", {{"const StationArgs& a", "a"}, {"double* out", "out"}},
                    {}, "out", {}};
  EXPECT_EQ(emit_declaration(spec),
            "/// Flap weak-form density.\nvoid flap_density(const StationArgs& a, double* out) noexcept;");
}

TEST(emit, errors) {
  symbol x("x"), y("y");
  EXPECT_THROW(cpp_expr(pow(x, numeric(0.5))), std::invalid_argument);
  EXPECT_NE(error_of([&] { cpp_expr(pow(x, numeric(0.5))); }).find("floating-point exponent"), std::string::npos);
  EXPECT_THROW(cpp_expr(pow(x, y)), std::invalid_argument);
  EXPECT_NE(error_of([&] { cpp_expr(atan(x)); }).find("'atan'"), std::string::npos);
  EXPECT_THROW(cpp_expr(GiNaC::I * x), std::invalid_argument);

  FunctionSpec spec{"f", "", {{"const A& a", "a"}, {"double* out", "out"}}, {{x, "a.x"}}, "out", {{"bad", sinh(x)}}};
  const std::string msg = error_of([&] { emit_function(spec); });
  EXPECT_NE(msg.find("'sinh'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("output 'bad'"), std::string::npos) << msg;

  spec.outputs = {{"float_exp", pow(x, numeric(1.5))}};
  EXPECT_THROW(emit_function(spec), std::invalid_argument);

  spec.outputs = {{"unbound", x * y}};
  EXPECT_NE(error_of([&] { emit_function(spec); }).find("'y' is used but is not among the inputs"),
            std::string::npos);

  symbol other_x("x");
  spec.outputs = {{"twin", other_x}};
  EXPECT_NE(error_of([&] { emit_function(spec); }).find("two distinct symbols"), std::string::npos);

  symbol t3("t3");
  spec.inputs = {{t3, "a.t3"}};
  spec.outputs = {{"o", t3}};
  EXPECT_THROW(emit_function(spec), std::invalid_argument);
}

TEST(emit, latex_small_expression) {
  symbol x("x"), y("y"), z("z"), beta("beta"), v_x("v_x"), psi("psi");
  const std::map<std::string, std::string> names = {{"beta", "\\beta"}, {"psi", "\\psi"}};
  EXPECT_EQ(latex(2 * x * y - z / 3 + pow(beta, 2), names), "-\\tfrac{1}{3}\\,z + \\beta^{2} + 2\\,x\\,y");
  EXPECT_EQ(latex(v_x / x + 1), "v\\_x\\,x^{-1} + 1");  // factors by base: v_x < x
  EXPECT_EQ(latex(sin(psi) * pow(cos(psi), 2), names), "\\cos^{2}(\\psi)\\,\\sin(\\psi)");
  EXPECT_EQ(latex(sqrt(x) + pow(x, numeric(1, 3))), "x^{1/3} + \\sqrt{x}");  // same base: by exponent
  EXPECT_EQ(latex(pow(x + y, 2)), "\\left(x + y\\right)^{2}");
  EXPECT_EQ(latex(-x * (y + z) * beta, names), "-\\beta\\,x\\,\\left(y + z\\right)");
}

}  // namespace
