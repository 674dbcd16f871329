// Harmonic balance + trim in one Newton system, and Floquet about the periodic orbit. See rotor/analysis/forward.hpp and
// docs/forward_flight.md.
#include "rotor/analysis/forward.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <boost/numeric/odeint.hpp>

#include "../two_pi.hpp"

namespace rotor {

namespace {

// Trim variables, in this order, in the Newton unknowns (those that are free) and in Controls::v.
enum Var { kTheta0 = 0, kTheta1c, kTheta1s, kAlpha, kLambda, kVars };

struct Controls {
  double v[kVars] = {0, 0, 0, 0, 0};
};

// The operating point of controls c at advance ratio mu (no inflow gradient, full airloads).
OperatingPoint operating_point(const Controls& c, double mu) {
  OperatingPoint op;
  op.collective = c.v[kTheta0];
  op.theta_1c = c.v[kTheta1c], op.theta_1s = c.v[kTheta1s];
  op.inflow = c.v[kLambda];
  op.advance_ratio = mu;
  op.shaft_angle = c.v[kAlpha];
  return op;
}

// Fourier basis phi_c(psi) and its psi-derivatives: c = 0 constant, 2h-1 cos h psi, 2h sin h psi.
void basis(int H, double psi, Eigen::VectorXd& f, Eigen::VectorXd& fd, Eigen::VectorXd& fdd) {
  const int nb = 2 * H + 1;
  f.resize(nb), fd.resize(nb), fdd.resize(nb);
  f[0] = 1, fd[0] = 0, fdd[0] = 0;
  for (int h = 1; h <= H; ++h) {
    const double c = std::cos(h * psi), s = std::sin(h * psi);
    f[2 * h - 1] = c, fd[2 * h - 1] = -h * s, fdd[2 * h - 1] = -h * h * c;
    f[2 * h] = s, fd[2 * h] = h * c, fdd[2 * h] = -h * h * s;
  }
}

// Everything the Newton system needs at one iterate.
struct Problem {
  const BladeSystem& blade;
  const ForwardOptions& opt;
  int n, H, nb, Ns, Na;
  std::vector<double> psi;
  std::vector<Eigen::VectorXd> f, fd, fdd;
  std::vector<int> free;  // trim variables among the unknowns
  // trim equations: which ones
  bool propulsive = false, wind = false, thrust_eq = false, moments = false, flapping = false, inflow_eq = false;
  double ct_target = 0, cw = 0, drag_area = 0, mu = 0, kappa = 1;
  double induced = 1;  // 0 for aero.inflow: none (no induced inflow in the inflow equation)
  Eigen::RowVectorXd tip_flap;  // tip flap deflection per coordinate

  Problem(const BladeSystem& b, const ForwardOptions& o) : blade(b), opt(o) {}

  // Per-sample state from the coefficient matrix A (n x nb).
  void state(const Eigen::MatrixXd& A, int k, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const {
    q = A * f[k], qd = A * fd[k], qdd = A * fdd[k];
  }

  // Projected residual (Fourier coefficients of Q, n*nb) and the steady hub loads (hub frame, per blade:
  // F_X aft, F_Y, F_Z, M_X, M_Y, M_Z) at controls c; with the exact Jacobians in the coefficients (J, Jhub) and
  // in the blade inputs theta_0, theta_1c, theta_1s, lambda (Jc: Na x 4, Jhubc: 6 x 4) when asked.
  void evaluate(const Eigen::MatrixXd& A, const Controls& c, Eigen::VectorXd& R, Eigen::Matrix<double, 6, 1>& hub,
                Eigen::MatrixXd* J, Eigen::MatrixXd* Jhub, Eigen::MatrixXd* Jc = nullptr,
                Eigen::MatrixXd* Jhubc = nullptr) {
    const OperatingPoint op = operating_point(c, mu);
    R.setZero(Na);
    hub.setZero();
    if (J) J->setZero(Na, Na);
    if (Jhub) Jhub->setZero(6, Na);
    if (Jc) Jc->setZero(Na, 4);
    if (Jhubc) Jhubc->setZero(6, 4);
    const LinearizeRequest request{.tangents = J != nullptr,
                                   .hub = true,
                                   .hub_tangents = Jhub != nullptr,
                                   .inputs = Jc != nullptr || Jhubc != nullptr};
    // blade inputs of the trim variables theta_0, theta_1c, theta_1s, lambda
    constexpr int kIn[4] = {BladeSystem::kInputTheta0, BladeSystem::kInputTheta1c, BladeSystem::kInputTheta1s,
                            BladeSystem::kInputLambda0};
    Eigen::VectorXd q, qd, qdd;
    for (int k = 0; k < Ns; ++k) {
      state(A, k, q, qd, qdd);
      const Linearization l = blade.linearize(op, psi[k], q, qd, qdd, request);
      const double cp = std::cos(psi[k]), sp = std::sin(psi[k]);
      // rotating (E1 radial, E2 direction of rotation) -> hub frame (X aft at psi = 0), per Ns samples
      Eigen::Matrix<double, 6, 6> Rot = Eigen::Matrix<double, 6, 6>::Zero();
      Rot(0, 0) = cp, Rot(0, 1) = -sp, Rot(1, 0) = sp, Rot(1, 1) = cp, Rot(2, 2) = 1;
      Rot(3, 3) = cp, Rot(3, 4) = -sp, Rot(4, 3) = sp, Rot(4, 4) = cp, Rot(5, 5) = 1;
      const Eigen::Matrix<double, 6, 6> RN = Rot / Ns;
      hub += RN * l.hub;
      for (int cidx = 0; cidx < nb; ++cidx)
        R.segment(cidx * n, n) += (cidx == 0 ? 1.0 : 2.0) / Ns * f[k][cidx] * l.residual;
      if (J) {
        const Tangents& t = l.tangents;
        for (int cc = 0; cc < nb; ++cc) {
          const Eigen::MatrixXd D = t.stiffness * f[k][cc] + t.damping * fd[k][cc] + t.mass * fdd[k][cc];
          for (int r = 0; r < nb; ++r)
            J->block(r * n, cc * n, n, n) += ((r == 0 ? 1.0 : 2.0) / Ns * f[k][r]) * D;
        }
      }
      if (Jhub) {
        const Tangents& t = l.hub_tangents;
        for (int cc = 0; cc < nb; ++cc)
          Jhub->middleCols(cc * n, n) += RN * (t.stiffness * f[k][cc] + t.damping * fd[k][cc] + t.mass * fdd[k][cc]);
      }
      for (int i = 0; i < 4; ++i) {
        if (Jc)
          for (int r = 0; r < nb; ++r)
            Jc->block(r * n, i, n, 1) += ((r == 0 ? 1.0 : 2.0) / Ns * f[k][r]) * l.residual_inputs.col(kIn[i]);
        if (Jhubc) Jhubc->col(i) += RN * l.hub_inputs.col(kIn[i]);
      }
    }
  }

  // Trim equations from the steady hub loads and the controls; `dE_dhub` (m x 6) and `dE_dc` (m x kVars) are
  // their explicit partial derivatives.
  Eigen::VectorXd trim_equations(const Eigen::MatrixXd& A, const Eigen::Matrix<double, 6, 1>& hub, const Controls& c,
                                 Eigen::MatrixXd& dE_dhub, Eigen::MatrixXd& dE_dc, Eigen::MatrixXd& dE_dA) const {
    const int m = static_cast<int>(free.size());
    Eigen::VectorXd E = Eigen::VectorXd::Zero(m);
    dE_dhub.setZero(m, 6);
    dE_dc.setZero(m, kVars);
    dE_dA.setZero(m, Na);
    const double al = c.v[kAlpha], lam = c.v[kLambda];
    const double T = hub[2], Hf = hub[0];  // per-blade means; coefficient = kappa * mean
    int r = 0;
    if (propulsive) {
      // vertical: C_T cos a + C_H sin a = C_W; horizontal: C_T sin a - C_H cos a = C_D, C_D = (1/2)(mu/cos a)^2 f.
      const double ca = std::cos(al), sa = std::sin(al);
      E[r] = T * ca + Hf * sa - cw / kappa;
      dE_dhub(r, 2) = ca, dE_dhub(r, 0) = sa, dE_dc(r, kAlpha) = -T * sa + Hf * ca;
      ++r;
      const double cd = 0.5 * mu * mu / (ca * ca) * drag_area;
      E[r] = T * sa - Hf * ca - cd / kappa;
      dE_dhub(r, 2) = sa, dE_dhub(r, 0) = -ca;
      dE_dc(r, kAlpha) = T * ca + Hf * sa - (mu * mu * drag_area * sa / (ca * ca * ca)) / kappa;
      ++r;
    }
    if (thrust_eq) {
      E[r] = T - ct_target / kappa;
      dE_dhub(r, 2) = 1;
      ++r;
    }
    if (moments) {
      E[r] = hub[3], dE_dhub(r, 3) = 1, ++r;
      E[r] = hub[4], dE_dhub(r, 4) = 1, ++r;
    }
    if (flapping) {
      // 1/rev tip flap: cos and sin coefficients
      E[r] = tip_flap.dot(A.col(1));
      dE_dA.block(r, 1 * n, 1, n) = tip_flap;
      ++r;
      E[r] = tip_flap.dot(A.col(2));
      dE_dA.block(r, 2 * n, 1, n) = tip_flap;
      ++r;
    }
    if (inflow_eq) {
      // lambda = mu tan a + C_T / (2 sqrt(mu^2 + lambda^2))
      const double V = std::sqrt(mu * mu + lam * lam);
      const double ct = kappa * T;
      const bool in = induced > 0;  // aero.inflow: none has lambda = mu tan a (and V may vanish)
      E[r] = lam - mu * std::tan(al) - (in ? ct / (2 * V) : 0.0);
      dE_dhub(r, 2) = in ? -kappa / (2 * V) : 0.0;
      dE_dc(r, kLambda) = 1 + (in ? ct * lam / (2 * V * V * V) : 0.0);
      dE_dc(r, kAlpha) = -mu / (std::cos(al) * std::cos(al));
      ++r;
    }
    return E;
  }
};

Controls initial_controls(const Model& m, double mu, double sigma_a, double ct) {
  Controls c;
  const Flight& fl = m.flight;
  // The twist as the line tw_offset + tw x (exact for a linear twist; a twist column's chord through its ends).
  const auto [tw_offset, tw] = linear_twist(m.blade);
  const double gamma = m.rotor.lock_number;
  const double nu = m.blade.flap_frequency.value_or(1.0);
  double alpha = fl.shaft_angle.value_or(0.0);
  if (fl.trim == Trim::propulsive && !fl.shaft_angle) {
    const double cd = 0.5 * mu * mu * fl.flat_plate_area.value_or(0.0);
    alpha = std::atan2(cd, std::max(ct, 1e-6));
  }
  double lam = m.aero.inflow == Inflow::prescribed ? m.aero.inflow_ratio.value_or(0.0) : std::sqrt(std::abs(ct) / 2);
  if (m.aero.inflow != Inflow::prescribed)
    for (int it = 0; it < 50; ++it) lam = mu * std::tan(alpha) + ct / (2 * std::sqrt(mu * mu + lam * lam + 1e-12));
  // cases.md §6 with zero flapping: C_T/(sigma a) = (1/2)[th0 (1/3 + mu^2/2) + tw (1 + mu^2)/4 + mu th1s/2 - lam/2],
  // th1s = -[(8/3) mu th0 + 2 mu tw - 2 mu lam]/(1 + 3 mu^2/2).
  const double d = 1 + 1.5 * mu * mu;
  const double a0 = (1.0 / 3 + mu * mu / 2) - mu / 2 * (8.0 / 3 * mu) / d;
  const double rest = tw * (1 + mu * mu) / 4 - lam / 2 - mu / 2 * (2 * mu * tw - 2 * mu * lam) / d;
  double th0 = (2 * ct / sigma_a - rest) / a0;
  double th1s = -(8.0 / 3 * mu * th0 + 2 * mu * tw - 2 * mu * lam) / d;
  const double beta0 = gamma / (8 * nu * nu) * (th0 * (1 + mu * mu) + tw * (0.8 + 2 * mu * mu / 3) + 4.0 / 3 * mu * th1s -
                                                4.0 / 3 * lam);
  double th1c = 4.0 / 3 * mu * beta0 / (1 + mu * mu / 2);
  th0 -= tw_offset;  // the control pitch at x = 0 under the twist's offset
  if (fl.trim == Trim::none) {
    if (fl.collective) th0 = *fl.collective;
    th1c = fl.theta_1c.value_or(0.0);
    th1s = fl.theta_1s.value_or(0.0);
  } else {
    if (fl.collective) th0 = *fl.collective;
    if (fl.theta_1c) th1c = *fl.theta_1c;
    if (fl.theta_1s) th1s = *fl.theta_1s;
  }
  c.v[kTheta0] = std::clamp(th0, -1.0, 1.0);
  c.v[kTheta1c] = std::clamp(th1c, -0.5, 0.5);
  c.v[kTheta1s] = std::clamp(th1s, -0.5, 0.5);
  c.v[kAlpha] = alpha;
  c.v[kLambda] = lam;
  return c;
}

}  // namespace

Eigen::VectorXd ForwardSolution::q(double psi, int derivative) const {
  if (orbit) return orbit->at(psi, derivative);
  Eigen::VectorXd f, fd, fdd;
  basis(harmonics, psi, f, fd, fdd);
  return coefficients * (derivative == 0 ? f : derivative == 1 ? fd : fdd);
}

namespace {

// solve_forward (fixed == nullptr) or solve_response (controls, shaft angle and inflow held at *fixed).
// At advance ratio mu, from `start` (its harmonics and trim) when given, else from the closed-form rigid-blade trim.
// Sets up P (sizes, time samples of H harmonics, the trim unknowns and equations of the model's flight.trim, or
// none at the fixed controls) and returns the starting controls.
Controls configure(Problem& P, const BladeSystem& blade, const ForwardOptions& options, const TrimState* fixed,
                   double mu, int H) {
  const Model& m = blade.model();
  const Flight& fl = m.flight;
  P.n = blade.size();
  P.H = H;
  P.nb = 2 * P.H + 1;
  P.Ns = options.samples > 0 ? std::max(options.samples, P.nb) : 4 * P.H + 6;
  P.Na = P.n * P.nb;
  P.mu = mu;
  const double sigma_a = m.rotor.solidity * m.rotor.lift_slope;
  P.kappa = m.rotor.lock_number > 0 ? 3.0 * sigma_a / m.rotor.lock_number : 1.0;
  for (int k = 0; k < P.Ns; ++k) {
    P.psi.push_back(kTwoPi * k / P.Ns);
    Eigen::VectorXd f, fd, fdd;
    basis(P.H, P.psi.back(), f, fd, fdd);
    P.f.push_back(f), P.fd.push_back(fd), P.fdd.push_back(fdd);
  }
  P.tip_flap = Eigen::RowVectorXd::Zero(P.n);
  for (int j = 0; j < P.n; ++j) P.tip_flap[j] = blade.tip(Eigen::VectorXd::Unit(P.n, j))[1];

  // Every inflow model but prescribed solves lambda with the trim: uniform momentum inflow (also the steady state
  // of the dynamic models, whose perturbations live in rotor/rotor/multiblade.hpp), or lambda = mu tan(alpha) for none.
  const bool uniform = m.aero.inflow != Inflow::prescribed;
  P.induced = m.aero.inflow == Inflow::none ? 0.0 : 1.0;
  double ct_estimate = 0;
  switch (fixed ? Trim::none : fl.trim) {
    case Trim::propulsive:
      P.propulsive = true;
      P.cw = fl.weight_coefficient.value_or(0.0) * m.rotor.solidity;
      P.drag_area = fl.flat_plate_area.value_or(0.0);
      P.free = {kTheta0, kTheta1c, kTheta1s, kAlpha};
      ct_estimate = P.cw;
      break;
    case Trim::wind_tunnel:
      P.thrust_eq = true;
      P.ct_target = fl.thrust_coefficient.value_or(0.0);
      P.free = {kTheta0, kTheta1c, kTheta1s};
      ct_estimate = P.ct_target;
      break;
    case Trim::none:
      if (fl.thrust_coefficient) {
        P.thrust_eq = true;
        P.ct_target = *fl.thrust_coefficient;
        P.free = {kTheta0};
        ct_estimate = P.ct_target;
      } else {
        ct_estimate = 0;
      }
      break;
  }
  if (fl.trim != Trim::none && !fixed) {
    (fl.moment_target == MomentTarget::zero_flapping ? P.flapping : P.moments) = true;
  }
  if (uniform && !fixed) {
    P.inflow_eq = true;
    P.free.push_back(kLambda);
  }
  Controls c = initial_controls(m, mu, sigma_a, ct_estimate);
  if (fixed) {
    P.thrust_eq = false;
    P.free.clear();
    c.v[kTheta0] = fixed->theta_0, c.v[kTheta1c] = fixed->theta_1c, c.v[kTheta1s] = fixed->theta_1s;
    c.v[kAlpha] = fixed->shaft_angle, c.v[kLambda] = fixed->inflow;
  } else if (fl.trim == Trim::none && !fl.thrust_coefficient && uniform) {
    // fixed controls: inflow estimate from the blade-element thrust at these controls
    const double th = c.v[kTheta0], mu = P.mu;
    const std::array<double, 2> tw_line = linear_twist(m.blade);
    double lam = 0.05;
    for (int it = 0; it < 100; ++it) {
      const double ct = sigma_a / 2 * ((th + tw_line[0]) * (1.0 / 3 + mu * mu / 2) + tw_line[1] * (1 + mu * mu) / 4 +
                                       mu * c.v[kTheta1s] / 2 - lam / 2);
      lam = 0.5 * lam + 0.5 * (mu * std::tan(c.v[kAlpha]) + ct / (2 * std::sqrt(mu * mu + lam * lam + 1e-12)));
    }
    c.v[kLambda] = lam;
  }
  return c;
}

// The Newton unknowns z: the Fourier coefficients (column by column) and the free trim variables.
void unpack_state(const Problem& P, const Eigen::VectorXd& z, Eigen::MatrixXd& Am, Controls& cm) {
  for (int cc = 0; cc < P.nb; ++cc) Am.col(cc) = z.segment(cc * P.n, P.n);
  for (std::size_t i = 0; i < P.free.size(); ++i) cm.v[P.free[i]] = z[P.Na + static_cast<int>(i)];
}
Eigen::VectorXd pack_state(const Problem& P, const Eigen::MatrixXd& Am, const Controls& cm) {
  const int nt = static_cast<int>(P.free.size());
  Eigen::VectorXd z(P.Na + nt);
  for (int cc = 0; cc < P.nb; ++cc) z.segment(cc * P.n, P.n) = Am.col(cc);
  for (int i = 0; i < nt; ++i) z[P.Na + i] = cm.v[P.free[i]];
  return z;
}

// The Newton system F(z) = (harmonic residuals, trim equations) at z (the trim variables that are not free taken
// from `base`), and optionally its exact Jacobian. `dE_dhub`, when given, receives the trim equations' derivative
// in the steady hub loads (nt x 6).
void newton_system(Problem& P, const Controls& base, const Eigen::VectorXd& z, Eigen::VectorXd& F,
                   Eigen::MatrixXd* Jac, Eigen::MatrixXd* dE_dhub = nullptr) {
  const int nt = static_cast<int>(P.free.size());
  const int N = P.Na + nt;
  Eigen::MatrixXd Am(P.n, P.nb);
  Controls cm = base;
  unpack_state(P, z, Am, cm);
  Eigen::VectorXd R;
  Eigen::Matrix<double, 6, 1> hub;
  Eigen::MatrixXd J, Jh, Jc, Jhc;
  P.evaluate(Am, cm, R, hub, Jac ? &J : nullptr, Jac ? &Jh : nullptr, Jac ? &Jc : nullptr, Jac ? &Jhc : nullptr);
  Eigen::MatrixXd dEh, dEc, dEA;
  const Eigen::VectorXd E = P.trim_equations(Am, hub, cm, dEh, dEc, dEA);
  if (dE_dhub) *dE_dhub = dEh;
  F.resize(N);
  F << R, E;
  if (!Jac) return;
  Jac->setZero(N, N);
  Jac->topLeftCorner(P.Na, P.Na) = J;
  Jac->bottomLeftCorner(nt, P.Na) = dEh * Jh + dEA;
  // Control and inflow columns: exact derivatives of (R, hub) in the blade inputs (theta_0, theta_1c, theta_1s
  // and lambda enter the station setup); the shaft angle enters the trim equations only.
  for (int i = 0; i < nt; ++i) {
    const int var = P.free[i];
    Eigen::VectorXd dR = Eigen::VectorXd::Zero(P.Na);
    Eigen::Matrix<double, 6, 1> dhub = Eigen::Matrix<double, 6, 1>::Zero();
    if (var != kAlpha) {
      const int col = var == kLambda ? 3 : var;  // kTheta0, kTheta1c, kTheta1s are 0, 1, 2
      dR = Jc.col(col);
      dhub = Jhc.col(col);
    }
    Jac->block(0, P.Na + i, P.Na, 1) = dR;
    Jac->block(P.Na, P.Na + i, nt, 1) = dEh * dhub + dEc.col(var);
  }
}

ForwardSolution solve(const BladeSystem& blade, const ForwardOptions& options, const TrimState* fixed, double mu,
                      const ForwardSolution* start) {
  ForwardSolution out;
  Problem P(blade, options);
  Controls c = configure(P, blade, options, fixed, mu, blade.model().analysis.harmonics);
  const int nt = static_cast<int>(P.free.size());
  const int N = P.Na + nt;

  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(P.n, P.nb);
  if (start && start->coefficients.rows() == P.n && start->coefficients.cols() == P.nb) {
    A = start->coefficients;
    c.v[kTheta0] = start->trim.theta_0, c.v[kTheta1c] = start->trim.theta_1c, c.v[kTheta1s] = start->trim.theta_1s;
    c.v[kAlpha] = start->trim.shaft_angle, c.v[kLambda] = start->trim.inflow;
  }
  auto unpack = [&](const Eigen::VectorXd& z, Eigen::MatrixXd& Am, Controls& cm) { unpack_state(P, z, Am, cm); };
  auto pack = [&](const Eigen::MatrixXd& Am, const Controls& cm) { return pack_state(P, Am, cm); };
  // F(z), and optionally its Jacobian.
  auto system = [&](const Eigen::VectorXd& z, Eigen::VectorXd& F, Eigen::MatrixXd* Jac) {
    newton_system(P, c, z, F, Jac);
  };

  Eigen::VectorXd z = pack(A, c), F;
  system(z, F, nullptr);
  double norm = F.norm();
  SolveStatus status = std::isfinite(norm) ? SolveStatus::max_iterations : SolveStatus::non_finite;
  for (int it = 0; it < options.max_newton && status != SolveStatus::non_finite; ++it) {
    if (norm <= options.tolerance) {
      status = SolveStatus::converged;
      break;
    }
    Eigen::MatrixXd Jac;
    system(z, F, &Jac);
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(Jac);
    // Numerically singular (e.g. a coordinate without any stiffness): the step would be huge or not finite and
    // the line search would spend every iteration on it. Healthy trims have rcond >= 1e-8, this one ~1e-22.
    if (!(lu.rcond() > N * std::numeric_limits<double>::epsilon())) {
      status = SolveStatus::singular_jacobian;
      break;
    }
    const Eigen::VectorXd dz = -lu.solve(F);
    if (!dz.allFinite()) {
      status = std::abs(lu.determinant()) == 0.0 ? SolveStatus::singular_jacobian : SolveStatus::non_finite;
      break;
    }
    double step = 1.0, nn = 0;
    Eigen::VectorXd zn, Fn;
    for (int ls = 0; ls <= 12; ++ls, step *= 0.5) {
      zn = z + step * dz;
      system(zn, Fn, nullptr);
      nn = Fn.norm();
      if (std::isfinite(nn) && nn < norm) break;
    }
    if (!std::isfinite(nn)) {
      status = SolveStatus::non_finite;
      break;
    }
    z = zn, F = Fn, norm = nn;
    ++out.iterations;
    out.history.push_back(norm);
  }
  if (status == SolveStatus::max_iterations && norm <= options.tolerance) status = SolveStatus::converged;

  unpack(z, A, c);
  Eigen::VectorXd R;
  Eigen::Matrix<double, 6, 1> hub;
  P.evaluate(A, c, R, hub, nullptr, nullptr);
  out.status = status;
  out.harmonics = P.H;
  out.coefficients = A;
  out.trim = {c.v[kTheta0], c.v[kTheta1c], c.v[kTheta1s], c.v[kAlpha], c.v[kLambda]};
  out.operating_point = operating_point(c, P.mu);
  out.thrust_coefficient = P.kappa * hub[2];
  out.h_force = P.kappa * hub[0];
  out.side_force = P.kappa * hub[1];
  out.roll_moment = P.kappa * hub[3];
  out.pitch_moment = P.kappa * hub[4];
  out.residual = norm;
  if (status != SolveStatus::converged)
    out.message = std::string(fixed ? "harmonic balance at fixed controls: " : "harmonic balance and trim: ") + to_string(status) + " after " +
                  std::to_string(out.iterations) + " Newton iterations";
  return out;
}

}  // namespace

std::string fmt_continuation(double reached) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "; continuation in the advance ratio reached only mu = %.4g", reached);
  return buf;
}

// Newton from the closed-form start; if that fails, continuation in the advance ratio (mu/4, mu/2, 3mu/4, mu, each
// started from the previous solution; every step halved again, down to mu/64, where one does not converge). The
// path depends only on the point itself, so sweeps stay independent of their thread count.
ForwardSolution continued(const BladeSystem& blade, const ForwardOptions& options, const TrimState* fixed) {
  const double mu = blade.model().flight.advance_ratio;
  ForwardSolution direct = solve(blade, options, fixed, mu, nullptr);
  if (direct.status == SolveStatus::converged || mu == 0.0) return direct;
  // Steps from a converged neighbour converge in a few iterations: cap them so a fold is found quickly.
  ForwardOptions step_options = options;
  step_options.max_newton = std::min(options.max_newton, 12);
  ForwardSolution last = solve(blade, step_options, fixed, 0.0, nullptr);
  if (last.status != SolveStatus::converged) return direct;
  double at = 0.0, step = mu / 4;
  int total = direct.iterations + last.iterations;
  while (at < mu && step >= mu / 64) {
    const double next = std::min(mu, at + step);
    ForwardSolution s = solve(blade, step_options, fixed, next, &last);
    total += s.iterations;
    if (s.status == SolveStatus::converged) {
      last = std::move(s), at = next;
    } else {
      step /= 2;
    }
  }
  if (at < mu) {
    direct.message += fmt_continuation(at);
    return direct;
  }
  last.iterations = total;
  return last;
}

std::string forward_model_error(const Model& m) {
  if (m.blade.structural_loss_factor && *m.blade.structural_loss_factor != 0.0)
    return model_error(m, "blade.structural_loss_factor",
                       "a hysteretic loss factor K(1 + i g) is defined only for the hover eigenanalysis (frequency "
                       "domain); the forward-flight response, Floquet and multiblade analyses are in the time domain: "
                       "use blade.structural_damping (viscous) there")
        .what();
  return {};
}

ForwardSolution solve_forward(const BladeSystem& blade, const ForwardOptions& options) {
  if (const std::string e = forward_model_error(blade.model()); !e.empty()) throw ModelError(e);
  return continued(blade, options, nullptr);
}

ForwardSolution solve_response(const BladeSystem& blade, const TrimState& controls, const ForwardOptions& options) {
  if (const std::string e = forward_model_error(blade.model()); !e.empty()) throw ModelError(e);
  return continued(blade, options, &controls);
}

SolvedKeys forward_solved_keys(const Model& m) {
  // The trim unknowns of solve() (Problem::free) other than the inflow, which no model key sets when it is solved.
  switch (m.flight.trim) {
    case Trim::propulsive:
      return {{"flight.collective", "flight.theta_1c", "flight.theta_1s", "flight.shaft_angle"},
              "flight.trim: propulsive"};
    case Trim::wind_tunnel:
      return {{"flight.collective", "flight.theta_1c", "flight.theta_1s"}, "flight.trim: wind_tunnel"};
    case Trim::none:
      if (m.flight.thrust_coefficient) return {{"flight.collective"}, "the trim to flight.thrust_coefficient"};
      return {};
  }
  return {};
}

ForwardSolution solve_trimmed(const BladeSystem& blade, const ForwardOptions& options, ForwardSolution* trim_solution) {
  const Model& m = blade.model();
  if (m.flight.trim_fields == TrimFields::all || m.flight.trim == Trim::none) return solve_forward(blade, options);
  Model flap = m;
  flap.blade.modes.lag = 0;
  flap.blade.modes.torsion = 0;
  BladeSystem flap_blade(flap, blade.options());
  ForwardSolution t = solve_forward(flap_blade, options);
  if (trim_solution) *trim_solution = t;
  if (t.status != SolveStatus::converged) {
    t.message = "flap-only trim: " + t.message;
    return t;
  }
  ForwardSolution r = solve_response(blade, t.trim, options);
  r.iterations += t.iterations;
  return r;
}

FloquetResult forward_floquet(const BladeSystem& blade, const ForwardSolution& sol, const ForwardOptions& options) {
  const bool switches = actuation_switches(blade.model());
  if (sol.orbit || switches) {
    // Smart springs switching (issue #13): the coefficients jump at the switching azimuths and repeat only after
    // the least common period 2 pi q of the rotor and the actuation; the integrator's steps end at every switch and
    // the tangents are evaluated at its own azimuths (an interpolant would smear the jumps). Steps per rev kept.
    // About a shooting orbit: q and q' from the orbit's Hermite interpolant, q'' from the equations themselves (one
    // Newton correction on Q(psi, q, q', q'') = 0 from the interpolated q''), over the orbit's period.
    const int revs = actuation_period_revs(blade.model());
    FloquetOptions fo = options.floquet;
    fo.period = sol.orbit ? sol.period : kTwoPi * revs;
    fo.steps = options.floquet.steps * static_cast<int>(std::lround(fo.period / kTwoPi));
    if (switches) fo.switches = switching_azimuths(blade.model(), sol.operating_point.blade);
    const PeriodicCoefficients sys = [&](double psi, Eigen::MatrixXd& M, Eigen::MatrixXd& C, Eigen::MatrixXd& K) {
      const Eigen::VectorXd q = sol.q(psi, 0), qd = sol.q(psi, 1);
      Eigen::VectorXd qdd = sol.q(psi, 2);
      if (sol.orbit) {
        const Linearization l = blade.linearize(sol.operating_point, psi, q, qd, qdd,
                                                {.tangents = true, .hub = false, .hub_tangents = false, .inputs = false});
        qdd -= l.tangents.mass.partialPivLu().solve(l.residual);
      }
      Tangents t = blade.tangents(sol.operating_point, psi, q, qd, qdd);
      M = std::move(t.mass), C = std::move(t.damping), K = std::move(t.stiffness);
    };
    return floquet(sys, layout_of(blade), fo);
  }
  if (blade.model().aero.reversed_flow) {
    // With the reversed-flow region the tangents are only once continuously differentiable in psi (where its
    // boundary enters or leaves the span), so a trigonometric interpolant of samples would converge slowly:
    // the integrator gets the tangents about the periodic solution at each of its azimuths.
    const PeriodicCoefficients sys = [&](double psi, Eigen::MatrixXd& M, Eigen::MatrixXd& C, Eigen::MatrixXd& K) {
      Tangents t = blade.tangents(sol.operating_point, psi, sol.q(psi, 0), sol.q(psi, 1), sol.q(psi, 2));
      M = std::move(t.mass), C = std::move(t.damping), K = std::move(t.stiffness);
    };
    return floquet(sys, layout_of(blade), options.floquet);
  }
  const int P = std::max(options.floquet_samples, 4 * sol.harmonics + 6);
  std::vector<Eigen::MatrixXd> Ms, Cs, Ks;
  for (int j = 0; j < P; ++j) {
    const double psi = kTwoPi * j / P;
    const Tangents t = blade.tangents(sol.operating_point, psi, sol.q(psi, 0), sol.q(psi, 1), sol.q(psi, 2));
    Ms.push_back(t.mass), Cs.push_back(t.damping), Ks.push_back(t.stiffness);
  }
  const PeriodicMatrix Mi(Ms), Ci(Cs), Ki(Ks);
  const PeriodicCoefficients sys = [&](double psi, Eigen::MatrixXd& M, Eigen::MatrixXd& C, Eigen::MatrixXd& K) {
    M = Mi(psi), C = Ci(psi), K = Ki(psi);
  };
  return floquet(sys, layout_of(blade), options.floquet);
}

// ---------------------------------------------------------------------------------------------------------------
// Periodic orbit by shooting (docs/forward_flight.md §3a).

const char* to_string(OrbitMethod method) {
  return method == OrbitMethod::shooting ? "shooting" : "harmonic_balance";
}

Eigen::VectorXd TimeOrbit::at(double azimuth, int derivative) const {
  double t0 = std::fmod(azimuth, period);
  if (t0 < 0) t0 += period;
  const auto it = std::upper_bound(psi.begin(), psi.end(), t0);
  const int k = std::clamp(static_cast<int>(it - psi.begin()) - 1, 0, static_cast<int>(psi.size()) - 2);
  const double h = psi[k + 1] - psi[k], t = (t0 - psi[k]) / h;
  const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  // Quintic Hermite basis on [0, 1]: values (p0, v0, a0, p1, v1, a1) and their first and second derivatives in t.
  double b[6];
  if (derivative == 0) {
    b[0] = 1 - 10 * t3 + 15 * t4 - 6 * t5, b[1] = t - 6 * t3 + 8 * t4 - 3 * t5;
    b[2] = 0.5 * (t2 - 3 * t3 + 3 * t4 - t5), b[3] = 10 * t3 - 15 * t4 + 6 * t5;
    b[4] = -4 * t3 + 7 * t4 - 3 * t5, b[5] = 0.5 * (t3 - 2 * t4 + t5);
  } else if (derivative == 1) {
    b[0] = -30 * t2 + 60 * t3 - 30 * t4, b[1] = 1 - 18 * t2 + 32 * t3 - 15 * t4;
    b[2] = 0.5 * (2 * t - 9 * t2 + 12 * t3 - 5 * t4), b[3] = 30 * t2 - 60 * t3 + 30 * t4;
    b[4] = -12 * t2 + 28 * t3 - 15 * t4, b[5] = 0.5 * (3 * t2 - 8 * t3 + 5 * t4);
  } else {
    b[0] = -60 * t + 180 * t2 - 120 * t3, b[1] = -36 * t + 96 * t2 - 60 * t3;
    b[2] = 0.5 * (2 - 18 * t + 36 * t2 - 20 * t3), b[3] = 60 * t - 180 * t2 + 120 * t3;
    b[4] = -24 * t + 84 * t2 - 60 * t3, b[5] = 0.5 * (6 * t - 24 * t2 + 20 * t3);
  }
  const double scale = derivative == 0 ? 1.0 : derivative == 1 ? 1.0 / h : 1.0 / (h * h);
  return scale * (b[0] * q[k] + h * b[1] * qd[k] + h * h * b[2] * qdd_start[k] + b[3] * q[k + 1] +
                  h * b[4] * qd[k + 1] + h * h * b[5] * qdd_end[k]);
}

namespace {

namespace odeint = boost::numeric::odeint;
using OdeState = std::vector<double>;

// The integration grid over [0, T]: segment ends (0, the breakpoints modulo T, T) and the step nodes of each
// segment (its share of steps_per_2pi, at least one).
struct OrbitGrid {
  std::vector<double> nodes;      // psi_0 = 0 ... psi_N = T
  std::vector<double> seg_a, seg_b;  // per step: the segment it lies in
  std::vector<double> ends;       // segment ends, 0 ... T
};

OrbitGrid orbit_grid(double T, const std::vector<double>& breakpoints, int steps_per_2pi) {
  OrbitGrid g;
  g.ends = {0.0, T};
  for (double b : breakpoints) {
    double r = std::fmod(b, T);
    if (r < 0) r += T;
    g.ends.push_back(r);
  }
  std::sort(g.ends.begin(), g.ends.end());
  std::vector<double> u;
  for (double e : g.ends)
    if (u.empty() || e - u.back() > 1e-12 * T) u.push_back(e);
  u.back() = T;
  g.ends = u;
  g.nodes.push_back(0.0);
  for (std::size_t s = 0; s + 1 < g.ends.size(); ++s) {
    const double a = g.ends[s], b = g.ends[s + 1];
    const int m = std::max(1, static_cast<int>(std::ceil(steps_per_2pi * (b - a) / kTwoPi - 1e-9)));
    for (int j = 1; j <= m; ++j) {
      g.nodes.push_back(j == m ? b : a + (b - a) * j / m);
      g.seg_a.push_back(a), g.seg_b.push_back(b);
    }
  }
  return g;
}

// The azimuth at which to evaluate the coefficients for a stage at psi in the segment [a, b]: psi, moved inside
// by delta at the ends, so that a stage at an end sees the segment's own side of a jump.
double inside(double psi, double a, double b) {
  const double delta = std::min(1e-11 * std::max(1.0, b), 0.25 * (b - a));
  return std::clamp(psi, a + delta, b - delta);
}

// q'' from Q(psi, q, q', q'') = 0 (Newton on q'' with the mass tangent; the residual is affine in q'' for every
// scheme, so the second pass only confirms it), and the linearization at the solution.
Linearization accelerations(const BladeSystem& blade, const OperatingPoint& op, double psi, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd, Eigen::VectorXd& qdd, const LinearizeRequest& request) {
  const LinearizeRequest first{.tangents = true, .hub = false, .hub_tangents = false, .inputs = false};
  qdd = Eigen::VectorXd::Zero(q.size());
  Linearization l = blade.linearize(op, psi, q, qd, qdd, first);
  const double r0 = l.residual.norm();
  for (int it = 0; it < 4; ++it) {
    qdd -= l.tangents.mass.partialPivLu().solve(l.residual);
    l = blade.linearize(op, psi, q, qd, qdd, request);
    if (!(l.residual.norm() > 1e-13 * (1 + r0))) break;
  }
  return l;
}

// The shooting problem: unknowns x0 = (q(0), q'(0)) and the free trim variables; equations x(T) - x0 and the trim
// equations with the hub loads and the 1/rev coefficients of q averaged over the period.
struct Shooting {
  Problem& P;  // trim equations (H = 1: its A is n x 3, columns constant, cos psi, sin psi)
  const BladeSystem& blade;
  OrbitGrid grid;
  double T = kTwoPi;
  int n = 0, nx = 0, nq = 0;  // states 2n; quadratures 6 + 2n (hub loads, cos and sin coefficients of q)
  bool sens_u = false;  // control sensitivities (the trim has free variables)
  static constexpr int nu = 4;  // theta_0, theta_1c, theta_1s, lambda_0
  // offsets in the augmented state
  int oPhi = 0, oS = 0, oQ = 0, oQx = 0, oQu = 0, size = 0;

  Shooting(Problem& p, const BladeSystem& b, const ShootingOptions& so) : P(p), blade(b) {
    T = so.period;
    grid = orbit_grid(T, so.breakpoints, so.steps);
    n = blade.size(), nx = 2 * n, nq = 6 + 2 * n;
    sens_u = !P.free.empty();
    oPhi = nx, oS = oPhi + nx * nx, oQ = oS + (sens_u ? nx * nu : 0), oQx = oQ + nq, oQu = oQx + nq * nx;
    size = oQu + (sens_u ? nq * nu : 0);
  }

  // z' at psi in the segment [a, b].
  void rhs(const OperatingPoint& op, const OdeState& z, OdeState& dz, double psi, double a, double b) const {
    using Map = Eigen::Map<const Eigen::MatrixXd>;
    using MapW = Eigen::Map<Eigen::MatrixXd>;
    const double pc = inside(psi, a, b);
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(z.data(), n);
    const Eigen::VectorXd qd = Eigen::Map<const Eigen::VectorXd>(z.data() + n, n);
    Eigen::VectorXd qdd;
    const Linearization l =
        accelerations(blade, op, pc, q, qd, qdd, {.tangents = true, .hub = true, .hub_tangents = sens_u, .inputs = sens_u});
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(l.tangents.mass);
    const Tangents& t = l.tangents;
    const Tangents& ht = l.hub_tangents;
    dz.assign(z.size(), 0.0);
    Eigen::Map<Eigen::VectorXd>(dz.data(), n) = qd;
    Eigen::Map<Eigen::VectorXd>(dz.data() + n, n) = qdd;
    const double cp = std::cos(pc), sp = std::sin(pc);
    Eigen::Matrix<double, 6, 6> Rot = Eigen::Matrix<double, 6, 6>::Zero();
    Rot(0, 0) = cp, Rot(0, 1) = -sp, Rot(1, 0) = sp, Rot(1, 1) = cp, Rot(2, 2) = 1;
    Rot(3, 3) = cp, Rot(3, 4) = -sp, Rot(4, 3) = sp, Rot(4, 4) = cp, Rot(5, 5) = 1;
    Rot /= T;
    const double wc = 2 * cp / T, ws = 2 * sp / T;
    // quadratures
    Eigen::Map<Eigen::VectorXd> dQ(dz.data() + oQ, nq);
    dQ.head<6>() = Rot * l.hub;
    dQ.segment(6, n) = wc * q, dQ.segment(6 + n, n) = ws * q;
    // state-transition matrix
    const Map Phi(z.data() + oPhi, nx, nx);
    MapW dPhi(dz.data() + oPhi, nx, nx);
    const Eigen::MatrixXd G = -lu.solve(t.stiffness * Phi.topRows(n) + t.damping * Phi.bottomRows(n));
    dPhi.topRows(n) = Phi.bottomRows(n);
    dPhi.bottomRows(n) = G;
    MapW dQx(dz.data() + oQx, nq, nx);
    dQx.middleRows(6, n) = wc * Phi.topRows(n), dQx.middleRows(6 + n, n) = ws * Phi.topRows(n);
    if (!sens_u) return;  // no trim equations: the hub loads only for output, without tangents
    dQx.topRows(6) = Rot * (ht.stiffness * Phi.topRows(n) + ht.damping * Phi.bottomRows(n) + ht.mass * G);
    const Map S(z.data() + oS, nx, nu);
    MapW dS(dz.data() + oS, nx, nu);
    const Eigen::MatrixXd Ru = l.residual_inputs.leftCols(nu), Hu = l.hub_inputs.leftCols(nu);
    const Eigen::MatrixXd Gu = -lu.solve(t.stiffness * S.topRows(n) + t.damping * S.bottomRows(n) + Ru);
    dS.topRows(n) = S.bottomRows(n);
    dS.bottomRows(n) = Gu;
    MapW dQu(dz.data() + oQu, nq, nu);
    dQu.topRows(6) = Rot * (ht.stiffness * S.topRows(n) + ht.damping * S.bottomRows(n) + ht.mass * Gu + Hu);
    dQu.middleRows(6, n) = wc * S.topRows(n), dQu.middleRows(6 + n, n) = ws * S.topRows(n);
  }

  // Integrates over one period from x0 at the operating point; z holds the final augmented state. Nodes receive
  // the state at every grid node when given. False if a value turned non-finite.
  bool integrate(const OperatingPoint& op, const Eigen::VectorXd& x0, OdeState& z,
                 std::vector<Eigen::VectorXd>* nodes = nullptr) const {
    z.assign(size, 0.0);
    for (int i = 0; i < nx; ++i) z[i] = x0[i], z[oPhi + i * nx + i] = 1.0;
    odeint::runge_kutta_fehlberg78<OdeState> stepper;
    if (nodes) nodes->assign(1, x0);
    for (std::size_t k = 0; k + 1 < grid.nodes.size(); ++k) {
      const double a = grid.seg_a[k], b = grid.seg_b[k];
      auto f = [&](const OdeState& y, OdeState& dy, double psi) { rhs(op, y, dy, psi, a, b); };
      stepper.do_step(f, z, grid.nodes[k], grid.nodes[k + 1] - grid.nodes[k]);
      if (!std::isfinite(z[0]) || !std::isfinite(z[nx - 1])) return false;
      if (nodes) nodes->push_back(Eigen::Map<const Eigen::VectorXd>(z.data(), nx));
    }
    for (double v : z)
      if (!std::isfinite(v)) return false;
    return true;
  }
};

}  // namespace

ForwardSolution solve_periodic_orbit(const BladeSystem& blade, const ForwardSolution& start,
                                     const ShootingOptions& shooting, const ForwardOptions& options) {
  if (const std::string e = forward_model_error(blade.model()); !e.empty()) throw ModelError(e);
  const Model& m = blade.model();
  ForwardSolution out;
  out.method = OrbitMethod::shooting;
  out.period = shooting.period;
  // flight.trim_fields: flap: the response of the full blade at the flap-only trim's controls (start's).
  const bool fixed = m.flight.trim_fields == TrimFields::flap && m.flight.trim != Trim::none;
  Problem P(blade, options);
  Controls c = configure(P, blade, options, fixed ? &start.trim : nullptr, m.flight.advance_ratio, 1);
  c.v[kTheta0] = start.trim.theta_0, c.v[kTheta1c] = start.trim.theta_1c, c.v[kTheta1s] = start.trim.theta_1s;
  c.v[kAlpha] = start.trim.shaft_angle, c.v[kLambda] = start.trim.inflow;
  const Shooting S(P, blade, shooting);
  const int n = S.n, nx = S.nx, nt = static_cast<int>(P.free.size()), N = nx + nt;

  Eigen::VectorXd y(N);
  y.head(n) = start.q(0.0, 0), y.segment(n, n) = start.q(0.0, 1);
  for (int i = 0; i < nt; ++i) y[nx + i] = c.v[P.free[i]];
  auto controls_of = [&](const Eigen::VectorXd& v) {
    Controls cm = c;
    for (int i = 0; i < nt; ++i) cm.v[P.free[i]] = v[nx + i];
    return cm;
  };
  // F(y) and its Jacobian; false if the integration turned non-finite.
  OdeState z;
  Eigen::Matrix<double, 6, 1> hub;
  std::vector<Eigen::VectorXd> trial_nodes, nodes;  // states at the grid nodes of the last and the accepted iterate
  auto system = [&](const Eigen::VectorXd& v, Eigen::VectorXd& F, Eigen::MatrixXd* Jac) {
    const Controls cm = controls_of(v);
    const Eigen::VectorXd x0 = v.head(nx);
    if (!S.integrate(operating_point(cm, P.mu), x0, z, &trial_nodes)) return false;
    const Eigen::Map<const Eigen::VectorXd> xT(z.data(), nx);
    const Eigen::Map<const Eigen::VectorXd> Q(z.data() + S.oQ, S.nq);
    hub = Q.head<6>();
    Eigen::MatrixXd A3 = Eigen::MatrixXd::Zero(n, 3);
    A3.col(1) = Q.segment(6, n), A3.col(2) = Q.segment(6 + n, n);
    Eigen::MatrixXd dEh, dEc, dEA;
    const Eigen::VectorXd E = P.trim_equations(A3, hub, cm, dEh, dEc, dEA);
    F.resize(N);
    F << xT - x0, E;
    if (!Jac) return F.allFinite();
    const Eigen::Map<const Eigen::MatrixXd> Phi(z.data() + S.oPhi, nx, nx);
    const Eigen::Map<const Eigen::MatrixXd> Qx(z.data() + S.oQx, S.nq, nx);
    // dE/d(quadratures): hub loads, then the cos and sin coefficients (A3 columns 1 and 2)
    Eigen::MatrixXd dEQ(nt, S.nq);
    dEQ << dEh, dEA.middleCols(n, n), dEA.middleCols(2 * n, n);
    Jac->setZero(N, N);
    Jac->topLeftCorner(nx, nx) = Phi - Eigen::MatrixXd::Identity(nx, nx);
    Jac->bottomLeftCorner(nt, nx) = dEQ * Qx;
    if (nt > 0) {
      const Eigen::Map<const Eigen::MatrixXd> Su(z.data() + S.oS, nx, S.nu);
      const Eigen::Map<const Eigen::MatrixXd> Qu(z.data() + S.oQu, S.nq, S.nu);
      for (int i = 0; i < nt; ++i) {
        const int var = P.free[i];
        Jac->block(nx, nx + i, nt, 1) = dEc.col(var);
        if (var == kAlpha) continue;  // the shaft angle enters the trim equations only
        const int col = var == kLambda ? 3 : var;
        Jac->block(0, nx + i, nx, 1) = Su.col(col);
        Jac->block(nx, nx + i, nt, 1) += dEQ * Qu.col(col);
      }
    }
    return F.allFinite() && Jac->allFinite();
  };

  Eigen::VectorXd F;
  Eigen::MatrixXd Jac;
  bool finite = system(y, F, &Jac);
  double norm = finite ? F.norm() : HUGE_VAL;
  Eigen::Matrix<double, 6, 1> hub_accepted = hub;
  nodes = trial_nodes;
  SolveStatus status = finite ? SolveStatus::max_iterations : SolveStatus::non_finite;
  for (int it = 0; it < shooting.max_newton && status != SolveStatus::non_finite; ++it) {
    if (norm <= shooting.tolerance) {
      status = SolveStatus::converged;
      break;
    }
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Jac);
    // A multiplier at 1 (a neutral mode) makes the periodicity singular: the orbit is not isolated.
    if (!(lu.rcond() > N * std::numeric_limits<double>::epsilon())) {
      status = SolveStatus::singular_jacobian;
      break;
    }
    const Eigen::VectorXd dy = -lu.solve(F);
    double step = 1.0, nn = HUGE_VAL;
    Eigen::VectorXd yn, Fn;
    Eigen::MatrixXd Jn;
    for (int ls = 0; ls <= 12; ++ls, step *= 0.5) {
      yn = y + step * dy;
      if (system(yn, Fn, &Jn) && (nn = Fn.norm()) < norm) break;
      nn = HUGE_VAL;
    }
    if (!std::isfinite(nn)) {
      status = SolveStatus::non_finite;
      break;
    }
    y = yn, F = Fn, Jac = Jn, norm = nn, hub_accepted = hub, nodes = trial_nodes;
    ++out.iterations;
    out.history.push_back(norm);
  }
  if (status == SolveStatus::max_iterations && norm <= shooting.tolerance) status = SolveStatus::converged;
  out.status = status;
  out.residual = norm;
  c = controls_of(y);
  out.trim = {c.v[kTheta0], c.v[kTheta1c], c.v[kTheta1s], c.v[kAlpha], c.v[kLambda]};
  out.operating_point = operating_point(c, P.mu);
  if (status != SolveStatus::converged) {
    out.message = std::string("shooting") + (nt > 0 ? " and trim" : "") + ": " + to_string(status) + " after " +
                  std::to_string(out.iterations) + " Newton iterations";
    return out;
  }
  // The orbit (of the accepted iterate): states at the nodes, q'' at both ends of every step (its own side of a
  // breakpoint).
  hub = hub_accepted;
  auto orbit = std::make_shared<TimeOrbit>();
  orbit->period = S.T;
  orbit->psi = S.grid.nodes;
  const LinearizeRequest none{.tangents = true, .hub = false, .hub_tangents = false, .inputs = false};
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    orbit->q.push_back(nodes[k].head(n)), orbit->qd.push_back(nodes[k].tail(n));
    Eigen::VectorXd qdd;
    if (k + 1 < nodes.size()) {
      accelerations(blade, out.operating_point, inside(S.grid.nodes[k], S.grid.seg_a[k], S.grid.seg_b[k]),
                    orbit->q[k], orbit->qd[k], qdd, none);
      orbit->qdd_start.push_back(qdd);
    }
    if (k > 0) {
      const bool same = k + 1 < nodes.size() && S.grid.seg_a[k] == S.grid.seg_a[k - 1];
      if (same) {
        orbit->qdd_end.push_back(orbit->qdd_start.back());
      } else {
        accelerations(blade, out.operating_point, inside(S.grid.nodes[k], S.grid.seg_a[k - 1], S.grid.seg_b[k - 1]),
                      orbit->q[k], orbit->qd[k], qdd, none);
        orbit->qdd_end.push_back(qdd);
      }
    }
  }
  // the last node is the first one again (periodicity to the tolerance): close the interpolant exactly
  orbit->q.back() = orbit->q.front(), orbit->qd.back() = orbit->qd.front();
  out.orbit = orbit;
  // For output: the orbit's Fourier coefficients to H harmonics of psi (projections over the period).
  const int H = m.analysis.harmonics, nb = 2 * H + 1;
  const int samples = 16 * static_cast<int>(S.grid.nodes.size());
  out.harmonics = H;
  out.coefficients = Eigen::MatrixXd::Zero(n, nb);
  for (int j = 0; j < samples; ++j) {
    const double psi = S.T * (j + 0.5) / samples;
    Eigen::VectorXd f, fd, fdd;
    basis(H, psi, f, fd, fdd);
    const Eigen::VectorXd q = orbit->at(psi, 0);
    for (int cc = 0; cc < nb; ++cc) out.coefficients.col(cc) += (cc == 0 ? 1.0 : 2.0) / samples * f[cc] * q;
  }
  out.thrust_coefficient = P.kappa * hub[2];
  out.h_force = P.kappa * hub[0];
  out.side_force = P.kappa * hub[1];
  out.roll_moment = P.kappa * hub[3];
  out.pitch_moment = P.kappa * hub[4];
  return out;
}

ForwardSolution solve_orbit(const BladeSystem& blade, const ForwardOptions& options) {
  ForwardSolution hb = solve_trimmed(blade, options);
  if (!hb.ok() || !actuation_switches(blade.model())) return hb;
  ForwardSolution s = solve_periodic_orbit(blade, hb, shooting_options(blade.model()), options);
  s.iterations += hb.iterations;
  return s;
}

ShootingOptions shooting_options(const Model& m) {
  ShootingOptions so;
  so.period = kTwoPi * actuation_period_revs(m);
  if (actuation_switches(m)) so.breakpoints = switching_azimuths(m, 0);
  return so;
}

OrbitVerification verify_periodic_orbit(const BladeSystem& blade, const ForwardSolution& sol,
                                        const std::vector<double>& breakpoints, double tolerance) {
  const int n = blade.size();
  const OrbitGrid g = orbit_grid(sol.period, breakpoints, 1);
  OrbitVerification v;
  v.tolerance = tolerance;
  OdeState y(2 * n);
  const Eigen::VectorXd q0 = sol.q(0.0, 0), qd0 = sol.q(0.0, 1);
  for (int i = 0; i < n; ++i) y[i] = q0[i], y[n + i] = qd0[i];
  const LinearizeRequest none{.tangents = true, .hub = false, .hub_tangents = false, .inputs = false};
  for (std::size_t s = 0; s + 1 < g.ends.size(); ++s) {
    const double a = g.ends[s], b = g.ends[s + 1];
    auto f = [&](const OdeState& x, OdeState& dx, double psi) {
      const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
      const Eigen::VectorXd qd = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
      Eigen::VectorXd qdd;
      accelerations(blade, sol.operating_point, inside(psi, a, b), q, qd, qdd, none);
      dx.resize(2 * n);
      for (int i = 0; i < n; ++i) dx[i] = qd[i], dx[n + i] = qdd[i];
    };
    v.steps += static_cast<int>(odeint::integrate_adaptive(
        odeint::make_controlled(tolerance, tolerance, odeint::runge_kutta_dopri5<OdeState>()), f, y, a, b,
        std::min(1e-2, 0.5 * (b - a))));
  }
  for (int i = 0; i < 2 * n; ++i) {
    const double x0 = i < n ? q0[i] : qd0[i - n];
    v.return_error = std::max(v.return_error, std::abs(y[i] - x0));
    v.state_scale = std::max(v.state_scale, std::abs(x0));
  }
  if (!std::isfinite(v.return_error)) v.return_error = HUGE_VAL;
  return v;
}

ForwardSensitivity forward_sensitivity(const BladeSystem& blade, const ForwardSolution& solution, int inputs,
                                       const InputDerivative& input, bool trimmed, const ForwardOptions& options) {
  if (solution.method != OrbitMethod::harmonic_balance || solution.orbit)
    throw std::invalid_argument("forward_sensitivity: needs a harmonic-balance solution (not a shooting orbit)");
  Problem P(blade, options);
  const TrimState held = solution.trim;
  Controls c = configure(P, blade, options, trimmed ? nullptr : &held, solution.operating_point.advance_ratio,
                         solution.harmonics);
  if (solution.coefficients.rows() != P.n || solution.coefficients.cols() != P.nb)
    throw std::invalid_argument("forward_sensitivity: the solution's coefficients do not match the blade");
  c.v[kTheta0] = held.theta_0, c.v[kTheta1c] = held.theta_1c, c.v[kTheta1s] = held.theta_1s;
  c.v[kAlpha] = held.shaft_angle, c.v[kLambda] = held.inflow;
  const Eigen::VectorXd z = pack_state(P, solution.coefficients, c);
  Eigen::VectorXd F;
  Eigen::MatrixXd Jac, dEh;
  newton_system(P, c, z, F, &Jac, &dEh);
  const int nt = static_cast<int>(P.free.size());
  // dF/du: the harmonic projections of dQ/du and the trim equations through the steady hub loads (hub frame).
  Eigen::MatrixXd dF = Eigen::MatrixXd::Zero(P.Na + nt, inputs);
  Eigen::MatrixXd dhub_steady = Eigen::MatrixXd::Zero(6, inputs);
  Eigen::VectorXd q, qd, qdd;
  for (int k = 0; k < P.Ns; ++k) {
    P.state(solution.coefficients, k, q, qd, qdd);
    Eigen::MatrixXd dQ = Eigen::MatrixXd::Zero(P.n, inputs), dH = Eigen::MatrixXd::Zero(6, inputs);
    input(P.psi[k], q, dQ, dH);
    for (int r = 0; r < P.nb; ++r) dF.middleRows(r * P.n, P.n) += ((r == 0 ? 1.0 : 2.0) / P.Ns * P.f[k][r]) * dQ;
    const double cp = std::cos(P.psi[k]), sp = std::sin(P.psi[k]);
    Eigen::Matrix<double, 6, 6> Rot = Eigen::Matrix<double, 6, 6>::Zero();
    Rot(0, 0) = cp, Rot(0, 1) = -sp, Rot(1, 0) = sp, Rot(1, 1) = cp, Rot(2, 2) = 1;
    Rot(3, 3) = cp, Rot(3, 4) = -sp, Rot(4, 3) = sp, Rot(4, 4) = cp, Rot(5, 5) = 1;
    dhub_steady += Rot * dH / P.Ns;
  }
  if (nt > 0) dF.bottomRows(nt) = dEh * dhub_steady;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(Jac);
  ForwardSensitivity out;
  out.rcond = lu.rcond();
  if (!(out.rcond > Jac.rows() * std::numeric_limits<double>::epsilon()))
    throw std::invalid_argument("forward_sensitivity: the Newton Jacobian is numerically singular (rcond " +
                                std::to_string(out.rcond) + ")");
  const Eigen::MatrixXd dz = -lu.solve(dF);
  for (int j = 0; j < inputs; ++j) {
    Eigen::MatrixXd dA(P.n, P.nb);
    Controls dc;  // zeros: the held variables do not move
    unpack_state(P, dz.col(j), dA, dc);
    out.coefficients.push_back(dA);
    out.trim.push_back({dc.v[kTheta0], dc.v[kTheta1c], dc.v[kTheta1s], dc.v[kAlpha], dc.v[kLambda]});
  }
  return out;
}

}  // namespace rotor
