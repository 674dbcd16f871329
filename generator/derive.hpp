// The derivation: kinematics, energies, airloads and Hamilton's principle, ordered by a scheme.
// docs/derivation.md gives every step with equation numbers; comments here cite them as (D.n).
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

#include "scheme.hpp"

namespace rotorgen {

/// What happened to one term of one density under the scheme.
struct TermFate {
  GiNaC::ex term;   // one monomial (coefficients may contain sin/cos of theta)
  Order order;      // epsilon order of the term in its equation
  Source source;
  int degree = 0;   // polynomial degree in the fields (u_F counts 2)
  bool kept = false;
  std::string reason;  // "order 2 <= truncation 2", "rule at line 31: ...", ...
  int rule_line = 0;   // line in the scheme file of the rule that decided the fate; 0: no rule did
};

/// One residual density: the coefficient of one virtual displacement (e.g. delta w') in the weak form,
/// or the axial load density, or one hub-load density.
struct Density {
  std::string name;   // C++-friendly: "R_w_x" is the coefficient of delta w'
  std::string latex;  // "R_{w'}"
  Equation equation;
  GiNaC::ex value;                        // kept terms, all sources, epsilon = 1
  std::map<Source, GiNaC::ex> by_source;  // kept terms by source
  std::vector<TermFate> fates;            // every term that was considered
};

/// The output of one derivation.
struct Derivation {
  std::string scheme_name;
  int denominator = 1;                // D: orders are multiples of 1/D
  int lagrangian_degree = 0;          // highest delta power carried through the energies
  std::vector<Density> residual;      // coefficients of delta v, v', v'', w, w', w'', phi, phi'
  Density axial;                      // p_u: axial load density (N(x) = int_x^1 p_u)
  /// The foreshortening integrand and its rates: uF_x = G (u_F(x) = int_e^x G), uF_xt, uF_xtt. G is the
  /// axial shortening per length of the elastic axis that inextensibility implies (the factor of N in the
  /// tension energy), kept term by term exactly where its tension variations N dG/da are kept (D.5c).
  std::vector<Density> foreshortening;
  /// Terms of G whose tension variations are kept in some residuals and dropped in others (the scheme makes
  /// u_F inconsistent with the tension terms); empty for a consistent scheme.
  std::vector<std::string> foreshortening_mismatch;
  std::vector<Density> hub;           // root loads on the hub, rotating frame: Fx, Fy, Fz, Mx, My, Mz
};

/// Names of the residual components, in output order, and the argument whose variation each multiplies.
const std::vector<std::string>& residual_variation_args();  // {"v","v_x","v_xx","w",...,"phi_x"}

/// Argument groups of the tangent blocks, in column order.
const std::vector<std::string>& tangent_group_names();  // {"mass","damping","stiffness","nonlocal","inputs"}
const std::vector<std::string>& tangent_group(const std::string& group);

/// Derive the ordered residual densities of the elastic blade for a scheme.
Derivation derive(const Scheme& scheme);

/// The ordering context (weights of each symbol in units of eps^(1/D)); exposed for the modal models.
struct Weights {
  int denominator = 1;
  std::map<std::string, int> of_symbol;  // weight of every symbol in the table (0 for unordered ones)
};
Weights weights_for(const Scheme& scheme);

/// Polynomial degree of a monomial in the field arguments (u_F and its rates count 2).
int field_degree(const GiNaC::ex& term);

}  // namespace rotorgen
