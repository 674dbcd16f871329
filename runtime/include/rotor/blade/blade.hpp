// The blade as an assembled system: a validated Model turned into calibrated section properties, root
// conditions, a Galerkin basis (rotating uncoupled modes at zero pitch, or the rigid hinge rotations), the
// station setup that feeds the generated densities, and the Assembler over them (docs/analysis.md §1).
//
// Units throughout (nondimensional, docs/model_format.md): lengths by R, time by 1/Omega (psi is the time),
// mass per length by m0, EI and GJ by m0*Omega^2*R^4, root springs by m0*Omega^2*R^3, generalised forces of a
// unit-tip mode by m0*Omega^2*R^2 (bending) or m0*Omega^2*R^3 (torsion), thrust per blade by m0*Omega^2*R^2.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <memory>
#include <vector>

#include "rotor/blade/assembly.hpp"
#include "rotor/blade/field.hpp"
#include "rotor/generated_interface.hpp"
#include "rotor/model/model.hpp"
#include "rotor/blade/structure.hpp"

namespace rotor {

/// Discretisation choices of a BladeSystem.
struct BladeOptions {
  /// Finite elements per field for the rotating modes and the calibration (structure.hpp).
  int elements = 60;
  /// Gauss-Legendre nodes of the Galerkin assembly on [e, 1].
  int nodes = 32;
};

/// Adapter Basis over a ModeSet: shape(f, i, x, d) = set.of(f)[i].value(x, d); count(f) = min(requested,
/// available).
class ModeBasis final : public Basis {
 public:
  ModeBasis(ModeSet set, std::array<int, 3> counts);
  int count(Field f) const override;
  double shape(Field f, int i, double x, int d) const override;
  const ModeSet& modes() const { return set_; }

 private:
  ModeSet set_;
  std::array<int, 3> n_;
};

/// The rigid-blade basis: lag v = zeta*(x - e), flap w = beta*(x - e) (unit root-slope = hinge rotation in
/// rad), torsion phi = phi_0 (a rigid pitch rotation); each field 0 or 1 shape.
class RigidBasis final : public Basis {
 public:
  RigidBasis(std::array<int, 3> counts, double root);
  int count(Field f) const override;
  double shape(Field f, int i, double x, int d) const override;

 private:
  std::array<int, 3> n_;
  double root_;
};

/// Section stiffnesses in the pitched section frame for elastic coupling parameter R: the principal
/// stiffness axes (EI_y flapwise, EI_z chordwise at zero pitch) turn by R*theta while the section turns by
/// theta, so with delta = (1 - R)*theta
///   EI_y' = EI_y cos^2 delta + EI_z sin^2 delta, EI_z' = EI_y sin^2 delta + EI_z cos^2 delta,
///   EI_yz' = (EI_z - EI_y) sin delta cos delta
/// (the sign belongs to U = EI_y K2^2/2 + EI_z K3^2/2 + EI_yz K2 K3 of docs/derivation.md D.3b). By m0*Omega^2*R^4.
struct SectionStiffness {
  double EI_y = 0, EI_z = 0, EI_yz = 0;
};
SectionStiffness coupled_stiffness(double EI_y, double EI_z, double coupling, double theta);

/// A blade model ready for analysis: calibrated, discretised and assembled. Holds the operating inputs
/// (collective, uniform inflow) that the station setup reads; not copyable (the assembler refers to it).
class BladeSystem {
 public:
  /// Calibrates and discretises `model` (throws ModelError for a model the analyses cannot use, e.g. an
  /// unreachable frequency, with the key it came from).
  explicit BladeSystem(const Model& model, BladeOptions options = {});
  BladeSystem(const BladeSystem&) = delete;
  BladeSystem& operator=(const BladeSystem&) = delete;

  const Model& model() const { return model_; }
  const BladeOptions& options() const { return options_; }
  const gen::SchemeEquations& equations() const { return *eq_; }
  bool rigid() const { return model_.blade.structure == Structure::rigid; }
  /// Root station e (hub radius or hinge offset), by R.
  double root() const { return beam_.root; }
  /// The calibrated section properties (rigid blade: mass, k_m, zero bending stiffness).
  const BeamProperties& beam() const { return beam_; }
  const RootConditions& root_conditions() const { return roots_; }
  /// The rotating uncoupled modes at zero pitch used as the basis (elastic blade; empty lists for rigid).
  const ModeSet& modes() const { return modes_; }
  const Basis& basis() const { return *basis_; }
  const Assembler& assembler() const { return *assembler_; }

  /// Number of generalised coordinates (lag, flap, torsion modes in this order), offsets and counts.
  int size() const { return assembler_->size(); }
  int offset(Field f) const { return assembler_->offset(f); }
  int count(Field f) const { return assembler_->count(f); }

  /// Operating inputs: collective theta_0 (rad, pitch at x = 0) and uniform inflow lambda (by Omega*R).
  void set_collective(double theta_0) { collective_ = theta_0; }
  void set_inflow(double lambda) { inflow_ = lambda; }
  double collective() const { return collective_; }
  double inflow() const { return inflow_; }
  /// Cyclic pitch, rad: theta = theta_0 + theta_tw x + theta_1c cos psi + theta_1s sin psi (with the matching
  /// theta_t, theta_tt in the station setup). Default 0.
  void set_cyclic(double theta_1c, double theta_1s) { theta_1c_ = theta_1c, theta_1s_ = theta_1s; }
  double theta_1c() const { return theta_1c_; }
  double theta_1s() const { return theta_1s_; }
  /// Advance ratio mu (by Omega*R); initially flight.advance_ratio of the model.
  void set_advance_ratio(double mu) { mu_ = mu; }
  double advance_ratio() const { return mu_; }
  /// Linear inflow lambda(x, psi) = lambda_0 + x (lambda_c cos psi + lambda_s sin psi), lambda_0 = inflow().
  /// Default 0.
  void set_inflow_gradient(double lambda_c, double lambda_s) { lambda_c_ = lambda_c, lambda_s_ = lambda_s; }
  double inflow_c() const { return lambda_c_; }
  double inflow_s() const { return lambda_s_; }
  /// Scale of the airloads: the station setup uses scale * rotor.lock_number (default 1). At 0 the residual and
  /// hub loads are the inertial and structural parts alone; the airloads are linear in the Lock number, so the
  /// aerodynamic hub loads are the difference (rotor/rotor/multiblade.hpp).
  void set_airload_scale(double scale) { airload_scale_ = scale; }

  /// Everything of StationArgs except fields and nonlocal quantities at station x, azimuth psi.
  void setup(double x, double psi, gen::StationArgs& a) const { setup(x, psi, a, false); }

  /// Tangents of the conservative blade at rest: q = q' = q'' = 0, zero pitch and inflow, no airloads
  /// (lock 0), root springs included. Its stiffness over mass gives the uncoupled frequencies at zero pitch.
  Tangents conservative_tangents() const;

  /// Root springs, as a stiffness on the coordinates (by m0*Omega^2*R^3), added to the assembled residual and
  /// tangents. Rigid blade: K_zeta, K_beta, K_phi on the hinge rotations (diagonal). Elastic blade: zero, except
  /// with a root torsion spring K_phi = f*GJ(e) (blade.root_torsion_stiffness), which gives
  /// K_phi * Phi_i(e) * Phi_j(e) on the torsion coordinates i, j (Phi the torsion modes, e the root); the
  /// bending coordinates get none (clamped).
  const Eigen::MatrixXd& spring_stiffness() const { return springs_; }

  /// Generalised residual at azimuth psi, root springs included.
  Eigen::VectorXd residual(double psi, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                           const Eigen::VectorXd& qdd) const;
  /// Exact tangents at (psi, q, q', q''), root springs included.
  Tangents tangents(double psi, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                    const Eigen::VectorXd& qdd) const;

  /// Hub force along the shaft of one blade, int_e^1 F_z dx (generated hub block), static state q (q' = q'' = 0)
  /// at psi = 0; by m0*Omega^2*R^2.
  double thrust(const Eigen::VectorXd& q) const;
  /// Rotor thrust coefficient C_T = T/(rho*pi*R^2*(Omega*R)^2) = (3*sigma*a/gamma) * thrust(q) (all blades
  /// alike; gamma = 3*rho*a*c*R/m0, sigma = b*c/(pi*R)).
  double thrust_coefficient(const Eigen::VectorXd& q) const;
  /// Tip lag v(1), flap w(1) (by R) and elastic twist phi(1) (rad) of the state q.
  std::array<double, 3> tip(const Eigen::VectorXd& q) const;

  /// Root loads of one blade on the hub, rotating frame (docs/derivation.md D.7), integrated over the span at
  /// (psi, q, q', q''): forces Fx (radial), Fy (direction of rotation), Fz (along the shaft) by m0*Omega^2*R^2,
  /// moments Mx, My, Mz about the hub centre by m0*Omega^2*R^3; with their exact tangents (6 x n) when asked.
  struct HubLoads {
    Eigen::Matrix<double, 6, 1> value;
    Eigen::MatrixXd mass, damping, stiffness;  // d/dq'', d/dq', d/dq
  };
  HubLoads hub_loads(double psi, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                     bool with_tangents) const;

  /// The input parameters of Linearization::residual_inputs / hub_inputs, in this column order: collective
  /// theta_0, cyclic theta_1c, theta_1s (rad), inflow lambda_0, lambda_c, lambda_s (by Omega*R; the linear inflow
  /// of set_inflow_gradient). The derivatives are exact (generated input tangents, the nonlocal chain, and the
  /// turning stiffness axes for R < 1).
  enum Input { kInputTheta0 = 0, kInputTheta1c, kInputTheta1s, kInputLambda0, kInputLambdaC, kInputLambdaS };
  static constexpr int kInputCount = 6;
  /// Residual (root springs included), tangents, hub loads and their tangents, and the input derivatives at
  /// (psi, q, q', q'') in one evaluation of the densities.
  Linearization linearize(double psi, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                          const LinearizeRequest& request = {}) const;

 private:
  void setup(double x, double psi, gen::StationArgs& a, bool conservative) const;
  void input_directions(double x, double psi, InputDirection* d) const;

  Model model_;
  const gen::SchemeEquations* eq_ = nullptr;
  BladeOptions options_;
  BeamProperties beam_;
  RootConditions roots_;
  ModeSet modes_;
  std::unique_ptr<Basis> basis_;
  std::unique_ptr<Assembler> assembler_;
  std::unique_ptr<Assembler> conservative_;  // the same basis with setup(..., conservative = true)
  Eigen::MatrixXd springs_;
  double collective_ = 0, inflow_ = 0;
  double theta_1c_ = 0, theta_1s_ = 0, mu_ = 0, lambda_c_ = 0, lambda_s_ = 0;
  double airload_scale_ = 1;
  double k_m1_ratio_ = 0, k_m2_ratio_ = 0;  // k_m1/k_m, k_m2/k_m
};

/// One line per rotating uncoupled mode at zero pitch (the `rotor modes` output).
struct UncoupledMode {
  Field field = Field::flap;
  int index = 0;
  /// Signed frequency, per rev.
  double frequency = 0;
  /// Generalised mass of the unit-tip shape (bending by m0*R, torsion by m0*R^3; rigid: of the hinge shape).
  double generalized_mass = 0;
};

/// The rotating uncoupled modes at zero pitch, per active field, ascending within a field: the Galerkin basis
/// of an elastic blade; for a rigid blade the hinge frequencies sqrt(K_ii/M_ii) of the assembled system at
/// zero pitch without airloads.
std::vector<UncoupledMode> uncoupled_modes(const BladeSystem& blade);

/// "lag", "flap", "torsion".
const char* to_string(Field f);

}  // namespace rotor
