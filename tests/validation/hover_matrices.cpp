// Diagnostic (not a test): linearised hover matrices of a model, split into airload and structural
// (inertial + elastic + tension) parts, and the work balance of each mode.
//
//   hover_matrices MODEL [KEY=VALUE ...]
//
// The structural part is the same assembly with lock = 0 (no airloads) at the same equilibrium q and inflow;
// the aero part is the difference. For each eigenpair s = sigma + i omega, x, of M s^2 + C s + K = 0 the
// imaginary part of x^H (s^2 M + s C + K) x = 0 gives
//   sigma (2 omega x^H M x + Im x^H C_skew x) = -(omega x^H C_sym x + Im x^H K_skew x),
// so the energy fed into the mode per radian of oscillation comes from the dissipative C_sym and the
// circulatory (nonconservative) K_skew. The contribution of entry (i, j) of a matrix A to -(...) is printed.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "rotor/blade/assembly.hpp"
#include "rotor/blade/blade.hpp"
#include "rotor/analysis/hover.hpp"
#include "rotor/model/model.hpp"

using namespace rotor;

static void print(const char* name, const Eigen::MatrixXd& A) {
  std::printf("%s =\n", name);
  for (int i = 0; i < A.rows(); ++i) {
    for (int j = 0; j < A.cols(); ++j) std::printf(" %+.6e", A(i, j));
    std::printf("\n");
  }
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: hover_matrices MODEL [KEY=VALUE ...]\n");
    return 2;
  }
  std::vector<std::string> overrides(argv + 2, argv + argc);
  const Model model = load_model(argv[1], overrides);
  BladeSystem blade(model);
  const HoverEquilibrium eq = solve_hover(blade);
  if (eq.status != SolveStatus::converged) {
    std::fprintf(stderr, "no equilibrium: %s\n", eq.message.c_str());
    return 1;
  }
  std::printf("collective %.6f inflow %.6f C_T %.6f tip v %.5f w %.5f phi %.5f\n", eq.collective, eq.inflow,
              eq.thrust_coefficient, eq.tip[0], eq.tip[1], eq.tip[2]);
  const int n = blade.size();
  std::printf("coordinates:");
  for (Field f : {Field::lag, Field::flap, Field::torsion})
    for (int i = 0; i < blade.count(f); ++i) std::printf(" %s%d", to_string(f), i + 1);
  std::printf("\n");

  const Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  Tangents t = blade.tangents(eq.operating_point, 0.0, eq.q, z, z);
  auto no_air = [&blade, &eq](double x, double psi, gen::StationArgs& a) {
    blade.setup(eq.operating_point, x, psi, a);
    a.lock = 0;
  };
  const Assembler structural(blade.equations(), blade.basis(), blade.root(), no_air, 32);
  Tangents s = structural.tangents(0.0, eq.q, z, z);
  s.stiffness += blade.spring_stiffness();
  Tangents a{t.mass - s.mass, t.damping - s.damping, t.stiffness - s.stiffness};
  // The noncirculatory pitch-rate lift and couple (Theodorsen's pitch damping) are in the generated airloads since
  // b32b584 (docs/derivation.md D.4), so they are part of "C aero" below. The former switch NONCIRC=1 (which added
  // them here by hand) is gone; NONCIRC=2 is now APPARENT_MASS=1.
  if (std::getenv("NONCIRC"))
    std::fprintf(stderr, "hover_matrices: NONCIRC is obsolete (the pitch-rate terms are generated); "
                         "APPARENT_MASS=1 adds the apparent mass\n");
  // Optional (env APPARENT_MASS=1): the noncirculatory apparent-mass terms that the generator still omits, elastic
  // axis at the aerodynamic centre (x_A = 0, quarter chord; t_2 toward the leading edge, so the mid-chord point
  // moves with w - (b/2) phi). With pi rho b^2 = pi*gamma*c/(12 a) (nondimensional, per m0), b = c/2:
  //   lift   L_am = pi rho b^2 [-w_ddot + (b/2) phi_ddot]                        (up, at mid-chord)
  //   moment M_am = pi rho b^2 [(b/2) w_ddot - (3/8) b^2 phi_ddot]               (nose up, about x_A)
  // R_w = ... - L, R_phi = ... - M: the symmetric mass pi rho b^2 [[1, -b/2], [-b/2, 3 b^2/8]] per unit length
  // (a point mass at mid-chord plus b^2/8 of rotary inertia). (Until this change the diagnostic had +b/2.)
  const char* am = std::getenv("APPARENT_MASS");
  if (am && std::atoi(am) > 0) {
    const Model& md = blade.model();
    const double c = md.blade.chord, b = c / 2;
    const double prb2 = M_PI * md.rotor.lock_number * c / (12.0 * md.rotor.lift_slope);
    const QuadratureRule rule = gauss_legendre(32, blade.root(), 1.0);
    const Basis& B = blade.basis();
    Eigen::MatrixXd extra = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t k = 0; k < rule.x.size(); ++k) {
      const double x = rule.x[k], wq = rule.w[k];
      for (int i = 0; i < blade.count(Field::torsion); ++i) {
        const int I = blade.offset(Field::torsion) + i;
        const double Pi = B.shape(Field::torsion, i, x, 0);
        for (int j = 0; j < blade.count(Field::torsion); ++j) {
          const int J = blade.offset(Field::torsion) + j;
          extra(I, J) += wq * prb2 * 0.375 * b * b * Pi * B.shape(Field::torsion, j, x, 0);
        }
        for (int j = 0; j < blade.count(Field::flap); ++j) {
          const int J = blade.offset(Field::flap) + j;
          const double Wj = B.shape(Field::flap, j, x, 0);
          extra(I, J) -= wq * prb2 * 0.5 * b * Pi * Wj;  // R_phi = -M_am, M_am has +(b/2) w_ddot
          extra(J, I) -= wq * prb2 * 0.5 * b * Pi * Wj;  // R_w = -L_am, L_am has +(b/2) phi_ddot
        }
      }
      for (int i = 0; i < blade.count(Field::flap); ++i) {
        const int I = blade.offset(Field::flap) + i;
        const double Wi = B.shape(Field::flap, i, x, 0);
        for (int j = 0; j < blade.count(Field::flap); ++j) {
          const int J = blade.offset(Field::flap) + j;
          extra(I, J) += wq * prb2 * Wi * B.shape(Field::flap, j, x, 0);
        }
      }
    }
    a.mass += extra;
    t.mass += extra;
    std::printf("added the noncirculatory apparent mass, pi rho b^2 = %.6e\n", prb2);
  }
  print("M", t.mass);
  print("C structural", s.damping);
  print("C aero", a.damping);
  print("K structural", s.stiffness);
  print("K aero", a.stiffness);

  const std::vector<HoverMode> modes = linear_modes(blade, t);
  for (const HoverMode& m : modes) {
    const std::complex<double> sv = m.exponent;
    if (sv.imag() <= 0) continue;
    const Eigen::VectorXcd& x = m.shape;
    const double w = sv.imag();
    std::printf("\nmode %s  s = %+.6f %+.6fi  shape:", m.label.c_str(), sv.real(), sv.imag());
    for (int i = 0; i < n; ++i) std::printf(" (%+.4f%+.4fi)", x[i].real(), x[i].imag());
    std::printf("\n");
    const double mm = (x.adjoint() * t.mass * x)(0).real();
    const Eigen::MatrixXd Cskew = 0.5 * (t.damping - t.damping.transpose());
    const double cg = (x.adjoint() * Cskew * x)(0).imag();
    const double denom = 2 * w * mm + cg;
    // entry contributions to sigma: -(omega Re(conj(x_i) C_ij x_j) + Im(conj(x_i) K_ij x_j)) / denom.
    // (Summing over all (i, j) of the full C and K gives exactly the symmetric/skew split above.)
    double total = 0;
    for (int part = 0; part < 2; ++part) {
      const Tangents& T = part == 0 ? s : a;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const std::complex<double> xc = std::conj(x[i]) * x[j];
          const double dc = -w * (xc * T.damping(i, j)).real() / denom;
          const double dk = -(xc * T.stiffness(i, j)).imag() / denom;
          total += dc + dk;
          if (std::abs(dc) > 1e-4 * std::abs(sv.real()) + 1e-7 || std::abs(dk) > 1e-4 * std::abs(sv.real()) + 1e-7)
            std::printf("  %s (%d,%d): from C %+.6f, from K %+.6f\n", part == 0 ? "struct" : "aero  ", i, j, dc, dk);
        }
    }
    std::printf("  sum of contributions %+.6f (sigma %+.6f)\n", total, sv.real());
  }
  return 0;
}
