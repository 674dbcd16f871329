// Explicit modal equations, derived from the ordered weak-form densities by substituting mode shapes and
// integrating over the span (docs/derivation.md §D.11):
//  - one mode per field, v = V(x) q_v, w = W(x) q_w, phi = Phi(x) q_phi, with every spatial integral named
//    (I_n over the span, U_k(x) = int_e^x for the foreshortening, N_j(x) = int_x^1 for the axial force);
//  - the rigid spring-restrained flap-lag-torsion blade with hinge offset e: v = (x - e) zeta,
//    w = (x - e) beta, phi = phi_0, uniform section properties, root springs K_zeta, K_beta, K_phi; all
//    integrals done in closed form.
// Both assume no pretwist (theta independent of x) and the inflow lambda = lambda_0 + lambda_1 x.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

#include "derive.hpp"
#include "scheme.hpp"

namespace rotorgen {

/// One named spatial integral of the modal equations.
struct NamedIntegral {
  enum class Kind { span, from_root, to_tip };  // int_e^1, int_e^x (a function of x), int_x^1 (a function of x)
  std::string name;                              // "I_3", "U_1", "N_2"
  GiNaC::symbol sym;
  Kind kind = Kind::span;
  GiNaC::ex integrand;  // in x, the shape symbols, the section properties and earlier U_k / N_j
};

/// Modal equations Q_i(q, q', q'') = 0 of a blade with three coordinates (lag, flap, torsion).
struct ModalModel {
  std::string title;
  std::vector<GiNaC::symbol> q, qd, qdd;     // coordinates, their rates and accelerations
  std::vector<std::string> equation;          // "lag", "flap", "torsion"
  std::vector<GiNaC::ex> residual;            // Q_i, in the named integrals (elastic) or explicit (rigid)
  std::vector<NamedIntegral> integrals;       // definitions (elastic); empty for the rigid blade
  /// Elastic: u_F, uF_t, uF_tt and N, which stay symbols (functions of x) inside the span integrals, as sums
  /// of outer factors times the U_k(x), N_j(x).
  std::vector<std::pair<GiNaC::ex, GiNaC::ex>> nonlocal;
};

/// The symbols of the modal models (shapes, coordinates, hinge offset, springs, inflow), shared with tests.
struct ModalSymbols {
  GiNaC::symbol V0, V1, V2, W0, W1, W2, P0, P1;  // V, V', V'', W, W', W'', Phi, Phi'
  GiNaC::symbol qv, qw, qp, qdv, qdw, qdp, qddv, qddw, qddp;
  GiNaC::symbol zeta, beta, phi0, zeta_t, beta_t, phi0_t, zeta_tt, beta_tt, phi0_tt;
  GiNaC::symbol e, K_zeta, K_beta, K_phi, lambda0, lambda1;
  static const ModalSymbols& get();
  /// LaTeX of every modal symbol and of the station symbols.
  std::map<std::string, std::string> latex_names() const;

 private:
  ModalSymbols();
};

/// One mode per field with named spatial-integral coefficients.
ModalModel one_mode_per_field(const Derivation& d);
/// One mode per field with the nonlocal u_F, its rates and N multiplied out, so that every coordinate is outside
/// the span integrals, named J_n (their integrands hold the U_k(x), N_j(x) of one_mode_per_field). The
/// multiblade step linearises this form (docs/multiblade_symbolic.md).
ModalModel one_mode_per_field_explicit(const Derivation& d);
/// The rigid spring-restrained flap-lag-torsion blade with hinge offset (closed form in e).
ModalModel rigid_blade(const Derivation& d);

/// Resolve the named integrals of a one-mode model exactly for shapes and properties given as polynomials in x
/// (`spatial` maps the shape and property symbols to them) and root station `root` (tests, reviews).
GiNaC::ex resolve_integrals(const ModalModel& m, const GiNaC::ex& e, const GiNaC::exmap& spatial, const GiNaC::ex& root);

/// generated/<scheme>/modal_equations.md.
std::string modal_markdown(const Scheme& scheme, const ModalModel& elastic, const ModalModel& rigid,
                           const std::string& input_hash);

}  // namespace rotorgen
