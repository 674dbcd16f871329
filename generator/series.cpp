#include "series.hpp"

#include <algorithm>

namespace rotorgen {

using GiNaC::ex;

GiNaC::ex trig_normal(const GiNaC::ex& e) {
  const ex x = GiNaC::expand(e);
  if (!x.has(GiNaC::cos(GiNaC::wild()))) return x;
  return GiNaC::expand(x.subs(GiNaC::pow(GiNaC::cos(GiNaC::wild()), 2) == 1 - GiNaC::pow(GiNaC::sin(GiNaC::wild()), 2),
                              GiNaC::subs_options::algebraic));
}

Series Series::term(const ex& e, int degree, int n) {
  Series r(n);
  if (degree <= n) r[degree] = GiNaC::expand(e);
  return r;
}

Series Series::operator+(const Series& o) const {
  const int n = std::min(max_degree(), o.max_degree());
  Series r(n);
  for (int k = 0; k <= n; ++k) r[k] = (*this)[k] + o[k];
  return r;
}

Series Series::operator-(const Series& o) const {
  const int n = std::min(max_degree(), o.max_degree());
  Series r(n);
  for (int k = 0; k <= n; ++k) r[k] = (*this)[k] - o[k];
  return r;
}

Series Series::operator-() const {
  Series r(max_degree());
  for (int k = 0; k <= max_degree(); ++k) r[k] = -(*this)[k];
  return r;
}

Series& Series::operator+=(const Series& o) {
  *this = *this + o;
  return *this;
}

Series Series::operator*(const Series& o) const {
  const int n = std::min(max_degree(), o.max_degree());
  Series r(n);
  for (int i = 0; i <= n; ++i) {
    if ((*this)[i].is_zero()) continue;
    for (int j = 0; i + j <= n; ++j) {
      if (o[j].is_zero()) continue;
      r[i + j] += (*this)[i] * o[j];
    }
  }
  for (int k = 0; k <= n; ++k) r[k] = trig_normal(r[k]);
  return r;
}

Series Series::operator*(const ex& s) const {
  Series r(max_degree());
  for (int k = 0; k <= max_degree(); ++k) r[k] = trig_normal((*this)[k] * s);
  return r;
}

Series Series::diff(const GiNaC::symbol& sym, int weight) const {
  Series r(max_degree() - weight);
  for (int k = 0; k <= r.max_degree(); ++k) r[k] = trig_normal((*this)[k + weight].diff(sym));
  return r;
}

Series Series::truncated(int n) const {
  Series r(std::min(n, max_degree()));
  for (int k = 0; k <= r.max_degree(); ++k) r[k] = (*this)[k];
  return r;
}

ex Series::sum(int n) const {
  ex s = 0;
  for (int k = 0; k <= std::min(n, max_degree()); ++k) s += (*this)[k];
  return s;
}

namespace {
// sum_k a_k h^k for a power series without constant part h, k = 0..n
Series taylor(const Series& h, const std::vector<ex>& a) {
  const int n = h.max_degree();
  Series result = Series::term(a.empty() ? ex(0) : a[0], 0, n);
  Series power = Series::term(1, 0, n);
  for (std::size_t k = 1; k < a.size() && static_cast<int>(k) <= n; ++k) {
    power = power * h;
    if (!a[k].is_zero()) result += power * a[k];
  }
  return result;
}

Series without_constant(const Series& s) {
  Series h = s;
  h[0] = 0;
  return h;
}
}  // namespace

Series sin(const Series& s) {
  const int n = s.max_degree();
  const Series h = without_constant(s);
  std::vector<ex> sa(static_cast<std::size_t>(n) + 1, ex(0)), ca(static_cast<std::size_t>(n) + 1, ex(0));
  GiNaC::numeric f = 1;
  for (int k = 0; k <= n; ++k) {
    if (k > 0) f = f * k;
    const ex c = GiNaC::numeric(1) / f;
    if (k % 4 == 0) ca[k] = c;
    if (k % 4 == 1) sa[k] = c;
    if (k % 4 == 2) ca[k] = -c;
    if (k % 4 == 3) sa[k] = -c;
  }
  const ex s0 = s[0];
  return taylor(h, ca) * GiNaC::sin(s0) + taylor(h, sa) * GiNaC::cos(s0);
}

Series cos(const Series& s) {
  const int n = s.max_degree();
  const Series h = without_constant(s);
  std::vector<ex> sa(static_cast<std::size_t>(n) + 1, ex(0)), ca(static_cast<std::size_t>(n) + 1, ex(0));
  GiNaC::numeric f = 1;
  for (int k = 0; k <= n; ++k) {
    if (k > 0) f = f * k;
    const ex c = GiNaC::numeric(1) / f;
    if (k % 4 == 0) ca[k] = c;
    if (k % 4 == 1) sa[k] = c;
    if (k % 4 == 2) ca[k] = -c;
    if (k % 4 == 3) sa[k] = -c;
  }
  const ex s0 = s[0];
  return taylor(h, ca) * GiNaC::cos(s0) - taylor(h, sa) * GiNaC::sin(s0);
}

Series sqrt_one_plus(const Series& h) {
  // binomial series (1 + h)^(1/2)
  const int n = h.max_degree();
  std::vector<ex> a(static_cast<std::size_t>(n) + 1);
  GiNaC::numeric c = 1;
  for (int k = 0; k <= n; ++k) {
    a[k] = c;
    c = c * (GiNaC::numeric(1, 2) - k) / (k + 1);
  }
  return taylor(without_constant(h), a);
}

Series inverse_one_plus(const Series& h) {
  const int n = h.max_degree();
  std::vector<ex> a(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) a[k] = (k % 2 == 0) ? 1 : -1;
  return taylor(without_constant(h), a);
}

Series dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 scale(const Vec3& a, const Series& s) { return {a[0] * s, a[1] * s, a[2] * s}; }

Vec3 mul(const Mat3& m, const Vec3& v) { return {dot(m[0], v), dot(m[1], v), dot(m[2], v)}; }

Vec3 mul_t(const Mat3& m, const Vec3& v) {
  Vec3 r;
  for (int j = 0; j < 3; ++j) r[j] = m[0][j] * v[0] + m[1][j] * v[1] + m[2][j] * v[2];
  return r;
}

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}

}  // namespace rotorgen
