// Scheme-consistency report: does the conservative part of the ordered equations keep the structure of a
// Lagrangian system (mass symmetric, gyroscopic skew-symmetric, stiffness symmetric)? docs/ordering.md §5.
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "derive.hpp"

namespace rotorgen {

/// One monomial that breaks a symmetry, with where it is and where its partner went.
struct Breaker {
  GiNaC::ex monomial;       // without numeric coefficient
  GiNaC::ex in_ij, in_ji;   // coefficient of the monomial in entry (i,j) and (j,i)
  std::string explanation;  // which rule of the scheme kept or dropped the terms involved
  int rule_line = 0;        // line of the rule that dropped (else kept) one of the terms involved; 0: truncation
};

/// A violated pair (i, j) of one matrix.
struct Violation {
  std::string matrix;  // "mass", "gyroscopic", "stiffness"
  std::string state;   // "linear" (about the undeformed blade) or "nonlinear" (about a static deformed state)
  int i = 0, j = 0;    // indices into residual_variation_args(), then 8 = u_F (residual p_u)
  GiNaC::ex difference;  // A_ij - A_ji (mass, stiffness) or G_ij + G_ji (gyroscopic)
  std::vector<Breaker> breakers;
  std::string arg_i, arg_j;  // names of the two coordinates
};

struct ConsistencyReport {
  bool linear_consistent = true;
  bool nonlinear_consistent = true;
  std::vector<Violation> violations;
  /// One-line summary per state, e.g. "linear: mass symmetric, gyroscopic skew-symmetric, stiffness symmetric".
  std::vector<std::string> summary;
};

/// Check the conservative part (inertial, elastic, tension sources; aerodynamics excluded) of a derivation,
/// pointwise in the station densities, with all rates and the pitch rate set to zero (hover, static state).
ConsistencyReport check_consistency(const Derivation& d);

/// The error for a scheme whose consistency report does not match what it declares, or "" (docs/ordering.md,
/// "Consistency of the conservative equations"): an inconsistent scheme without `accept_inconsistency: true`
/// (the first offending pair named, at the line of the rule that decided it, else of `truncation:`), or a
/// consistent one with it. One line, "FILE:LINE: key 'KEY': ...", like every scheme error.
std::string consistency_error(const Scheme& s, const Derivation& d, const ConsistencyReport& r);

}  // namespace rotorgen
