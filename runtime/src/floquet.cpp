// Floquet analysis: monodromy by 3-stage Gauss-Legendre, exponents with the frequency ambiguity resolved from
// the harmonics of the eigen-solutions, labels as in hover. See rotor/floquet.hpp, docs/forward_flight.md §4.
#include "rotor/floquet.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "rotor/blade.hpp"

namespace rotor {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Butcher tableau of the 3-stage Gauss-Legendre method (order 6).
struct Gauss3 {
  double c[3], a[3][3], b[3];
  Gauss3() {
    const double r = std::sqrt(15.0);
    c[0] = 0.5 - r / 10, c[1] = 0.5, c[2] = 0.5 + r / 10;
    a[0][0] = 5.0 / 36, a[0][1] = 2.0 / 9 - r / 15, a[0][2] = 5.0 / 36 - r / 30;
    a[1][0] = 5.0 / 36 + r / 24, a[1][1] = 2.0 / 9, a[1][2] = 5.0 / 36 - r / 24;
    a[2][0] = 5.0 / 36 + r / 30, a[2][1] = 2.0 / 9 + r / 15, a[2][2] = 5.0 / 36;
    b[0] = 5.0 / 18, b[1] = 4.0 / 9, b[2] = 5.0 / 18;
  }
};

// First-order system matrix [[0, I], [-M^-1 K, -M^-1 C]] at psi: converged, non_finite (M, C, K or A) or
// singular_jacobian (M numerically singular).
SolveStatus first_order(const PeriodicCoefficients& sys, int n, double psi, Eigen::MatrixXd& A, Eigen::MatrixXd* Msum,
                        Eigen::MatrixXd* Ksum) {
  Eigen::MatrixXd M(n, n), C(n, n), K(n, n);
  sys(psi, M, C, K);
  if (!M.allFinite() || !C.allFinite() || !K.allFinite()) return SolveStatus::non_finite;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
  if (!(lu.rcond() > n * std::numeric_limits<double>::epsilon())) return SolveStatus::singular_jacobian;
  A.setZero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -lu.solve(K);
  A.bottomRightCorner(n, n) = -lu.solve(C);
  if (Msum) *Msum += M;
  if (Ksum) *Ksum += K;
  return A.allFinite() ? SolveStatus::converged : SolveStatus::non_finite;
}

struct Integration {
  bool ok = false;
  SolveStatus status = SolveStatus::max_iterations;  // why not ok
  double psi = 0;                                     // where it stopped
  std::vector<Eigen::MatrixXd> phi;  // Phi(psi_k), k = 0 .. steps (Phi(0) = I)
  Eigen::MatrixXd M_mean, K_mean;
};

Integration integrate(const PeriodicCoefficients& sys, int n, int steps, bool keep) {
  static const Gauss3 g;
  Integration out;
  const int m = 2 * n;
  const double h = kTwoPi / steps;
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(m, m);
  out.M_mean = Eigen::MatrixXd::Zero(n, n);
  out.K_mean = Eigen::MatrixXd::Zero(n, n);
  if (keep) out.phi.push_back(Phi);
  Eigen::MatrixXd A[3], L(3 * m, 3 * m), rhs(3 * m, m);
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    for (int i = 0; i < 3; ++i) {
      out.psi = t + g.c[i] * h;
      out.status = first_order(sys, n, out.psi, A[i], i == 1 ? &out.M_mean : nullptr, i == 1 ? &out.K_mean : nullptr);
      if (out.status != SolveStatus::converged) return out;
    }
    // Stages k_i = A_i (Phi + h sum_j a_ij k_j): (I - h a_ij A_i) k = A_i Phi, one linear solve per step.
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        L.block(i * m, j * m, m, m) = -h * g.a[i][j] * A[i];
        if (i == j) L.block(i * m, j * m, m, m).diagonal().array() += 1.0;
      }
      rhs.middleRows(i * m, m) = A[i] * Phi;
    }
    const Eigen::MatrixXd stages = Eigen::PartialPivLU<Eigen::MatrixXd>(L).solve(rhs);
    for (int i = 0; i < 3; ++i) Phi += h * g.b[i] * stages.middleRows(i * m, m);
    if (!Phi.allFinite()) {
      out.status = SolveStatus::non_finite;
      out.psi = t + h;
      return out;
    }
    if (keep) out.phi.push_back(Phi);
  }
  if (!keep) out.phi.push_back(Phi);
  out.M_mean /= steps;
  out.K_mean /= steps;
  out.ok = true;
  out.status = SolveStatus::converged;
  return out;
}

}  // namespace

CoordinateLayout layout_of(const BladeSystem& blade) {
  CoordinateLayout l;
  for (Field f : {Field::lag, Field::flap, Field::torsion}) {
    l.offset[static_cast<int>(f)] = blade.offset(f);
    l.count[static_cast<int>(f)] = blade.count(f);
  }
  return l;
}

FloquetResult floquet(const PeriodicCoefficients& system, const CoordinateLayout& layout,
                      const FloquetOptions& options) {
  FloquetResult res;
  const int n = layout.size();
  const int m = 2 * n;
  const int steps = std::max(2, options.steps + (options.steps % 2));
  res.steps = steps;
  const Integration run = integrate(system, n, steps, true);
  if (!run.ok) {
    res.status = run.status;
    const char* why = run.status == SolveStatus::singular_jacobian ? "singular mass matrix"
                                                                   : "non-finite coefficients or state";
    res.message = "Floquet integration stopped at psi = " + std::to_string(run.psi) + " rad: " + why;
    return res;
  }
  res.monodromy = run.phi.back();
  Eigen::EigenSolver<Eigen::MatrixXd> es(res.monodromy);
  if (es.info() != Eigen::Success) {
    res.status = SolveStatus::max_iterations;
    res.message = "eigenvalues of the monodromy matrix did not converge";
    return res;
  }
  const Eigen::VectorXcd lambda = es.eigenvalues();
  const Eigen::MatrixXcd V = es.eigenvectors();

  if (options.check_refinement) {
    const Integration coarse = integrate(system, n, steps / 2, false);
    if (coarse.ok) {
      const Eigen::VectorXcd lc = Eigen::EigenSolver<Eigen::MatrixXd>(coarse.phi.back(), false).eigenvalues();
      double worst = 0;
      for (int i = 0; i < m; ++i) {
        double best = HUGE_VAL;
        for (int j = 0; j < m; ++j) best = std::min(best, std::abs(lambda[i] - lc[j]));
        worst = std::max(worst, best / (kTwoPi * std::max(std::abs(lambda[i]), 1e-300)));
      }
      res.refinement_change = worst;
    }
  }

  // Resolve each exponent: s0 = log(Lambda)/(2 pi) (principal), x(psi) = Phi(psi) v = exp(s0 psi) p(psi) with p
  // periodic; the harmonic j of p with the most energy (displacements) is the frequency shift: s = s0 + i j.
  const int N = steps;
  res.exponents.resize(m);
  std::vector<int> shift(m, 0);
  std::vector<Eigen::VectorXd> share(m);
  for (int e = 0; e < m; ++e) {
    const std::complex<double> s0 = std::log(lambda[e]) / kTwoPi;
    const Eigen::VectorXcd v = V.col(e);
    std::vector<Eigen::VectorXcd> p(N);
    Eigen::VectorXd energy = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < N; ++k) {
      const double psi = kTwoPi * k / N;
      p[k] = std::exp(-s0 * psi) * (run.phi[k] * v);
      // Energy of coordinate i in the periodic part (mean stiffness and mass, cross terms shared), summed over psi.
      const Eigen::VectorXcd x = p[k].head(n), xd = p[k].tail(n);
      const Eigen::VectorXcd Kx = run.K_mean * x, Mxd = run.M_mean * xd;
      for (int i = 0; i < n; ++i)
        energy[i] += std::abs(std::conj(x[i]) * Kx[i]) + std::abs(std::conj(xd[i]) * Mxd[i]);
    }
    if (energy.sum() > 0) energy /= energy.sum();
    share[e] = energy;
    const int hmax = N / 2 - 1;
    std::vector<std::complex<double>> twiddle(N);
    for (int k = 0; k < N; ++k) twiddle[k] = std::polar(1.0, -kTwoPi * k / N);
    double best = -1;
    int jbest = 0;
    for (int j = -hmax; j <= hmax; ++j) {
      double pw = 0;
      for (int i = 0; i < n; ++i) {
        std::complex<double> c = 0;
        for (int k = 0; k < N; ++k) c += p[k][i] * twiddle[((j * k) % N + N) % N];
        pw += std::norm(c);
      }
      // ties (a real solution has a symmetric spectrum): the lower |frequency| wins
      const double freq = std::abs(s0.imag() + j);
      if (pw > best * (1 + 1e-9) ||
          (pw > best * (1 - 1e-9) && freq < std::abs(s0.imag() + jbest) - 1e-12)) {
        best = pw, jbest = j;
      }
    }
    shift[e] = jbest;
    res.exponents[e] = s0 + std::complex<double>(0.0, jbest);
    if (!std::isfinite(res.exponents[e].real()) || !std::isfinite(res.exponents[e].imag())) {
      // a multiplier 0 (or inf): log gives -inf, and no exponent is a result
      res.status = SolveStatus::non_finite;
      res.message = "non-finite characteristic exponent (Floquet multiplier " + std::to_string(lambda[e].real()) +
                    (lambda[e].imag() < 0 ? " - " : " + ") + std::to_string(std::abs(lambda[e].imag())) + "i)";
      res.exponents.clear();
      return res;
    }
  }

  // One mode per conjugate pair (the member with Im Lambda > 0) and per real multiplier.
  std::vector<int> pick;
  for (int e = 0; e < m; ++e)
    if (lambda[e].imag() >= 0) pick.push_back(e);
  std::vector<Eigen::VectorXd> shares;
  for (int e : pick) {
    FloquetMode mode;
    mode.multiplier = lambda[e];
    mode.real_multiplier = lambda[e].imag() == 0.0;
    std::complex<double> s = res.exponents[e];
    if (s.imag() < 0) s = std::conj(s);  // the pair's frequency, reported as omega >= 0
    mode.exponent = s;
    mode.harmonic_shift = shift[e];
    const double a = std::abs(s);
    mode.damping_ratio = a > 0 ? -s.real() / a : 0.0;
    for (int f = 0; f < 3; ++f) mode.energy_share[f] = share[e].segment(layout.offset[f], layout.count[f]).sum();
    res.modes.push_back(mode);
    shares.push_back(share[e]);
  }
  // Labels: each mode takes the coordinate it shares the most energy with, each coordinate once, largest shares
  // first (hover.cpp's rule); modes beyond the coordinates take their dominant field and the next index.
  const int nm = static_cast<int>(res.modes.size());
  std::vector<bool> done(nm, false), used(n, false);
  for (int round = 0; round < std::min(nm, n); ++round) {
    int bm = -1, bc = -1;
    double best = -1;
    for (int k = 0; k < nm; ++k)
      for (int i = 0; i < n; ++i)
        if (!done[k] && !used[i] && shares[k][i] > best) best = shares[k][i], bm = k, bc = i;
    if (bm < 0) break;
    done[bm] = used[bc] = true;
    for (int f = 0; f < 3; ++f)
      if (bc >= layout.offset[f] && bc < layout.offset[f] + layout.count[f]) {
        res.modes[bm].field = static_cast<Field>(f);
        res.modes[bm].index = bc - layout.offset[f] + 1;
      }
  }
  int extra[3] = {0, 0, 0};
  for (int k = 0; k < nm; ++k) {
    if (done[k]) continue;
    int best = 0;
    for (int f = 1; f < 3; ++f)
      if (res.modes[k].energy_share[f] > res.modes[k].energy_share[best]) best = f;
    res.modes[k].field = static_cast<Field>(best);
    res.modes[k].index = layout.count[best] + ++extra[best];
  }
  for (FloquetMode& md : res.modes) md.label = std::string(to_string(md.field)) + " " + std::to_string(md.index);
  std::sort(res.modes.begin(), res.modes.end(), [](const FloquetMode& a, const FloquetMode& b) {
    if (a.exponent.imag() != b.exponent.imag()) return a.exponent.imag() < b.exponent.imag();
    return std::abs(a.exponent) < std::abs(b.exponent);
  });
  res.ok = true;
  res.status = SolveStatus::converged;
  return res;
}

// ---------------------------------------------------------------------------------------------------------------
PeriodicMatrix::PeriodicMatrix(const std::vector<Eigen::MatrixXd>& samples) : p_(static_cast<int>(samples.size())) {
  if (p_ == 0) return;
  rows_ = samples.front().rows();
  cols_ = samples.front().cols();
  const int hmax = p_ / 2;
  a_.assign(hmax + 1, Eigen::MatrixXd::Zero(rows_, cols_));
  b_.assign(hmax + 1, Eigen::MatrixXd::Zero(rows_, cols_));
  for (int j = 0; j < p_; ++j) {
    const double psi = kTwoPi * j / p_;
    for (int h = 0; h <= hmax; ++h) {
      a_[h] += std::cos(h * psi) * samples[j];
      b_[h] += std::sin(h * psi) * samples[j];
    }
  }
  for (int h = 0; h <= hmax; ++h) {
    const bool edge = h == 0 || (p_ % 2 == 0 && h == hmax);
    const double f = (edge ? 1.0 : 2.0) / p_;
    a_[h] *= f;
    b_[h] *= f;
  }
  if (p_ % 2 == 0) b_[hmax].setZero();  // sin(P psi/2) vanishes at every sample
}

Eigen::MatrixXd PeriodicMatrix::operator()(double psi) const {
  Eigen::MatrixXd out = a_.empty() ? Eigen::MatrixXd() : a_[0];
  for (std::size_t h = 1; h < a_.size(); ++h) {
    out += std::cos(h * psi) * a_[h];
    out += std::sin(h * psi) * b_[h];
  }
  return out;
}

}  // namespace rotor
