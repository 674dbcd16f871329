// Floquet analysis (rotor/analysis/floquet.hpp, docs/forward_flight.md §4): the rigid centrally hinged flapping blade in
// forward flight against an independent Boost.Odeint integration of reference/cases.md §5 (and with the
// reversed-flow region at mu >= 1, issue #11 item 1), Liouville's formula, and a constant-coefficient system
// against its matrix eigenvalues.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "rotor/blade/blade.hpp"
#include "rotor/analysis/floquet.hpp"
#include "rotor/analysis/forward.hpp"
#include "rotor/model/model.hpp"

namespace {

using rotor::BladeSystem;
constexpr double kTwoPi = 2 * std::numbers::pi;

// Rigid flap-only blade, hinge at the centre, no drag, chord -> 0 (the closed form has no chord terms).
std::string rigid_flap_yaml(double gamma, double nu, double mu) {
  return "rotor: {blades: 3, lock_number: " + std::to_string(gamma) +
         ", solidity: 0.1, lift_slope: 6.283185307179586, profile_drag: 0.0, precone: 0.0}\n"
         "blade: {structure: rigid, hinge_offset: 0.0, flap_frequency: " +
         std::to_string(nu) +
         ", torsion: rigid, chord: 1.0e-9, twist: 0.0, modes: {flap: 1, lag: 0}}\n"
         "flight: {collective: 0.0, advance_ratio: " +
         std::to_string(mu) + ", shaft_angle: 0.0}\n";
}

// The monodromy of beta'' + (g/8)(1 + 4/3 mu sin psi) beta' + [nu^2 + (g/8)(4/3 mu cos psi + mu^2 sin 2psi)] beta = 0
// by Dormand-Prince 5(4) at tolerance 1e-13: an independent code path.
Eigen::Matrix2d reference_monodromy(double g, double nu, double mu) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<double, 2>;
  auto rhs = [&](const State& y, State& dy, double psi) {
    const double c = g / 8 * (1 + 4.0 / 3 * mu * std::sin(psi));
    const double k = nu * nu + g / 8 * (4.0 / 3 * mu * std::cos(psi) + mu * mu * std::sin(2 * psi));
    dy[0] = y[1];
    dy[1] = -c * y[1] - k * y[0];
  };
  Eigen::Matrix2d Phi;
  for (int j = 0; j < 2; ++j) {
    State y{j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0};
    odeint::integrate_adaptive(odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_dopri5<State>()), rhs, y,
                               0.0, kTwoPi, 1e-3);
    Phi(0, j) = y[0];
    Phi(1, j) = y[1];
  }
  return Phi;
}

rotor::PeriodicCoefficients blade_coefficients(const BladeSystem& blade) {
  return [&blade](double psi, Eigen::MatrixXd& M, Eigen::MatrixXd& C, Eigen::MatrixXd& K) {
    const Eigen::VectorXd z = Eigen::VectorXd::Zero(blade.size());
    const rotor::Tangents t = blade.tangents(rotor::initial_operating_point(blade.model()), psi, z, z, z);
    M = t.mass, C = t.damping, K = t.stiffness;
  };
}

struct Case {
  double gamma, nu, mu;
};

TEST(floquet, rigid_flap_matches_independent_integration) {
  bool saw_real = false;
  for (const Case& c : {Case{6, 1.0, 0.3}, Case{8, 1.1, 0.5}, Case{12, 1.0, 0.8}, Case{12, 1.0, 1.5},
                        Case{12, 1.0, 2.0}, Case{3, 1.0, 1.0}}) {
    SCOPED_TRACE("gamma " + std::to_string(c.gamma) + " nu " + std::to_string(c.nu) + " mu " + std::to_string(c.mu));
    const BladeSystem blade(rotor::parse_model(rigid_flap_yaml(c.gamma, c.nu, c.mu), "flap.yaml"));
    ASSERT_EQ(blade.size(), 1);
    rotor::FloquetOptions opt;
    opt.steps = 512;
    const rotor::FloquetResult r = rotor::floquet(blade_coefficients(blade), rotor::layout_of(blade), opt);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LT(r.refinement_change, 1e-7);
    // Multipliers: the monodromy of the generated system is that of beta = q (M = I_beta = 1/3 scales out).
    const Eigen::Matrix2d ref = reference_monodromy(c.gamma, c.nu, c.mu);
    const Eigen::Vector2cd lr = Eigen::EigenSolver<Eigen::Matrix2d>(ref).eigenvalues();
    ASSERT_EQ(r.exponents.size(), 2u);
    double sum = 0;
    for (const auto& s : r.exponents) {
      const std::complex<double> lam = std::exp(kTwoPi * s);
      const double d = std::min(std::abs(lam - lr[0]), std::abs(lam - lr[1]));
      EXPECT_LT(d / (kTwoPi * std::abs(lam)), 1e-6) << "exponent " << s;
      sum += s.real();
    }
    // Exponents (real parts, and the frequency modulo 1) of the reference
    for (int i = 0; i < 2; ++i) {
      const std::complex<double> sr = std::log(lr[i]) / kTwoPi;
      double best = HUGE_VAL;
      for (const auto& s : r.exponents) {
        const double dim = std::remainder(s.imag() - sr.imag(), 1.0);
        const double dim2 = std::remainder(s.imag() + sr.imag(), 1.0);
        best = std::min(best, std::abs(s.real() - sr.real()) + std::min(std::abs(dim), std::abs(dim2)));
      }
      EXPECT_LT(best, 1e-6) << "reference exponent " << sr;
    }
    // Liouville: s1 + s2 = (1/2 pi) int tr A = -gamma/8.
    EXPECT_NEAR(sum, -c.gamma / 8, 1e-10);
    if (lr[0].imag() == 0.0) saw_real = true;
    for (const auto& m : r.modes) EXPECT_EQ(m.label.substr(0, 4), "flap");
  }
  EXPECT_TRUE(saw_real) << "no case with split real roots";
}

// At moderate mu the flap mode's frequency is near the hover value sqrt(nu^2 - (gamma/16)^2), about 1 per rev:
// the principal logarithm gives about 0, the eigenvector's harmonics put it back.
TEST(floquet, frequency_ambiguity_resolved_for_flap) {
  const double gamma = 6, nu = 1.1;
  const BladeSystem blade(rotor::parse_model(rigid_flap_yaml(gamma, nu, 0.1), "flap.yaml"));
  const rotor::FloquetResult r = rotor::floquet(blade_coefficients(blade), rotor::layout_of(blade));
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.modes.size(), 1u);
  const double hover = std::sqrt(nu * nu - std::pow(gamma / 16, 2));
  EXPECT_NEAR(r.modes[0].exponent.imag(), hover, 0.02);
  EXPECT_EQ(r.modes[0].harmonic_shift, 1);
  EXPECT_EQ(r.modes[0].label, "flap 1");
}

// int_0^1 |x + a| x^n dx in closed form: the integrand changes sign at x_b = -a.
double abs_moment(double a, int n) {
  const double plain = 1.0 / (n + 2) + a / (n + 1);
  const double b = -a;
  if (b <= 0) return plain;
  if (b >= 1) return -plain;
  return plain + 2 * std::pow(b, n + 2) / ((n + 1.0) * (n + 2.0));
}

// The monodromy of beta'' + C(psi) beta' + K(psi) beta = 0 with the reversed-flow region (issue #11 item 1):
// C = (g/2) int_0^1 |x + mu sin psi| x^2 dx, K = nu^2 + (g/2) mu cos psi int_0^1 |x + mu sin psi| x dx, the span
// integrals in closed form, Dormand-Prince 5(4) at 1e-13 between the azimuths where the boundary -mu sin psi
// crosses the root (psi = pi) or the tip (sin psi = -1/mu), where C and K are only once differentiable.
Eigen::Matrix2d reversed_flow_monodromy(double g, double nu, double mu) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<double, 2>;
  auto rhs = [&](const State& y, State& dy, double psi) {
    const double a = mu * std::sin(psi);
    const double c = g / 2 * abs_moment(a, 2);
    const double k = nu * nu + g / 2 * mu * std::cos(psi) * abs_moment(a, 1);
    dy[0] = y[1];
    dy[1] = -c * y[1] - k * y[0];
  };
  std::vector<double> breaks{0.0, std::numbers::pi};
  if (mu > 1) {
    const double t = std::asin(1.0 / mu);
    breaks.push_back(std::numbers::pi + t);
    breaks.push_back(kTwoPi - t);
  }
  breaks.push_back(kTwoPi);
  Eigen::Matrix2d Phi;
  for (int j = 0; j < 2; ++j) {
    State y{j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0};
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i)
      odeint::integrate_adaptive(odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_dopri5<State>()), rhs, y,
                                 breaks[i], breaks[i + 1], 1e-3);
    Phi(0, j) = y[0];
    Phi(1, j) = y[1];
  }
  return Phi;
}

// Largest distance of the runtime's multipliers exp(2 pi s) from the reference monodromy's eigenvalues, as an
// exponent error |d Lambda| / (2 pi |Lambda|).
double multiplier_error(const std::vector<std::complex<double>>& exponents, const Eigen::Matrix2d& reference) {
  const Eigen::Vector2cd lr = Eigen::EigenSolver<Eigen::Matrix2d>(reference).eigenvalues();
  double worst = 0;
  for (const auto& s : exponents) {
    const std::complex<double> lam = std::exp(kTwoPi * s);
    worst = std::max(worst, std::min(std::abs(lam - lr[0]), std::abs(lam - lr[1])) / (kTwoPi * std::abs(lam)));
  }
  // and each reference multiplier is matched (a conjugate pair is reported once)
  for (int i = 0; i < 2; ++i) {
    double best = HUGE_VAL;
    for (const auto& s : exponents)
      for (const std::complex<double> lam : {std::exp(kTwoPi * s), std::conj(std::exp(kTwoPi * s))})
        best = std::min(best, std::abs(lam - lr[i]) / (kTwoPi * std::abs(lr[i])));
    worst = std::max(worst, best);
  }
  return worst;
}

// Issue #11 item 1: with aero.reversed_flow the lift is |U_T| U_T theta - |U_T| U_P; for the rigid centrally
// hinged blade at zero pitch and inflow the exponents are those of the closed-form reference above, both with
// the tangents evaluated at the integrator's azimuths (the span split at the boundary) and on the command's path
// (harmonic balance about the orbit, then forward_floquet). Without the key the blade neglects the region and
// misses the reference by far more.
// 8 Gauss points: the span integrands are cubics on each side of the boundary, so the split rule (6 points or
// more per side) integrates C and K exactly (1e-12; K to 1e-8, which holds the O(chord) = 1e-9 terms of the
// generated blade that the reference lacks); one 8-point rule across the jump misses them by up to 8e-3 (and
// the exponents by 8e-6).
TEST(floquet, reversed_flow_rigid_flap_matches_independent_integration) {
  for (const Case& c : {Case{8, 1.0, 1.0}, Case{8, 1.15, 1.5}}) {
    SCOPED_TRACE("gamma " + std::to_string(c.gamma) + " nu " + std::to_string(c.nu) + " mu " + std::to_string(c.mu));
    const Eigen::Matrix2d ref = reversed_flow_monodromy(c.gamma, c.nu, c.mu);
    const std::string yaml = rigid_flap_yaml(c.gamma, c.nu, c.mu) + "analysis: {scheme: linear}\n";
    const BladeSystem blade(rotor::parse_model(yaml + "aero: {reversed_flow: true}\n", "flap.yaml"), {.nodes = 8});
    ASSERT_EQ(blade.size(), 1);
    // The coefficients themselves, by M = I_beta = 1/3, at azimuths with the boundary inside the span, at the
    // root and beyond the tip.
    for (double psi : {0.5, 3.3, 4.0, 4.7, 5.5}) {
      const Eigen::VectorXd z = Eigen::VectorXd::Zero(1);
      const rotor::Tangents t = blade.tangents(rotor::initial_operating_point(blade.model()), psi, z, z, z);
      const double a = c.mu * std::sin(psi);
      EXPECT_NEAR(t.mass(0, 0), 1.0 / 3, 1e-14);
      EXPECT_NEAR(t.damping(0, 0) / t.mass(0, 0), c.gamma / 2 * abs_moment(a, 2), 1e-12) << "psi " << psi;
      EXPECT_NEAR(t.stiffness(0, 0) / t.mass(0, 0),
                  c.nu * c.nu + c.gamma / 2 * c.mu * std::cos(psi) * abs_moment(a, 1), 1e-8)
          << "psi " << psi;
    }
    const rotor::FloquetResult r = rotor::floquet(blade_coefficients(blade), rotor::layout_of(blade));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LT(r.refinement_change, 1e-6);
    const double direct = multiplier_error(r.exponents, ref);
    EXPECT_LT(direct, 1e-5);

    const rotor::ForwardSolution sol = rotor::solve_forward(blade);
    ASSERT_TRUE(sol.ok()) << sol.message;
    EXPECT_LT(sol.coefficients.cwiseAbs().maxCoeff(), 1e-12);  // zero pitch and inflow: the orbit is beta = 0
    const rotor::FloquetResult f = rotor::forward_floquet(blade, sol);
    ASSERT_TRUE(f.ok()) << f.message;
    const double command = multiplier_error(f.exponents, ref);
    EXPECT_LT(command, 1e-5);

    const BladeSystem neglected(rotor::parse_model(yaml + "aero: {reversed_flow: false}\n", "flap.yaml"),
                                {.nodes = 8});
    const double without =
        multiplier_error(rotor::floquet(blade_coefficients(neglected), rotor::layout_of(neglected)).exponents, ref);
    EXPECT_GT(without, 1e-3);
    std::printf("reversed flow, gamma %.0f nu %.2f mu %.1f: exponent error %.2e (tangents), %.2e (forward_floquet), "
                "%.2e with the region neglected\n",
                c.gamma, c.nu, c.mu, direct, command, without);
  }
}

TEST(floquet, constant_coefficients_equal_matrix_eigenvalues) {
  const int n = 3;
  Eigen::MatrixXd M(n, n), C(n, n), K(n, n);
  M << 2.0, 0.1, 0.0, 0.1, 1.0, 0.05, 0.0, 0.05, 0.5;
  C << 0.05, 0.02, 0.0, -0.02, 0.2, 0.01, 0.0, 0.03, 0.1;
  K << 0.4, 0.05, 0.0, 0.05, 3.0, 0.2, 0.0, 0.2, 3.6;  // frequencies about 0.45, 1.7, 2.7 per rev
  const rotor::PeriodicCoefficients sys = [&](double, Eigen::MatrixXd& m, Eigen::MatrixXd& c, Eigen::MatrixXd& k) {
    m = M, c = C, k = K;
  };
  rotor::CoordinateLayout layout;
  layout.offset = {0, 1, 2};
  layout.count = {1, 1, 1};
  const rotor::FloquetResult r = rotor::floquet(sys, layout);
  ASSERT_TRUE(r.ok()) << r.message;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -M.inverse() * K;
  A.bottomRightCorner(n, n) = -M.inverse() * C;
  const Eigen::VectorXcd s = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
  ASSERT_EQ(r.exponents.size(), 6u);
  for (const auto& e : r.exponents) {
    double best = HUGE_VAL;
    for (int i = 0; i < 2 * n; ++i) best = std::min(best, std::abs(e - s[i]));
    EXPECT_LT(best, 1e-9) << "exponent " << e;  // equal, frequency included (not only modulo 1)
  }
  ASSERT_EQ(r.modes.size(), 3u);
  EXPECT_EQ(r.modes[0].label, "lag 1");
  EXPECT_EQ(r.modes[1].label, "flap 1");
  EXPECT_EQ(r.modes[2].label, "torsion 1");
}

TEST(floquet, periodic_matrix_interpolates_band_limited_functions) {
  std::vector<Eigen::MatrixXd> samples;
  auto f = [](double p) {
    Eigen::MatrixXd m(1, 2);
    m << 1 + std::cos(p) - 0.5 * std::sin(3 * p), std::sin(7 * p) + 0.25 * std::cos(8 * p);
    return m;
  };
  for (int j = 0; j < 18; ++j) samples.push_back(f(kTwoPi * j / 18));
  const rotor::PeriodicMatrix P(samples);
  for (double p : {0.1, 1.3, 2.9, 5.5}) EXPECT_LT((P(p) - f(p)).norm(), 1e-13);
}

}  // namespace
