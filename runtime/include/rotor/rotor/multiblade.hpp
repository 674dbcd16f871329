// The rotor as a whole: the linearised periodic equations of b identical blades on the same periodic orbit (blade
// k at psi_k = psi + 2 pi k/b), Coleman-transformed to the fixed frame, optionally coupled with three-state
// dynamic inflow through the perturbation thrust, roll and pitch moments, and their Floquet analysis with the
// period 2 pi/b (b >= 3) or the constant-coefficient approximation (docs/multiblade.md).
//
// Units: time psi = Omega*t, exponents per rev (multiplier exp(T s) over the period T); coordinates as for one
// blade (rotor/blade/blade.hpp); inflow states by Omega*R.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <complex>
#include <string>
#include <vector>

#include "rotor/blade/blade.hpp"
#include "rotor/analysis/floquet.hpp"
#include "rotor/analysis/forward.hpp"
#include "rotor/rotor/inflow.hpp"

namespace rotor {

/// Multiblade coordinates of b >= 2 blades: q_k = Q_0 + sum_{j=1}^{J} (Q_jc cos j psi_k + Q_js sin j psi_k)
/// [+ (-1)^k Q_d for even b], J = (b - 1)/2 (odd b) or (b - 2)/2 (even b); coordinate order 0, 1c, 1s, ..., Jc, Js,
/// d. b x b matrices.
class Coleman {
 public:
  /// Throws std::invalid_argument for b < 2.
  explicit Coleman(int blades);
  int blades() const { return b_; }
  /// Number of cyclic harmonics J.
  int cyclics() const { return J_; }
  bool differential() const { return b_ % 2 == 0; }
  /// T(k, g) = d^r/dpsi^r of the weight of coordinate g in blade k at azimuth psi (r = derivative 0, 1, 2).
  Eigen::MatrixXd matrix(double psi, int derivative = 0) const;
  /// T^-1 at psi (rows 0: 1/b; jc, js: (2/b) cos, sin j psi_k; d: (-1)^k/b).
  Eigen::MatrixXd inverse(double psi) const;
  /// Harmonic of coordinate g: 0 collective, j cyclic, b/2 differential; and whether it is a sine coordinate.
  int harmonic(int g) const;
  bool sine(int g) const;
  /// "collective", "1c", "1s", ..., "differential".
  std::string name(int g) const;

 private:
  int b_, J_;
};

/// Why the generated multiblade equations (generated/<scheme>/multiblade_equations.*, rotor/multiblade_registry.hpp)
/// do not cover a model: "" when they do (a multiblade analysis of a rigid blade with uniform sections, no twist,
/// fixed root springs, no dampers, pitch couplings, structural damping, smart springs, reversed flow or dynamic
/// inflow, in a scheme with multiblade output), else the first gap as a sentence naming its key
/// (docs/multiblade.md §2a).
std::string generated_multiblade_gap(const Model& model);

/// The fixed-frame perturbation equations of the rotor about a forward-flight (or hover) solution:
///   M_F Q'' + C_F Q' + K_F Q + G_F y = 0,     M_I y' + L^-1 y = E_m Q'' + E_d Q' + E_s Q + E_y y,
/// Q the b n multiblade coordinates (group-major: the n blade coordinates of 0, then of 1c, ...), y the inflow
/// states (rotor/rotor/inflow.hpp; none without dynamic inflow). M_F = T^-1 M T, C_F = T^-1 (2 M T' + C T),
/// K_F = T^-1 (M T'' + C T' + K T) with the block-diagonal blade matrices at psi_k and T = Coleman (x) I_n.
class MultibladeSystem {
 public:
  /// Samples the blade tangents (and, with dynamic inflow, the aerodynamic hub-load tangents and the inflow
  /// derivatives) at options.floquet_samples azimuths about `solution`, at its operating point (the
  /// aerodynamic hub loads as the difference to the same point at airload_scale 0). Throws
  /// std::invalid_argument for b < 2. The fixed-frame equations are the generated ones or the numeric
  /// transformation as equations() says (analysis.multiblade_equations, docs/multiblade.md §2a); asked for generated
  /// where generated_multiblade_gap is not empty, it throws that ModelError (stability_model_error reports it first).
  /// With a switching smart spring (actuation_switches, issue #13) nothing is sampled: every blade k is evaluated at
  /// its own azimuth with its own device phases (OperatingPoint::blade = k) at every call, about the same periodic
  /// orbit solution.q(psi_k); then `blade` must outlive the system.
  MultibladeSystem(const BladeSystem& blade, const ForwardSolution& solution, const ForwardOptions& options = {});

  int blades() const { return coleman_.blades(); }
  const Coleman& coleman() const { return coleman_; }
  /// Blade coordinates n, inflow states (0 or 3), first-order states 2 b n + inflow states.
  int coordinates() const { return n_; }
  int inflow_states() const { return ni_; }
  int states() const { return 2 * blades() * n_ + ni_; }
  /// Period of the fixed-frame coefficients, 2 pi/b. For even b exactly periodic only up to the sign of the
  /// differential coordinate (blade k+1 takes blade k's place, (-1)^k changes sign): A(psi + T) = D A(psi) D with
  /// D = diag(twist()).
  /// With a switching smart spring: 2 pi/b when the devices keep the b-fold symmetry (actuation_symmetric) and each
  /// switches an integer number of times per rev (q = 1); otherwise the full period 2 pi actuation_period_revs
  /// (individual phases, or p/q with q > 1), over which the Coleman coordinates return to themselves (no twist).
  double period() const;
  /// Whether period() is the full period of a smart-spring actuation that breaks the b-fold symmetry.
  bool full_period() const { return full_period_; }
  /// The azimuths psi in [0, period()) at which a device of any blade switches (blade k's own azimuth is
  /// psi + 2 pi k/b); empty without a switching device.
  const std::vector<double>& switches() const { return switches_; }
  /// +-1 per first-order state: -1 on the differential coordinates and their rates (even b); empty for odd b and
  /// for a full period.
  Eigen::VectorXd twist() const;
  const InflowDynamics& inflow() const { return inflow_; }
  /// Which fixed-frame equations the system uses (analysis.multiblade_equations; unset: generated where they cover
  /// the model and the trim state is within their truncation, numeric otherwise) and why, one sentence (the
  /// truncation when generated equations take fewer trim harmonics than the solution has).
  MultibladePath equations() const { return path_; }
  const std::string& equations_reason() const { return path_reason_; }
  /// Generated path: the largest trim harmonic (rad) and Fourier part of sin, cos theta beyond the H harmonics the
  /// generated equations take (0 when they are exact for this solution).
  double dropped_trim_harmonic() const { return dropped_trim_; }
  double dropped_pitch_harmonic() const { return dropped_pitch_; }

  /// The second-order fixed-frame matrices at psi (without the inflow coupling).
  void second_order(double psi, Eigen::MatrixXd& M, Eigen::MatrixXd& C, Eigen::MatrixXd& K) const;
  /// The first-order matrix A(psi) of x = (Q, Q', y), states() x states().
  void first_order(double psi, Eigen::MatrixXd& A) const;
  /// The constant-coefficient approximation: A of the fixed-frame matrices M_F, C_F, K_F, G_F, E and the inflow
  /// matrices averaged over one rev (`samples` equally spaced azimuths; exact for their harmonics below samples).
  Eigen::MatrixXd mean_first_order(int samples = 64) const;

 private:
  struct Fixed {
    Eigen::MatrixXd M, C, K, G, Em, Ed, Es, Ey;
  };
  void fixed(double psi, Fixed& f, bool with_inflow) const;
  Eigen::MatrixXd assemble(const Fixed& f) const;

  Coleman coleman_;
  int n_ = 0, ni_ = 0;
  double kappa_ = 1;  // 3 sigma a / gamma: per-blade load -> rotor coefficient
  InflowDynamics inflow_;
  // Per-blade samples stacked as [[M C K G], [Am Ad As Ay]] ((n + 3) x (3n + 3)), interpolated over 2 pi.
  PeriodicMatrix stack_;
  // The stack of blade k at its own azimuth psi, evaluated (switching smart springs: blade_ is set).
  Eigen::MatrixXd sample(double psi, int k, const BladeSystem* through = nullptr) const;
  const BladeSystem* blade_ = nullptr;
  ForwardSolution solution_;
  OperatingPoint op_, inertial_op_;
  double period_ = 0;
  bool full_period_ = false;
  std::vector<double> switches_;
  // Generated path (path_ generated): the fixed-frame M_F, C_F, K_F parts, cos or sin of harmonic psi.
  struct GeneratedPart {
    int harmonic = 0;
    bool sine = false;
    Eigen::MatrixXd M, C, K;
  };
  std::vector<GeneratedPart> generated_;
  MultibladePath path_ = MultibladePath::numeric;
  std::string path_reason_;
  double dropped_trim_ = 0, dropped_pitch_ = 0;
  bool use_generated(const BladeSystem& blade, const ForwardSolution& sol);
};

/// One fixed-frame mode (a complex pair once, Im s >= 0; a real multiplier on its own).
struct MultibladeMode {
  /// "lag 1 regressing", "flap 1 progressing", "lag 1 collective", "lag 1 differential", "flap 2 regressing 2" (second
  /// cyclic harmonic, b >= 5); inflow modes by their largest inflow state, "inflow 0", "inflow 1c", "inflow 1s", or,
  /// for a complex pair, their two largest, "inflow 0+1c" (skew coupling), "inflow 1c+1s" (a whirling inflow tilt).
  std::string label;
  /// Field and index of the blade coordinate (inflow modes: index 0), multiblade group name ("collective", "1c"
  /// for a cyclic pair, "differential", "inflow").
  Field field = Field::flap;
  int index = 0;
  std::string group;
  std::complex<double> exponent, multiplier;
  bool real_multiplier = false;
  /// The other member of this mode's real pair (index into MultibladeResult::modes), -1 if none.
  int partner = -1;
  double damping_ratio = 0;
  /// Participation of the lag, flap, torsion and inflow states, summing to 1.
  std::array<double, 4> share{0, 0, 0, 0};
  /// exponent and damping_ratio are fixed-frame values. The rotating-frame equivalent of a blade mode
  /// (docs/multiblade.md, "Frames"): the same Re s at the rotating-frame frequency omega_R (collective and
  /// differential: omega_R = omega; cyclic harmonic j: omega + j for backward whirl, omega - j for the progressing
  /// mode, j - omega for forward whirl below j), zeta_R = -Re s/|Re s + i omega_R|. False for inflow modes.
  bool has_rotating = false;
  double rotating_frequency = 0, rotating_damping_ratio = 0;
  /// The harmonic-resolved shape for tracking along a sweep (rotor/analysis/tracking.hpp), over all states.
  ModeSignature signature;
};

/// Outcome of the multiblade stability analysis (not ok(): the status of the Floquet integration, or
/// max_iterations when the eigenvalues of the averaged matrix did not converge, with the message).
struct MultibladeResult : SolveOutcome {
  FloquetMethod method = FloquetMethod::floquet;
  /// MultibladeSystem::equations(), equations_reason().
  MultibladePath equations = MultibladePath::numeric;
  std::string equations_reason;
  int blades = 0, states = 0, inflow_states = 0;
  /// Period of the integration (Floquet), steps over it, and the refinement change (-1 if not checked or CCA).
  double period = 0;
  int steps = 0;
  double refinement_change = -1;
  /// All resolved exponents (per rev) and the labelled modes, ascending in Im s.
  std::vector<std::complex<double>> exponents;
  std::vector<MultibladeMode> modes;
};

/// Floquet analysis (period 2 pi/b for b >= 3, options.floquet.steps scaled by that period so that the step size
/// is the single-blade one) or the constant-coefficient approximation of the multiblade system.
MultibladeResult multiblade_stability(const MultibladeSystem& system, const CoordinateLayout& layout,
                                      FloquetMethod method, const ForwardOptions& options = {});

/// Derivatives of the blade residual (n x 3) and of the hub loads (6 x 3) with respect to the inflow
/// (lambda_0, lambda_c, lambda_s) at operating point op and (psi, q, q', q''): the exact input tangents of
/// BladeSystem::linearize.
struct InflowTangents {
  Eigen::MatrixXd residual, hub;
};
InflowTangents inflow_tangents(const BladeSystem& blade, const OperatingPoint& op, double psi,
                               const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd);

}  // namespace rotor
