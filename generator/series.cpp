#include "series.hpp"

#include <algorithm>
#include <memory>
#include <set>

namespace rotorgen {

using GiNaC::ex;

namespace {

// The reference implementation: pattern substitution on the expanded expression. Kept for the shapes the
// fast path does not handle (cos inside a function argument or under a non-integer/negative power).
ex trig_normal_subs(const ex& x) {
  return GiNaC::expand(x.subs(GiNaC::pow(GiNaC::cos(GiNaC::wild()), 2) == 1 - GiNaC::pow(GiNaC::sin(GiNaC::wild()), 2),
                              GiNaC::subs_options::algebraic));
}

bool is_cos(const ex& f) { return GiNaC::is_the_function<GiNaC::cos_SERIAL>(f); }

// Does e contain a cos(...)? A plain walk: GiNaC's has() with a wildcard pattern goes through the matcher.
bool has_cos(const ex& e) {
  if (GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::numeric>(e)) return false;
  if (is_cos(e)) return true;
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (has_cos(e.op(i))) return true;
  return false;
}

// How one factor of an expanded monomial stands with respect to the cos^2 rule.
enum class FactorKind { plain, reducible, unknown };

FactorKind classify_factor(const ex& f) {
  if (GiNaC::is_a<GiNaC::symbol>(f) || GiNaC::is_a<GiNaC::numeric>(f)) return FactorKind::plain;
  if (GiNaC::is_a<GiNaC::function>(f)) {
    for (std::size_t i = 0; i < f.nops(); ++i)
      if (has_cos(f.op(i))) return FactorKind::unknown;
    return FactorKind::plain;
  }
  if (GiNaC::is_a<GiNaC::power>(f)) {
    const ex& b = f.op(0);
    const ex& e = f.op(1);
    if (GiNaC::is_a<GiNaC::symbol>(b)) return FactorKind::plain;
    if (is_cos(b)) {
      if (has_cos(b.op(0))) return FactorKind::unknown;
      if (!GiNaC::is_a<GiNaC::numeric>(e) || !GiNaC::ex_to<GiNaC::numeric>(e).is_pos_integer())
        return FactorKind::unknown;
      return FactorKind::reducible;  // cos(a)^n, n >= 2 (GiNaC never stores n = 1 as a power)
    }
    if (GiNaC::is_a<GiNaC::function>(b)) return classify_factor(b);
    return has_cos(f) ? FactorKind::unknown : FactorKind::plain;
  }
  return has_cos(f) ? FactorKind::unknown : FactorKind::plain;
}

// cos(a)^n -> cos(a)^(n mod 2) (1 - sin(a)^2)^(n div 2).
ex reduce_cos_power(const ex& p) {
  const ex& c = p.op(0);
  const long n = GiNaC::ex_to<GiNaC::numeric>(p.op(1)).to_long();
  const ex one_minus_s2 = 1 - GiNaC::pow(GiNaC::sin(c.op(0)), 2);
  return GiNaC::pow(one_minus_s2, n / 2) * (n % 2 ? c : ex(1));
}

// Reduce one monomial of an expanded sum; sets *unknown when the fast path cannot decide.
ex reduce_term(const ex& t, bool* changed, bool* unknown) {
  if (GiNaC::is_a<GiNaC::mul>(t)) {
    GiNaC::exvector factors;
    bool any = false;
    for (std::size_t i = 0; i < t.nops(); ++i) {
      const ex& f = t.op(i);
      const FactorKind k = classify_factor(f);
      if (k == FactorKind::unknown) {
        *unknown = true;
        return t;
      }
      if (k == FactorKind::reducible) {
        any = true;
        factors.push_back(reduce_cos_power(f));
      } else {
        factors.push_back(f);
      }
    }
    if (!any) return t;
    *changed = true;
    return GiNaC::expand(GiNaC::mul(factors));
  }
  const FactorKind k = classify_factor(t);
  if (k == FactorKind::unknown) {
    *unknown = true;
    return t;
  }
  if (k == FactorKind::plain) return t;
  *changed = true;
  return GiNaC::expand(reduce_cos_power(t));
}

}  // namespace

// Fast path: walk the monomials of the expanded expression once and rewrite only those with a factor
// cos(a)^n, n >= 2. Equal to the substitution cos^2 -> 1 - sin^2 followed by expand (the canonical form is an
// expanded polynomial in which no cos has degree above 1), but without GiNaC's pattern matcher.
GiNaC::ex trig_normal(const GiNaC::ex& e) {
  const ex x = GiNaC::expand(e);
  bool changed = false, unknown = false;
  if (GiNaC::is_a<GiNaC::add>(x)) {
    GiNaC::exvector terms;
    terms.reserve(x.nops());
    for (std::size_t i = 0; i < x.nops() && !unknown; ++i) terms.push_back(reduce_term(x.op(i), &changed, &unknown));
    if (unknown) return trig_normal_subs(x);
    if (!changed) return x;
    return GiNaC::expand(GiNaC::add(terms));
  }
  const ex r = reduce_term(x, &changed, &unknown);
  if (unknown) return trig_normal_subs(x);
  return changed ? GiNaC::expand(r) : x;
}

namespace {

// The terms of a sum and, for every symbol, the terms that contain it. Tangents differentiate the same
// density by one column after another, so the index of the last few sums is kept (a cache only: which
// entry is found never changes a result).
struct TermIndex {
  ex sum;  // held, so that the identity test below cannot be fooled by a reused address
  GiNaC::exvector terms;
  std::map<ex, std::vector<std::size_t>, GiNaC::ex_is_less> containing;

  explicit TermIndex(const ex& e) : sum(e) {
    terms.reserve(e.nops());
    for (std::size_t i = 0; i < e.nops(); ++i) terms.push_back(e.op(i));
    for (std::size_t i = 0; i < terms.size(); ++i) {
      std::set<ex, GiNaC::ex_is_less> seen;
      for (auto it = terms[i].preorder_begin(); it != terms[i].preorder_end(); ++it)
        if (GiNaC::is_a<GiNaC::symbol>(*it) && seen.insert(*it).second) containing[*it].push_back(i);
    }
  }
};

const TermIndex& term_index(const ex& e) {
  thread_local std::vector<std::unique_ptr<TermIndex>> recent;  // most recent first
  for (std::size_t i = 0; i < recent.size(); ++i) {
    if (GiNaC::are_ex_trivially_equal(recent[i]->sum, e)) {
      if (i) std::rotate(recent.begin(), recent.begin() + static_cast<std::ptrdiff_t>(i),
                         recent.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      return *recent.front();
    }
  }
  if (recent.size() == 8) recent.pop_back();
  recent.insert(recent.begin(), std::make_unique<TermIndex>(e));
  return *recent.front();
}

}  // namespace

GiNaC::ex diff_terms(const GiNaC::ex& e, const GiNaC::symbol& s) {
  if (!GiNaC::is_a<GiNaC::add>(e)) return e.has(s) ? e.diff(s) : ex(0);
  if (e.nops() < 16) {
    GiNaC::exvector d;
    for (std::size_t i = 0; i < e.nops(); ++i)
      if (e.op(i).has(s)) d.push_back(e.op(i).diff(s));
    return GiNaC::add(d);
  }
  const TermIndex& idx = term_index(e);
  const auto it = idx.containing.find(s);
  if (it == idx.containing.end()) return 0;
  GiNaC::exvector d;
  d.reserve(it->second.size());
  for (std::size_t i : it->second) d.push_back(idx.terms[i].diff(s));
  return GiNaC::add(d);
}

// ---- the polynomial arithmetic behind Series ------------------------------------------------------------

namespace {

using detail::Monomial;
using detail::Poly;

// Every atom met so far, with what the arithmetic needs to know about it. Ids are given in the order atoms
// are first met; they only order the terms of a Poly, and the GiNaC form of a Poly does not depend on that
// order (GiNaC sorts sums and products canonically), so the output is deterministic either way.
struct Atoms {
  std::vector<ex> of;
  std::map<ex, int, GiNaC::ex_is_less> index;
  std::vector<bool> is_symbol;
  std::map<int, Poly> cos_square;                      // id of cos(a) -> 1 - sin(a)^2
  std::map<std::pair<int, int>, Poly> derivative;      // (atom, symbol atom) -> d atom / d symbol

  static Atoms& get() {
    static Atoms k;
    return k;
  }
  int id(const ex& a) {
    auto it = index.find(a);
    if (it != index.end()) return it->second;
    const int i = static_cast<int>(of.size());
    of.push_back(a);
    is_symbol.push_back(GiNaC::is_a<GiNaC::symbol>(a));
    index.emplace(a, i);
    return i;
  }
};

void add_term(Poly& p, const Monomial& m, const GiNaC::numeric& c) {
  if (c.is_zero()) return;
  auto [it, inserted] = p.emplace(m, c);
  if (!inserted) {
    it->second += c;
    if (it->second.is_zero()) p.erase(it);
  }
}

void add_poly(Poly& p, const Poly& q, const GiNaC::numeric& scale = 1) {
  for (const auto& [m, c] : q) add_term(p, m, c * scale);
}

Poly from_ex(const ex& e);
void add_product(Poly& r, const Poly& a, const Poly& b);

// 1 - sin(a)^2 for the atom cos(a).
const Poly& cos_square(int id) {
  Atoms& A = Atoms::get();
  auto it = A.cos_square.find(id);
  if (it != A.cos_square.end()) return it->second;
  Poly p = from_ex(1 - GiNaC::pow(GiNaC::sin(A.of[static_cast<std::size_t>(id)].op(0)), 2));
  return A.cos_square.emplace(id, std::move(p)).first->second;
}

// Add c * m to r, replacing cos(a)^2 by 1 - sin(a)^2 (the canonical form of trig_normal).
void add_reduced(Poly& r, Monomial m, const GiNaC::numeric& c) {
  const Atoms& A = Atoms::get();
  for (std::size_t i = 0; i < m.size(); ++i) {
    const int id = m[i].first;
    if (m[i].second < 2 || A.is_symbol[static_cast<std::size_t>(id)] ||
        !is_cos(A.of[static_cast<std::size_t>(id)]))
      continue;
    if ((m[i].second -= 2) == 0) m.erase(m.begin() + static_cast<std::ptrdiff_t>(i));
    Poly rest;
    rest.emplace(std::move(m), c);
    add_product(r, rest, cos_square(id));
    return;
  }
  add_term(r, m, c);
}

Monomial times(const Monomial& a, const Monomial& b) {
  Monomial m;
  m.reserve(a.size() + b.size());
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].first < b[j].first)) {
      m.push_back(a[i++]);
    } else if (i == a.size() || b[j].first < a[i].first) {
      m.push_back(b[j++]);
    } else {
      const int e = a[i].second + b[j].second;
      if (e != 0) m.emplace_back(a[i].first, e);
      ++i;
      ++j;
    }
  }
  return m;
}

void add_product(Poly& r, const Poly& a, const Poly& b) {
  for (const auto& [ma, ca] : a)
    for (const auto& [mb, cb] : b) add_reduced(r, times(ma, mb), ca * cb);
}

Poly product(const Poly& a, const Poly& b) {
  Poly r;
  add_product(r, a, b);
  return r;
}

Poly constant(const GiNaC::numeric& c) {
  Poly p;
  if (!c.is_zero()) p.emplace(Monomial{}, c);
  return p;
}

Poly atom_power(const ex& a, int n) {
  Poly r;
  add_reduced(r, Monomial{{Atoms::get().id(a), n}}, 1);
  return r;
}

// The canonical polynomial of any expression: products and positive integer powers of sums are multiplied
// out (as GiNaC::expand does); symbols, functions and anything else are atoms.
Poly from_ex(const ex& e) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return constant(GiNaC::ex_to<GiNaC::numeric>(e));
  if (GiNaC::is_a<GiNaC::add>(e)) {
    Poly r;
    for (std::size_t i = 0; i < e.nops(); ++i) add_poly(r, from_ex(e.op(i)));
    return r;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    Poly r = constant(1);
    for (std::size_t i = 0; i < e.nops(); ++i) r = product(r, from_ex(e.op(i)));
    return r;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const ex& b = e.op(0);
    const ex& x = e.op(1);
    if (GiNaC::is_a<GiNaC::numeric>(x) && GiNaC::ex_to<GiNaC::numeric>(x).is_integer()) {
      const int n = GiNaC::ex_to<GiNaC::numeric>(x).to_int();
      if (GiNaC::is_a<GiNaC::add>(b)) {
        if (n < 0) return atom_power(GiNaC::expand(e), 1);
        const Poly pb = from_ex(b);
        Poly r = constant(1);
        for (int k = 0; k < n; ++k) r = product(r, pb);
        return r;
      }
      if (GiNaC::is_a<GiNaC::symbol>(b) || GiNaC::is_a<GiNaC::function>(b)) return atom_power(b, n);
    }
    return atom_power(e, 1);
  }
  return atom_power(e, 1);
}

ex to_ex(const Poly& p) {
  const Atoms& A = Atoms::get();
  GiNaC::exvector terms;
  terms.reserve(p.size());
  for (const auto& [m, c] : p) {
    GiNaC::exvector f;
    f.reserve(m.size() + 1);
    f.push_back(c);
    for (const auto& [id, n] : m) f.push_back(GiNaC::pow(A.of[static_cast<std::size_t>(id)], n));
    terms.push_back(GiNaC::mul(f));
  }
  return GiNaC::add(terms);
}

// d atom / d sym as a polynomial (sin(theta) -> cos(theta), ...), cached.
const Poly& atom_derivative(int atom, int sym_atom) {
  Atoms& A = Atoms::get();
  auto it = A.derivative.find({atom, sym_atom});
  if (it != A.derivative.end()) return it->second;
  const ex& a = A.of[static_cast<std::size_t>(atom)];
  Poly d = a.has(A.of[static_cast<std::size_t>(sym_atom)])
               ? from_ex(a.diff(GiNaC::ex_to<GiNaC::symbol>(A.of[static_cast<std::size_t>(sym_atom)])))
               : Poly{};
  return A.derivative.emplace(std::make_pair(atom, sym_atom), std::move(d)).first->second;
}

// d p / d sym, added to r with the factor `scale` (a polynomial, e.g. the symbol of a chain rule).
void add_derivative(Poly& r, const Poly& p, const GiNaC::symbol& sym, const Poly& scale) {
  Atoms& A = Atoms::get();
  const int s = A.id(sym);
  for (const auto& [m, c] : p) {
    for (std::size_t i = 0; i < m.size(); ++i) {
      const auto [id, n] = m[i];
      const Poly* inner = nullptr;
      if (id != s) {
        if (A.is_symbol[static_cast<std::size_t>(id)]) continue;
        inner = &atom_derivative(id, s);
        if (inner->empty()) continue;
      }
      Monomial rest = m;
      if (n == 1) rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
      else rest[i].second = n - 1;
      Poly t;
      t.emplace(std::move(rest), c * n);
      if (inner) t = product(t, *inner);
      add_product(r, t, scale);
    }
  }
}

bool poly_has(const Poly& p, const GiNaC::symbol& sym) {
  Atoms& A = Atoms::get();
  const int s = A.id(sym);
  for (const auto& [m, c] : p)
    for (const auto& [id, n] : m)
      if (id == s || (!A.is_symbol[static_cast<std::size_t>(id)] && A.of[static_cast<std::size_t>(id)].has(sym)))
        return true;
  return false;
}

}  // namespace

const detail::Poly& Series::poly(int k) const {
  Coef& c = c_[static_cast<std::size_t>(k)];
  if (c.written) {
    c.p = from_ex(c.e);
    c.written = false;
    c.normal = false;
    c.e_valid = false;  // the written form may not be canonical
  }
  return c.p;
}

void Series::set(int k, detail::Poly p) {
  Coef& c = c_[static_cast<std::size_t>(k)];
  c.p = std::move(p);
  c.written = false;
  c.normal = false;
  c.e_valid = false;
}

const ex& Series::operator[](int k) const {
  const Coef& c = c_[static_cast<std::size_t>(k)];
  if (!c.e_valid && !c.written) {
    c.e = to_ex(c.p);
    c.e_valid = true;
  }
  return c.e;
}

ex& Series::operator[](int k) {
  Coef& c = c_[static_cast<std::size_t>(k)];
  if (!c.e_valid && !c.written) c.e = to_ex(c.p);
  c.written = true;
  c.normal = false;
  c.e_valid = false;
  return c.e;
}

Series Series::term(const ex& e, int degree, int n) {
  Series r(n);
  if (degree <= n) r.set(degree, from_ex(e));
  return r;
}

Series Series::operator+(const Series& o) const {
  const int n = std::min(max_degree(), o.max_degree());
  Series r(n);
  for (int k = 0; k <= n; ++k) {
    Poly p = poly(k);
    add_poly(p, o.poly(k));
    r.set(k, std::move(p));
  }
  return r;
}

Series Series::operator-(const Series& o) const {
  const int n = std::min(max_degree(), o.max_degree());
  Series r(n);
  for (int k = 0; k <= n; ++k) {
    Poly p = poly(k);
    add_poly(p, o.poly(k), -1);
    r.set(k, std::move(p));
  }
  return r;
}

Series Series::operator-() const {
  Series r(max_degree());
  for (int k = 0; k <= max_degree(); ++k) {
    Poly p;
    add_poly(p, poly(k), -1);
    r.set(k, std::move(p));
  }
  return r;
}

Series& Series::operator+=(const Series& o) {
  *this = *this + o;
  return *this;
}

Series Series::operator*(const Series& o) const {
  const int n = std::min(max_degree(), o.max_degree());
  std::vector<Poly> r(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const Poly& a = poly(i);
    if (a.empty()) continue;
    for (int j = 0; i + j <= n; ++j) {
      const Poly& b = o.poly(j);
      if (!b.empty()) add_product(r[static_cast<std::size_t>(i + j)], a, b);
    }
  }
  Series out(n);
  for (int k = 0; k <= n; ++k) out.set(k, std::move(r[static_cast<std::size_t>(k)]));
  return out;
}

Series Series::operator*(const ex& s) const {
  const Poly f = from_ex(s);
  Series r(max_degree());
  for (int k = 0; k <= max_degree(); ++k) r.set(k, product(poly(k), f));
  return r;
}

Series Series::diff(const GiNaC::symbol& sym, int weight) const {
  Series r(max_degree() - weight);
  const Poly one = constant(1);
  for (int k = 0; k <= r.max_degree(); ++k) {
    Poly p;
    add_derivative(p, poly(k + weight), sym, one);
    r.set(k, std::move(p));
  }
  return r;
}

Series Series::chain(const std::vector<std::tuple<GiNaC::symbol, GiNaC::symbol, int>>& map) const {
  std::vector<Poly> r(static_cast<std::size_t>(max_degree()) + 1);
  for (const auto& [from, to, shift] : map) {
    const Poly target = from_ex(to);
    for (int d = 0; d <= max_degree(); ++d) {
      const int k = d + shift;
      if (k < 0 || k > max_degree()) continue;
      add_derivative(r[static_cast<std::size_t>(d)], poly(k), from, target);
    }
  }
  Series out(max_degree());
  for (int d = 0; d <= max_degree(); ++d) out.set(d, std::move(r[static_cast<std::size_t>(d)]));
  return out;
}

bool Series::has(int k, const GiNaC::symbol& sym) const { return poly_has(poly(k), sym); }

void Series::assign_terms(int k, const GiNaC::exvector& monomials) {
  Coef& c = c_[static_cast<std::size_t>(k)];
  c.e = GiNaC::add(monomials);
  c.e_valid = false;
  c.written = true;
  c.normal = true;
}

std::vector<ex> Series::terms(int k) const {
  // A coefficient made by the arithmetic is canonical already; one written from outside is normalised.
  const Coef& c = c_[static_cast<std::size_t>(k)];
  const ex x = c.written && !c.normal ? trig_normal(c.e) : (*this)[k];
  std::vector<ex> out;
  if (x.is_zero()) return out;
  if (GiNaC::is_a<GiNaC::add>(x)) {
    out.reserve(x.nops());
    for (std::size_t i = 0; i < x.nops(); ++i) out.push_back(x.op(i));
  } else {
    out.push_back(x);
  }
  return out;
}

Series Series::truncated(int n) const {
  Series r(std::min(n, max_degree()));
  for (int k = 0; k <= r.max_degree(); ++k) r.set(k, poly(k));
  return r;
}

ex Series::sum(int n) const {
  Poly p;
  for (int k = 0; k <= std::min(n, max_degree()); ++k) add_poly(p, poly(k));
  return to_ex(p);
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

std::vector<GiNaC::ex> summands(const GiNaC::ex& e) {
  std::vector<GiNaC::ex> out;
  if (e.is_zero()) return out;
  if (GiNaC::is_a<GiNaC::add>(e)) {
    out.reserve(e.nops());
    for (std::size_t i = 0; i < e.nops(); ++i) out.push_back(e.op(i));
  } else {
    out.push_back(e);
  }
  return out;
}

}  // namespace rotorgen
