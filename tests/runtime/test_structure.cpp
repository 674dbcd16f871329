// Tests of rotor::rotating_modes and the stiffness calibration (runtime/src/blade/structure.cpp).
// References: /work/shared/reference/cases.md section 3 (uniform rotating cantilever, torsion) and section 4
// (rigid blade with hinge offset), plus exact solutions derived in the comments below.
#include "rotor/blade/structure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using rotor::BeamProperties;
using rotor::BendingRoot;
using rotor::Field;
using rotor::ModeShape;
using rotor::RootConditions;
using rotor::SpanFunction;

constexpr double kPi = std::numbers::pi;

// cases.md section 3: omega*sqrt(m R^4 / EI) of the uniform rotating cantilever, lambda = Omega sqrt(m R^4/EI).
struct TableRow {
  double lambda;
  std::array<double, 3> value;
};
constexpr std::array<TableRow, 7> kCantileverTable{{
    {0.0, {3.5160, 22.0345, 61.6972}},
    {2.0, {4.1373, 22.6149, 62.2732}},
    {4.0, {5.5850, 24.2733, 63.9668}},
    {6.0, {7.3604, 26.8091, 66.6839}},
    {8.0, {9.2568, 29.9954, 70.2930}},
    {10.0, {11.2023, 33.6404, 74.6493}},
    {12.0, {13.1702, 37.6031, 79.6145}},
}};

// Uniform blade, m = 1, e = 0, bending stiffness 1/lambda^2 (lambda = 0: EI = 1 and no rotation).
BeamProperties uniform_cantilever(double lambda) {
  BeamProperties b;
  const double ei = lambda > 0.0 ? 1.0 / (lambda * lambda) : 1.0;
  b.flap_stiffness = ei;
  b.lag_stiffness = ei;
  b.cos_precone_sq = lambda > 0.0 ? 1.0 : 0.0;
  return b;
}

double relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

// The measured number behind an assertion, for docs/structure.md (visible with ctest -V).
void report(const char* what, double value) { std::printf("[ measured ] %s = %.5g\n", what, value); }

// The root of f near `guess`: widen a bracket around it until f changes sign, then bisect in long double.
// The guess (an FE eigenvalue) only selects which root; the root itself is f's.
template <class F>
double root_near(F f, double guess) {
  long double lo = guess * (1.0 - 1e-4), hi = guess * (1.0 + 1e-4);
  while (std::signbit(f(lo)) == std::signbit(f(hi))) {
    lo -= 0.01L * guess;
    hi += 0.01L * guess;
  }
  const bool lo_negative = std::signbit(f(lo));
  for (int i = 0; i < 200 && hi - lo > 1e-17L * std::abs(hi); ++i) {
    const long double mid = 0.5L * (lo + hi);
    (std::signbit(f(mid)) == lo_negative ? lo : hi) = mid;
  }
  return static_cast<double>(0.5L * (lo + hi));
}

// Power series of the uniform rotating cantilever (exact up to rounding), per rev, m = 1, e = 0:
//   a w'''' - ((1 - x^2)/2 w')' - s w = 0,  s = omega^2 (flap; lag: s = omega^2 + 1),
// i.e. a w'''' - (1 - x^2)/2 w'' + x w' - s w = 0. With w = sum c_k x^k:
//   c_{k+4} = [(k+1)(k+2)/2 c_{k+2} - (k(k-1)/2 + k - s) c_k] / (a (k+1)(k+2)(k+3)(k+4)).
// Clamped root: c_0 = c_1 = 0, c_2 and c_3 free; the free tip w''(1) = w'''(1) = 0 (T(1) = 0) gives a 2x2
// determinant. The series is entire; long double keeps the cancellation harmless for lambda <= 12.
long double cantilever_determinant(long double a, long double s) {
  constexpr int kTerms = 480;
  std::array<std::array<long double, 2>, 2> tip{};
  for (int start = 2; start <= 3; ++start) {
    std::vector<long double> c(kTerms + 4, 0.0L);
    c[static_cast<std::size_t>(start)] = 1.0L;
    for (int k = 0; k < kTerms; ++k) {
      const long double kk = k;
      c[static_cast<std::size_t>(k + 4)] =
          ((kk + 1) * (kk + 2) / 2 * c[static_cast<std::size_t>(k + 2)] -
           (kk * (kk - 1) / 2 + kk - s) * c[static_cast<std::size_t>(k)]) /
          (a * (kk + 1) * (kk + 2) * (kk + 3) * (kk + 4));
    }
    long double d2 = 0.0L, d3 = 0.0L;
    for (int k = 2; k < kTerms + 4; ++k) {
      const long double kk = k;
      d2 += kk * (kk - 1) * c[static_cast<std::size_t>(k)];
      d3 += kk * (kk - 1) * (kk - 2) * c[static_cast<std::size_t>(k)];
    }
    tip[static_cast<std::size_t>(start - 2)] = {d2, d3};
  }
  return tip[0][0] * tip[1][1] - tip[0][1] * tip[1][0];
}

// The root s of the series determinant near `guess`.
double series_eigenvalue(double a, double guess) {
  return root_near([a](long double s) { return cantilever_determinant(a, s); }, guess);
}

// Uniform rotating torsion (m = 1, e = 0, Omega = 1), exact by power series:
//   -((GJ + T k_A^2) phi')' + (k2^2 - k1^2) phi = omega^2 k_m^2 phi,  T = (1 - x^2)/2,  k_m^2 = k1^2 + k2^2.
// Divided by k_m^2: ((alpha - beta x^2) phi')' + mu phi = 0 with alpha = (GJ + k_A^2/2)/k_m^2,
// beta = k_A^2/(2 k_m^2), mu = omega^2 - (k2^2 - k1^2)/k_m^2. With phi = sum c_k x^k:
//   c_{k+2} = (beta k (k+1) - mu) c_k / (alpha (k+1)(k+2)),
// convergent for |x| < sqrt(alpha/beta) > 1. Root: clamped c0 = 0, c1 = 1; spring
// (GJ + T(0) k_A^2) phi'(0) = K phi(0): c0 = 1, c1 = K/(alpha k_m^2). Free tip: phi'(1) = 0 (GJ > 0).
struct UniformTorsion {
  double gj, k1, k2, k_a;
  std::optional<double> spring;  // K_phi; absent: clamped
  double km2() const { return k1 * k1 + k2 * k2; }
  long double tip_slope(long double omega_squared) const {
    const long double alpha = (gj + 0.5L * k_a * k_a) / km2();
    const long double beta = 0.5L * k_a * k_a / km2();
    const long double mu = omega_squared - (k2 * k2 - k1 * k1) / km2();
    std::array<long double, 2> c{spring ? 1.0L : 0.0L, spring ? *spring / (alpha * km2()) : 1.0L};
    long double slope = c[1];
    for (int k = 0; k < 2000; ++k) {
      long double& ck = c[static_cast<std::size_t>(k % 2)];
      const long double next = (beta * k * (k + 1) - mu) * ck / (alpha * (k + 1) * (k + 2));
      ck = next;
      slope += (k + 2) * next;
    }
    return slope;
  }
  double eigenvalue_near(double guess) const {
    return root_near([this](long double s) { return tip_slope(s); }, guess);
  }
};

// beta_n of the nonrotating uniform cantilever, cos(b) cosh(b) = -1; omega_n = beta_n^2 sqrt(EI/m).
double cantilever_beta(int n);

// Bisection for a sign change of f on [a, b].
template <class F>
double bisect(F f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (a + b);
    const double fm = f(mid);
    if ((fm < 0.0) == (fa < 0.0)) {
      a = mid;
      fa = fm;
    } else {
      b = mid;
    }
  }
  return 0.5 * (a + b);
}

double cantilever_beta(int n) {
  const double guess = (n - 0.5) * kPi;  // asymptotically exact; the root lies within 0.31 of it
  return bisect([](double x) { return std::cos(x) * std::cosh(x) + 1.0; }, guess - 0.4, guess + 0.4);
}

// Torsion data shared by the torsion tests: k_m1/k_m2 nonzero so the propeller term is exercised.
BeamProperties torsion_blade(double gj) {
  BeamProperties b;
  b.flap_stiffness = 0.01;
  b.lag_stiffness = 0.1;
  b.torsion_stiffness = gj;
  b.k_m1 = 0.01;
  b.k_m2 = 0.024;
  return b;
}

}  // namespace

// ----------------------------------------------------------------------------------------------------------
// Uniform rotating cantilever, cases.md section 3

TEST(structure, uniform_flap_matches_published_table) {
  double worst = 0.0;
  for (const auto& row : kCantileverTable) {
    const auto modes = rotor::field_modes(uniform_cantilever(row.lambda), {}, Field::flap, 3);
    for (int n = 0; n < 3; ++n) {
      const double scale = row.lambda > 0.0 ? row.lambda : 1.0;  // per rev * lambda = omega sqrt(mR^4/EI)
      const double value = modes[static_cast<std::size_t>(n)].frequency * scale;
      worst = std::max(worst, relative(value, row.value[static_cast<std::size_t>(n)]));
      EXPECT_LT(relative(value, row.value[static_cast<std::size_t>(n)]), 1e-4)
          << "lambda " << row.lambda << " mode " << n + 1 << ": " << value;
      EXPECT_EQ(modes[static_cast<std::size_t>(n)].index, n + 1);
      EXPECT_EQ(modes[static_cast<std::size_t>(n)].field, Field::flap);
    }
  }
  report("uniform cantilever flap vs published table (4-5 digits): max rel. error", worst);
}

TEST(structure, uniform_lag_is_flap_minus_one_per_rev_squared) {
  double worst = 0.0;
  for (const auto& row : kCantileverTable) {
    const auto set = rotor::rotating_modes(uniform_cantilever(row.lambda), {}, 3);
    ASSERT_EQ(set.lag.size(), 3u);
    ASSERT_TRUE(set.torsion.empty());  // no radii of gyration given
    for (std::size_t n = 0; n < 3; ++n) {
      const double centrifugal = row.lambda > 0.0 ? 1.0 : 0.0;
      const double scale = row.lambda > 0.0 ? row.lambda : 1.0;
      const double flap_per_rev = row.value[n] / scale;
      const double expected = std::sqrt(flap_per_rev * flap_per_rev - centrifugal);
      worst = std::max(worst, relative(set.lag[n].frequency, expected));
      EXPECT_LT(relative(set.lag[n].frequency, expected), 1e-4) << "lambda " << row.lambda << " mode " << n + 1;
      // Same discretisation, so the relation holds to rounding.
      EXPECT_NEAR(set.lag[n].omega_squared, set.flap[n].omega_squared - centrifugal,
                  1e-10 * set.flap[n].omega_squared);
    }
  }
  report("uniform cantilever lag vs sqrt(table^2 - 1): max rel. error", worst);
}

TEST(structure, uniform_flap_and_lag_match_power_series_tightly) {
  // Flap: s = omega^2; lag: the -m v term shifts it, s = omega^2 + 1 (same EI, m = 1).
  double worst = 0.0;
  for (const auto& row : kCantileverTable) {
    if (row.lambda == 0.0) continue;
    const double a = 1.0 / (row.lambda * row.lambda);
    const auto set = rotor::rotating_modes(uniform_cantilever(row.lambda), {}, 3);
    for (std::size_t n = 0; n < 3; ++n) {
      const double flap = series_eigenvalue(a, set.flap[n].omega_squared);
      const double lag = series_eigenvalue(a, set.lag[n].omega_squared + 1.0) - 1.0;
      EXPECT_LT(relative(set.flap[n].omega_squared, flap), 1e-6) << "lambda " << row.lambda << " mode " << n + 1;
      EXPECT_LT(relative(set.lag[n].omega_squared, lag), 1e-6) << "lambda " << row.lambda << " mode " << n + 1;
      worst = std::max({worst, relative(set.flap[n].omega_squared, flap), relative(set.lag[n].omega_squared, lag)});
    }
  }
  report("uniform cantilever flap+lag, 60 elements: max rel. error of omega^2 vs power series", worst);
}

TEST(structure, nonrotating_cantilever_matches_exact_beta) {
  // omega_n = beta_n^2 with cos(beta) cosh(beta) = -1 (EI = m = 1); beta_1..3 = 1.87510407, 4.69409113, 7.85475744.
  EXPECT_NEAR(cantilever_beta(1), 1.87510407, 1e-8);
  EXPECT_NEAR(cantilever_beta(2), 4.69409113, 1e-8);
  EXPECT_NEAR(cantilever_beta(3), 7.85475744, 1e-8);
  const auto set = rotor::rotating_modes(uniform_cantilever(0.0), {}, 3);
  double worst = 0.0;
  for (int n = 1; n <= 3; ++n) {
    const double exact = std::pow(cantilever_beta(n), 2);
    for (const auto* modes : {&set.flap, &set.lag}) {
      const double error = relative((*modes)[static_cast<std::size_t>(n - 1)].frequency, exact);
      EXPECT_LT(error, 1e-6) << "mode " << n;
      worst = std::max(worst, error);
    }
  }
  report("nonrotating cantilever, 60 elements: max rel. error of omega", worst);
}

TEST(structure, flap_error_converges_at_fourth_order) {
  const double lambda = 8.0;
  const double a = 1.0 / (lambda * lambda);
  auto third_mode = [&](int elements) {
    return rotor::field_modes(uniform_cantilever(lambda), {}, Field::flap, 3, elements)[2].omega_squared;
  };
  const double exact = series_eigenvalue(a, third_mode(200));
  double previous = 0.0;
  for (int elements : {5, 10, 20, 40}) {
    const double error = relative(third_mode(elements), exact);
    if (previous > 0.0) {
      const double rate = std::log2(previous / error);
      std::printf("[ measured ] flap mode 3, lambda 8: convergence rate %d -> %d elements = %.3f\n", elements / 2,
                  elements, rate);
      EXPECT_GT(rate, 3.7) << elements << " elements";  // Hermite cubic: omega^2 error O(h^4)
      EXPECT_LT(rate, 4.3) << elements << " elements";
    }
    previous = error;
  }
}

TEST(structure, nonrotating_flap_shape_matches_exact_cantilever_shape) {
  // w = cosh(bx) - cos(bx) - s (sinh(bx) - sin(bx)), s = (cosh b + cos b)/(sinh b + sin b), b = 1.8751...
  const double b = bisect([](double x) { return std::cos(x) * std::cosh(x) + 1.0; }, 1.5, 2.5);
  const double s = (std::cosh(b) + std::cos(b)) / (std::sinh(b) + std::sin(b));
  auto w = [&](double x) { return std::cosh(b * x) - std::cos(b * x) - s * (std::sinh(b * x) - std::sin(b * x)); };
  auto dw = [&](double x) {
    return b * (std::sinh(b * x) + std::sin(b * x) - s * (std::cosh(b * x) - std::cos(b * x)));
  };
  auto ddw = [&](double x) {
    return b * b * (std::cosh(b * x) + std::cos(b * x) - s * (std::sinh(b * x) + std::sin(b * x)));
  };
  const ModeShape mode = rotor::field_modes(uniform_cantilever(0.0), {}, Field::flap, 1)[0];
  EXPECT_NEAR(mode.value(1.0), 1.0, 1e-15);
  const double tip = w(1.0);
  std::array<double, 3> worst{};
  for (double x = 0.0; x <= 1.0; x += 0.0731) {
    worst[0] = std::max(worst[0], std::abs(mode.value(x) - w(x) / tip));
    worst[1] = std::max(worst[1], std::abs(mode.slope(x) - dw(x) / tip));
    worst[2] = std::max(worst[2], std::abs(mode.curvature(x) - ddw(x) / tip));
  }
  EXPECT_LT(worst[0], 1e-8);
  EXPECT_LT(worst[1], 1e-6);
  EXPECT_LT(worst[2], 1e-3);  // piecewise linear curvature, O(h^2) at these stations
  report("nonrotating flap mode 1 shape: max abs. error of value (tip = 1)", worst[0]);
  report("nonrotating flap mode 1 shape: max abs. error of slope", worst[1]);
  report("nonrotating flap mode 1 shape: max abs. error of curvature", worst[2]);
  // Generalised mass int m w^2 of the unit-tip shape: 1/4 of the tip value squared for this beam.
  EXPECT_NEAR(mode.generalized_mass, 0.25, 1e-9);
}

TEST(structure, southwell_coefficient_of_first_flap_mode) {
  // d(omega^2)/d(Omega^2) at Omega = 0 = int T w'^2 / int m w^2 with the nonrotating shape: 1.1933 (cases.md).
  const ModeShape mode = rotor::field_modes(uniform_cantilever(0.0), {}, Field::flap, 1)[0];
  const std::array<double, 3> gx{-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const std::array<double, 3> gw{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double numerator = 0.0;
  const auto& mesh = mode.mesh();
  for (std::size_t e = 0; e + 1 < mesh.size(); ++e) {
    const double mid = 0.5 * (mesh[e] + mesh[e + 1]);
    const double half = 0.5 * (mesh[e + 1] - mesh[e]);
    for (std::size_t g = 0; g < 3; ++g) {
      const double x = mid + half * gx[g];
      numerator += half * gw[g] * 0.5 * (1.0 - x * x) * mode.slope(x) * mode.slope(x);
    }
  }
  EXPECT_NEAR(numerator / mode.generalized_mass, 1.1933, 5e-5);
  report("Southwell coefficient of flap mode 1 (published 1.1933)", numerator / mode.generalized_mass);
  // The same number from the eigenvalues: cos_precone_sq scales every centrifugal term like Omega^2.
  BeamProperties slightly = uniform_cantilever(0.0);
  slightly.cos_precone_sq = 1e-6;
  const double derivative =
      (rotor::field_modes(slightly, {}, Field::flap, 1)[0].omega_squared - mode.omega_squared) / 1e-6;
  EXPECT_NEAR(derivative, numerator / mode.generalized_mass, 1e-5);
}

// ----------------------------------------------------------------------------------------------------------
// Torsion

TEST(structure, uniform_torsion_matches_exact_formula) {
  // -GJ phi'' + m (k2^2 - k1^2) phi = omega^2 m k_m^2 phi, phi(0) = 0, phi'(1) = 0 (k_A = 0: no tension term):
  // omega_n^2 = ((2n-1) pi/2)^2 GJ/(m k_m^2) + (k2^2 - k1^2)/k_m^2, shape sin((2n-1) pi x/2).
  double worst_value = 0.0, worst_slope = 0.0, worst_frequency = 0.0;
  for (double gj : {1e-4, 4e-3, 0.05}) {
    const BeamProperties blade = torsion_blade(gj);
    const double k1 = 0.01, k2 = 0.024, km2 = k1 * k1 + k2 * k2;
    const auto modes = rotor::field_modes(blade, {}, Field::torsion, 3);
    for (int n = 1; n <= 3; ++n) {
      const double beta = (2 * n - 1) * kPi / 2;
      const double exact = beta * beta * gj / km2 + (k2 * k2 - k1 * k1) / km2;
      const ModeShape& mode = modes[static_cast<std::size_t>(n - 1)];
      EXPECT_LT(relative(mode.omega_squared, exact), 1e-6) << "GJ " << gj << " mode " << n;
      EXPECT_EQ(mode.field, Field::torsion);
      const double tip = std::sin(beta);
      double value_error = 0.0, slope_error = 0.0;
      for (double x = 0.0; x <= 1.0; x += 0.0917) {
        value_error = std::max(value_error, std::abs(mode.value(x) - std::sin(beta * x) / tip));
        slope_error = std::max(slope_error, std::abs(mode.slope(x) - beta * std::cos(beta * x) / tip));
      }
      // Cubic Lagrange: value error O(h^4 beta^4), slope error O(h^3 beta^4) (beta = 7.85 for mode 3).
      EXPECT_LT(value_error, 2e-10 * std::pow(beta, 4)) << "GJ " << gj << " mode " << n;
      EXPECT_LT(slope_error, 1e-7 * std::pow(beta, 4)) << "GJ " << gj << " mode " << n;
      worst_value = std::max(worst_value, value_error / std::pow(beta, 4));
      worst_slope = std::max(worst_slope, slope_error / std::pow(beta, 4));
      worst_frequency = std::max(worst_frequency, relative(mode.omega_squared, exact));
    }
  }
  report("uniform torsion (no tension), modes 1-3: max rel. error of omega^2", worst_frequency);
  report("uniform torsion: max abs. error of value / beta^4", worst_value);
  report("uniform torsion: max abs. error of slope / beta^4", worst_slope);
}

TEST(structure, torsion_with_root_spring_matches_transcendental_equation) {
  // Root spring K_phi: GJ phi'(0) = K_phi phi(0). With phi = cos(beta (1 - x)) (free tip) the root condition is
  //   beta tan(beta) = f,  f = K_phi / GJ  (lengths by R),
  // one root beta_n in ((n-1) pi, (n-1) pi + pi/2); omega_n^2 = (GJ beta_n^2 + k2^2 - k1^2) / k_m^2 (m = 1).
  const double gj = 4e-3;
  const double k1 = 0.01, k2 = 0.024, km2 = k1 * k1 + k2 * k2;
  double worst = 0.0;
  for (double f : {0.3, 2.0, 15.0}) {
    RootConditions root;
    root.torsion_spring = f * gj;
    const auto modes = rotor::field_modes(torsion_blade(gj), root, Field::torsion, 3);
    for (int n = 1; n <= 3; ++n) {
      const double left = (n - 1) * kPi;
      const double beta = bisect([f](double b) { return b * std::sin(b) - f * std::cos(b); }, left, left + kPi / 2);
      const double exact = (gj * beta * beta + k2 * k2 - k1 * k1) / km2;
      const ModeShape& mode = modes[static_cast<std::size_t>(n - 1)];
      EXPECT_LT(relative(mode.omega_squared, exact), 1e-6) << "f " << f << " mode " << n;
      worst = std::max(worst, relative(mode.omega_squared, exact));
      // The root condition itself, from the interpolated shape.
      EXPECT_NEAR(gj * mode.slope(0.0), root.torsion_spring.value() * mode.value(0.0), 1e-4 * gj * beta);
    }
  }
  report("torsion with root spring (no tension), modes 1-3: max rel. error of omega^2", worst);
}

TEST(structure, torsion_with_stiffness_jump_matches_two_segment_solution) {
  // GJ = g1 on [0, c), g2 on (c, 1]: phi = sin(b1 x) inboard, B cos(b2 (1 - x)) outboard, b_i^2 = q / g_i,
  // q = omega^2 k_m^2 - (k2^2 - k1^2). Continuity of phi and GJ phi' at c:
  //   g1 b1 cos(b1 c) cos(b2 (1-c)) - g2 b2 sin(b1 c) sin(b2 (1-c)) = 0.
  const double g1 = 6e-3, g2 = 1.5e-3, c = 0.537;
  const double k1 = 0.01, k2 = 0.024, km2 = k1 * k1 + k2 * k2;
  BeamProperties blade = torsion_blade(0.0);
  blade.torsion_stiffness = SpanFunction::table({0.0, c, c, 1.0}, {g1, g1, g2, g2});
  const auto modes = rotor::field_modes(blade, {}, Field::torsion, 3);
  EXPECT_TRUE(std::find(modes[0].mesh().begin(), modes[0].mesh().end(), c) != modes[0].mesh().end());
  auto det = [&](double q) {
    const double b1 = std::sqrt(q / g1), b2 = std::sqrt(q / g2);
    return g1 * b1 * std::cos(b1 * c) * std::cos(b2 * (1 - c)) - g2 * b2 * std::sin(b1 * c) * std::sin(b2 * (1 - c));
  };
  std::vector<double> roots;
  for (double q = 1e-7; roots.size() < 3; q += 1e-5)
    if ((det(q) < 0.0) != (det(q + 1e-5) < 0.0)) roots.push_back(bisect(det, q, q + 1e-5));
  double worst = 0.0;
  for (std::size_t n = 0; n < 3; ++n) {
    const double exact = (roots[n] + k2 * k2 - k1 * k1) / km2;
    EXPECT_LT(relative(modes[n].omega_squared, exact), 1e-8) << "mode " << n + 1;
    worst = std::max(worst, relative(modes[n].omega_squared, exact));
  }
  // GJ phi' is continuous across the jump although phi' is not.
  const double inboard = modes[0].slope(c - 1e-9), outboard = modes[0].slope(c + 1e-9);
  EXPECT_NEAR(g1 * inboard, g2 * outboard, 1e-3 * g1 * std::abs(inboard));
  report("torsion with GJ jump vs two-segment solution: max rel. error of omega^2", worst);
}

TEST(structure, negative_omega_squared_is_reported_not_nan) {
  // k_m1 > k_m2 makes the propeller moment destabilising; with a very soft GJ omega^2 < 0 (formula as above).
  BeamProperties blade = torsion_blade(1e-6);
  blade.k_m1 = 0.024;
  blade.k_m2 = 0.01;
  const double k1 = 0.024, k2 = 0.01, km2 = k1 * k1 + k2 * k2;
  const ModeShape mode = rotor::field_modes(blade, {}, Field::torsion, 1)[0];
  const double exact = kPi * kPi / 4 * 1e-6 / km2 + (k2 * k2 - k1 * k1) / km2;
  ASSERT_LT(exact, 0.0);
  EXPECT_LT(relative(mode.omega_squared, exact), 1e-6);
  EXPECT_DOUBLE_EQ(mode.frequency, -std::sqrt(-mode.omega_squared));
  // Lag of a centrally hinged blade without spring: omega^2 = 0 exactly (a rigid lag rotation), no NaN.
  BeamProperties hinged = uniform_cantilever(4.0);
  RootConditions root;
  root.lag = BendingRoot::hinged;
  const ModeShape lag = rotor::field_modes(hinged, root, Field::lag, 1)[0];
  EXPECT_NEAR(lag.omega_squared, 0.0, 1e-10);
  EXPECT_FALSE(std::isnan(lag.frequency));
}

// ----------------------------------------------------------------------------------------------------------
// Hinged blades: rigid limit, cases.md section 4

TEST(structure, stiff_hinged_blade_reproduces_rigid_blade_frequencies) {
  // nu_beta^2 = 1 + (3/2) e/(1-e) + K/I, nu_zeta^2 = (3/2) e/(1-e) + K/I, I = (1-e)^3/3 for m = 1.
  const double e = 0.1;
  const double inertia = std::pow(1.0 - e, 3) / 3.0;
  double worst = 0.0;
  for (double spring : {0.0, 0.05, 0.4}) {
    BeamProperties blade;
    blade.root = e;
    blade.flap_stiffness = 1e6;
    blade.lag_stiffness = 1e6;
    RootConditions root;
    root.flap = BendingRoot::hinged;
    root.lag = BendingRoot::hinged;
    root.flap_spring = spring;
    root.lag_spring = 1.5 * spring;
    // A handful of elements: the rigid mode is linear (exact on any mesh), and few elements keep the
    // assembly rounding, of order eps EI / h^3, far below the tolerance.
    const auto set = rotor::rotating_modes(blade, root, 1, 8);
    const double flap = 1.0 + 1.5 * e / (1.0 - e) + spring / inertia;
    const double lag = 1.5 * e / (1.0 - e) + 1.5 * spring / inertia;
    EXPECT_LT(relative(set.flap[0].omega_squared, flap), 1e-4) << "K " << spring;
    EXPECT_LT(std::abs(set.lag[0].omega_squared - lag), 1e-4 * std::max(lag, 1.0)) << "K " << spring;
    worst = std::max({worst, relative(set.flap[0].omega_squared, flap), relative(set.lag[0].omega_squared, lag)});
    // The shape is the rigid rotation (x - e)/(1 - e).
    for (double x : {0.1, 0.33, 0.7, 1.0}) EXPECT_NEAR(set.flap[0].value(x), (x - e) / (1 - e), 1e-5) << x;
  }
  report("hinged blade, EI = 1e6, e = 0.1: max rel. error of omega^2 vs rigid-blade formula", worst);
}

TEST(structure, hinged_root_spring_condition_holds_in_the_shape) {
  // EI w''(e) = K w'(e) at a hinge with spring, for an elastic blade (the natural condition of the element).
  BeamProperties blade;
  blade.root = 0.05;
  blade.flap_stiffness = 0.01;
  RootConditions root;
  root.flap = BendingRoot::hinged;
  root.flap_spring = 0.02;
  const auto modes = rotor::field_modes(blade, root, Field::flap, 2, 240);
  for (const ModeShape& m : modes) {
    EXPECT_NEAR(m.value(0.05), 0.0, 1e-14);
    EXPECT_NEAR(0.01 * m.curvature(0.05), 0.02 * m.slope(0.05), 2e-3 * 0.02 * std::abs(m.slope(0.05)) + 1e-4);
  }
}

// ----------------------------------------------------------------------------------------------------------
// Nonuniform blades

TEST(structure, nonuniform_blade_converges_to_refined_mesh) {
  BeamProperties blade;
  blade.root = 0.04;
  blade.mass = SpanFunction::table({0.04, 1.0}, {1.4, 0.6});
  blade.flap_stiffness = SpanFunction::table({0.04, 1.0}, {0.03, 0.004});
  blade.lag_stiffness = SpanFunction::table({0.04, 1.0}, {0.3, 0.05});
  blade.torsion_stiffness = SpanFunction::table({0.04, 1.0}, {0.006, 0.002});
  blade.k_m1 = SpanFunction::table({0.04, 1.0}, {0.012, 0.006});
  blade.k_m2 = SpanFunction::table({0.04, 1.0}, {0.03, 0.02});
  blade.k_A = SpanFunction::table({0.04, 1.0}, {0.03, 0.025});
  RootConditions root;
  root.flap = BendingRoot::hinged;
  root.flap_spring = 0.01;
  const auto coarse = rotor::rotating_modes(blade, root, 3, 60);
  const auto fine = rotor::rotating_modes(blade, root, 3, 240);
  for (std::size_t n = 0; n < 3; ++n) {
    EXPECT_LT(relative(coarse.flap[n].omega_squared, fine.flap[n].omega_squared), 1e-6) << n;
    EXPECT_LT(relative(coarse.lag[n].omega_squared, fine.lag[n].omega_squared), 1e-6) << n;
    EXPECT_LT(relative(coarse.torsion[n].omega_squared, fine.torsion[n].omega_squared), 1e-8) << n;
    for (double x = 0.04; x <= 1.0; x += 0.0613) {
      EXPECT_NEAR(coarse.flap[n].value(x), fine.flap[n].value(x), 1e-6) << n << " " << x;
      EXPECT_NEAR(coarse.lag[n].slope(x), fine.lag[n].slope(x), 1e-4) << n << " " << x;
      EXPECT_NEAR(coarse.torsion[n].value(x), fine.torsion[n].value(x), 1e-6) << n << " " << x;
    }
  }
  // The tension-torsion term raises the torsion frequencies.
  BeamProperties no_tension = blade;
  no_tension.k_A = 0.0;
  EXPECT_GT(coarse.torsion[0].omega_squared, rotor::field_modes(no_tension, root, Field::torsion, 1)[0].omega_squared);
}

TEST(structure, segmented_blade_with_jumps_converges) {
  // A soft "smart spring" region in mass, flap and torsion stiffness; the flap-stiffness jump at 0.452 is 0.12 of
  // an element from the mass jump at 0.45 and still becomes a node; one at 0.6 + 1e-5 (< h/100) does not.
  BeamProperties blade;
  blade.mass = SpanFunction::table({0.0, 0.3, 0.3, 0.45, 0.45, 1.0}, {1.0, 1.0, 1.6, 1.6, 1.0, 0.9});
  blade.flap_stiffness =
      SpanFunction::table({0.0, 0.3, 0.3, 0.452, 0.452, 1.0}, {0.02, 0.02, 0.008, 0.008, 0.015, 0.01});
  blade.lag_stiffness = SpanFunction::table({0.0, 0.6, 0.60001, 1.0}, {0.2, 0.2, 0.19, 0.19});
  blade.torsion_stiffness =
      SpanFunction::table({0.0, 0.3, 0.3, 0.45, 0.45, 1.0}, {0.005, 0.005, 0.001, 0.001, 0.004, 0.004});
  blade.k_m2 = 0.025;
  const auto coarse = rotor::rotating_modes(blade, {}, 3, 60);
  const auto fine = rotor::rotating_modes(blade, {}, 3, 240);
  double worst = 0.0;
  for (std::size_t n = 0; n < 3; ++n) {
    EXPECT_LT(relative(coarse.flap[n].omega_squared, fine.flap[n].omega_squared), 1e-6) << n;
    EXPECT_LT(relative(coarse.lag[n].omega_squared, fine.lag[n].omega_squared), 1e-6) << n;
    EXPECT_LT(relative(coarse.torsion[n].omega_squared, fine.torsion[n].omega_squared), 1e-6) << n;
    worst = std::max({worst, relative(coarse.flap[n].omega_squared, fine.flap[n].omega_squared),
                      relative(coarse.lag[n].omega_squared, fine.lag[n].omega_squared),
                      relative(coarse.torsion[n].omega_squared, fine.torsion[n].omega_squared)});
  }
  report("segmented blade, 60 vs 240 elements: max rel. difference of omega^2", worst);
  const auto& mesh = coarse.flap[0].mesh();
  for (double b : {0.3, 0.45, 0.452, 0.6, 0.60001}) {
    const bool is_node = std::find(mesh.begin(), mesh.end(), b) != mesh.end();
    EXPECT_EQ(is_node, b != 0.60001) << b;
  }
}

// ----------------------------------------------------------------------------------------------------------
// Hodges-Ormiston hypothetical blade (cases.md section 2; k_m = 0.025, k_m1 = 0, (k_A/k_m)^2 = 1.5, m = 1, e = 0):
// nonrotating lag 0.576, flap 0.425, torsion 1.908 or 4.732 per rev, calibrated and then spun up.

namespace {

constexpr double kHoKm = 0.025;

BeamProperties hodges_ormiston_blade() {
  BeamProperties b;
  b.k_m1 = 0.0;
  b.k_m2 = kHoKm;
  b.k_A = kHoKm * std::sqrt(1.5);
  return b;
}

// beta tan(beta) = f, first root (the clamped limit f -> infinity gives pi/2).
double spring_beta(double f) {
  return bisect([f](double b) { return b * std::sin(b) - f * std::cos(b); }, 1e-9, kPi / 2);
}

}  // namespace

TEST(structure, hodges_ormiston_bending_calibration_and_rotating_frequencies) {
  // Nonrotating calibration, exact: omega_0 = beta_1^2 sqrt(EI) (m = 1), so EI = (omega_0 / beta_1^2)^2.
  // Rotating (Omega = 1): the power series of the uniform rotating cantilever with that EI.
  const double beta1_sq = std::pow(cantilever_beta(1), 2);
  struct Case {
    Field field;
    double nonrotating;
  };
  double worst_stiffness = 0.0, worst_rotating = 0.0;
  for (const Case c : {Case{Field::lag, 0.576}, Case{Field::flap, 0.425}}) {
    const BeamProperties blade = hodges_ormiston_blade();
    const double exact_ei = std::pow(c.nonrotating / beta1_sq, 2);
    const double ei = rotor::stiffness_for_frequency(blade, {}, c.field, c.nonrotating, false);
    EXPECT_LT(relative(ei, exact_ei), 1e-4) << static_cast<int>(c.field);
    BeamProperties spun = blade;
    (c.field == Field::lag ? spun.lag_stiffness : spun.flap_stiffness) = ei;
    const double omega = rotor::field_modes(spun, {}, c.field, 1)[0].frequency;
    const double shift = c.field == Field::lag ? 1.0 : 0.0;  // lag: s = omega^2 + 1
    const double exact = std::sqrt(series_eigenvalue(exact_ei, omega * omega + shift) - shift);
    EXPECT_LT(relative(omega, exact), 1e-4) << static_cast<int>(c.field) << ": " << omega << " vs " << exact;
    worst_stiffness = std::max(worst_stiffness, relative(ei, exact_ei));
    worst_rotating = std::max(worst_rotating, relative(omega, exact));
    // The rounded rotating values the literature quotes for this blade (cases.md sections 1-2): 0.7, 1.15.
    EXPECT_NEAR(omega, c.field == Field::lag ? 0.70 : 1.15, 0.005);
    std::printf("[ measured ] Hodges-Ormiston %s: nonrotating %.3f -> EI = %.9g, rotating %.6f per rev (exact %.6f)\n",
                c.field == Field::lag ? "lag" : "flap", c.nonrotating, ei, omega, exact);
  }
  report("Hodges-Ormiston bending: max rel. error of calibrated stiffness", worst_stiffness);
  report("Hodges-Ormiston bending: max rel. error of rotating frequency", worst_rotating);
}

TEST(structure, hodges_ormiston_torsion_with_and_without_root_spring) {
  // Nonrotating (no tension, no propeller term): GJ phi'' + omega_0^2 k_m^2 phi = 0, free tip; clamped root gives
  // omega_0^2 k_m^2 = GJ (pi/2)^2, a root spring K = f GJ with GJ phi'(0) = K phi(0) gives beta tan(beta) = f and
  // omega_0^2 k_m^2 = GJ beta^2. Rotating: UniformTorsion's power series, tension T k_A^2 in the field equation
  // and in the spring condition (GJ + T(0) k_A^2) phi'(0) = K phi(0), propeller term (k2^2 - k1^2)/k_m^2 = 1.
  const double f = 5.0;
  double worst_stiffness = 0.0, worst_rotating = 0.0;
  for (const double nonrotating : {1.908, 4.732}) {
    for (const bool spring : {false, true}) {
      const double beta = spring ? spring_beta(f) : kPi / 2;
      const double exact_gj = std::pow(nonrotating * kHoKm / beta, 2);
      RootConditions root;
      if (spring) root.torsion_spring = f * exact_gj;  // K fixed at f times the exact GJ while calibrating
      BeamProperties blade = hodges_ormiston_blade();
      const double gj = rotor::stiffness_for_frequency(blade, root, Field::torsion, nonrotating, false);
      EXPECT_LT(relative(gj, exact_gj), 1e-4) << nonrotating << " spring " << spring;
      blade.torsion_stiffness = gj;
      if (spring) root.torsion_spring = f * gj;
      const auto modes = rotor::field_modes(blade, root, Field::torsion, 3);
      const UniformTorsion exact{exact_gj, 0.0, kHoKm, kHoKm * std::sqrt(1.5),
                                 spring ? std::optional<double>(f * exact_gj) : std::nullopt};
      for (std::size_t n = 0; n < 3; ++n) {
        const double reference = std::sqrt(exact.eigenvalue_near(modes[n].omega_squared));
        EXPECT_LT(relative(modes[n].frequency, reference), 1e-4)
            << nonrotating << " spring " << spring << " mode " << n + 1 << ": " << modes[n].frequency;
        worst_rotating = std::max(worst_rotating, relative(modes[n].frequency, reference));
      }
      worst_stiffness = std::max(worst_stiffness, relative(gj, exact_gj));
      // Clamped: the rounded rotating values of the literature, 2.5 and 5.0 per rev (cases.md sections 1-2).
      if (!spring) {
        EXPECT_NEAR(modes[0].frequency, nonrotating < 3.0 ? 2.5 : 5.0, 0.005);
      }
      std::printf("[ measured ] Hodges-Ormiston torsion %.3f%s: GJ = %.9g, rotating %.6f %.6f %.6f per rev\n",
                  nonrotating, spring ? " (f = 5)" : "", gj, modes[0].frequency, modes[1].frequency,
                  modes[2].frequency);
    }
  }
  report("Hodges-Ormiston torsion: max rel. error of calibrated GJ", worst_stiffness);
  report("Hodges-Ormiston torsion: max rel. error of rotating frequencies 1-3", worst_rotating);
}

TEST(structure, torsion_series_reference_reduces_to_closed_forms) {
  // The series solver used above, checked against the k_A = 0 closed forms (no tension): clamped
  // omega^2 = (pi/2)^2 GJ/k_m^2 + 1, and with a spring beta tan(beta) = K/GJ.
  const double gj = 4e-3;
  const UniformTorsion clamped{gj, 0.0, kHoKm, 0.0, std::nullopt};
  const double km2 = kHoKm * kHoKm;
  EXPECT_LT(relative(clamped.eigenvalue_near(2.4 * gj / km2 + 1.0), kPi * kPi / 4 * gj / km2 + 1.0), 1e-12);
  const UniformTorsion sprung{gj, 0.0, kHoKm, 0.0, 5.0 * gj};
  const double beta = spring_beta(5.0);
  EXPECT_LT(relative(sprung.eigenvalue_near(beta * beta * gj / km2 + 1.0), beta * beta * gj / km2 + 1.0), 1e-12);
}

// ----------------------------------------------------------------------------------------------------------
// The modal basis as the Galerkin assembly uses it

namespace {

// A tapered blade with every root condition in use: hinged flap with spring, clamped lag, torsion spring.
struct TaperedBlade {
  static constexpr double e = 0.04;
  static constexpr double m_root = 1.4, m_tip = 0.6;
  BeamProperties props;
  RootConditions root;
  TaperedBlade() {
    props.root = e;
    props.mass = SpanFunction::table({e, 1.0}, {m_root, m_tip});
    props.flap_stiffness = SpanFunction::table({e, 1.0}, {0.03, 0.004});
    props.lag_stiffness = SpanFunction::table({e, 1.0}, {0.3, 0.05});
    props.torsion_stiffness = SpanFunction::table({e, 1.0}, {0.006, 0.002});
    props.k_m1 = SpanFunction::table({e, 1.0}, {0.012, 0.006});
    props.k_m2 = SpanFunction::table({e, 1.0}, {0.03, 0.02});
    props.k_A = SpanFunction::table({e, 1.0}, {0.03, 0.025});
    root.flap = BendingRoot::hinged;
    root.flap_spring = 0.01;
    root.torsion_spring = 0.02;
  }
  // T(x) = int_x^1 m(xi) xi dxi for m = a + b xi, written out independently of the runtime.
  double tension(double x) const {
    const double b = (m_tip - m_root) / (1.0 - e);
    const double a = m_root - b * e;
    return a * (1.0 - x * x) / 2.0 + b * (1.0 - x * x * x) / 3.0;
  }
};

// Mass and stiffness inner products of two modes of one field, by 5-point Gauss quadrature per element
// (exact: the integrands are polynomials of degree <= 9 per element). Stiffness as in docs/structure.md:
// bending int EI f'' g'' + T f' g' (lag: - m f g) + K f'(e) g'(e); torsion
// int (GJ + T k_A^2) f' g' + m (k2^2 - k1^2) f g + K f(e) g(e); mass int m f g (torsion: m k_m^2 f g).
std::pair<double, double> inner_products(const TaperedBlade& blade, const ModeShape& f, const ModeShape& g) {
  const std::array<double, 5> gx{-0.90617984593866399, -0.53846931010568309, 0.0, 0.53846931010568309,
                                 0.90617984593866399};
  const std::array<double, 5> gw{0.23692688505618909, 0.47862867049936647, 0.56888888888888889,
                                 0.47862867049936647, 0.23692688505618909};
  const BeamProperties& p = blade.props;
  double mass = 0.0, stiffness = 0.0;
  const auto& mesh = f.mesh();
  for (std::size_t el = 0; el + 1 < mesh.size(); ++el) {
    const double mid = 0.5 * (mesh[el] + mesh[el + 1]), half = 0.5 * (mesh[el + 1] - mesh[el]);
    for (std::size_t q = 0; q < 5; ++q) {
      const double x = mid + half * gx[q], w = half * gw[q];
      const auto a = f.derivatives(x);
      const auto b = g.derivatives(x);
      const double m = p.mass(x);
      switch (f.field) {
        case Field::flap:
          mass += w * m * a[0] * b[0];
          stiffness += w * (p.flap_stiffness(x) * a[2] * b[2] + blade.tension(x) * a[1] * b[1]);
          break;
        case Field::lag:
          mass += w * m * a[0] * b[0];
          stiffness += w * (p.lag_stiffness(x) * a[2] * b[2] + blade.tension(x) * a[1] * b[1] - m * a[0] * b[0]);
          break;
        case Field::torsion: {
          const double k1 = p.k_m1(x), k2 = p.k_m2(x), ka = p.k_A(x);
          mass += w * m * (k1 * k1 + k2 * k2) * a[0] * b[0];
          stiffness += w * ((p.torsion_stiffness(x) + blade.tension(x) * ka * ka) * a[1] * b[1] +
                            m * (k2 * k2 - k1 * k1) * a[0] * b[0]);
          break;
        }
      }
    }
  }
  const double e = TaperedBlade::e;
  if (f.field == Field::flap) stiffness += blade.root.flap_spring * f.slope(e) * g.slope(e);
  if (f.field == Field::torsion) stiffness += *blade.root.torsion_spring * f.value(e) * g.value(e);
  return {mass, stiffness};
}

}  // namespace

TEST(structure, modes_are_mass_and_stiffness_orthogonal) {
  const TaperedBlade blade;
  const auto set = rotor::rotating_modes(blade.props, blade.root, 4);
  double worst_mass = 0.0, worst_stiffness = 0.0, worst_diagonal = 0.0;
  for (const Field field : {Field::lag, Field::flap, Field::torsion}) {
    const auto& modes = set.of(field);
    ASSERT_EQ(modes.size(), 4u);
    for (std::size_t i = 0; i < modes.size(); ++i) {
      EXPECT_NEAR(modes[i].value(1.0), 1.0, 1e-14);  // the documented normalisation
      const auto [mii, kii] = inner_products(blade, modes[i], modes[i]);
      EXPECT_LT(relative(modes[i].generalized_mass, mii), 1e-12);
      // The stiffness energy over the mass is omega^2 (Rayleigh quotient of the eigenvector).
      EXPECT_LT(relative(kii / mii, modes[i].omega_squared), 1e-9) << static_cast<int>(field) << " " << i;
      worst_diagonal = std::max(worst_diagonal, relative(kii / mii, modes[i].omega_squared));
      for (std::size_t j = 0; j < i; ++j) {
        const auto [mij, kij] = inner_products(blade, modes[i], modes[j]);
        const double mjj = modes[j].generalized_mass;
        const double kjj = modes[j].omega_squared * mjj;
        EXPECT_LT(std::abs(mij) / std::sqrt(mii * mjj), 1e-10) << static_cast<int>(field) << " " << i << " " << j;
        EXPECT_LT(std::abs(kij) / std::sqrt(std::abs(kii * kjj)), 1e-9) << static_cast<int>(field) << " " << i << j;
        worst_mass = std::max(worst_mass, std::abs(mij) / std::sqrt(mii * mjj));
        worst_stiffness = std::max(worst_stiffness, std::abs(kij) / std::sqrt(std::abs(kii * kjj)));
      }
    }
  }
  report("tapered blade, 4 modes per field: max normalised off-diagonal mass product", worst_mass);
  report("tapered blade: max normalised off-diagonal stiffness product", worst_stiffness);
  report("tapered blade: max rel. difference of stiffness/mass and omega^2", worst_diagonal);
}

TEST(structure, shape_derivatives_agree_with_finite_differences) {
  const TaperedBlade blade;
  const auto set = rotor::rotating_modes(blade.props, blade.root, 3);
  double worst = 0.0;
  for (const Field field : {Field::lag, Field::flap, Field::torsion}) {
    for (const ModeShape& mode : set.of(field)) {
      const auto& mesh = mode.mesh();
      const int top = field == Field::torsion ? 1 : 2;  // orders the weak form uses
      double scale[3] = {0.0, 0.0, 0.0};                // largest |f^(d)| at the sample stations
      std::vector<double> stations;
      for (std::size_t el = 0; el + 1 < mesh.size(); el += 7)
        for (double s : {0.13, 0.5, 0.81}) stations.push_back(mesh[el] + s * (mesh[el + 1] - mesh[el]));
      for (double x : stations)
        for (int d = 0; d <= top; ++d) scale[d] = std::max(scale[d], std::abs(mode.value(x, d)));
      for (double x : stations) {
        const double h = 1e-4 * (mesh[1] - mesh[0]);  // stays inside the element
        const auto all = mode.derivatives(x);
        EXPECT_EQ(all[0], mode.value(x));
        EXPECT_EQ(all[1], mode.slope(x));
        EXPECT_EQ(all[2], mode.curvature(x));
        for (int d = 1; d <= top; ++d) {
          const double central = (mode.value(x + h, d - 1) - mode.value(x - h, d - 1)) / (2.0 * h);
          const double error = std::abs(central - mode.value(x, d)) / scale[d];
          EXPECT_LT(error, 1e-7) << static_cast<int>(field) << " mode " << mode.index << " d " << d << " x " << x;
          worst = std::max(worst, error);
        }
      }
      // Continuity across element boundaries: value always, slope for the C1 bending shapes.
      for (std::size_t k = 1; k + 1 < mesh.size(); ++k) {
        const double left = std::nextafter(mesh[k], 0.0);
        EXPECT_NEAR(mode.value(left), mode.value(mesh[k]), 1e-12 * scale[0]);
        if (field != Field::torsion) {
          EXPECT_NEAR(mode.slope(left), mode.slope(mesh[k]), 1e-9 * scale[1]);
        }
      }
      // Root conditions: flap hinged (w(e) = 0), lag clamped (v = v' = 0), torsion spring (phi(e) free).
      if (field != Field::torsion) {
        EXPECT_NEAR(mode.value(TaperedBlade::e), 0.0, 1e-15);
      }
      if (field == Field::lag) {
        EXPECT_NEAR(mode.slope(TaperedBlade::e), 0.0, 1e-15);
      }
    }
  }
  report("mode shapes: max central-difference mismatch of derivatives (relative to the largest)", worst);
}

// ----------------------------------------------------------------------------------------------------------
// Calibration

TEST(structure, calibration_round_trip) {
  BeamProperties blade;
  blade.k_m1 = 0.0;
  blade.k_m2 = 0.025;
  blade.k_A = 0.025 * std::sqrt(1.5);
  struct Case {
    Field field;
    double target;
    bool rotating;
  };
  for (const Case& c : {Case{Field::flap, 1.15, true}, Case{Field::lag, 0.7, true}, Case{Field::lag, 1.4, true},
                        Case{Field::torsion, 5.0, true}, Case{Field::flap, 1.15, false}}) {
    const double stiffness = rotor::stiffness_for_frequency(blade, {}, c.field, c.target, c.rotating);
    BeamProperties calibrated = blade;
    if (!c.rotating) calibrated.cos_precone_sq = 0.0;
    (c.field == Field::flap ? calibrated.flap_stiffness
     : c.field == Field::lag ? calibrated.lag_stiffness
                             : calibrated.torsion_stiffness) = stiffness;
    const double frequency = rotor::field_modes(calibrated, {}, c.field, 1)[0].frequency;
    EXPECT_NEAR(frequency, c.target, 1e-8 * c.target) << static_cast<int>(c.field) << " " << c.target;
  }
  // Flap 1.15 per rev lies between the table rows lambda = 8 (9.2568/8 = 1.1571 per rev) and lambda = 10
  // (1.1202 per rev), so EI = 1/lambda^2 lies between 1/100 and 1/64.
  const double ei = rotor::stiffness_for_frequency(blade, {}, Field::flap, 1.15, true);
  EXPECT_GT(ei, 1.0 / 100.0);
  EXPECT_LT(ei, 1.0 / 64.0);
}

TEST(structure, calibration_rejects_unreachable_targets) {
  BeamProperties blade;
  // A cantilever flaps above 1 per rev at any stiffness.
  EXPECT_THROW(rotor::stiffness_for_frequency(blade, {}, Field::flap, 0.95, true), std::invalid_argument);
  // A hinged blade cannot exceed its rigid frequency, sqrt(1 + K/I) with e = 0.
  RootConditions hinged;
  hinged.flap = BendingRoot::hinged;
  hinged.flap_spring = 0.1;
  EXPECT_THROW(rotor::stiffness_for_frequency(blade, hinged, Field::flap, 1.5, true), std::invalid_argument);
  const double ei = rotor::stiffness_for_frequency(blade, hinged, Field::flap, 1.1, true);
  blade.flap_stiffness = ei;
  EXPECT_NEAR(rotor::field_modes(blade, hinged, Field::flap, 1)[0].frequency, 1.1, 1e-8);
}

// ----------------------------------------------------------------------------------------------------------
// Inputs

TEST(structure, span_function_tables_and_jumps) {
  const SpanFunction f = SpanFunction::table({0.0, 0.5, 0.5, 1.0}, {1.0, 2.0, 5.0, 7.0});
  EXPECT_DOUBLE_EQ(f(0.25), 1.5);
  EXPECT_DOUBLE_EQ(f(0.5), 5.0);  // outboard value at the jump
  EXPECT_DOUBLE_EQ(f.left_limit(0.5), 2.0);
  EXPECT_DOUBLE_EQ(f(0.75), 6.0);
  EXPECT_DOUBLE_EQ(f(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(f(2.0), 7.0);
  EXPECT_DOUBLE_EQ(f.minimum(0.2, 0.9), 1.4);
  EXPECT_EQ(f.breakpoints(), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_DOUBLE_EQ(SpanFunction::constant(3.0)(0.4), 3.0);
  EXPECT_DOUBLE_EQ(SpanFunction{}(0.4), 0.0);
  EXPECT_THROW(SpanFunction::table({0.0, 1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(SpanFunction::table({0.5, 0.2}, {1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(SpanFunction::table({0.0, 0.5, 0.5, 0.5}, {1.0, 1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(SpanFunction::table({0.0, NAN}, {1.0, 1.0}), std::invalid_argument);
}

TEST(structure, invalid_input_is_rejected) {
  BeamProperties blade = uniform_cantilever(6.0);
  EXPECT_THROW(rotor::rotating_modes(blade, {}, 0), std::invalid_argument);
  EXPECT_THROW(rotor::rotating_modes(blade, {}, 2, 0), std::invalid_argument);
  EXPECT_THROW(rotor::rotating_modes(blade, {}, 500, 10), std::invalid_argument);
  EXPECT_THROW(rotor::field_modes(blade, {}, Field::torsion, 1), std::invalid_argument);  // no k_m
  BeamProperties bad = blade;
  bad.root = 1.0;
  EXPECT_THROW(rotor::rotating_modes(bad, {}, 1), std::invalid_argument);
  bad = blade;
  bad.mass = SpanFunction::table({0.0, 1.0}, {1.0, -0.1});
  EXPECT_THROW(rotor::rotating_modes(bad, {}, 1), std::invalid_argument);
  RootConditions root;
  root.flap = BendingRoot::hinged;
  root.flap_spring = -1.0;
  EXPECT_THROW(rotor::rotating_modes(blade, root, 1), std::invalid_argument);
  const ModeShape mode = rotor::field_modes(blade, {}, Field::flap, 1)[0];
  EXPECT_THROW((void)mode.value(1.1), std::invalid_argument);
  EXPECT_THROW((void)mode.value(NAN), std::invalid_argument);
  EXPECT_THROW((void)mode.value(0.5, 3), std::invalid_argument);
  EXPECT_THROW((void)mode.value(0.5, -1), std::invalid_argument);
  EXPECT_THROW((void)ModeShape{}.value(0.5), std::logic_error);
  EXPECT_THROW(rotor::rotating_modes(blade, {}, 1, 5000), std::invalid_argument);
  BeamProperties torsion = torsion_blade(0.01);
  torsion.k_A = -0.01;
  EXPECT_THROW(rotor::field_modes(torsion, {}, Field::torsion, 1), std::invalid_argument);
  RootConditions negative_torsion_spring;
  negative_torsion_spring.torsion_spring = -1.0;
  EXPECT_THROW(rotor::field_modes(torsion_blade(0.01), negative_torsion_spring, Field::torsion, 1),
               std::invalid_argument);
  EXPECT_THROW(rotor::stiffness_for_frequency(blade, {}, Field::flap, NAN, true), std::invalid_argument);
  // The message names the quantity.
  try {
    bad = blade;
    bad.root = -0.1;
    (void)rotor::rotating_modes(bad, {}, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("root station"), std::string::npos) << error.what();
  }
  try {
    (void)rotor::rotating_modes(blade, root, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("flap_spring"), std::string::npos) << error.what();
  }
}

// The fast lowest eigenvalue of the calibrations (inverse iteration on a sparse LDL^T) is the dense solver's
// eigenvalue: uniform cantilever flap and lag, the Hodges-Ormiston torsion with and without a root spring, a
// negative omega^2 (propeller moment), a hinged lag root with omega^2 = 0; 1e-12 relative (absolute near 0).
TEST(structure, lowest_omega_squared_equals_dense_eigenvalue) {
  struct Case {
    BeamProperties blade;
    RootConditions root;
    Field field;
  };
  std::vector<Case> cases;
  cases.push_back({uniform_cantilever(4.0), {}, Field::flap});
  cases.push_back({uniform_cantilever(4.0), {}, Field::lag});
  BeamProperties ho = hodges_ormiston_blade();
  ho.torsion_stiffness = 0.01;
  cases.push_back({ho, {}, Field::torsion});
  RootConditions spring;
  spring.torsion_spring = 0.05;
  cases.push_back({ho, spring, Field::torsion});
  BeamProperties negative = torsion_blade(1e-6);
  negative.k_m1 = 0.024;
  negative.k_m2 = 0.01;
  cases.push_back({negative, {}, Field::torsion});
  RootConditions hinged;
  hinged.lag = BendingRoot::hinged;
  cases.push_back({uniform_cantilever(4.0), hinged, Field::lag});
  for (const Case& c : cases) {
    const double dense = rotor::field_modes(c.blade, c.root, c.field, 1).front().omega_squared;
    const double fast = rotor::lowest_omega_squared(c.blade, c.root, c.field);
    EXPECT_NEAR(fast, dense, 1e-12 * std::max(1.0, std::abs(dense))) << static_cast<int>(c.field);
  }
}
