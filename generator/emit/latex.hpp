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

}  // namespace rotorgen::emit
