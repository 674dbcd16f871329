// modal.*: the explicit modal equations (generated/<scheme>/modal_equations.md) against an independent second
// method, the runtime's Galerkin assembly of the compiled densities with Gauss quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "derive.hpp"
#include "modal.hpp"
#include "rotor/blade/assembly.hpp"
#include "rotor/scheme_registry.hpp"
#include "scheme.hpp"
#include "symbols.hpp"

using namespace rotorgen;
using GiNaC::ex;

namespace {

Scheme load_named(const std::string& name) {
  const Symbols& S = Symbols::get();
  return load_scheme(std::string(ROTOR_SOURCE_DIR) + "/models/orderings/" + name + ".yaml", S.orderable(),
                     S.argument_names());
}

double num(const ex& e) {
  const ex v = GiNaC::evalf(e);
  if (!GiNaC::is_a<GiNaC::numeric>(v)) throw std::runtime_error("not numeric: " + [&] {
    std::ostringstream s;
    s << v;
    return s.str();
  }());
  return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
}

// The station values shared by both methods: the section properties as polynomials in x (spanwise) and the
// azimuth-dependent inputs (uniform pitch, linear inflow).
struct Conditions {
  double theta = 0.2, theta_t = 0.03, theta_tt = -0.02, lambda0 = 0.04, lambda1 = 0.01, psi = 0.7, mu = 0.3;
  double lock = 5, lift_slope = 5.7, cd0 = 0.01, precone = 0.03;
  bool uniform = false;  // rigid blade: uniform section properties
  // property values: constant + slope * x
  double prop(const std::string& n, double x) const {
    struct P { const char* name; double c, s; };
    static const P table[] = {{"m", 1.0, -0.3},     {"e_g", 0.01, 0.005}, {"k_m1", 0.008, 0},  {"k_m2", 0.025, 0},
                              {"EI_y", 0.012, -0.005}, {"EI_z", 0.05, 0}, {"EI_yz", 0.003, 0}, {"GJ", 0.004, 0.004},
                              {"e_A", 0.005, 0},   {"k_A", 0.02, 0},     {"chord", 0.08, 0}, {"x_A", 0.003, 0}};
    for (const P& p : table)
      if (n == p.name) return p.c + (uniform ? 0 : p.s) * x;
    throw std::logic_error(n);
  }
  void fill(double x, double psi_, rotor::gen::StationArgs& a) const {
    a.x = x;
    a.theta = theta, a.theta_x = 0, a.theta_t = theta_t, a.theta_tt = theta_tt;
    a.lambda = lambda0 + lambda1 * x;
    a.cos_psi = std::cos(psi_), a.sin_psi = std::sin(psi_), a.rev = 1;
    a.m = prop("m", x), a.e_g = prop("e_g", x), a.k_m1 = prop("k_m1", x), a.k_m2 = prop("k_m2", x);
    a.EI_y = prop("EI_y", x), a.EI_z = prop("EI_z", x), a.EI_yz = prop("EI_yz", x), a.GJ = prop("GJ", x);
    a.e_A = prop("e_A", x), a.k_A = prop("k_A", x), a.chord = prop("chord", x), a.x_A = prop("x_A", x);
    a.precone = precone, a.lock = lock, a.lift_slope = lift_slope, a.cd0 = cd0, a.mu = mu;
  }
  // the outer (non-spatial) symbols
  GiNaC::exmap outer() const {
    const Symbols& S = Symbols::get();
    const ModalSymbols& M = ModalSymbols::get();
    return {{S("theta"), theta},     {S("theta_t"), theta_t}, {S("theta_tt"), theta_tt}, {M.lambda0, lambda0},
            {M.lambda1, lambda1},    {S("cos_psi"), std::cos(psi)}, {S("sin_psi"), std::sin(psi)}, {S("rev"), 1},
            {S("precone"), precone}, {S("lock"), lock},       {S("lift_slope"), lift_slope}, {S("cd0"), cd0},
            {S("mu"), mu}};
  }
  // the section properties as polynomials in x
  GiNaC::exmap sections() const {
    const Symbols& S = Symbols::get();
    GiNaC::exmap m;
    for (const char* n : {"m", "e_g", "k_m1", "k_m2", "EI_y", "EI_z", "EI_yz", "GJ", "e_A", "k_A", "chord", "x_A"}) {
      const double c = prop(n, 0), s = prop(n, 1) - c;
      m[S(n)] = GiNaC::numeric(GiNaC::numeric(c)) + GiNaC::numeric(s) * S("x");
    }
    return m;
  }
};

// Rigid shapes: lag and flap (x - e), torsion uniform.
class RigidBasis final : public rotor::Basis {
 public:
  explicit RigidBasis(double e) : e_(e) {}
  int count(rotor::Field) const override { return 1; }
  double shape(rotor::Field f, int, double x, int d) const override {
    if (f == rotor::Field::torsion) return d == 0 ? 1.0 : 0.0;
    return d == 0 ? x - e_ : d == 1 ? 1.0 : 0.0;
  }

 private:
  double e_;
};

}  // namespace

// Rigid blade with hinge offset: the closed-form modal equations equal the Galerkin assembly of the compiled
// densities on the rigid shapes (springs zero), at seeded random states, to 1e-10 relative.
TEST(modal, rigid_blade_equals_galerkin_assembly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const char* name : {"hodges_dowell", "reddy_warmbrodt"}) {
    const Derivation d = derive(load_named(name));
    const ModalModel rigid = rigid_blade(d);
    const ModalSymbols& M = ModalSymbols::get();
    Conditions c;
    c.uniform = true;
    const double e = 0.12;
    const rotor::gen::SchemeEquations* eq = rotor::gen::find_scheme(name);
    ASSERT_NE(eq, nullptr);
    const RigidBasis basis(e);
    const rotor::Assembler as(*eq, basis, e, [&](double x, double psi, rotor::gen::StationArgs& a) { c.fill(x, psi, a); },
                              24);
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd q(3), qd(3), qdd(3);
      for (int i = 0; i < 3; ++i) q[i] = 0.1 * u(rng), qd[i] = 0.1 * u(rng), qdd[i] = 0.1 * u(rng);
      const Eigen::VectorXd Q = as.residual(c.psi, q, qd, qdd);
      GiNaC::exmap vals = c.outer();
      for (const auto& [k, v] : c.sections()) vals[k] = v.subs(Symbols::get()("x") == 0);
      vals[M.e] = e;
      vals[M.K_zeta] = vals[M.K_beta] = vals[M.K_phi] = 0;
      for (int i = 0; i < 3; ++i) vals[rigid.q[i]] = q[i], vals[rigid.qd[i]] = qd[i], vals[rigid.qdd[i]] = qdd[i];
      for (int i = 0; i < 3; ++i) {
        const double ref = num(rigid.residual[i].subs(vals));
        EXPECT_NEAR(Q[i], ref, 1e-10 * std::max(1.0, std::abs(ref))) << name << " " << rigid.equation[i];
      }
    }
  }
}

// One mode per field: with the shapes V = W = x^2, Phi = x and spanwise-varying properties, resolving the named
// integrals exactly gives the Galerkin assembly of the compiled densities on PowerBasis(1, 1, 1).
TEST(modal, one_mode_per_field_equals_galerkin_assembly) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Symbols& S = Symbols::get();
  const ModalSymbols& M = ModalSymbols::get();
  const ex x = S("x");
  for (const char* name : {"hodges_dowell", "linear"}) {
    const Derivation d = derive(load_named(name));
    const ModalModel m = one_mode_per_field(d);
    EXPECT_GT(m.integrals.size(), 20u);
    Conditions c;
    const rotor::gen::SchemeEquations* eq = rotor::gen::find_scheme(name);
    ASSERT_NE(eq, nullptr);
    const rotor::PowerBasis basis(1, 1, 1, 0.0);
    const rotor::Assembler as(*eq, basis, 0.0, [&](double xx, double psi, rotor::gen::StationArgs& a) { c.fill(xx, psi, a); },
                              24);
    GiNaC::exmap spatial = c.sections();
    spatial[M.V0] = x * x, spatial[M.V1] = 2 * x, spatial[M.V2] = 2;
    spatial[M.W0] = x * x, spatial[M.W1] = 2 * x, spatial[M.W2] = 2;
    spatial[M.P0] = x, spatial[M.P1] = 1;
    std::vector<ex> resolved;
    for (const ex& r : m.residual) resolved.push_back(resolve_integrals(m, r, spatial, 0).subs(c.outer()));
    for (int trial = 0; trial < 2; ++trial) {
      Eigen::VectorXd q(3), qd(3), qdd(3);
      for (int i = 0; i < 3; ++i) q[i] = 0.1 * u(rng), qd[i] = 0.1 * u(rng), qdd[i] = 0.1 * u(rng);
      const Eigen::VectorXd Q = as.residual(c.psi, q, qd, qdd);
      GiNaC::exmap vals;
      for (int i = 0; i < 3; ++i) vals[m.q[i]] = q[i], vals[m.qd[i]] = qd[i], vals[m.qdd[i]] = qdd[i];
      for (int i = 0; i < 3; ++i) {
        const double ref = num(resolved[i].subs(vals));
        EXPECT_NEAR(Q[i], ref, 1e-10 * std::max(1.0, std::abs(ref))) << name << " " << m.equation[i];
      }
    }
  }
}

// The rigid blade's linear hover frequencies: nu_zeta^2 = (3/2) e/(1-e) + K_zeta/I, nu_beta^2 = 1 +
// (3/2) e/(1-e) + K_beta/I with I = (1-e)^3/3 (uniform mass, cases.md §4), read off the closed form.
TEST(modal, rigid_blade_frequencies_are_the_hinge_offset_formulas) {
  const Derivation d = derive(load_named("hodges_dowell"));
  const ModalModel r = rigid_blade(d);
  const Symbols& S = Symbols::get();
  const ModalSymbols& M = ModalSymbols::get();
  GiNaC::exmap zero;
  for (const char* n : {"theta", "theta_t", "theta_tt", "precone", "lock", "e_g", "k_m1", "k_m2", "e_A", "k_A", "x_A"})
    zero[S(n)] = 0;
  zero[S("m")] = 1;
  for (const auto* y : {&M.zeta_t, &M.beta_t, &M.phi0_t}) zero[*y] = 0;
  const ex e = M.e;
  const ex I = GiNaC::pow(1 - e, 3) / 3;
  // stiffness: coefficient of zeta in Q_zeta, of beta in Q_beta; mass: of the accelerations
  const ex kz = r.residual[0].subs(zero).expand().coeff(M.zeta, 1).subs(GiNaC::lst{M.beta == 0, M.phi0 == 0});
  const ex mz = r.residual[0].subs(zero).expand().coeff(M.zeta_tt, 1);
  const ex kb = r.residual[1].subs(zero).expand().coeff(M.beta, 1).subs(GiNaC::lst{M.zeta == 0, M.phi0 == 0});
  const ex mb = r.residual[1].subs(zero).expand().coeff(M.beta_tt, 1);
  EXPECT_TRUE((mz - I).expand().is_zero()) << mz;
  EXPECT_TRUE((mb - I).expand().is_zero()) << mb;
  EXPECT_TRUE(((kz / mz) - (GiNaC::numeric(3, 2) * e / (1 - e) + M.K_zeta / I)).normal().is_zero()) << kz;
  EXPECT_TRUE(((kb / mb) - (1 + GiNaC::numeric(3, 2) * e / (1 - e) + M.K_beta / I)).normal().is_zero()) << kb;
}
