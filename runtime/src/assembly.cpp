// Galerkin assembly of the generated densities; see rotor/assembly.hpp and docs/assembly.md.
#include "rotor/assembly.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace rotor {

namespace {

double power_shape(int p, double s, int d) {
  // d-th derivative of s^p
  double c = 1;
  for (int k = 0; k < d; ++k) {
    if (p - k <= 0) return 0;
    c *= p - k;
  }
  return c * std::pow(s, p - d);
}

}  // namespace

PowerBasis::PowerBasis(int lag, int flap, int torsion, double root) : n_{lag, flap, torsion}, root_(root) {
  if (lag < 0 || flap < 0 || torsion < 0) throw std::invalid_argument("PowerBasis: negative mode count");
  if (!(root >= 0 && root < 1)) throw std::invalid_argument("PowerBasis: root must be in [0, 1)");
}

int PowerBasis::count(Field f) const { return n_[static_cast<int>(f)]; }

double PowerBasis::shape(Field f, int i, double x, int d) const {
  const int p = f == Field::torsion ? i + 1 : i + 2;
  return power_shape(p, x - root_, d);
}

namespace {

// P_n(z) and P_{n-1}(z) by the three-term recurrence.
std::pair<double, double> legendre(int n, double z) {
  double p0 = 1, p1 = z;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return {p1, p0};
}

// One generated tangent block (row-major) into a fixed-size Eigen matrix (column-major).
template <int R, int C>
void read(gen::DensityFn fn, const gen::StationArgs& a, Eigen::Matrix<double, R, C>& out) {
  double buf[R * C];
  fn(a, buf);
  out = Eigen::Map<const Eigen::Matrix<double, R, C, C == 1 ? Eigen::ColMajor : Eigen::RowMajor>>(buf);
}

}  // namespace

QuadratureRule gauss_legendre(int n, double a, double b) {
  if (n < 1) throw std::invalid_argument("gauss_legendre: need at least one point");
  QuadratureRule r;
  r.x.resize(n);
  r.w.resize(n);
  for (int i = 0; i < n; ++i) {
    // Newton on P_n from the Chebyshev-like initial guess (Abramowitz & Stegun 25.4.29 form)
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    for (int it = 0; it < 100; ++it) {
      const auto [pn, pn1] = legendre(n, z);
      const double dz = pn / (n * (z * pn - pn1) / (z * z - 1));
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    const auto [pn, pn1] = legendre(n, z);
    const double dp = n * (z * pn - pn1) / (z * z - 1);
    // ascending order
    r.x[n - 1 - i] = 0.5 * (a + b) + 0.5 * (b - a) * z;
    r.w[n - 1 - i] = (b - a) / ((1 - z * z) * dp * dp);
  }
  return r;
}

struct Assembler::Evaluation {
  std::vector<gen::StationArgs> args;
  std::vector<double> g, gt, gtt;          // foreshortening integrand u_F' and its rates at the nodes
  Eigen::VectorXd p_u;                     // axial density at the nodes
  std::vector<Eigen::Matrix<double, 8, 1>> R;
  // tangents (when requested)
  std::vector<Eigen::Matrix<double, 8, 8>> Rm, Rd;
  std::vector<Eigen::Matrix<double, 8, 8>> Rs;
  std::vector<Eigen::Matrix<double, 8, 4>> Rn;
  std::vector<Eigen::Matrix<double, 1, 8>> Am, Ad;
  std::vector<Eigen::Matrix<double, 1, 8>> As;
  std::vector<Eigen::Matrix<double, 1, 4>> An;
  std::vector<Eigen::Matrix<double, 3, 8>> Fm, Fd;
  std::vector<Eigen::Matrix<double, 3, 8>> Fs;
};

Assembler::Assembler(const gen::SchemeEquations& equations, const Basis& basis, double root, StationSetup setup,
                     int nodes)
    : eq_(equations), setup_(std::move(setup)), root_(root) {
  if (!(root >= 0 && root < 1)) throw std::invalid_argument("Assembler: root station must be in [0, 1)");
  if (nodes < 2) throw std::invalid_argument("Assembler: need at least 2 quadrature nodes");
  if (!setup_) throw std::invalid_argument("Assembler: no station setup");
  for (int f = 0; f < 3; ++f) {
    count_[f] = basis.count(static_cast<Field>(f));
    if (count_[f] < 0) throw std::invalid_argument("Assembler: negative mode count");
    offset_[f] = n_;
    n_ += count_[f];
  }
  if (n_ == 0) throw std::invalid_argument("Assembler: the basis has no shape functions");

  const QuadratureRule rule = gauss_legendre(nodes, root, 1.0);
  nodes_.resize(nodes);
  for (int k = 0; k < nodes; ++k) {
    Node& nd = nodes_[k];
    nd.x = rule.x[k];
    nd.w = rule.w[k];
    nd.B = Eigen::Matrix<double, 8, Eigen::Dynamic>::Zero(8, n_);
    for (int i = 0; i < count_[0]; ++i)
      for (int d = 0; d < 3; ++d) nd.B(0 + d, offset_[0] + i) = basis.shape(Field::lag, i, nd.x, d);
    for (int i = 0; i < count_[1]; ++i)
      for (int d = 0; d < 3; ++d) nd.B(3 + d, offset_[1] + i) = basis.shape(Field::flap, i, nd.x, d);
    for (int i = 0; i < count_[2]; ++i)
      for (int d = 0; d < 2; ++d) nd.B(6 + d, offset_[2] + i) = basis.shape(Field::torsion, i, nd.x, d);
  }

  // Integration matrices of the Lagrange interpolant through the nodes: S(k, j) = int_e^{x_k} l_j, exact by a
  // Gauss rule of the same size on [e, x_k] (l_j has degree nodes - 1).
  S_.resize(nodes, nodes);
  T_.resize(nodes, nodes);
  auto lagrange = [&](int j, double x) {
    double v = 1;
    for (int m = 0; m < nodes; ++m)
      if (m != j) v *= (x - rule.x[m]) / (rule.x[j] - rule.x[m]);
    return v;
  };
  for (int k = 0; k < nodes; ++k) {
    const QuadratureRule sub = gauss_legendre(nodes, root, rule.x[k]);
    for (int j = 0; j < nodes; ++j) {
      double s = 0;
      for (int m = 0; m < nodes; ++m) s += sub.w[m] * lagrange(j, sub.x[m]);
      S_(k, j) = s;
      T_(k, j) = rule.w[j] - s;
    }
  }

  // The tension must be explicit: p_u may not depend on N.
  gen::StationArgs a;
  setup_(0.5 * (root + 1), 0.0, a);
  double an[gen::kNonlocalCols];
  eq_.axial.nonlocal(a, an);
  if (an[3] != 0) throw std::invalid_argument("Assembler: the axial density of scheme " + std::string(eq_.name) +
                                              " depends on N");
}

void Assembler::evaluate(double psi, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                         Evaluation& e, bool with_tangents) const {
  if (q.size() != n_ || qd.size() != n_ || qdd.size() != n_)
    throw std::invalid_argument("Assembler: state vectors must have " + std::to_string(n_) + " entries");
  const int K = static_cast<int>(nodes_.size());
  e.args.assign(K, gen::StationArgs{});
  e.g.assign(K, 0);
  e.gt.assign(K, 0);
  e.gtt.assign(K, 0);
  for (int k = 0; k < K; ++k) {
    const Node& nd = nodes_[k];
    gen::StationArgs& a = e.args[k];
    setup_(nd.x, psi, a);
    a.x = nd.x;
    const Eigen::Matrix<double, 8, 1> s = nd.B * q, sd = nd.B * qd, sdd = nd.B * qdd;
    a.v = s[0], a.v_x = s[1], a.v_xx = s[2], a.w = s[3], a.w_x = s[4], a.w_xx = s[5], a.phi = s[6],
    a.phi_x = s[7];
    a.v_t = sd[0], a.v_xt = sd[1], a.v_xxt = sd[2], a.w_t = sd[3], a.w_xt = sd[4], a.w_xxt = sd[5],
    a.phi_t = sd[6], a.phi_xt = sd[7];
    a.v_tt = sdd[0], a.v_xtt = sdd[1], a.v_xxtt = sdd[2], a.w_tt = sdd[3], a.w_xtt = sdd[4], a.w_xxtt = sdd[5],
    a.phi_tt = sdd[6], a.phi_xtt = sdd[7];
    double f[gen::kForeshorteningCount];
    eq_.foreshortening.value(a, f);
    e.g[k] = f[0];
    e.gt[k] = f[1];
    e.gtt[k] = f[2];
  }
  for (int k = 0; k < K; ++k) {
    double uf = 0, uft = 0, uftt = 0;
    for (int j = 0; j < K; ++j) {
      uf += S_(k, j) * e.g[j];
      uft += S_(k, j) * e.gt[j];
      uftt += S_(k, j) * e.gtt[j];
    }
    e.args[k].u_F = uf, e.args[k].uF_t = uft, e.args[k].uF_tt = uftt;
    e.args[k].N = 0;
  }
  e.p_u.resize(K);
  for (int k = 0; k < K; ++k) eq_.axial.value(e.args[k], &e.p_u[k]);
  const Eigen::VectorXd N = T_ * e.p_u;
  e.R.resize(K);
  for (int k = 0; k < K; ++k) {
    e.args[k].N = N[k];
    eq_.residual.value(e.args[k], e.R[k].data());
  }
  if (!with_tangents) return;
  e.Rm.resize(K), e.Rd.resize(K), e.Rs.resize(K), e.Rn.resize(K);
  e.Am.resize(K), e.Ad.resize(K), e.As.resize(K), e.An.resize(K);
  e.Fm.resize(K), e.Fd.resize(K), e.Fs.resize(K);
  for (int k = 0; k < K; ++k) {
    const gen::StationArgs& a = e.args[k];
    read(eq_.residual.mass, a, e.Rm[k]);
    read(eq_.residual.damping, a, e.Rd[k]);
    read(eq_.residual.stiffness, a, e.Rs[k]);
    read(eq_.residual.nonlocal, a, e.Rn[k]);
    read(eq_.axial.mass, a, e.Am[k]);
    read(eq_.axial.damping, a, e.Ad[k]);
    read(eq_.axial.stiffness, a, e.As[k]);
    read(eq_.axial.nonlocal, a, e.An[k]);
    read(eq_.foreshortening.mass, a, e.Fm[k]);
    read(eq_.foreshortening.damping, a, e.Fd[k]);
    read(eq_.foreshortening.stiffness, a, e.Fs[k]);
  }
}

Eigen::VectorXd Assembler::residual(double psi, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                    const Eigen::VectorXd& qdd) const {
  Evaluation e;
  evaluate(psi, q, qd, qdd, e, false);
  Eigen::VectorXd Q = Eigen::VectorXd::Zero(n_);
  for (std::size_t k = 0; k < nodes_.size(); ++k) Q.noalias() += nodes_[k].w * (nodes_[k].B.transpose() * e.R[k]);
  return Q;
}

SpanState Assembler::span_state(double psi, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd& qdd) const {
  Evaluation e;
  evaluate(psi, q, qd, qdd, e, false);
  SpanState s;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    s.x.push_back(nodes_[k].x);
    s.u_F.push_back(e.args[k].u_F);
    s.N.push_back(e.args[k].N);
  }
  return s;
}

Tangents Assembler::tangents(double psi, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& qdd) const {
  Evaluation e;
  evaluate(psi, q, qd, qdd, e, true);
  const int K = static_cast<int>(nodes_.size());
  Tangents t;
  // which = 0: d/dq'' (mass), 1: d/dq' (damping), 2: d/dq (stiffness)
  for (int which = 0; which < 3; ++which) {
    // per node: derivatives of the foreshortening integrands (rows g, g_t, g_tt) with respect to the coordinates
    std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> dg(K);
    for (int k = 0; k < K; ++k) dg[k] = (which == 2 ? e.Fs[k] : which == 1 ? e.Fd[k] : e.Fm[k]) * nodes_[k].B;
    // derivatives of (u_F, uF_t, uF_tt) at the nodes, then of p_u and N
    std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> duf(K);
    for (int k = 0; k < K; ++k) {
      duf[k] = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n_);
      for (int j = 0; j < K; ++j) duf[k] += S_(k, j) * dg[j];
    }
    Eigen::MatrixXd dpu(K, n_);
    for (int k = 0; k < K; ++k) {
      const Eigen::Matrix<double, 1, 8>& coef = which == 2 ? e.As[k] : which == 1 ? e.Ad[k] : e.Am[k];
      Eigen::RowVectorXd row = coef * nodes_[k].B;
      row += e.An[k].head<3>() * duf[k];
      dpu.row(k) = row;
    }
    const Eigen::MatrixXd dN = T_ * dpu;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n_, n_);
    for (int k = 0; k < K; ++k) {
      const Eigen::Matrix<double, 8, 8>& coef = which == 2 ? e.Rs[k] : which == 1 ? e.Rd[k] : e.Rm[k];
      Eigen::MatrixXd dR = coef * nodes_[k].B;
      dR += e.Rn[k].leftCols<3>() * duf[k];
      dR += e.Rn[k].col(3) * dN.row(k);
      J.noalias() += nodes_[k].w * (nodes_[k].B.transpose() * dR);
    }
    (which == 0 ? t.mass : which == 1 ? t.damping : t.stiffness) = std::move(J);
  }
  return t;
}

}  // namespace rotor
