// Truncated power series in the bookkeeping parameter: the engine of the ordering scheme.
//
// Every orderable symbol s of order p/q is carried as delta^(p D/q) s, with delta = eps^(1/D) and D the least
// common denominator of the scheme's orders. A Series stores the coefficients of delta^0 ... delta^n, each
// an expanded GiNaC expression free of delta; products truncate at n, so intermediate expressions never grow
// past what the scheme keeps (docs/derivation.md §6).
#pragma once

#include <ginac/ginac.h>

#include <array>
#include <vector>

namespace rotorgen {

class Series {
 public:
  Series() = default;
  /// The zero series truncated at degree n.
  explicit Series(int n) : c_(static_cast<std::size_t>(n) + 1, GiNaC::ex(0)) {}
  /// e * delta^degree, truncated at n (zero if degree > n).
  static Series term(const GiNaC::ex& e, int degree, int n);

  int max_degree() const { return static_cast<int>(c_.size()) - 1; }
  const GiNaC::ex& operator[](int k) const { return c_[static_cast<std::size_t>(k)]; }
  GiNaC::ex& operator[](int k) { return c_[static_cast<std::size_t>(k)]; }

  Series operator+(const Series& o) const;
  Series operator-(const Series& o) const;
  Series operator-() const;
  Series operator*(const Series& o) const;       // truncated Cauchy product, coefficients expanded
  Series operator*(const GiNaC::ex& s) const;    // s is of order 0
  Series& operator+=(const Series& o);

  /// Apply f to every coefficient (f must not change orders, e.g. a time derivative).
  template <class F>
  Series map(F f) const {
    Series r(max_degree());
    for (int k = 0; k <= max_degree(); ++k) r[k] = trig_normal(f(c_[static_cast<std::size_t>(k)]));
    return r;
  }
  /// d/d(sym) where sym carries weight w: coefficient k of the result is d c_{k+w} / d sym.
  Series diff(const GiNaC::symbol& sym, int weight) const;
  /// The same series truncated at a lower degree.
  Series truncated(int n) const;
  /// Sum of the coefficients up to degree n (delta = 1).
  GiNaC::ex sum(int n) const;
  GiNaC::ex sum() const { return sum(max_degree()); }

 private:
  std::vector<GiNaC::ex> c_;
};

/// sin, cos of a series: the order-0 part is kept exact (sin, cos of it), the rest is expanded in Taylor
/// series up to the truncation degree.
Series sin(const Series& s);
Series cos(const Series& s);
/// sqrt(1 + h) and 1/(1 + h) for a series h without order-0 part.
Series sqrt_one_plus(const Series& h);
Series inverse_one_plus(const Series& h);

/// Canonical trigonometric form: every cos(a)^2 replaced by 1 - sin(a)^2 (then expanded), so that sums
/// such as m cos^2(theta) + m sin^2(theta) collapse to m and equal expressions compare equal.
GiNaC::ex trig_normal(const GiNaC::ex& e);

using Vec3 = std::array<Series, 3>;
using Mat3 = std::array<Vec3, 3>;  // rows

Series dot(const Vec3& a, const Vec3& b);
Vec3 cross(const Vec3& a, const Vec3& b);
Vec3 operator+(const Vec3& a, const Vec3& b);
Vec3 operator-(const Vec3& a, const Vec3& b);
Vec3 scale(const Vec3& a, const Series& s);
Vec3 mul(const Mat3& m, const Vec3& v);        // m v
Vec3 mul_t(const Mat3& m, const Vec3& v);      // m^T v
Mat3 mul(const Mat3& a, const Mat3& b);

}  // namespace rotorgen
