// Floquet stability of a periodic linear system M(psi) q'' + C(psi) q' + K(psi) q = 0 with period 2 pi
// (docs/forward_flight.md §4): the monodromy matrix by a fixed-step 3-stage Gauss-Legendre integrator (order 6,
// A-stable) checked by step refinement, the characteristic exponents with the frequency ambiguity resolved from
// the harmonic content of the eigenvectors, and mode labels as in hover (docs/analysis.md §3).
//
// Units: time psi = Omega*t; exponents s = eta + i omega per rev (the multiplier is exp(2 pi s)).
#pragma once

#include <Eigen/Dense>

#include <array>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "rotor/field.hpp"
#include "rotor/status.hpp"

namespace rotor {

class BladeSystem;

/// Where each field's coordinates sit in q (lag, flap, torsion order), for the mode labels.
struct CoordinateLayout {
  std::array<int, 3> offset{0, 0, 0};
  std::array<int, 3> count{0, 0, 0};
  int size() const { return count[0] + count[1] + count[2]; }
};
/// The layout of a blade's generalised coordinates.
CoordinateLayout layout_of(const BladeSystem& blade);

/// The periodic coefficients at azimuth psi: fills M (invertible), C, K (n x n).
using PeriodicCoefficients =
    std::function<void(double psi, Eigen::MatrixXd& M, Eigen::MatrixXd& C, Eigen::MatrixXd& K)>;

/// Integration controls.
struct FloquetOptions {
  /// Gauss-Legendre steps per rev of the reported monodromy (the refinement check also runs steps/2).
  int steps = 256;
  /// Run the half-step-count integration and report the change of the exponents (refinement_change).
  bool check_refinement = true;
};

/// One characteristic exponent (a complex pair once, Im >= 0; a real multiplier on its own).
struct FloquetMode {
  /// "lag 1", "flap 2", ...: the uncoupled coordinate that shares the most energy with the mode (hover rule).
  std::string label;
  Field field = Field::flap;
  int index = 0;
  /// s = eta + i omega per rev, omega resolved (not only modulo 1) from the eigenvector's harmonics.
  std::complex<double> exponent;
  /// The Floquet multiplier exp(2 pi s), as computed.
  std::complex<double> multiplier;
  /// True for a real multiplier (then omega is 0 or 1/2 modulo 1 and the mode is not a conjugate pair).
  bool real_multiplier = false;
  /// Damping ratio -eta/|s|.
  double damping_ratio = 0;
  /// Energy share of each field (lag, flap, torsion) over the rev, summing to 1.
  std::array<double, 3> energy_share{0, 0, 0};
  /// The integer added to the principal frequency Im(log Lambda)/(2 pi).
  int harmonic_shift = 0;
};

/// Outcome of the Floquet analysis.
struct FloquetResult {
  /// False when the integration gave non-finite numbers, M was singular, the eigen-solver failed or an exponent
  /// is not finite; then `status` says which (non_finite, singular_jacobian for M, max_iterations for the
  /// eigen-solver) and `message` in one line, and there are no modes.
  bool ok = false;
  SolveStatus status = SolveStatus::max_iterations;
  std::string message;
  /// State-transition matrix over one rev of x = (q, q'), 2n x 2n.
  Eigen::MatrixXd monodromy;
  /// All 2n exponents (resolved frequencies), in the eigen-solver's order.
  std::vector<std::complex<double>> exponents;
  /// Modes, ascending in Im s (then |s|).
  std::vector<FloquetMode> modes;
  /// Steps per rev used.
  int steps = 0;
  /// Largest change of any multiplier-derived exponent between steps/2 and steps (per rev); -1 if not checked.
  double refinement_change = -1;
};

/// Floquet analysis of M q'' + C q' + K q = 0 (period 2 pi, n coordinates laid out by `layout`).
FloquetResult floquet(const PeriodicCoefficients& system, const CoordinateLayout& layout,
                      const FloquetOptions& options = {});

/// Trigonometric interpolant of a 2 pi-periodic matrix function from P equally spaced samples psi_j = 2 pi j/P
/// (exact for harmonics below P/2; the Nyquist term is split symmetrically).
class PeriodicMatrix {
 public:
  PeriodicMatrix() = default;
  explicit PeriodicMatrix(const std::vector<Eigen::MatrixXd>& samples);
  Eigen::MatrixXd operator()(double psi) const;
  int samples() const { return p_; }

 private:
  int p_ = 0;
  Eigen::Index rows_ = 0, cols_ = 0;
  std::vector<Eigen::MatrixXd> a_, b_;  // cos and sin coefficients, harmonic 0 .. P/2
};

}  // namespace rotor
