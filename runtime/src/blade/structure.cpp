// Rotating uncoupled blade modes by finite elements. Derivation and accuracy: docs/structure.md.
#include "rotor/blade/structure.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace rotor {

namespace {

// 5-point Gauss-Legendre rule on [-1, 1]: exact to degree 9, which covers every element integrand when the
// properties are linear (radii of gyration squared: quadratic) between breakpoints, T cubic.
constexpr std::array<double, 5> kGaussX{-0.90617984593866399, -0.53846931010568309, 0.0,
                                        0.53846931010568309, 0.90617984593866399};
constexpr std::array<double, 5> kGaussW{0.23692688505618909, 0.47862867049936647, 0.56888888888888889,
                                        0.47862867049936647, 0.23692688505618909};

// Breakpoints closer than this fraction of the nominal element length to a node are not made nodes: a sliver
// element of relative length r scales its stiffness entries by 1/r^3, and below r ~ 1e-3 the rounding shows in
// the eigenvalues. The quadrature is still split there, so the property jump is only displaced by < h/100
// within one element. (At 1/5 instead, a jump 0.12 h from another cost 4e-4 in a flap omega^2.)
constexpr double kMinSegmentFraction = 0.01;

// Dense eigensolver: beyond this the O(n^3) cost, not accuracy, is the limit.
constexpr int kMaxElements = 2000;

std::string format_number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument("structure: " + message); }

const char* field_name(Field f) {
  switch (f) {
    case Field::lag: return "lag";
    case Field::flap: return "flap";
    case Field::torsion: return "torsion";
  }
  return "?";
}

// Hermite cubic on an element of length h, local s in [0, 1]: shape functions and x-derivatives.
struct HermiteBasis {
  std::array<double, 4> n, d1, d2;
  HermiteBasis(double s, double h) {
    const double s2 = s * s;
    const double s3 = s2 * s;
    n = {1.0 - 3.0 * s2 + 2.0 * s3, h * (s - 2.0 * s2 + s3), 3.0 * s2 - 2.0 * s3, h * (s3 - s2)};
    d1 = {(6.0 * s2 - 6.0 * s) / h, 1.0 - 4.0 * s + 3.0 * s2, (6.0 * s - 6.0 * s2) / h, 3.0 * s2 - 2.0 * s};
    d2 = {(12.0 * s - 6.0) / (h * h), (6.0 * s - 4.0) / h, (6.0 - 12.0 * s) / (h * h), (6.0 * s - 2.0) / h};
  }
};

// Lagrange cubic with nodes at s = 0, 1/3, 2/3, 1 of an element of length h.
struct LagrangeBasis {
  std::array<double, 4> n, d1, d2;
  LagrangeBasis(double s, double h) {
    const double s2 = s * s;
    const double s3 = s2 * s;
    n = {1.0 - 5.5 * s + 9.0 * s2 - 4.5 * s3, 9.0 * s - 22.5 * s2 + 13.5 * s3, -4.5 * s + 18.0 * s2 - 13.5 * s3,
         s - 4.5 * s2 + 4.5 * s3};
    d1 = {(-5.5 + 18.0 * s - 13.5 * s2) / h, (9.0 - 45.0 * s + 40.5 * s2) / h,
          (-4.5 + 36.0 * s - 40.5 * s2) / h, (1.0 - 9.0 * s + 13.5 * s2) / h};
    const double h2 = h * h;
    d2 = {(18.0 - 27.0 * s) / h2, (-45.0 + 81.0 * s) / h2, (36.0 - 81.0 * s) / h2, (-9.0 + 27.0 * s) / h2};
  }
};

// Centrifugal tension T(x) = c * int_x^1 m(xi) xi dxi, exact for piecewise-linear m.
class Tension {
 public:
  Tension(const SpanFunction& mass, double root, double factor) : factor_(factor) {
    pieces_.push_back(root);
    for (double b : mass.breakpoints())
      if (b > root && b < 1.0) pieces_.push_back(b);
    pieces_.push_back(1.0);
    const std::size_t n = pieces_.size() - 1;
    alpha_.resize(n);
    beta_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      // Interior samples avoid the one-sided values at a jump.
      const double a = pieces_[k];
      const double b = pieces_[k + 1];
      const double q1 = a + 0.25 * (b - a);
      const double q3 = a + 0.75 * (b - a);
      beta_[k] = (mass(q3) - mass(q1)) / (q3 - q1);
      alpha_[k] = mass(q1) - beta_[k] * q1;
    }
    cumulative_.assign(n + 1, 0.0);
    for (std::size_t k = n; k-- > 0;) cumulative_[k] = cumulative_[k + 1] + piece_integral(k, pieces_[k]);
  }

  double operator()(double x) const {
    if (x >= 1.0) return 0.0;
    const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), x);
    std::size_t k = it == pieces_.begin() ? 0 : static_cast<std::size_t>(std::distance(pieces_.begin(), it) - 1);
    k = std::min(k, alpha_.size() - 1);
    return factor_ * (cumulative_[k + 1] + piece_integral(k, x));
  }

 private:
  // int_x^{b_k} (alpha + beta xi) xi dxi
  double piece_integral(std::size_t k, double x) const {
    const double b = pieces_[k + 1];
    return alpha_[k] * 0.5 * (b - x) * (b + x) + beta_[k] * (b - x) * (b * b + b * x + x * x) / 3.0;
  }

  double factor_;
  std::vector<double> pieces_, alpha_, beta_, cumulative_;
};

std::vector<double> all_breakpoints(const BeamProperties& p) {
  std::vector<double> out;
  for (const SpanFunction* f : {&p.mass, &p.flap_stiffness, &p.lag_stiffness, &p.torsion_stiffness, &p.k_m1,
                                &p.k_m2, &p.k_A}) {
    const auto b = f->breakpoints();
    out.insert(out.end(), b.begin(), b.end());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  std::vector<double> inside;
  for (double b : out)
    if (b > p.root && b < 1.0) inside.push_back(b);
  return inside;
}

struct Mesh {
  std::vector<double> nodes;   // element ends, e .. 1
  std::vector<double> breaks;  // every property breakpoint inside (e, 1), for split quadrature
};

Mesh build_mesh(const BeamProperties& p, int elements) {
  Mesh mesh;
  mesh.breaks = all_breakpoints(p);
  const double e = p.root;
  const double min_gap = kMinSegmentFraction * (1.0 - e) / elements;
  std::vector<double> fixed{e};
  for (double b : mesh.breaks)
    if (b - fixed.back() >= min_gap && 1.0 - b >= min_gap) fixed.push_back(b);
  fixed.push_back(1.0);

  // Elements per segment: proportional to length, at least one, largest remainder first.
  const std::size_t segments = fixed.size() - 1;
  std::vector<int> count(segments);
  std::vector<std::pair<double, std::size_t>> remainder;
  int total = 0;
  for (std::size_t s = 0; s < segments; ++s) {
    const double share = elements * (fixed[s + 1] - fixed[s]) / (1.0 - e);
    count[s] = std::max(1, static_cast<int>(std::floor(share)));
    total += count[s];
    remainder.emplace_back(share - std::floor(share), s);
  }
  std::stable_sort(remainder.begin(), remainder.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; total < elements && i < remainder.size(); ++i, ++total) ++count[remainder[i].second];

  mesh.nodes.push_back(e);
  for (std::size_t s = 0; s < segments; ++s) {
    const double a = fixed[s];
    const double b = fixed[s + 1];
    for (int j = 1; j <= count[s]; ++j) mesh.nodes.push_back(j == count[s] ? b : a + (b - a) * j / count[s]);
  }
  return mesh;
}

// Quadrature points (x, weight) over [a, b], split at the breakpoints strictly inside.
std::vector<std::pair<double, double>> element_points(double a, double b, const std::vector<double>& breaks) {
  std::vector<double> cuts{a};
  for (auto it = std::upper_bound(breaks.begin(), breaks.end(), a); it != breaks.end() && *it < b; ++it)
    cuts.push_back(*it);
  cuts.push_back(b);
  std::vector<std::pair<double, double>> points;
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    const double mid = 0.5 * (cuts[c] + cuts[c + 1]);
    const double half = 0.5 * (cuts[c + 1] - cuts[c]);
    for (std::size_t g = 0; g < kGaussX.size(); ++g) points.emplace_back(mid + half * kGaussX[g], half * kGaussW[g]);
  }
  return points;
}

// One field discretised: per element, the quadrature points with the coefficients of the energy densities
//   strain + centrifugal:  A f''^2 + B f'^2 + C f^2,   kinetic:  D f-dot^2
// bending: A = EI, B = T, C = -c m (lag only), D = m;
// torsion: A = 0,  B = GJ + T k_A^2, C = c m (k_m2^2 - k_m1^2), D = m (k_m1^2 + k_m2^2).
struct Point {
  double s, weight, a, b, c, d;
};
struct Element {
  double start, length;
  std::vector<Point> points;
};
struct FieldModel {
  Field field = Field::flap;
  std::vector<Element> elements;
  std::size_t size = 0;         // all degrees of freedom, constrained ones included
  std::vector<int> free;        // unconstrained degrees of freedom
  int spring_dof = -1;          // root spring acts on this degree of freedom (slope; torsion: twist)
  double spring = 0.0;
  bool hermite() const { return field != Field::torsion; }
  std::size_t stride() const { return hermite() ? 2 : 3; }  // first coefficient of element j: stride * j
};

FieldModel discretise(const BeamProperties& p, const RootConditions& rc, Field field, const Mesh& mesh) {
  FieldModel model;
  model.field = field;
  const Tension tension(p.mass, p.root, p.cos_precone_sq);
  const double c = p.cos_precone_sq;
  const std::size_t count = mesh.nodes.size() - 1;
  for (std::size_t el = 0; el < count; ++el) {
    Element element{mesh.nodes[el], mesh.nodes[el + 1] - mesh.nodes[el], {}};
    for (const auto& [x, w] : element_points(mesh.nodes[el], mesh.nodes[el + 1], mesh.breaks)) {
      const double s = (x - element.start) / element.length;
      const double m = p.mass(x);
      switch (field) {
        case Field::lag: element.points.push_back({s, w, p.lag_stiffness(x), tension(x), -c * m, m}); break;
        case Field::flap: element.points.push_back({s, w, p.flap_stiffness(x), tension(x), 0.0, m}); break;
        case Field::torsion: {
          const double k1 = p.k_m1(x), k2 = p.k_m2(x), ka = p.k_A(x);
          element.points.push_back({s, w, 0.0, p.torsion_stiffness(x) + tension(x) * ka * ka,
                                    c * m * (k2 * k2 - k1 * k1), m * (k1 * k1 + k2 * k2)});
          break;
        }
      }
    }
    model.elements.push_back(std::move(element));
  }
  int first_free = 0;
  if (field == Field::torsion) {
    model.size = 3 * count + 1;
    first_free = rc.torsion_spring ? 0 : 1;
    if (rc.torsion_spring) {
      model.spring_dof = 0;  // (GJ + T k_A^2) phi' = K_phi phi at the root
      model.spring = *rc.torsion_spring;
    }
  } else {
    const bool lag = field == Field::lag;
    model.size = 2 * (count + 1);
    if ((lag ? rc.lag : rc.flap) == BendingRoot::hinged) {
      first_free = 1;
      model.spring_dof = 1;  // EI w'' = K w' at the root
      model.spring = lag ? rc.lag_spring : rc.flap_spring;
    } else {
      first_free = 2;
    }
  }
  for (int i = first_free; i < static_cast<int>(model.size); ++i) model.free.push_back(i);
  return model;
}

// Local basis (value, slope, curvature) at a point of an element.
std::array<std::array<double, 4>, 3> basis_at(const FieldModel& model, double s, double h) {
  if (model.hermite()) {
    const HermiteBasis b(s, h);
    return {b.n, b.d1, b.d2};
  }
  const LagrangeBasis b(s, h);
  return {b.n, b.d1, b.d2};
}

// Element stiffness and mass by the element's quadrature points.
void element_matrices(const FieldModel& model, const Element& element, Eigen::Matrix4d& ke, Eigen::Matrix4d& me) {
  ke.setZero();
  me.setZero();
  for (const Point& q : element.points) {
    const auto [f, d1, d2] = basis_at(model, q.s, element.length);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
        ke(i, j) += q.weight * (q.a * d2[ui] * d2[uj] + q.b * d1[ui] * d1[uj] + q.c * f[ui] * f[uj]);
        me(i, j) += q.weight * q.d * f[ui] * f[uj];
      }
  }
}

void assemble(const FieldModel& model, Eigen::MatrixXd& stiffness, Eigen::MatrixXd& mass) {
  const auto n = static_cast<Eigen::Index>(model.size);
  stiffness = Eigen::MatrixXd::Zero(n, n);
  mass = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t el = 0; el < model.elements.size(); ++el) {
    const Element& element = model.elements[el];
    Eigen::Matrix4d ke, me;
    element_matrices(model, element, ke, me);
    const auto offset = static_cast<Eigen::Index>(model.stride() * el);
    stiffness.block<4, 4>(offset, offset) += ke;
    mass.block<4, 4>(offset, offset) += me;
  }
  if (model.spring_dof >= 0) stiffness(model.spring_dof, model.spring_dof) += model.spring;
}

// Energies of a shape from the element quadrature: the Rayleigh quotient numerator (strain + centrifugal)
// and denominator (generalised mass). The strain energy is a sum of squares of curvatures (slopes) computed
// from the element coefficients, so a rigid-body-like shape of a very stiff blade does not suffer the
// O(eps EI/h^3) cancellation that the assembled matrix carries; the quotient is stationary at the
// eigenvector, so this recovers the eigenvalue to near rounding of the energies.
std::pair<double, double> energies(const FieldModel& model, const Eigen::VectorXd& x) {
  double strain = 0.0;
  double kinetic = 0.0;
  for (std::size_t el = 0; el < model.elements.size(); ++el) {
    const Element& element = model.elements[el];
    const auto first = static_cast<Eigen::Index>(model.stride() * el);
    for (const Point& q : element.points) {
      const auto [f, d1, d2] = basis_at(model, q.s, element.length);
      double v = 0.0, dv = 0.0, ddv = 0.0;
      for (std::size_t i = 0; i < 4; ++i) {
        const double coefficient = x(first + static_cast<Eigen::Index>(i));
        v += f[i] * coefficient;
        dv += d1[i] * coefficient;
        ddv += d2[i] * coefficient;
      }
      strain += q.weight * (q.a * ddv * ddv + q.b * dv * dv + q.c * v * v);
      kinetic += q.weight * q.d * v * v;
    }
  }
  if (model.spring_dof >= 0) strain += model.spring * x(model.spring_dof) * x(model.spring_dof);
  return {strain, kinetic};
}

// The `modes` largest mu of M x = mu (K + sigma M) x by subspace iteration with a sparse LDL^T of the banded
// K + sigma M and Rayleigh-Ritz on a block of modes + 6 vectors; mu ascending, vectors as columns (only the
// block). False (the caller uses the dense solver) for a small system, a failed factorisation, a slow rate or
// no convergence in 200 iterations.
bool subspace_iteration(const Eigen::MatrixXd& shifted, const Eigen::MatrixXd& m, int modes, Eigen::VectorXd& mu,
                        Eigen::MatrixXd& vectors) {
  const Eigen::Index n = shifted.rows(), p = std::min<Eigen::Index>(n, modes + 6);
  if (n < 4 * p) return false;
  const Eigen::SparseMatrix<double> ks = shifted.sparseView(), ms = m.sparseView();
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(ks);
  if (ldlt.info() != Eigen::Success) return false;
  Eigen::MatrixXd X(n, p);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < p; ++j) X(i, j) = std::sin(0.7 + (j + 1.0) * (i + 1.0) * 3.0 / static_cast<double>(n));
  Eigen::VectorXd previous = Eigen::VectorXd::Zero(p);
  int stop = -1;
  for (int it = 0; it < 200; ++it) {
    const Eigen::MatrixXd Y = ldlt.solve(ms * X);
    if (ldlt.info() != Eigen::Success || !Y.allFinite()) return false;
    const Eigen::MatrixXd kr = Y.transpose() * (ks * Y), mr = Y.transpose() * (ms * Y);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ritz(mr, kr);
    if (ritz.info() != Eigen::Success) return false;
    X = Y * ritz.eigenvectors();  // (K + sigma M)-orthonormal, mu ascending
    mu = ritz.eigenvalues();
    if (stop >= 0) {
      if (it >= stop) {
        vectors = X;
        return true;
      }
      continue;
    }
    // The Ritz values carry ~1e-10 rounding (the projection cancels stiffness entries ~1/h^3), so they only
    // show that the subspace has been found; then the vectors get enough further iterations to shrink their
    // error below 1e-16, at the rate r = mu_(p+1)/mu_i <= mu_p/mu_(wanted smallest).
    const double change = ((mu - previous).tail(modes).cwiseAbs().array() / mu.tail(modes).cwiseAbs().array()).maxCoeff();
    previous = mu;
    if (change <= 1e-8 && mu(0) > 0) {
      const double rate = mu(0) / mu(p - modes);
      if (!(rate < 0.5)) return false;
      stop = it + static_cast<int>(std::ceil(std::log(1e-16) / std::log(rate))) + 1;
    }
  }
  return false;
}

std::vector<ModeShape> solve(const FieldModel& model, const BeamProperties& p, int modes, const Mesh& mesh) {
  const auto& free = model.free;
  const std::string name = field_name(model.field);
  if (modes > static_cast<int>(free.size()))
    fail(name + ": " + std::to_string(modes) + " modes requested but the mesh has only " +
         std::to_string(free.size()) + " degrees of freedom");
  Eigen::MatrixXd full_k, full_m;
  assemble(model, full_k, full_m);
  const Eigen::MatrixXd k = full_k(free, free);
  const Eigen::MatrixXd m = full_m(free, free);
  // Shift-invert: solve M x = mu (K + sigma M) x with mu = 1/(omega^2 + sigma). The centrifugal softening
  // (-c m v, propeller moment) is bounded below by -c M, so sigma = 1 + c makes K + sigma M positive definite;
  // the wanted lowest omega^2 become the largest, best-resolved mu, and a negative omega^2 is no difficulty.
  const double sigma = 1.0 + p.cos_precone_sq;
  const Eigen::MatrixXd shifted = k + sigma * m;
  // mu ascending and the matching eigenvectors (columns): the wanted modes are the last ones.
  Eigen::VectorXd mu;
  Eigen::MatrixXd vectors;
  if (!subspace_iteration(shifted, m, modes, mu, vectors)) {
    if (Eigen::LLT<Eigen::MatrixXd>(shifted).info() != Eigen::Success)
      fail(name + ": singular eigenproblem (zero inertia and stiffness over the span?)");
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(m, shifted);
    if (solver.info() != Eigen::Success) throw std::runtime_error("structure: " + name + ": eigensolver failed");
    mu = solver.eigenvalues();
    vectors = solver.eigenvectors();
  }
  const Eigen::Index count = mu.size();
  const double mu_floor = 64.0 * std::numeric_limits<double>::epsilon() * mu(count - 1);
  const Eigen::Index value_stride = model.hermite() ? 2 : 1;  // spacing of nodal displacement coefficients
  std::vector<ModeShape> out;
  out.reserve(static_cast<std::size_t>(modes));
  for (int r = 0; r < modes; ++r) {
    const Eigen::Index col = count - 1 - r;
    if (!(mu(col) > mu_floor))
      fail(name + ": mode " + std::to_string(r + 1) + " has no inertia on this mesh (zero mass or gyration radius?)");
    Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.size));
    x(free) = vectors.col(col);
    // Unit tip value; if the tip does not move (not for a free tip, but be safe) unit largest displacement.
    double largest = 0.0;
    for (Eigen::Index i = 0; i < x.size(); i += value_stride)
      if (std::abs(x(i)) > std::abs(largest)) largest = x(i);
    const double tip = x(x.size() - value_stride);
    x /= std::abs(tip) > 1e-9 * std::abs(largest) ? tip : largest;
    const auto [strain, kinetic] = energies(model, x);
    ModeShape shape(model.field, r + 1, strain / kinetic, mesh.nodes,
                    std::vector<double>(x.data(), x.data() + x.size()));
    shape.generalized_mass = kinetic;
    out.push_back(std::move(shape));
  }
  return out;
}

bool finite(double v) { return std::isfinite(v); }

void validate(const BeamProperties& p, const RootConditions& rc, Field field, int modes, int elements) {
  if (!finite(p.root) || p.root < 0.0 || p.root >= 1.0)
    fail("root station e = " + format_number(p.root) + " must satisfy 0 <= e < 1");
  if (!finite(p.cos_precone_sq) || p.cos_precone_sq < 0.0)
    fail("cos_precone_sq = " + format_number(p.cos_precone_sq) + " must be finite and >= 0");
  if (modes < 1) fail("modes per field must be >= 1, got " + std::to_string(modes));
  if (elements < 1 || elements > kMaxElements)
    fail("element count must be in 1.." + std::to_string(kMaxElements) + ", got " + std::to_string(elements));
  if (!(p.mass.minimum(p.root, 1.0) > 0.0)) fail("mass per length must be positive on [e, 1]");
  auto check_nonnegative = [&](const SpanFunction& f, const char* name) {
    if (!(f.minimum(p.root, 1.0) >= 0.0)) fail(std::string(name) + " must be >= 0 on [e, 1]");
  };
  auto check_spring = [](double k, const char* name) {
    if (!finite(k) || k < 0.0) fail(std::string(name) + " = " + format_number(k) + " must be finite and >= 0");
  };
  switch (field) {
    case Field::lag:
      check_nonnegative(p.lag_stiffness, "lag_stiffness");
      check_spring(rc.lag_spring, "lag_spring");
      break;
    case Field::flap:
      check_nonnegative(p.flap_stiffness, "flap_stiffness");
      check_spring(rc.flap_spring, "flap_spring");
      break;
    case Field::torsion:
      check_nonnegative(p.torsion_stiffness, "torsion_stiffness");
      check_nonnegative(p.k_m1, "k_m1");
      check_nonnegative(p.k_m2, "k_m2");
      check_nonnegative(p.k_A, "k_A");
      if (rc.torsion_spring) check_spring(*rc.torsion_spring, "torsion_spring");
      break;
  }
}

bool has_torsion_data(const BeamProperties& p) {
  auto zero = [](const SpanFunction& f) { return f.is_constant() && f(0.0) == 0.0; };
  return !(zero(p.k_m1) && zero(p.k_m2));
}

SpanFunction& stiffness_of(BeamProperties& p, Field f) {
  switch (f) {
    case Field::lag: return p.lag_stiffness;
    case Field::flap: return p.flap_stiffness;
    case Field::torsion: return p.torsion_stiffness;
  }
  return p.flap_stiffness;
}

// Brent's method for a bracketed root of g on [a, b] with g(a) < 0 < g(b).
template <class F>
double brent(F&& g, double a, double b, double ga, double gb, double gtol) {
  double c = a, gc = ga, d = b - a, e = d;
  for (int iteration = 0; iteration < 200; ++iteration) {
    if ((gb > 0.0) == (gc > 0.0)) {
      c = a;
      gc = ga;
      d = e = b - a;
    }
    if (std::abs(gc) < std::abs(gb)) {
      a = b;
      b = c;
      c = a;
      ga = gb;
      gb = gc;
      gc = ga;
    }
    const double tol = 2.0 * std::numeric_limits<double>::epsilon() * std::abs(b) + 1e-300;
    const double half = 0.5 * (c - b);
    if (std::abs(half) <= tol || std::abs(gb) <= gtol) return b;
    if (std::abs(e) >= tol && std::abs(ga) > std::abs(gb)) {
      double p, q;
      const double s = gb / ga;
      if (a == c) {
        p = 2.0 * half * s;
        q = 1.0 - s;
      } else {
        const double qa = ga / gc;
        const double r = gb / gc;
        p = s * (2.0 * half * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::abs(p);
      if (2.0 * p < std::min(3.0 * half * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = half;
        e = d;
      }
    } else {
      d = half;
      e = d;
    }
    a = b;
    ga = gb;
    b += std::abs(d) > tol ? d : (half > 0.0 ? tol : -tol);
    gb = g(b);
  }
  return b;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// SpanFunction

SpanFunction::SpanFunction(double c) : v_{c} {
  if (!finite(c)) fail("span function constant is not finite");
}

SpanFunction SpanFunction::constant(double c) { return SpanFunction(c); }

SpanFunction SpanFunction::table(std::vector<double> x, std::vector<double> v) {
  if (x.size() != v.size())
    fail("span table has " + std::to_string(x.size()) + " abscissae but " + std::to_string(v.size()) + " values");
  if (x.empty()) fail("span table is empty");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!finite(x[i]) || !finite(v[i])) fail("span table entry " + std::to_string(i) + " is not finite");
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (x[i] < x[i - 1])
      fail("span table abscissae must be nondecreasing (x[" + std::to_string(i) + "] = " + format_number(x[i]) +
           " < " + format_number(x[i - 1]) + ")");
    if (i >= 2 && x[i] == x[i - 1] && x[i] == x[i - 2])
      fail("span table repeats x = " + format_number(x[i]) + " more than twice (a jump needs exactly two)");
  }
  SpanFunction f;
  if (x.size() == 1) {
    f.v_ = std::move(v);
    return f;
  }
  f.x_ = std::move(x);
  f.v_ = std::move(v);
  return f;
}

double SpanFunction::operator()(double x) const {
  if (x_.empty()) return v_.empty() ? 0.0 : v_.front();
  if (x >= x_.back()) return v_.back();
  if (x < x_.front()) return v_.front();
  const auto i = static_cast<std::size_t>(std::distance(x_.begin(), std::upper_bound(x_.begin(), x_.end(), x)));
  // x_[i-1] <= x < x_[i]; a repeated x_[i-1] has already been passed, so this is the outboard piece.
  const double t = (x - x_[i - 1]) / (x_[i] - x_[i - 1]);
  return v_[i - 1] + t * (v_[i] - v_[i - 1]);
}

double SpanFunction::left_limit(double x) const {
  if (x_.empty()) return v_.empty() ? 0.0 : v_.front();
  if (x <= x_.front()) return v_.front();
  if (x > x_.back()) return v_.back();
  const auto i = static_cast<std::size_t>(std::distance(x_.begin(), std::lower_bound(x_.begin(), x_.end(), x)));
  // x_[i-1] < x <= x_[i]: the inboard piece ending at (or beyond) x.
  const double t = (x - x_[i - 1]) / (x_[i] - x_[i - 1]);
  return v_[i - 1] + t * (v_[i] - v_[i - 1]);
}

std::vector<double> SpanFunction::breakpoints() const {
  std::vector<double> b = x_;
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

double SpanFunction::minimum(double a, double b) const {
  double lowest = std::min((*this)(a), left_limit(b));
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (x_[i] >= a && x_[i] <= b) lowest = std::min(lowest, v_[i]);
  return lowest;
}

// ---------------------------------------------------------------------------------------------------------
// ModeShape

ModeShape::ModeShape(Field field_, int index_, double omega_squared_, std::vector<double> nodes,
                     std::vector<double> coefficients)
    : field(field_),
      index(index_),
      omega_squared(omega_squared_),
      frequency(std::copysign(std::sqrt(std::abs(omega_squared_)), omega_squared_)),
      nodes_(std::move(nodes)),
      coefficients_(std::move(coefficients)) {
  if (nodes_.size() < 2) fail("mode shape needs at least two mesh nodes");
  for (std::size_t i = 1; i < nodes_.size(); ++i)
    if (!(nodes_[i] > nodes_[i - 1])) fail("mode shape mesh must be strictly ascending");
  const std::size_t expected = field == Field::torsion ? 3 * (nodes_.size() - 1) + 1 : 2 * nodes_.size();
  if (coefficients_.size() != expected)
    fail("mode shape has " + std::to_string(coefficients_.size()) + " coefficients, expected " +
         std::to_string(expected));
}

ModeShape::Local ModeShape::locate(double x) const {
  if (nodes_.empty()) throw std::logic_error("structure: evaluating an empty ModeShape");
  const double span = nodes_.back() - nodes_.front();
  const double slack = 1e-12 * span;
  if (!(x >= nodes_.front() - slack && x <= nodes_.back() + slack))
    throw std::invalid_argument("structure: station x = " + format_number(x) + " outside the blade [" +
                            format_number(nodes_.front()) + ", " + format_number(nodes_.back()) + "]");
  const auto it = std::upper_bound(nodes_.begin(), nodes_.end(), x);
  std::size_t el = it == nodes_.begin() ? 0 : static_cast<std::size_t>(std::distance(nodes_.begin(), it) - 1);
  el = std::min(el, nodes_.size() - 2);
  const double h = nodes_[el + 1] - nodes_[el];
  return {el, std::clamp((x - nodes_[el]) / h, 0.0, 1.0), h};
}

namespace {
// Derivative `order` (0, 1, 2) of the element interpolation at local s.
double evaluate(Field field, const std::vector<double>& c, std::size_t element, double s, double h, int order) {
  auto pick = [order](const auto& basis) -> std::array<double, 4> {
    return order == 0 ? basis.n : order == 1 ? basis.d1 : basis.d2;
  };
  const bool torsion = field == Field::torsion;
  const std::size_t first = torsion ? 3 * element : 2 * element;
  const std::array<double, 4> f = torsion ? pick(LagrangeBasis(s, h)) : pick(HermiteBasis(s, h));
  return c[first] * f[0] + c[first + 1] * f[1] + c[first + 2] * f[2] + c[first + 3] * f[3];
}
}  // namespace

double ModeShape::value(double x) const {
  const Local l = locate(x);
  return evaluate(field, coefficients_, l.element, l.s, l.h, 0);
}

double ModeShape::value(double x, int derivative) const {
  if (derivative < 0 || derivative > 2)
    fail("mode shape derivative order must be 0, 1 or 2, got " + std::to_string(derivative));
  const Local l = locate(x);
  return evaluate(field, coefficients_, l.element, l.s, l.h, derivative);
}

std::array<double, 3> ModeShape::derivatives(double x) const {
  const Local l = locate(x);
  return {evaluate(field, coefficients_, l.element, l.s, l.h, 0),
          evaluate(field, coefficients_, l.element, l.s, l.h, 1),
          evaluate(field, coefficients_, l.element, l.s, l.h, 2)};
}

double ModeShape::slope(double x) const {
  const Local l = locate(x);
  return evaluate(field, coefficients_, l.element, l.s, l.h, 1);
}

double ModeShape::curvature(double x) const {
  const Local l = locate(x);
  return evaluate(field, coefficients_, l.element, l.s, l.h, 2);
}

// ---------------------------------------------------------------------------------------------------------
// Modes and calibration

std::vector<ModeShape> field_modes(const BeamProperties& blade, const RootConditions& root, Field field, int modes,
                                   int elements) {
  validate(blade, root, field, modes, elements);
  if (field == Field::torsion && !has_torsion_data(blade))
    fail("torsion modes need the radii of gyration k_m1, k_m2 (both are zero)");
  const Mesh mesh = build_mesh(blade, elements);
  return solve(discretise(blade, root, field, mesh), blade, modes, mesh);
}

ModeSet rotating_modes(const BeamProperties& blade, const RootConditions& root, int modes_per_field, int elements) {
  ModeSet set;
  set.lag = field_modes(blade, root, Field::lag, modes_per_field, elements);
  set.flap = field_modes(blade, root, Field::flap, modes_per_field, elements);
  if (has_torsion_data(blade)) set.torsion = field_modes(blade, root, Field::torsion, modes_per_field, elements);
  return set;
}

double lowest_omega_squared(const BeamProperties& blade, const RootConditions& root, Field field, int elements) {
  validate(blade, root, field, 1, elements);
  if (field == Field::torsion && !has_torsion_data(blade))
    fail("torsion modes need the radii of gyration k_m1, k_m2 (both are zero)");
  const Mesh mesh = build_mesh(blade, elements);
  const FieldModel model = discretise(blade, root, field, mesh);
  // K + sigma M on the free degrees of freedom, assembled straight into a sparse matrix (banded: element blocks
  // overlap in the shared nodal coefficients). The shift of solve(): positive definite, the lowest omega^2 the
  // dominant 1/(omega^2 + sigma).
  const double sigma = 1.0 + blade.cos_precone_sq;
  std::vector<int> index(model.size, -1);
  for (std::size_t i = 0; i < model.free.size(); ++i) index[static_cast<std::size_t>(model.free[i])] = static_cast<int>(i);
  std::vector<Eigen::Triplet<double>> kt, mt;
  for (std::size_t el = 0; el < model.elements.size(); ++el) {
    const Element& element = model.elements[el];
    Eigen::Matrix4d ke, me;
    element_matrices(model, element, ke, me);
    const std::size_t offset = model.stride() * el;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const int r = index[offset + static_cast<std::size_t>(i)], c = index[offset + static_cast<std::size_t>(j)];
        if (r < 0 || c < 0) continue;
        kt.emplace_back(r, c, ke(i, j) + sigma * me(i, j));
        mt.emplace_back(r, c, me(i, j));
      }
  }
  if (model.spring_dof >= 0 && index[static_cast<std::size_t>(model.spring_dof)] >= 0) {
    const int r = index[static_cast<std::size_t>(model.spring_dof)];
    kt.emplace_back(r, r, model.spring);
  }
  const auto nf = static_cast<Eigen::Index>(model.free.size());
  Eigen::SparseMatrix<double> shifted(nf, nf), m(nf, nf);
  shifted.setFromTriplets(kt.begin(), kt.end());
  m.setFromTriplets(mt.begin(), mt.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(shifted);
  auto dense = [&] { return solve(model, blade, 1, mesh).front().omega_squared; };
  if (ldlt.info() != Eigen::Success) return dense();
  // Start from a positive ramp (the lowest mode of every field has no interior node, so they overlap).
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nf, 1.0, 2.0);
  // The Rayleigh quotient from the element energies (sums of squares, as solve() reports omega^2): x'Kx itself
  // cancels large stiffness entries (~1/h^3) and carries ~1e-10 relative rounding.
  Eigen::VectorXd full = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.size));
  auto quotient = [&](const Eigen::VectorXd& v) {
    full(model.free) = v;
    const auto [strain, kinetic] = energies(model, full);
    return strain / kinetic;
  };
  double rq = quotient(x), previous = std::numeric_limits<double>::infinity();
  for (int it = 0; it < 400; ++it) {
    Eigen::VectorXd y = ldlt.solve(m * x);
    if (ldlt.info() != Eigen::Success || !y.allFinite()) return dense();
    x = y / y.norm();
    const double next = quotient(x);
    const double change = std::abs(next - rq), scale = std::max(1.0, std::abs(next));
    rq = next;
    // Converged: the change is at rounding level, or below 1e-13 and no longer falling (the rounding floor of
    // an ill-conditioned K, e.g. a very stiff trial blade). The Rayleigh quotient error is change/(1 - r^2),
    // r the ratio of the two dominant inverse eigenvalues.
    if (it > 2 && (change <= 1e-15 * scale || (change <= 1e-13 * scale && change >= previous))) return rq;
    previous = change;
  }
  return dense();  // the lowest pair is too close for the power iteration
}

double stiffness_for_frequency(const BeamProperties& blade, const RootConditions& root, Field field,
                               double target_frequency, bool rotating, int elements) {
  const std::string what = std::string(field_name(field)) + " target " + format_number(target_frequency) + " per rev";
  if (!finite(target_frequency)) fail(what + ": not finite");
  BeamProperties trial = blade;
  if (!rotating) trial.cos_precone_sq = 0.0;
  const double goal = target_frequency * std::abs(target_frequency);
  auto residual = [&](double stiffness) {
    stiffness_of(trial, field) = SpanFunction::constant(stiffness);
    return lowest_omega_squared(trial, root, field, elements) - goal;
  };
  const double gtol = 1e-14 * std::max(1.0, std::abs(goal));

  double lo = 0.0;
  double g_lo = residual(lo);
  if (std::abs(g_lo) <= gtol) return lo;
  if (g_lo > 0.0)
    fail(what + " is below the zero-stiffness value " +
         format_number(std::copysign(std::sqrt(std::abs(g_lo + goal)), g_lo + goal)) + " per rev");
  // omega^2 grows at most linearly with the stiffness; expand geometrically until the target is bracketed.
  double hi = 1e-2;
  double g_hi = residual(hi);
  while (g_hi < 0.0) {
    lo = hi;
    g_lo = g_hi;
    hi *= 8.0;
    if (hi > 1e12)
      fail(what + " is above the stiff-blade limit " +
           format_number(std::copysign(std::sqrt(std::abs(g_lo + goal)), g_lo + goal)) +
           " per rev (hinged root: the rigid-blade frequency)");
    g_hi = residual(hi);
  }
  if (std::abs(g_hi) <= gtol) return hi;
  return brent(residual, lo, hi, g_lo, g_hi, gtol);
}

}  // namespace rotor
