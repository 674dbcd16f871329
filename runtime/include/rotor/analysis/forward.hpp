// Forward flight: the periodic response by harmonic balance, solved in one Newton system with the trim (controls,
// shaft angle, uniform momentum inflow), and the Floquet analysis of the equations linearised about it
// (docs/forward_flight.md).
//
// Units: angles in rad, inflow and advance ratio by Omega*R, force coefficients C = F/(rho*pi*R^2*(Omega*R)^2)
// (all blades), moment coefficients by rho*pi*R^3*(Omega*R)^2, time psi = Omega*t, exponents per rev.
#pragma once

#include <Eigen/Dense>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rotor/blade/blade.hpp"
#include "rotor/analysis/floquet.hpp"
#include "rotor/analysis/hover.hpp"

namespace rotor {

/// Controls and inflow of a forward-flight state.
struct TrimState {
  /// Collective, lateral and longitudinal cyclic pitch, rad.
  double theta_0 = 0, theta_1c = 0, theta_1s = 0;
  /// Shaft angle alpha_s, rad, positive for a forward tilt.
  double shaft_angle = 0;
  /// Uniform inflow lambda, by Omega*R, positive down through the disk.
  double inflow = 0;
};

/// Iteration and discretisation controls of the forward-flight solution.
struct ForwardOptions {
  /// Newton convergence: ||F||_2 <= tolerance over the harmonic residuals (generalised forces) and the trim
  /// equations (per-blade force and moment means, inflow).
  double tolerance = 1e-10;
  int max_newton = 40;
  /// Time samples per rev of the alternating frequency-time evaluation; 0 = 4H + 6.
  int samples = 0;
  /// Floquet integration (steps per rev) and the number of samples of M, C, K about the orbit (trigonometric
  /// interpolation between them).
  FloquetOptions floquet;
  int floquet_samples = 64;
};

/// How a periodic orbit was computed: the truncated Fourier series of the harmonic balance, or time-domain
/// shooting (solve_periodic_orbit).
enum class OrbitMethod { harmonic_balance, shooting };
const char* to_string(OrbitMethod method);

/// A periodic orbit in the time domain (solve_periodic_orbit): x = (q, q') at the integration nodes
/// psi_0 = 0 < psi_1 < ... < psi_N = period (every breakpoint is a node), q'' at both ends of each step (from the
/// step's own side of a breakpoint, where q'' jumps), and the quintic Hermite interpolant of q through q, q', q''
/// at the two ends of a step between them (exact at the nodes; O(h^6) in q between).
struct TimeOrbit {
  double period = 0;
  std::vector<double> psi;
  std::vector<Eigen::VectorXd> q, qd;  // N + 1 nodes
  std::vector<Eigen::VectorXd> qdd_start, qdd_end;  // N steps
  /// q (derivative 0), q' (1) or q'' (2) at psi (taken modulo the period).
  Eigen::VectorXd at(double psi, int derivative) const;
};

/// The periodic response with its trim.
struct ForwardSolution : SolveOutcome {
  /// Harmonic balance (the Fourier coefficients are the solution) or shooting (`orbit` is the solution; the
  /// coefficients are then the orbit's discrete Fourier coefficients to `harmonics`, for output only).
  OrbitMethod method = OrbitMethod::harmonic_balance;
  /// Period of the orbit, rad of azimuth: 2 pi, or 2 pi q for an actuation of frequency p/q (shooting).
  double period = 2.0 * 3.14159265358979323846;
  /// The shooting orbit (null for the harmonic balance).
  std::shared_ptr<const TimeOrbit> orbit;
  /// Harmonics H; coefficients n x (2H + 1): columns constant, cos psi, sin psi, cos 2psi, sin 2psi, ...
  int harmonics = 0;
  Eigen::MatrixXd coefficients;
  TrimState trim;
  /// The operating point of the solution (the trim's controls, inflow and shaft angle at the advance ratio
  /// solved for): the one to evaluate the blade at about the orbit (forward_floquet, MultibladeSystem do).
  OperatingPoint operating_point;
  /// Steady rotor loads: thrust C_T (along the shaft), H-force C_H (aft, in the hub plane), side force C_Y,
  /// hub roll and pitch moments C_Mx, C_My (hub frame, about the hub centre).
  double thrust_coefficient = 0, h_force = 0, side_force = 0, roll_moment = 0, pitch_moment = 0;
  /// Newton iterations, final ||F||_2 and its history.
  int iterations = 0;
  double residual = 0;
  std::vector<double> history;

  /// q, q', q'' at psi: of the truncated Fourier series (harmonic balance) or of the shooting orbit.
  Eigen::VectorXd q(double psi, int derivative = 0) const;
};

/// Controls of the shooting solution (solve_periodic_orbit).
struct ShootingOptions {
  /// Period T of the orbit, rad of azimuth (2 pi, or 2 pi q).
  double period = 2.0 * 3.14159265358979323846;
  /// Azimuths in [0, T) where the coefficients may jump (switching instants): no integration step straddles one.
  std::vector<double> breakpoints;
  /// Runge-Kutta-Fehlberg 7(8) steps per 2 pi of azimuth (each segment between breakpoints gets its share, at
  /// least one step). 64 returns the seed-001 soft-inplane blade (torsion 2 at 14.6/rev) to 5e-11 by the Odeint
  /// check, the rigid flap-lag blade to 2e-12 already at 24.
  int steps = 64;
  /// Newton on the periodicity x(T) - x(0) = 0 and the trim equations: converged when ||F||_2 <= tolerance.
  double tolerance = 1e-10;
  int max_newton = 20;
};

/// Time-domain shooting for the periodic orbit of the nonlinear blade equations, with the trim of the model's
/// flight.trim (the same unknowns and equations as solve_forward, the hub loads averaged over the period) or at
/// the fixed controls of `fixed` (the response only). Newton on x(T) - x(0) with the exact state-transition
/// matrix and control sensitivities (the variational equations from the generated tangents, integrated with the
/// state by the same fixed-step Runge-Kutta-Fehlberg 7(8) steps aligned to the breakpoints), started from
/// `start` (the harmonic-balance solution: its state at psi = 0 and its trim). flight.trim_fields: flap is
/// solved as the response of the full blade at the controls of `start` (its flap-only trim).
/// docs/forward_flight.md §3a.
ForwardSolution solve_periodic_orbit(const BladeSystem& blade, const ForwardSolution& start,
                                     const ShootingOptions& shooting, const ForwardOptions& options = {});

/// The periodic orbit the model calls for: solve_trimmed (harmonic balance), then, when a smart spring switches
/// (actuation_switches), solve_periodic_orbit from it with shooting_options(model) (its trim and the response
/// are then those of the shooting orbit). `method` of the result says which.
ForwardSolution solve_orbit(const BladeSystem& blade, const ForwardOptions& options = {});

/// The shooting options of a model: the period 2 pi * actuation_period_revs (the least common period of the rotor
/// and its smart springs) and, when a device switches, the switching azimuths of blade 1 as breakpoints.
ShootingOptions shooting_options(const Model& model);

/// The check of a periodic orbit by an independent time integration: Boost.Odeint's adaptive Dormand-Prince 5(4)
/// at `tolerance` (absolute and relative), stopped at every breakpoint, over one period of the nonlinear
/// equations from the orbit's state at psi = 0.
struct OrbitVerification {
  /// max_i |x_i(T) - x_i(0)| over x = (q, q'), and max_i |x_i(0)| for scale.
  double return_error = 0, state_scale = 0;
  double tolerance = 0;
  /// Accepted steps of the integration.
  int steps = 0;
};
OrbitVerification verify_periodic_orbit(const BladeSystem& blade, const ForwardSolution& solution,
                                        const std::vector<double>& breakpoints = {}, double tolerance = 1e-12);

/// What the forward-flight trim of the model solves for (solve_forward, solve_trimmed; the values in the model
/// only start the Newton iteration): flight.collective, flight.theta_1c, flight.theta_1s and flight.shaft_angle
/// for flight.trim: propulsive; the first three for wind_tunnel; flight.collective for none with a
/// flight.thrust_coefficient; nothing otherwise (fixed controls).
SolvedKeys forward_solved_keys(const Model& model);

/// The forward-flight analyses a model cannot have, as its one-line model error (empty if none): a nonzero
/// blade.structural_loss_factor (hysteretic damping is a frequency-domain model; solve_forward and solve_response
/// throw this ModelError, and stability_model_error reports it).
std::string forward_model_error(const Model& model);

/// Solves the periodic response and the trim of the model's flight.trim (propulsive, wind_tunnel or fixed
/// controls) with aero.inflow uniform (momentum) or prescribed, at the model's flight.advance_ratio. The blade is
/// not changed (the solution carries its operating point).
ForwardSolution solve_forward(const BladeSystem& blade, const ForwardOptions& options = {});

/// The periodic response at fixed controls, shaft angle and inflow (harmonic balance only, no trim equations).
ForwardSolution solve_response(const BladeSystem& blade, const TrimState& controls,
                               const ForwardOptions& options = {});

/// The trim of the model's flight.trim_fields: `all` is solve_forward(blade); `flap` trims a flap-only copy of
/// the blade (lag and torsion modes off), then solves the response of `blade` at that trim (controls, shaft
/// angle, inflow). `trim_solution`, if given, receives the flap-only solution.
ForwardSolution solve_trimmed(const BladeSystem& blade, const ForwardOptions& options = {},
                              ForwardSolution* trim_solution = nullptr);

/// The exact first-order sensitivity of a harmonic-balance solution to m inputs u that enter the blade equations as
/// explicit functions of psi (the cos and sin amplitudes of harmonic loads, issue #14 item 4; docs/loads.md §9): the
/// implicit function theorem on the Newton system F(z, u) = 0 of the solution (z: the Fourier coefficients and the
/// free trim variables), dz/du = -(dF/dz)^-1 dF/du, with dF/dz the exact Jacobian the Newton iteration uses and
/// dF/du projected from `input`: at every time sample psi of the harmonic balance the derivative of the blade
/// residual (n x m) and of the rotating-frame hub loads (6 x m, about the hub centre) in the inputs, at state q.
/// `trimmed`: the trim unknowns and equations of the model's flight.trim (solve_forward: the thrust, and the
/// moments or flapping, held), else the controls held (solve_response). Throws std::invalid_argument for a shooting
/// orbit or a solution of another harmonic count.
struct ForwardSensitivity {
  /// Per input: d(coefficients) (n x (2H + 1)) and d(trim) (theta_0, theta_1c, theta_1s, shaft angle, inflow).
  std::vector<Eigen::MatrixXd> coefficients;
  std::vector<TrimState> trim;
  /// Reciprocal condition estimate of dF/dz.
  double rcond = 0;
};
using InputDerivative =
    std::function<void(double psi, const Eigen::VectorXd& q, Eigen::MatrixXd& dQ, Eigen::MatrixXd& dhub)>;
ForwardSensitivity forward_sensitivity(const BladeSystem& blade, const ForwardSolution& solution, int inputs,
                                       const InputDerivative& input, bool trimmed, const ForwardOptions& options = {});

/// Floquet analysis of the blade equations linearised about the periodic solution (at its operating point; inflow
/// held fixed).
FloquetResult forward_floquet(const BladeSystem& blade, const ForwardSolution& solution,
                              const ForwardOptions& options = {});

}  // namespace rotor
