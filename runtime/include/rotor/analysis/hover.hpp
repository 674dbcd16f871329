// Hover: the nonlinear static equilibrium of the blade with momentum inflow (and, if asked, the collective for
// a given thrust), and the eigenanalysis of the equations linearised about it (docs/analysis.md §2-4).
//
// Units: angles in rad, inflow by Omega*R, C_T = T/(rho*pi*R^2*(Omega*R)^2), tip deflections by R, twist in
// rad, eigenvalues (characteristic exponents) per rev, time psi = Omega*t.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "rotor/blade/blade.hpp"
#include "rotor/analysis/status.hpp"
#include "rotor/analysis/tracking.hpp"

namespace rotor {

/// Iteration controls of the hover equilibrium.
struct HoverOptions {
  /// Newton convergence: ||Q||_2 <= tolerance (generalised forces, m0*Omega^2*R^2 per unit tip deflection).
  double tolerance = 1e-10;
  /// Newton iterations per continuation step and inflow update.
  int max_newton = 30;
  /// Secant iterations on the inflow (and on the collective for a thrust target).
  int max_outer = 40;
  /// Thrust target: converged when also |C_T - target| <= thrust_tolerance (C_T units).
  double thrust_tolerance = 1e-10;
  /// Largest collective step of the continuation from 0, rad.
  double max_collective_step = 0.05;
};

/// The hover equilibrium: q' = q'' = 0, Q(q) = 0, lambda = sign(C_T) sqrt(|C_T|/2).
struct HoverEquilibrium : SolveOutcome {
  /// Collective theta_0, rad (given, or trimmed to the thrust target).
  double collective = 0;
  /// The thrust target C_T the collective was trimmed to (hover_thrust_target), if the model has one.
  std::optional<double> thrust_target;
  /// Uniform inflow lambda, by Omega*R.
  double inflow = 0;
  /// The operating point of the equilibrium (collective, inflow, the model's advance ratio): the one to
  /// evaluate the blade at about it (hover_modes does).
  OperatingPoint operating_point;
  /// Thrust coefficient C_T from the generated hub force.
  double thrust_coefficient = 0;
  /// Generalised coordinates (lag, flap, torsion).
  Eigen::VectorXd q;
  /// Tip lag, flap (by R) and elastic twist (rad).
  std::array<double, 3> tip{0, 0, 0};
  /// Newton iterations in total (all continuation steps and outer updates).
  int iterations = 0;
  /// Final ||Q||_2 of the equilibrium equations.
  double residual = 0;
  /// ||Q||_2 after each Newton iteration, in order.
  std::vector<double> history;
};

/// What the hover analyses cannot do with a model, as its one-line model error "FILE: key 'K': ..." (empty if
/// none): they need flight.advance_ratio 0 and solve the momentum inflow with the equilibrium (aero.inflow:
/// uniform).
std::string hover_model_error(const Model& model);

/// The thrust coefficient C_T the hover analyses trim the collective to, if the model asks for one (the same
/// targets and meanings as the forward-flight trim, docs/forward_flight.md §3): flight.thrust_coefficient (C_T
/// itself, any flight.trim), or with flight.trim: propulsive the weight C_W = (C_W/sigma)*sigma
/// (flight.weight_coefficient times rotor.solidity; at mu = 0 there is no drag to balance, so the shaft stays
/// upright and C_T = C_W). Without a target the collective is the model's flight.collective (0 if absent).
std::optional<double> hover_thrust_target(const Model& model);

/// The model keys an analysis solves for instead of reading (a value in the model only starts the iteration),
/// and the trim that solves them, as a user reads it ("flight.trim: propulsive").
struct SolvedKeys {
  std::vector<std::string> keys;
  std::string trim;
  bool contains(const std::string& key) const;
};

/// What the hover analyses solve for: flight.collective when the model has a thrust target
/// (hover_thrust_target), nothing otherwise.
SolvedKeys hover_solved_keys(const Model& model);

/// Solves the hover equilibrium of `blade` at the model's flight.collective, or with the collective trimmed to
/// hover_thrust_target, by Newton with the exact stiffness tangent, continuation in collective from 0, and a
/// secant iteration that makes the inflow the momentum value (and one on the collective that makes C_T the
/// target). The blade is not changed (its operating point is the result's).
HoverEquilibrium solve_hover(const BladeSystem& blade, const HoverOptions& options = {});

/// One eigenvalue s of M q'' + C q' + K q = 0 (per rev), with Im s >= 0 (the conjugate is implied).
struct HoverMode {
  /// "lag 1", "flap 2", "torsion 1": dominant field and its rank by frequency within that field.
  std::string label;
  Field field = Field::flap;
  int index = 0;
  /// The characteristic exponent s = real + i imag, per rev.
  std::complex<double> exponent;
  /// Damping ratio -Re(s)/|s|.
  double damping_ratio = 0;
  /// Modal energy share of each field (lag, flap, torsion), summing to 1.
  std::array<double, 3> energy_share{0, 0, 0};
  /// The eigenvector in the generalised coordinates (largest entry 1).
  Eigen::VectorXcd shape;
  /// A real root; `partner` the index (in the returned list) of the other root of its real pair (an overdamped
  /// mode), -1 if none. `mixed`: the label's field holds less than half of the energy (docs/analysis.md §3).
  bool real_root = false;
  int partner = -1;
  bool mixed = false;
  /// The shape for tracking along a sweep (rotor/analysis/tracking.hpp): the eigenvector, step 0.
  ModeSignature signature;
};

/// Tangents M, C, K at the equilibrium (at eq.operating_point) and their eigenvalues, ascending in Im s (real
/// roots by |s|).
std::vector<HoverMode> hover_modes(const BladeSystem& blade, const HoverEquilibrium& eq);

/// The tracking candidates of hover modes (rotor/analysis/tracking.hpp), in their order.
std::vector<TrackCandidate> track_candidates(const std::vector<HoverMode>& modes);

/// The eigenvalues of M q'' + C q' + K q = 0 labelled as in hover_modes (M must be invertible).
std::vector<HoverMode> linear_modes(const BladeSystem& blade, const Tangents& t);

}  // namespace rotor
