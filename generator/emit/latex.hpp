// LaTeX rendering of generated equations (for generated/<scheme>/equations.md).
//
// Same canonical term order as the C++ emitter (see cpp_emitter.hpp): sums `y + 2\,x - \tfrac{1}{3}\,z`
// with the numeric constant last, products `2\,x\,y` (coefficient first, factors separated by `\,`),
// powers `x^{2}`, `x^{-1}`, `x^{1/3}`, `\sqrt{x}`, rationals `\tfrac{1}{3}`, functions `\sin(x)`,
// `\cos^{2}(x)`, `\ln(x)`, `\left|x\right|`, compound bases and factors in `\left(...\right)`.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rotorgen::emit {

/// LaTeX for `e`. `symbol_latex` maps a symbol name to its LaTeX (e.g. "beta" -> "\\beta"); a symbol not
/// in the map prints as its name with `_` (and `#$%&`) escaped. Never throws for well-formed expressions;
/// throws std::invalid_argument only for distinct symbols sharing a name.
std::string latex(const GiNaC::ex& e, const std::map<std::string, std::string>& symbol_latex = {});

/// Same as latex(): every sum is printed in canonical term order.
inline std::string latex_term_sorted_sum(const GiNaC::ex& e,
                                         const std::map<std::string, std::string>& symbol_latex = {}) {
  return latex(e, symbol_latex);
}

/// Lines of generated markdown stay within this many columns, except where one indivisible term is longer
/// (tests/generator/test_codegen.cpp `codegen.line_lengths` allows 200).
inline constexpr std::size_t kMarkdownColumns = 100;

/// The body of a display equation: `s` itself if it fits in kMarkdownColumns, otherwise an `aligned`
/// environment with the top-level terms of `s` packed into lines of at most kMarkdownColumns (`&` at the start,
/// `\\` at the end of each line), so that both the source and the rendered equation break at term boundaries.
std::string display_body(const std::string& s);

/// `$$\nBODY\n$$\n` with BODY = display_body(lhs + s).
std::string display_equation(const std::string& s, const std::string& lhs = "");

/// A two-column markdown table of LaTeX cells (`| $KEY$ | $VALUE$ |`). A row longer than 200 characters
/// cannot be broken inside a table, so its value cell reads "below" and the row follows the table as a display
/// equation `KEY: VALUE` (display_equation()).
std::string latex_table(const std::string& key_header, const std::string& value_header,
                        const std::vector<std::pair<std::string, std::string>>& rows);

/// Wrap the prose lines of a markdown page at spaces outside inline math and code spans when they are longer
/// than kMarkdownColumns; table rows, headings, display equations and comments are left as they are.
std::string wrap_prose(const std::string& md);

}  // namespace rotorgen::emit
