// conservative.*: the conservative limit of every compiled scheme (no airloads, no structural damping, hover).
// The assembled linear mass matrix must be symmetric positive definite, the velocity matrix skew-symmetric
// (gyroscopic), the stiffness symmetric; the nonlinear equations must conserve the Jacobi integral
//   H(q, q') = (1/2) q'^T M(q) q' + V(q),   V(q) = int_0^1 Q(s q, 0, 0) . q ds,
// which holds exactly for Euler-Lagrange equations of a time-independent Lagrangian T2 + T1 + T0 - U (the
// rotating-frame blade in hover): H = T2 - T0 + U. Only M and the static residual enter H, so its conservation
// checks the velocity-dependent terms (Coriolis, Christoffel) against them, term by term.
// The blade has a tension-axis offset e_A and tension-torsion radius k_A: the foreshortening u_F = int u_F'
// must then include their terms (the generated foreshortening block) for the system to be conservative.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <string>
#include <vector>

#include "rotor/blade/assembly.hpp"
#include "rotor/scheme_registry.hpp"

using namespace rotor;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// A nonuniform, pitched, preconed blade with offsets and radii of gyration; no aero.
void conservative_blade(double x, double psi, gen::StationArgs& a) {
  a.x = x;
  a.theta = 0.25 - 0.1 * x;
  a.theta_x = -0.1;
  a.theta_t = a.theta_tt = 0;
  a.lambda = 0;
  a.cos_psi = std::cos(psi);
  a.sin_psi = std::sin(psi);
  a.rev = 1;
  a.m = 1.0 - 0.3 * x;
  a.e_g = 0.02 * (1 - 0.5 * x);
  a.k_m1 = 0.008;
  a.k_m2 = 0.025;
  a.EI_y = 0.012 * (1 - 0.4 * x);
  a.EI_z = 0.05 * (1 - 0.3 * x);
  a.EI_yz = 0.003;
  a.GJ = 0.004;
  a.e_A = 0.005;
  a.k_A = 0.02;
  a.precone = 0.05;
  a.lock = 0;
  a.cd0 = 0;
  a.chord = 0.08;
  a.x_A = 0;
  a.mu = 0;
}

double rel_asym(const MatrixXd& A, double sign) {  // ||A - sign A^T|| / ||A||
  return (A - sign * A.transpose()).norm() / A.norm();
}

struct Case {
  const gen::SchemeEquations* eq;
  PowerBasis basis{3, 3, 2, 0.0};
  Assembler as;
  explicit Case(const gen::SchemeEquations* e) : eq(e), as(*e, basis, 0.0, conservative_blade, 16) {}
};

// A deformed state: tip flap ~0.06, lag ~0.03, twist ~0.04.
VectorXd deformed(int n) {
  VectorXd q(n);
  const double v[] = {0.02, 0.01, -0.004, 0.05, 0.01, 0.003, 0.03, 0.01};
  for (int i = 0; i < n; ++i) q[i] = v[i % 8];
  return q;
}

// V(q) = int_0^1 Q(s q, 0, 0) . q ds by Gauss-Legendre in s: the ordered densities are polynomials of low degree in
// the state, which 10 nodes (exact to degree 19) integrate exactly.
double potential(const Assembler& as, const VectorXd& q) {
  const QuadratureRule r = gauss_legendre(10, 0.0, 1.0);
  const VectorXd z = VectorXd::Zero(q.size());
  double V = 0;
  for (std::size_t i = 0; i < r.x.size(); ++i) V += r.w[i] * as.residual(0.0, r.x[i] * q, z, z).dot(q);
  return V;
}

double jacobi(const Assembler& as, const VectorXd& q, const VectorXd& qd) {
  const VectorXd z = VectorXd::Zero(q.size());
  const MatrixXd M = as.tangents(0.0, q, qd, z).mass;
  return 0.5 * qd.dot(M * qd) + potential(as, q);
}

// Largest |H(t) - H(0)| over `revs` revolutions, relative to H(0), with error tolerance tol.
double jacobi_drift(const Assembler& as, double tol, double revs) {
  namespace odeint = boost::numeric::odeint;
  const int n = as.size();
  using State = std::vector<double>;
  // Residual and mass matrix from one evaluation of the densities.
  LinearizeRequest request;
  request.hub = request.hub_tangents = request.inputs = false;
  auto rhs = [&](const State& y, State& dy, double /*psi*/) {
    const VectorXd q = Eigen::Map<const VectorXd>(y.data(), n), qd = Eigen::Map<const VectorXd>(y.data() + n, n);
    const VectorXd z = VectorXd::Zero(n);
    const Linearization l = as.linearize(0.0, q, qd, z, request);
    const VectorXd qdd = l.tangents.mass.ldlt().solve(-l.residual);
    for (int i = 0; i < n; ++i) dy[i] = y[n + i], dy[n + i] = qdd[i];
  };
  State y(2 * n, 0.0);
  const VectorXd q0 = deformed(n);
  for (int i = 0; i < n; ++i) y[i] = q0[i], y[n + i] = 0.3 * q0[(i + 1) % n];
  auto H = [&](const State& s) {
    return jacobi(as, Eigen::Map<const VectorXd>(s.data(), n), Eigen::Map<const VectorXd>(s.data() + n, n));
  };
  const double H0 = H(y);
  double drift = 0;
  // Runge-Kutta-Fehlberg 7(8): at tol 1e-10 a third of the right-hand sides of Dormand-Prince 5(4).
  auto stepper = odeint::make_controlled(tol, tol, odeint::runge_kutta_fehlberg78<State>());
  // H is sampled 20 times a revolution (the controlled stepper steps onto each sample).
  odeint::integrate_const(stepper, rhs, y, 0.0, revs * 2 * M_PI, M_PI / 10,
                          [&](const State& s, double) { drift = std::max(drift, std::abs(H(s) - H0)); });
  return drift / std::abs(H0);
}

}  // namespace

// Linearised about the undeformed blade and about a deformed static state (q' = q'' = 0): M SPD, velocity
// matrix skew and nonzero (Coriolis), stiffness symmetric, to rounding (1e-12 relative).
TEST(conservative, linear_structure_of_every_scheme) {
  ASSERT_FALSE(gen::all_schemes().empty());
  for (const gen::SchemeEquations* eq : gen::all_schemes()) {
    Case c(eq);
    const int n = c.as.size();
    const VectorXd z = VectorXd::Zero(n);
    for (const VectorXd& q : {VectorXd(z), deformed(n)}) {
      const std::string where = std::string(eq->name) + (q.isZero() ? " undeformed" : " deformed");
      const Tangents t = c.as.tangents(0.0, q, z, z);
      EXPECT_LT(rel_asym(t.mass, 1), 1e-12) << where;
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(t.mass).eigenvalues().minCoeff(), 0) << where;
      EXPECT_GT(t.damping.norm(), 1e-3) << where << ": no Coriolis coupling";
      EXPECT_LT(rel_asym(t.damping, -1), 1e-12) << where;
      EXPECT_LT(rel_asym(t.stiffness, 1), 1e-12) << where;
    }
  }
}

// The Jacobi integral of the nonlinear conservative equations is constant to integration accuracy: its drift
// over two revolutions falls with the integrator's tolerance (a structural defect would leave a floor).
// One test per scheme, so that ctest runs them side by side.
class jacobi_integral : public ::testing::TestWithParam<const gen::SchemeEquations*> {};

TEST_P(jacobi_integral, is_constant) {
  const gen::SchemeEquations* eq = GetParam();
  Case c(eq);
  const double coarse = jacobi_drift(c.as, 1e-6, 2.0);
  const double fine = jacobi_drift(c.as, 1e-10, 2.0);
  RecordProperty(std::string(eq->name) + "_drift_1e-6", std::to_string(coarse));
  RecordProperty(std::string(eq->name) + "_drift_1e-10", std::to_string(fine));
  std::printf("%s: relative Jacobi drift %.2e (tol 1e-6), %.2e (tol 1e-10)\n", eq->name, coarse, fine);
  EXPECT_LT(fine, 1e-8) << eq->name;
  EXPECT_LT(fine, 0.01 * coarse) << eq->name;
}

INSTANTIATE_TEST_SUITE_P(conservative, jacobi_integral, ::testing::ValuesIn(gen::all_schemes()),
                         [](const ::testing::TestParamInfo<const gen::SchemeEquations*>& info) {
                           return std::string(info.param->name);
                         });
