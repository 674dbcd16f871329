// The outcome of every numerical solve (docs/architecture.md §3: numerical failure is a status, not an exception).
#pragma once

#include <string>

namespace rotor {

/// Outcome of an iterative solve or an integration: converged, out of iterations, a singular matrix in the way
/// (Jacobian, or a mass matrix), or non-finite numbers (residual, step, state or exponents).
enum class SolveStatus { converged, max_iterations, singular_jacobian, non_finite };
/// "converged", "max_iterations", "singular_jacobian", "non_finite".
const char* to_string(SolveStatus s);

/// The outcome every solver's result carries (HoverEquilibrium, ForwardSolution, FloquetResult,
/// FirstOrderFloquet, MultibladeResult, StabilityResult): the status and, unless converged, one line saying what
/// failed. A result that is not ok() has no numbers to print.
struct SolveOutcome {
  SolveStatus status = SolveStatus::max_iterations;
  std::string message;
  bool ok() const { return status == SolveStatus::converged; }
};

}  // namespace rotor
