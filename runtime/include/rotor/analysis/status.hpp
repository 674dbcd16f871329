// The outcome of every numerical solve (STYLE.md: numerical failure is a status, not an exception).
#pragma once

namespace rotor {

/// Outcome of an iterative solve or an integration: converged, out of iterations, a singular matrix in the way
/// (Jacobian, or a mass matrix), or non-finite numbers (residual, step, state or exponents).
enum class SolveStatus { converged, max_iterations, singular_jacobian, non_finite };
/// "converged", "max_iterations", "singular_jacobian", "non_finite".
const char* to_string(SolveStatus s);

}  // namespace rotor
