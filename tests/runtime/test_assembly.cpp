// assembly.*: Galerkin assembly of the generated densities (rotor/blade/assembly.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "rotor/blade/assembly.hpp"
#include "rotor/scheme_registry.hpp"

using namespace rotor;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// Hover with airloads, pitch, twist, precone, offsets, tension-axis terms: every density block is exercised.
void full_blade(double x, double psi, gen::StationArgs& a) {
  a.x = x;
  a.theta = 0.2 - 0.08 * x + 0.03 * std::cos(psi) - 0.02 * std::sin(psi);
  a.theta_x = -0.08;
  a.theta_t = -0.03 * std::sin(psi) - 0.02 * std::cos(psi);
  a.theta_tt = -0.03 * std::cos(psi) + 0.02 * std::sin(psi);
  a.lambda = 0.05 + 0.01 * x * std::cos(psi);
  a.cos_psi = std::cos(psi);
  a.sin_psi = std::sin(psi);
  a.rev = 1;
  a.m = 1.0 - 0.2 * x;
  a.e_g = 0.01;
  a.k_m1 = 0.006;
  a.k_m2 = 0.024;
  a.EI_y = 0.01;
  a.EI_z = 0.04;
  a.EI_yz = 0.002;
  a.GJ = 0.005;
  a.e_A = 0.005;
  a.k_A = 0.02;
  a.precone = 0.04;
  a.lock = 5;
  a.lift_slope = 5.7;
  a.cd0 = 0.01;
  a.chord = 0.08;
  a.x_A = 0.003;
  a.mu = 0.25;
}

void uniform_beam(double x, double psi, gen::StationArgs& a) {
  a = gen::StationArgs{};
  a.x = x;
  a.cos_psi = std::cos(psi);
  a.sin_psi = std::sin(psi);
  a.m = 1;
  a.EI_y = a.EI_z = 0.01;
  a.GJ = 0.01;
  a.k_m2 = 0.02;
}

}  // namespace

TEST(assembly, gauss_legendre_is_exact_to_degree_2n_minus_1) {
  const QuadratureRule r = gauss_legendre(7, 0.2, 1.0);
  for (int p = 0; p <= 13; ++p) {
    double s = 0;
    for (std::size_t i = 0; i < r.x.size(); ++i) s += r.w[i] * std::pow(r.x[i], p);
    const double exact = (1 - std::pow(0.2, p + 1)) / (p + 1);
    EXPECT_NEAR(s, exact, 1e-15) << "degree " << p;
  }
}

// u_F and N against closed forms: v = a x^2, w = b x^2 gives u_F = (2/3)(a^2 + b^2) x^3; on the undeformed
// uniform blade without precone the centrifugal tension is N = (1 - x^2)/2.
TEST(assembly, nonlocal_quantities_match_closed_forms) {
  const gen::SchemeEquations* eq = gen::find_scheme("hodges_dowell");
  ASSERT_NE(eq, nullptr);
  const PowerBasis basis(2, 2, 1);
  const Assembler as(*eq, basis, 0.0, uniform_beam, 12);
  VectorXd q = VectorXd::Zero(as.size());
  const VectorXd z = q;
  SpanState s = as.span_state(0.0, q, z, z);
  for (std::size_t k = 0; k < s.x.size(); ++k) EXPECT_NEAR(s.N[k], 0.5 * (1 - s.x[k] * s.x[k]), 1e-14);
  q[as.offset(Field::lag)] = 0.03;
  q[as.offset(Field::flap)] = 0.05;
  s = as.span_state(0.0, q, z, z);
  for (std::size_t k = 0; k < s.x.size(); ++k)
    EXPECT_NEAR(s.u_F[k], 2.0 / 3.0 * (0.03 * 0.03 + 0.05 * 0.05) * std::pow(s.x[k], 3), 1e-15);
}

// Where the setup's rev changes along the span (the reversed-flow boundary), the rule is split there: Gauss-Legendre
// on each side (6 points each for 8 nodes and two equal sides), found from the setup's -mu sin psi or, when
// that is not where rev changes, by bisection; u_F and N stay exact on the split rule (the closed forms above;
// the pure structure does not see rev).
TEST(assembly, span_is_split_where_rev_changes) {
  const gen::SchemeEquations* eq = gen::find_scheme("hodges_dowell");
  ASSERT_NE(eq, nullptr);
  const PowerBasis basis(2, 2, 1, 0.1);
  const double x_b = 0.55;
  // rev of -mu sin psi (mu = 0.55 at psi = 3 pi / 2), and a setup whose mu says nothing about it
  const StationSetup by_mu = [](double x, double psi, gen::StationArgs& a) {
    uniform_beam(x, psi, a);
    a.mu = 0.55;
    a.rev = x + a.mu * a.sin_psi < 0 ? -1 : 1;
  };
  const StationSetup other = [x_b](double x, double psi, gen::StationArgs& a) {
    uniform_beam(x, psi, a);
    a.rev = x < x_b ? -1 : 1;
  };
  const QuadratureRule in = gauss_legendre(6, 0.1, x_b), out = gauss_legendre(6, x_b, 1.0);
  for (const StationSetup* setup : {&by_mu, &other}) {
    const Assembler as(*eq, basis, 0.1, *setup, 8);
    VectorXd q = VectorXd::Zero(as.size());
    const VectorXd z = q;
    q[as.offset(Field::lag)] = 0.03;
    q[as.offset(Field::flap)] = 0.05;
    const SpanState s = as.span_state(1.5 * std::numbers::pi, q, z, z);
    ASSERT_EQ(s.x.size(), 12u);
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(s.x[k], in.x[k], 1e-14);
      EXPECT_NEAR(s.x[6 + k], out.x[k], 1e-14);
    }
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      EXPECT_NEAR(s.N[k], 0.5 * (1 - s.x[k] * s.x[k]), 1e-14);
      // u_F = int_e^x (0.03^2 + 0.05^2)/2 (2 (t - e))^2 dt for v = 0.03 (x - e)^2, w = 0.05 (x - e)^2
      EXPECT_NEAR(s.u_F[k], 2.0 / 3.0 * (0.03 * 0.03 + 0.05 * 0.05) * std::pow(s.x[k] - 0.1, 3), 1e-15);
    }
    // rev the same along the span: the plain 8-point rule
    EXPECT_EQ(as.span_state(0.5 * std::numbers::pi, q, z, z).x.size(), setup == &by_mu ? 8u : 12u);
  }
}

// The exact tangents equal central finite differences of the assembled residual (every scheme, a deformed
// moving state with airloads; step 1e-6, tolerance 1e-6 relative to the matrix scale).
TEST(assembly, tangents_match_finite_differences) {
  for (const gen::SchemeEquations* eq : gen::all_schemes()) {
    const PowerBasis basis(2, 3, 2, 0.05);
    const Assembler as(*eq, basis, 0.05, full_blade, 14);
    const int n = as.size();
    VectorXd q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) {
      q[i] = 0.02 * std::sin(1.0 + i);
      qd[i] = 0.03 * std::cos(2.0 + i);
      qdd[i] = 0.05 * std::sin(3.0 + 2 * i);
    }
    const double psi = 0.7;
    const Tangents t = as.tangents(psi, q, qd, qdd);
    const double h = 1e-6;
    MatrixXd fm(n, n), fd(n, n), fk(n, n);
    for (int j = 0; j < n; ++j) {
      VectorXd e = VectorXd::Zero(n);
      e[j] = h;
      fk.col(j) = (as.residual(psi, q + e, qd, qdd) - as.residual(psi, q - e, qd, qdd)) / (2 * h);
      fd.col(j) = (as.residual(psi, q, qd + e, qdd) - as.residual(psi, q, qd - e, qdd)) / (2 * h);
      fm.col(j) = (as.residual(psi, q, qd, qdd + e) - as.residual(psi, q, qd, qdd - e)) / (2 * h);
    }
    EXPECT_LT((t.mass - fm).norm(), 1e-6 * t.mass.norm()) << eq->name;
    EXPECT_LT((t.damping - fd).norm(), 1e-6 * t.damping.norm()) << eq->name;
    EXPECT_LT((t.stiffness - fk).norm(), 1e-6 * t.stiffness.norm()) << eq->name;
  }
}

TEST(assembly, rejects_bad_arguments) {
  const gen::SchemeEquations* eq = gen::find_scheme("linear");
  ASSERT_NE(eq, nullptr);
  EXPECT_THROW(Assembler(*eq, PowerBasis(0, 0, 0), 0.0, uniform_beam), std::invalid_argument);
  EXPECT_THROW(Assembler(*eq, PowerBasis(1, 1, 1), 1.0, uniform_beam), std::invalid_argument);
  EXPECT_THROW(Assembler(*eq, PowerBasis(1, 1, 1), 0.0, uniform_beam, 1), std::invalid_argument);
  const PowerBasis basis(1, 1, 1);  // outlives the assembler
  const Assembler as(*eq, basis, 0.0, uniform_beam);
  EXPECT_THROW(as.residual(0, VectorXd::Zero(2), VectorXd::Zero(3), VectorXd::Zero(3)), std::invalid_argument);
}
