// Derivation of the ordered weak-form densities (docs/derivation.md).
//
//   frames      (D.1)  rotating frame E, precone frame e, deformed-section triad T = R_theta R_beta R_zeta
//   kinematics  (D.2)  position and inertial velocity of the elastic axis, section angular velocity
//   energy      (D.3)  kinetic energy density, strain energy density, tension terms
//   airloads    (D.4)  quasi-steady strip theory from U_T, U_P, U_R at the 3/4-chord point
//   weak form   (D.5)  Hamilton's principle: coefficients of delta a for every local argument a
//   hub loads   (D.7)  root force and moment densities
//   ordering    (D.6)  truncation and rules, term by term
#include "derive.hpp"

#include <algorithm>
#include <sstream>
#include <numeric>
#include <set>
#include <stdexcept>

#include "series.hpp"
#include "symbols.hpp"

namespace rotorgen {

using GiNaC::ex;
using GiNaC::symbol;

const std::vector<std::string>& residual_variation_args() {
  static const std::vector<std::string> k{"v", "v_x", "v_xx", "w", "w_x", "w_xx", "phi", "phi_x"};
  return k;
}

const std::vector<std::string>& tangent_group_names() {
  static const std::vector<std::string> k{"mass", "damping", "stiffness", "nonlocal", "inputs"};
  return k;
}

const std::vector<std::string>& tangent_group(const std::string& group) {
  static const std::map<std::string, std::vector<std::string>> k{
      {"mass", {"v_tt", "v_xtt", "v_xxtt", "w_tt", "w_xtt", "w_xxtt", "phi_tt", "phi_xtt"}},
      {"damping", {"v_t", "v_xt", "v_xxt", "w_t", "w_xt", "w_xxt", "phi_t", "phi_xt"}},
      {"stiffness", {"v", "v_x", "v_xx", "w", "w_x", "w_xx", "phi", "phi_x"}},
      {"nonlocal", {"u_F", "uF_t", "uF_tt", "N"}},
      {"inputs", {"theta", "theta_t", "theta_tt", "lambda"}},
  };
  return k.at(group);
}

namespace {

// Weight of each symbol in the field degree (fields, rates, accelerations 1; u_F and its rates 2; others 0),
// and its index in the symbol table, looked up by GiNaC's canonical order (deterministic, no addresses).
struct SymbolIndex {
  std::map<ex, std::pair<int, int>, GiNaC::ex_is_less> of;  // symbol -> (table index, field-degree weight)
  SymbolIndex() {
    const Symbols& S = Symbols::get();
    int i = 0;
    for (const auto& s : S.all()) {
      int w = 0;
      if (s.kind == SymbolKind::field || s.kind == SymbolKind::rate || s.kind == SymbolKind::accel) w = 1;
      else if (s.name == "u_F" || s.name == "uF_t" || s.name == "uF_tt") w = 2;
      of.emplace(s.sym, std::make_pair(i++, w));
    }
  }
  static const SymbolIndex& get() {
    static const SymbolIndex k;
    return k;
  }
};

int field_degree_slow(const ex& term) {
  const Symbols& S = Symbols::get();
  int d = 0;
  for (const auto& s : S.all()) {
    if (s.kind == SymbolKind::field || s.kind == SymbolKind::rate || s.kind == SymbolKind::accel) {
      d += term.degree(s.sym);
    } else if (s.name == "u_F" || s.name == "uF_t" || s.name == "uF_tt") {
      d += 2 * term.degree(s.sym);
    }
  }
  return d;
}

// Field degree of one factor of a monomial; false if the factor is not of a monomial's simple shapes.
bool factor_degree(const ex& f, int* d) {
  if (GiNaC::is_a<GiNaC::numeric>(f)) return true;
  if (GiNaC::is_a<GiNaC::symbol>(f)) {
    const auto& idx = SymbolIndex::get().of;
    const auto it = idx.find(f);
    if (it == idx.end()) return false;
    *d += it->second.second;
    return true;
  }
  if (GiNaC::is_a<GiNaC::power>(f)) {
    const ex& e = f.op(1);
    if (!GiNaC::is_a<GiNaC::numeric>(e) || !GiNaC::ex_to<GiNaC::numeric>(e).is_integer()) return false;
    int b = 0;
    if (GiNaC::is_a<GiNaC::function>(f.op(0))) return true;  // sin(theta)^2: degree 0
    if (!GiNaC::is_a<GiNaC::symbol>(f.op(0)) || !factor_degree(f.op(0), &b)) return false;
    *d += b * GiNaC::ex_to<GiNaC::numeric>(e).to_int();
    return true;
  }
  if (GiNaC::is_a<GiNaC::function>(f)) return true;  // degree() of a function is 0 in every symbol
  return false;
}

}  // namespace

int field_degree(const ex& term) {
  int d = 0;
  if (GiNaC::is_a<GiNaC::mul>(term)) {
    for (std::size_t i = 0; i < term.nops(); ++i)
      if (!factor_degree(term.op(i), &d)) return field_degree_slow(term);
    return d;
  }
  if (!factor_degree(term, &d)) return field_degree_slow(term);
  return d;
}

namespace {

int to_weight(const Order& o, int D) { return static_cast<int>(o.num * (D / o.den)); }

// --- ordering context -------------------------------------------------------------------------------------
class Builder {
 public:
  Builder(const Weights& w, int n) : S_(Symbols::get()), w_(w), n_(n) {}

  int n() const { return n_; }
  int weight(const std::string& name) const { return w_.of_symbol.at(name); }
  Series sym(const std::string& name) const { return Series::term(S_(name), weight(name), n_); }
  Series num(const ex& e) const { return Series::term(e, 0, n_); }

  // Chain rule at coefficient level: d/d(chain) with the map a -> a' (docs/derivation.md §D.2).
  Series chain(const Series& s, const std::vector<std::pair<std::string, std::string>>& map) const {
    std::vector<std::tuple<symbol, symbol, int>> rule;
    for (const auto& [from, to] : map) {
      const int shift = weight(from) - weight(to);  // coefficient d of the result needs c_{d + shift}
      const symbol& a = S_(from);
      if (shift > 0) {
        for (int k = 0; k <= s.max_degree(); ++k)
          if (s.has(k, a))
            throw std::runtime_error("the order of '" + to + "' is lower than the order of '" + from +
                                     "': its derivative cannot be truncated consistently (give '" + to +
                                     "' an order >= that of '" + from + "')");
      }
      rule.emplace_back(a, S_(to), shift);
    }
    return s.chain(rule);
  }

  Series dx(const Series& s) const {
    static const std::vector<std::pair<std::string, std::string>> m{
        {"v", "v_x"}, {"v_x", "v_xx"}, {"w", "w_x"}, {"w_x", "w_xx"}, {"phi", "phi_x"}, {"theta", "theta_x"}};
    return chain(s, m);
  }
  Series dt(const Series& s) const {
    static const std::vector<std::pair<std::string, std::string>> m{
        {"v", "v_t"},       {"v_x", "v_xt"},     {"w", "w_t"},         {"w_x", "w_xt"},    {"phi", "phi_t"},
        {"u_F", "uF_t"},    {"theta", "theta_t"}, {"v_t", "v_tt"},     {"v_xt", "v_xtt"},  {"w_t", "w_tt"},
        {"w_xt", "w_xtt"},  {"phi_t", "phi_tt"}, {"uF_t", "uF_tt"},   {"theta_t", "theta_tt"},
        {"v_xx", "v_xxt"},  {"v_xxt", "v_xxtt"}, {"w_xx", "w_xxt"},   {"w_xxt", "w_xxtt"}, {"phi_x", "phi_xt"},
        {"phi_xt", "phi_xtt"}};
    return chain(s, m);
  }
  Vec3 dt(const Vec3& v) const { return {dt(v[0]), dt(v[1]), dt(v[2])}; }
  Mat3 dt(const Mat3& m) const { return {dt(m[0]), dt(m[1]), dt(m[2])}; }
  Vec3 dx(const Vec3& v) const { return {dx(v[0]), dx(v[1]), dx(v[2])}; }
  Mat3 dx(const Mat3& m) const { return {dx(m[0]), dx(m[1]), dx(m[2])}; }

  // d/da of a series, a carrying its own weight: the result's degrees are orders relative to a.
  Series d(const Series& s, const std::string& a) const { return s.diff(S_(a), weight(a)); }
  Vec3 d(const Vec3& v, const std::string& a) const { return {d(v[0], a), d(v[1], a), d(v[2], a)}; }

 private:
  const Symbols& S_;
  const Weights& w_;
  int n_;
};

// --- the physics (docs/derivation.md) ---------------------------------------------------------------------
struct Physics {
  Series kinetic;      // T, kinetic energy density (D.3a)
  Series elastic;      // U_e, strain energy density (D.3b)
  Series tension;      // N G (D.3c)
  Series foreshortening;  // G = g + tension-torsion + tension-offset terms: u_F' of the inextensional axis
  Vec3 force_e;        // aerodynamic force per length in precone-frame components (D.4)
  Series moment_ac;    // noncirculatory pitch-rate couple per length about the section axis t1 (D.4)
  Vec3 force_nc;       // noncirculatory pitch-rate lift per length (e components), acting at r_mid (D.4)
  Vec3 r_mid;          // mid-chord point of the section
  Vec3 axis, t2, normal;  // section rows t1, t2, t3 (e components): the moment axis and the virtual rotation about t1
  Vec3 r_ac;           // position of the aerodynamic center (D.2)
  Vec3 hub_force;      // blade load on the hub per length, rotating-frame components (D.7)
  Vec3 hub_moment;
};

Physics build_physics(const Builder& B) {
  const Symbols& S = Symbols::get();
  const Series one = B.num(1);
  const Series zero = B.num(0);

  // (D.1) precone frame e: e1 = cos(bpc) E1 + sin(bpc) E3, e2 = E2, e3 = -sin(bpc) E1 + cos(bpc) E3.
  const Series bpc = B.sym("precone");
  const Series cb = cos(bpc), sb = sin(bpc);
  const Vec3 Omega{sb, zero, cb};  // shaft angular velocity (Omega = 1) in e components

  // Deformed-section triad: lag rotation zeta about e3, flap rotation beta about the new y axis, twist
  // theta1 = theta + phi about the deformed axis; sin(beta) = w', cos(beta) sin(zeta) = v' (inextensional).
  const Series vx = B.sym("v_x"), wx = B.sym("w_x");
  const Series cbeta = sqrt_one_plus(-(wx * wx));
  const Series sbeta = wx;
  const Series inv_cbeta = inverse_one_plus(cbeta - one);
  const Series szeta = vx * inv_cbeta;
  // t1 = (sqrt(1 - v'^2 - w'^2), v', w'), the unit tangent of the inextensional axis (D.1d); its e1 component also
  // gives the foreshortening g (D.3c).
  const Series tangent_e1 = sqrt_one_plus(-(vx * vx) - wx * wx);
  const Series czeta = tangent_e1 * inv_cbeta;
  const Mat3 Rz{Vec3{czeta, szeta, zero}, Vec3{-szeta, czeta, zero}, Vec3{zero, zero, one}};
  const Mat3 Ry{Vec3{cbeta, zero, sbeta}, Vec3{zero, one, zero}, Vec3{-sbeta, zero, cbeta}};
  const Mat3 T0 = mul(Ry, Rz);  // unpitched deformed frame (t1, t2^0, t3^0), rows in e components
  const Series theta1 = B.sym("theta") + B.sym("phi");
  const Series c1 = cos(theta1), s1 = sin(theta1);
  const Mat3 Rt{Vec3{one, zero, zero}, Vec3{zero, c1, s1}, Vec3{zero, -s1, c1}};
  const Mat3 T = mul(Rt, T0);  // section frame (t1 along the axis, t2 toward the leading edge, t3 normal)

  // (D.2) elastic-axis position (axial displacement = -u_F) and inertial velocity, e components.
  const Vec3 r{B.sym("x") - B.sym("u_F"), B.sym("v"), B.sym("w")};
  const Vec3 V = B.dt(r) + cross(Omega, r);
  // Section angular velocity in section components: relative part from dT/dt plus the shaft rotation.
  const Mat3 Tt = B.dt(T);
  const Vec3 omega = Vec3{dot(Tt[1], T[2]), dot(Tt[2], T[0]), dot(Tt[0], T[1])} + mul(T, Omega);
  const Vec3 Vs = mul(T, V);  // elastic-axis velocity in section components

  // (D.3a) kinetic energy density: (1/2) int rho |V + omega x s|^2 dA, s = eta t2 + zeta t3,
  // int rho = m, int rho eta = m e_g, int rho zeta = 0, int rho eta^2 = m k_m2^2, int rho zeta^2 = m k_m1^2.
  const Series m = B.sym("m"), eg = B.sym("e_g"), km1 = B.sym("k_m1"), km2 = B.sym("k_m2");
  const Series km1sq = km1 * km1, km2sq = km2 * km2;
  const Series half = B.num(GiNaC::numeric(1, 2));
  Physics P;
  P.kinetic = half * m * dot(Vs, Vs) + m * eg * (Vs[2] * omega[0] - Vs[0] * omega[2]) +
              half * m *
                  (omega[1] * omega[1] * km1sq + omega[2] * omega[2] * km2sq +
                   omega[0] * omega[0] * (km1sq + km2sq));

  // (D.3b) curvatures K_i from dT/dx; elastic torsion kappa1 - theta'; bending kappa2 (flap), kappa3 (lag).
  const Mat3 Tx = B.dx(T);
  const Series K1 = dot(Tx[1], T[2]), K2 = dot(Tx[2], T[0]), K3 = dot(Tx[0], T[1]);
  const Series kap1 = K1 - B.sym("theta_x");
  P.elastic = half * B.sym("EI_y") * K2 * K2 + half * B.sym("EI_z") * K3 * K3 + B.sym("EI_yz") * K2 * K3 +
              half * B.sym("GJ") * kap1 * kap1;

  // (D.3c) the axial force N: foreshortening g = 1 - sqrt(1 - v'^2 - w'^2) = (v'^2 + w'^2)/2 + (v'^2 + w'^2)^2/8 + ...
  // (the shortening per length of an inextensional axis with tangent t1, to the degree carried: not only its
  // quadratic part, which cubic's truncation would cut short), tension-torsion (fibre strain
  // (eta^2 + zeta^2)(kappa1^2 - theta'^2)/2 weighted by the tension) and the tension-center offset.
  const Series g = one - tangent_e1;
  const Series kA = B.sym("k_A");
  P.foreshortening = g + kA * kA * (B.sym("theta_x") * kap1 + half * kap1 * kap1) - B.sym("e_A") * K3;
  P.tension = B.sym("N") * P.foreshortening;

  // (D.4) airloads. Relative air velocity at the 3/4-chord point in the unpitched deformed frame.
  const Series xA = B.sym("x_A");
  const Series xC = xA - half * B.sym("chord");  // collocation point, half a chord behind the a.c.
  const Vec3 Vc_s = Vs + Vec3{-(omega[2] * xC), zero, omega[0] * xC};
  const Vec3 Vc_e = mul_t(T, Vc_s);
  const Series mu = B.sym("mu"), lam = B.sym("lambda");
  const Series cpsi = B.sym("cos_psi"), spsi = B.sym("sin_psi");
  const Vec3 Vair_e{cb * mu * cpsi - sb * lam, -(mu * spsi), -(sb * mu * cpsi) - cb * lam};
  const Vec3 Vrel0 = mul(T0, Vair_e - Vc_e);
  const Series UR = Vrel0[0], UT = -Vrel0[1], UP = -Vrel0[2];
  // Lift from the small angle of attack theta1 - U_P/U_T, drag along the relative wind, U ~ U_T;
  // rev = sign(U_T) turns the same expressions into the reversed-flow model.
  const Series kL = B.sym("rev") * B.sym("lock") * B.num(GiNaC::numeric(1, 6));
  const Series kD = kL * B.sym("cd0") * B.num(1 / S("lift_slope"));
  const Vec3 F0{kD * UT * UR, -(kL * (UT * UP * theta1 - UP * UP) + kD * UT * UT),
                kL * (UT * UT * theta1 - UT * UP) - kD * UT * UP};
  P.force_e = mul_t(T0, F0);
  P.r_ac = r + scale(T[1], xA);
  // Noncirculatory pitch-rate terms of Theodorsen's quasi-steady theory (apparent-mass terms omitted): the lift
  // pi rho b^2 U alpha' at mid-chord and the couple -(pi/2) rho b^3 U alpha' (b = c/2); with the circulatory lift
  // at the a.c. and the 3/4-chord collocation they give Theodorsen's pitch-rate moment about the elastic axis,
  // -pi rho b^2 U (c/2 - x_A) alpha'. By m0 Omega^2 R^2 with gamma = 3 rho a c R^4 / (m0 R^3): lift
  // (pi gamma c / (12 a)) s_r U_T omega_1 along the section normal t3, couple -(pi gamma c^2 / (48 a)) s_r U_T
  // omega_1 about t1; omega_1 is the section's angular velocity about its axis. Virtual work: D.5.
  const Series kNC = B.sym("rev") * B.sym("lock") * B.sym("chord") * B.num(GiNaC::Pi / (12 * S("lift_slope"))) * UT *
                     omega[0];
  P.force_nc = scale(T[2], kNC);
  P.r_mid = r + scale(T[1], xA - B.num(GiNaC::numeric(1, 4)) * B.sym("chord"));
  P.moment_ac = -(kNC * B.sym("chord") * B.num(GiNaC::numeric(1, 4)));
  P.axis = T[0];
  P.t2 = T[1];
  P.normal = T[2];

  // (D.7) root loads: aerodynamic force minus the inertial force of the section (translation of the mass
  // center), and their moments about the hub center; rotating-frame components.
  const Vec3 r_cg = r + scale(T[1], eg);
  const Vec3 V_cg = B.dt(r_cg) + cross(Omega, r_cg);
  const Vec3 a_cg = B.dt(V_cg) + cross(Omega, V_cg);
  const Vec3 f_e = P.force_e + P.force_nc - scale(a_cg, m);
  const Vec3 mom_e = cross(P.r_ac, P.force_e) + cross(P.r_mid, P.force_nc) + scale(P.axis, P.moment_ac) -
                     scale(cross(r_cg, a_cg), m);
  auto to_E = [&](const Vec3& a) { return Vec3{a[0] * cb - a[2] * sb, a[1], a[0] * sb + a[2] * cb}; };
  P.hub_force = to_E(f_e);
  P.hub_moment = to_E(mom_e);
  return P;
}

// --- ordering (docs/derivation.md §D.6, docs/ordering.md) --------------------------------------------------
// The symbols of the table that occur in a term, found in one walk (rules ask about many names per term).
class TermSymbols {
 public:
  explicit TermSymbols(const ex& term) : present_(Symbols::get().all().size(), false) {
    const auto& idx = SymbolIndex::get().of;
    for (auto it = term.preorder_begin(); it != term.preorder_end(); ++it) {
      if (!GiNaC::is_a<GiNaC::symbol>(*it)) continue;
      const auto f = idx.find(*it);
      if (f != idx.end()) present_[static_cast<std::size_t>(f->second.first)] = true;
    }
  }
  // A symbol of the table by name, or any symbol that carries the order of an orderable name.
  bool has(const std::string& name) const {
    for (int i : indices_of(name))
      if (present_[static_cast<std::size_t>(i)]) return true;
    return false;
  }

 private:
  static const std::vector<int>& indices_of(const std::string& name) {
    static std::map<std::string, std::vector<int>> cache;
    auto it = cache.find(name);
    if (it != cache.end()) return it->second;
    const Symbols& S = Symbols::get();
    std::vector<int> v;
    const auto& all = S.all();
    if (S.has(name)) {
      for (std::size_t i = 0; i < all.size(); ++i)
        if (all[i].name == name) v.push_back(static_cast<int>(i));
    } else {
      for (std::size_t i = 0; i < all.size(); ++i)
        if (all[i].order_of == name) v.push_back(static_cast<int>(i));
    }
    return cache.emplace(name, std::move(v)).first->second;
  }
  std::vector<bool> present_;
};

bool rule_matches(const Rule& rule, Equation eq, Source src, const TermSymbols& term, const Order& order, int degree) {
  if (!rule.equations.empty() && std::find(rule.equations.begin(), rule.equations.end(), eq) == rule.equations.end())
    return false;
  if (!rule.sources.empty() && std::find(rule.sources.begin(), rule.sources.end(), src) == rule.sources.end())
    return false;
  for (const auto& n : rule.has_all)
    if (!term.has(n)) return false;
  if (!rule.has_any.empty() &&
      std::none_of(rule.has_any.begin(), rule.has_any.end(), [&](const std::string& n) { return term.has(n); }))
    return false;
  if (rule.min_degree && degree < *rule.min_degree) return false;
  if (rule.max_degree && degree > *rule.max_degree) return false;
  if (rule.from && order < *rule.from) return false;
  if (rule.through && !(order <= *rule.through)) return false;
  return true;
}

std::vector<ex> terms_of(const ex& e) { return summands(trig_normal(e)); }

void order_density(Density& dens, const Scheme& scheme, int D, Source src, const Series& s) {
  const Order trunc = scheme.truncation.at(dens.equation);
  GiNaC::exvector kept_terms;  // summed once at the end: `kept += t` would rebuild the sum for every term
  for (int k = 0; k <= s.max_degree(); ++k) {
    const Order order{static_cast<long>(k) / std::gcd(static_cast<long>(k), static_cast<long>(D)),
                      static_cast<long>(D) / std::gcd(static_cast<long>(k), static_cast<long>(D))};
    for (const ex& t : s.terms(k)) {
      // An axial-density term enters the residuals multiplied by a slope (N g'), so it counts one degree more.
      const int degree = field_degree(t) + (dens.equation == Equation::axial ? 1 : 0);
      TermFate f{t, order, src, degree, order <= trunc, ""};
      f.reason = f.kept ? "order " + to_string(order) + " <= truncation " + to_string(trunc)
                        : "order " + to_string(order) + " > truncation " + to_string(trunc);
      const TermSymbols present(scheme.rules.empty() ? ex(0) : t);
      for (const Rule& rule : scheme.rules) {
        if (!rule_matches(rule, dens.equation, src, present, order, f.degree)) continue;
        if (rule.action == Rule::Action::keep) {
          f.kept = true;
          f.reason = "kept by the rule at line " + std::to_string(rule.line);
          f.rule_line = rule.line;
        } else {
          f.kept = false;
          f.reason = "dropped by the rule at line " + std::to_string(rule.line);
          f.rule_line = rule.line;
        }
        if (!rule.why.empty()) f.reason += " (" + rule.why + ")";
      }
      // max_field_degree is absolute: applied after the rules, no rule re-admits a term above it.
      if (f.kept && scheme.max_field_degree && f.degree > *scheme.max_field_degree) {
        f.kept = false;
        f.rule_line = 0;
        f.reason = "field degree " + std::to_string(f.degree) + " > max_field_degree " +
                   std::to_string(*scheme.max_field_degree);
      }
      if (f.kept) kept_terms.push_back(t);
      dens.fates.push_back(std::move(f));
    }
  }
  const ex kept = GiNaC::add(kept_terms);
  dens.by_source[src] = dens.by_source.count(src) ? dens.by_source[src] + kept : kept;
  dens.value += kept;
}

Density make_density(const std::string& name, const std::string& latex, Equation eq) {
  Density d;
  d.name = name;
  d.latex = latex;
  d.equation = eq;
  d.value = 0;
  for (Source s : kAllSources) d.by_source[s] = 0;
  return d;
}

Order limit_of(const Scheme& scheme, Equation eq) {
  Order lim = scheme.truncation.at(eq);
  for (const Rule& r : scheme.rules) {
    if (r.action != Rule::Action::keep || !r.through) continue;
    if (!r.equations.empty() && std::find(r.equations.begin(), r.equations.end(), eq) == r.equations.end()) continue;
    if (lim < *r.through) lim = *r.through;
  }
  return lim;
}

Equation equation_of_arg(const std::string& a) {
  if (a[0] == 'v') return Equation::lag;
  if (a[0] == 'w') return Equation::flap;
  return Equation::torsion;
}

std::string latex_of_arg(const std::string& a) { return Symbols::get().info(a).latex; }

}  // namespace

Weights weights_for(const Scheme& scheme) {
  const Symbols& S = Symbols::get();
  long D = 1;
  // Weights are ints and the expansion runs to degree ~ truncation * D: refuse orders that overflow or that no
  // derivation could finish (was a signed overflow in lcm_long/to_weight and a crash).
  constexpr long kMaxWeight = 10000;
  const auto too_large = [&](const std::string& key, const Order& o) {
    throw SchemeError(scheme.path + ":0: key '" + key + "': order " + to_string(o) +
                      " is out of range (an order times the common denominator of all orders must be <= " +
                      std::to_string(kMaxWeight) + ")");
  };
  const auto check = [&](const std::string& key, const Order& o) {
    const long g = std::gcd(D, o.den);
    if (o.den / g > kMaxWeight / D) too_large(key, o);
    D = D / g * o.den;
    if (o.num > kMaxWeight * o.den || o.num < -kMaxWeight * o.den) too_large(key, o);
  };
  for (const auto& [name, o] : scheme.orders) check("orders." + name, o);
  for (const auto& [eq, o] : scheme.truncation) check(std::string("truncation.") + to_string(eq), o);
  for (std::size_t i = 0; i < scheme.rules.size(); ++i) {
    if (scheme.rules[i].through) check("rules[" + std::to_string(i) + "].through", *scheme.rules[i].through);
    if (scheme.rules[i].from) check("rules[" + std::to_string(i) + "].from", *scheme.rules[i].from);
  }
  const auto scaled_check = [&](const std::string& key, const Order& o) {
    const long scaled = o.num * (D / o.den);  // |num| <= kMaxWeight * den and D <= kMaxWeight: no overflow
    if (scaled > kMaxWeight || scaled < -kMaxWeight) too_large(key, o);
  };
  for (const auto& [name, o] : scheme.orders) scaled_check("orders." + name, o);
  for (const auto& [eq, o] : scheme.truncation) scaled_check(std::string("truncation.") + to_string(eq), o);
  Weights w;
  w.denominator = static_cast<int>(D);
  for (const auto& s : S.all()) {
    int wt = 0;
    if (!s.order_of.empty()) {
      const auto it = scheme.orders.find(s.order_of);
      if (it == scheme.orders.end())
        throw SchemeError(scheme.path + ":0: key 'orders." + s.order_of + "': missing order");
      if (it->second.num < 0)
        throw SchemeError(scheme.path + ":0: key 'orders." + s.order_of +
                          "': negative orders are not supported by the derivation (expected >= 0)");
      wt = to_weight(it->second, w.denominator);
    }
    w.of_symbol[s.name] = wt;
  }
  return w;
}

Derivation derive(const Scheme& scheme) {
  const Weights W = weights_for(scheme);
  const int D = W.denominator;

  // Highest delta power the energies must carry (D.6): every residual of field f needs degree
  // limit(eq)*D + weight(f); the axial density limit(axial)*D + weight(u_F); hub loads limit(hub)*D.
  int n = 0;
  for (const auto& a : residual_variation_args()) {
    const Order lim = limit_of(scheme, equation_of_arg(a));
    n = std::max(n, to_weight(lim, D) + W.of_symbol.at(a));
  }
  n = std::max(n, to_weight(limit_of(scheme, Equation::axial), D) + W.of_symbol.at("u_F"));
  n = std::max(n, to_weight(limit_of(scheme, Equation::hub), D));

  const Builder B(W, n);
  const Physics P = build_physics(B);

  Derivation out;
  out.scheme_name = scheme.name;
  out.denominator = D;
  out.lagrangian_degree = n;

  // (D.5) R_a = d/dt(dT/d a_t) - dT/da + dU/da + N dg/da - Q_a, Q_a = F . d r_ac / da.
  const std::map<std::string, std::string> rate_of{
      {"v", "v_t"}, {"v_x", "v_xt"}, {"w", "w_t"}, {"w_x", "w_xt"}, {"phi", "phi_t"}};
  for (const auto& a : residual_variation_args()) {
    Density dens = make_density("R_" + a, "R_{" + latex_of_arg(a) + "}", equation_of_arg(a));
    Series inertial = -B.d(P.kinetic, a);
    if (rate_of.count(a)) inertial = inertial + B.dt(B.d(P.kinetic, rate_of.at(a)));
    const Series elastic = B.d(P.elastic, a);
    const Series tension = B.d(P.tension, a);
    // virtual rotation about t1: dTheta_1/da = (dt2/da) . t3, as omega_1 = (dt2/dt) . t3 (D.2)
    const Series aero = -dot(P.force_e, B.d(P.r_ac, a)) - dot(P.force_nc, B.d(P.r_mid, a)) -
                        P.moment_ac * dot(B.d(P.t2, a), P.normal);
    order_density(dens, scheme, D, Source::inertial, inertial);
    order_density(dens, scheme, D, Source::elastic, elastic);
    order_density(dens, scheme, D, Source::tension, tension);
    order_density(dens, scheme, D, Source::aero, aero);
    out.residual.push_back(std::move(dens));
  }

  // (D.5b) axial load density p_u = -dT/du_F + d/dt(dT/d uF_t) - F . d r_ac / d u_F (u = -u_F).
  {
    Density dens = make_density("p_u", "p_u", Equation::axial);
    const Series inertial = -B.d(P.kinetic, "u_F") + B.dt(B.d(P.kinetic, "uF_t"));
    const Series aero = -dot(P.force_e, B.d(P.r_ac, "u_F")) - dot(P.force_nc, B.d(P.r_mid, "u_F"));
    order_density(dens, scheme, D, Source::inertial, inertial);
    order_density(dens, scheme, D, Source::aero, aero);
    out.axial = std::move(dens);
  }

  // (D.5c) foreshortening integrand G = u_F'. With u_F = int G in the kinetic energy, int p_u du_F = int N dG
  // is exactly the tension term of the residuals, so the equations are Euler-Lagrange equations of one
  // Lagrangian. A term t of G is kept iff every tension variation N dt/da (a a stiffness argument of t) is kept
  // in R_a; mixed fates are reported. The rates are exact time derivatives of the kept G.
  {
    const Symbols& S = Symbols::get();
    auto key_of = [](const ex& m) {  // the monomial without its numeric coefficient
      if (!GiNaC::is_a<GiNaC::mul>(m)) return GiNaC::is_a<GiNaC::numeric>(m) ? ex(1) : m;
      ex r = 1;
      for (std::size_t i = 0; i < m.nops(); ++i)
        if (!GiNaC::is_a<GiNaC::numeric>(m.op(i))) r *= m.op(i);
      return r;
    };
    auto order_at = [&](int k) {
      const long g = std::gcd(static_cast<long>(k), static_cast<long>(D));
      return Order{k / g, D / g};
    };
    // Keys of the kept tension terms of each residual, for the partner look-up below.
    std::vector<std::set<ex, GiNaC::ex_is_less>> kept_tension(out.residual.size());
    for (std::size_t r = 0; r < out.residual.size(); ++r)
      for (const TermFate& f : out.residual[r].fates)
        if (f.source == Source::tension && f.kept) kept_tension[r].insert(key_of(f.term));
    Density G = make_density("uF_x", "u_F'", Equation::axial);
    Series kept_series(P.foreshortening.max_degree());
    std::vector<GiNaC::exvector> kept_at(static_cast<std::size_t>(P.foreshortening.max_degree()) + 1);
    GiNaC::exvector G_terms;
    for (int k = 0; k <= P.foreshortening.max_degree(); ++k) {
      for (const ex& t : P.foreshortening.terms(k)) {
        std::vector<std::string> kept_in, dropped_in;
        for (std::size_t r = 0; r < out.residual.size(); ++r) {
          const std::string& a = residual_variation_args()[r];
          if (!t.has(S(a))) continue;
          bool all_kept = true;
          for (const ex& piece : terms_of((S("N") * t.diff(S(a))).expand()))
            all_kept &= kept_tension[r].count(key_of(piece)) > 0;
          (all_kept ? kept_in : dropped_in).push_back(out.residual[r].latex);
        }
        auto join = [](const std::vector<std::string>& v) {
          std::string j;
          for (const auto& x : v) j += (j.empty() ? "" : ", ") + x;
          return j;
        };
        TermFate f{t, order_at(k), Source::tension, field_degree(t), dropped_in.empty() && !kept_in.empty(), ""};
        if (f.kept) {
          f.reason = "its tension variations are kept in " + join(kept_in);
          kept_at[static_cast<std::size_t>(k)].push_back(t);
          G_terms.push_back(t);
        } else if (kept_in.empty()) {
          f.reason = "its tension variations are dropped in " + join(dropped_in);
        } else {
          f.reason = "dropped: its tension variations are kept in " + join(kept_in) + " but dropped in " +
                     join(dropped_in);
          std::ostringstream msg;
          msg << "u_F' term " << t << ": tension variation kept in " << join(kept_in) << ", dropped in "
              << join(dropped_in);
          out.foreshortening_mismatch.push_back(msg.str());
        }
        G.fates.push_back(std::move(f));
      }
    }
    for (int k = 0; k <= P.foreshortening.max_degree(); ++k)
      if (!kept_at[static_cast<std::size_t>(k)].empty()) kept_series[k] = GiNaC::add(kept_at[static_cast<std::size_t>(k)]);
    G.value = GiNaC::add(G_terms);
    G.by_source[Source::tension] = G.value;
    const Series Gt = B.dt(kept_series), Gtt = B.dt(Gt);
    auto rate_density = [&](const std::string& name, const std::string& latex, const Series& s) {
      Density d = make_density(name, latex, Equation::axial);
      GiNaC::exvector all;
      for (int k = 0; k <= s.max_degree(); ++k)
        for (const ex& t : s.terms(k)) {
          d.fates.push_back(TermFate{t, order_at(k), Source::tension, field_degree(t), true,
                                     "time derivative of the kept u_F'"});
          all.push_back(t);
        }
      d.value = GiNaC::add(all);
      d.by_source[Source::tension] = d.value;
      return d;
    };
    out.foreshortening.push_back(std::move(G));
    out.foreshortening.push_back(rate_density("uF_xt", "\\dot u_F'", Gt));
    out.foreshortening.push_back(rate_density("uF_xtt", "\\ddot u_F'", Gtt));
  }

  // (D.7) hub loads. Inertial and aerodynamic parts are ordered separately so that rules can tell them apart.
  {
    const char* names[6] = {"F_x", "F_y", "F_z", "M_x", "M_y", "M_z"};
    const char* latex[6] = {"F_x", "F_y", "F_z", "M_x", "M_y", "M_z"};
    // Recompute the two parts for ordering by source.
    for (int i = 0; i < 6; ++i) {
      Density dens = make_density(names[i], latex[i], Equation::hub);
      const Series total = i < 3 ? P.hub_force[static_cast<std::size_t>(i)] : P.hub_moment[static_cast<std::size_t>(i - 3)];
      // The aerodynamic part is the part proportional to the Lock number.
      const Symbols& S = Symbols::get();
      Series aero(total.max_degree()), inertial(total.max_degree());
      for (int k = 0; k <= total.max_degree(); ++k) {
        GiNaC::exvector a, i;
        for (const ex& t : total.terms(k)) (t.has(S("lock")) ? a : i).push_back(t);
        if (!a.empty()) aero.assign_terms(k, a);
        if (!i.empty()) inertial.assign_terms(k, i);
      }
      order_density(dens, scheme, D, Source::inertial, inertial);
      order_density(dens, scheme, D, Source::aero, aero);
      out.hub.push_back(std::move(dens));
    }
  }
  return out;
}

}  // namespace rotorgen
