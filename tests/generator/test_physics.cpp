// physics.*: limiting cases of the derived equations, checked symbolically against textbook results
// (docs/derivation.md, "Limiting cases").
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "derive.hpp"
#include "scheme.hpp"
#include "series.hpp"
#include "symbols.hpp"

using namespace rotorgen;
using GiNaC::ex;

namespace {

Scheme load_named(const std::string& name) {
  const Symbols& S = Symbols::get();
  return load_scheme(std::string(ROTOR_SOURCE_DIR) + "/models/orderings/" + name + ".yaml", S.orderable(),
                     S.argument_names());
}

const Symbols& S() { return Symbols::get(); }

ex residual(const Derivation& d, const std::string& arg) {
  for (const auto& r : d.residual)
    if (r.name == "R_" + arg) return r.value;
  throw std::runtime_error("no residual " + arg);
}

// Uniform untwisted blade without offsets, pitch or precone; no airloads.
GiNaC::exmap plain_beam() {
  GiNaC::exmap m;
  for (const char* n : {"theta", "theta_x", "theta_t", "theta_tt", "precone", "e_g", "e_A", "k_A", "EI_yz", "lock",
                        "x_A", "chord"})
    m[S()(n)] = 0;
  return m;
}

bool same(const ex& a, const ex& b) { return trig_normal(a - b).is_zero(); }

}  // namespace

// Linear uncoupled rotating beam: flap EI w'''' - (N w')' + m w_tt, lag with the centrifugal -m v,
// torsion with the propeller moment m (k_m2^2 - k_m1^2) phi (docs/derivation.md, limiting case 1).
// "Uncoupled": in the equation of one field only the terms of that field. Section rotary inertia is one order
// above Hodges-Dowell and appears in cubic: T gets (1/2) m k_m1^2 (w_t'^2 + w'^2) from the flap rotation of the
// section (the w'^2 part from Omega's components on the rotated section axes) and (1/2) m k_m2^2 v_t'^2.
TEST(physics, linear_uncoupled_rotating_beam) {
  const ex mm = S()("m"), N = S()("N"), km1 = S()("k_m1"), km2 = S()("k_m2");
  const std::vector<std::string> flap = {"w", "w_x", "w_xx", "w_t", "w_xt", "w_tt", "w_xtt"};
  const std::vector<std::string> lag = {"v", "v_x", "v_xx", "v_t", "v_xt", "v_tt", "v_xtt"};
  const std::vector<std::string> twist = {"phi", "phi_x", "phi_t", "phi_tt"};
  const std::vector<const std::vector<std::string>*> families = {&flap, &lag, &twist};
  for (const char* scheme : {"linear", "hodges_dowell", "reddy_warmbrodt", "cubic"}) {
    const bool cubic = std::string(scheme) == "cubic";
    const Derivation d = derive(load_named(scheme));
    const GiNaC::exmap m = plain_beam();
    // the degree-<=1 terms of e that contain no field outside `own`
    auto part = [&](const ex& e, const std::vector<std::string>& own) {
      ex out = 0;
      const ex x = trig_normal(e.subs(m)).expand();
      for (std::size_t i = 0; i < (GiNaC::is_a<GiNaC::add>(x) ? x.nops() : 1); ++i) {
        const ex t = GiNaC::is_a<GiNaC::add>(x) ? x.op(i) : x;
        if (field_degree(t) > 1) continue;
        bool foreign = false;
        for (const auto* fam : families) {
          if (fam == &own) continue;
          for (const auto& n : *fam) foreign |= t.has(S()(n));
        }
        if (!foreign) out += t;
      }
      return out;
    };
    auto check = [&](const std::string& arg, const std::vector<std::string>& own, const ex& expect) {
      const ex got = part(residual(d, arg), own);
      EXPECT_TRUE(same(got, expect)) << scheme << " R_" << arg << ": " << got << " expected " << expect;
    };
    check("w", flap, mm * S()("w_tt"));
    check("w_x", flap, N * S()("w_x") + (cubic ? mm * km1 * km1 * (S()("w_xtt") - S()("w_x")) : ex(0)));
    check("w_xx", flap, S()("EI_y") * S()("w_xx"));
    check("v", lag, mm * S()("v_tt") - mm * S()("v"));
    check("v_x", lag, N * S()("v_x") + (cubic ? mm * km2 * km2 * S()("v_xtt") : ex(0)));
    check("v_xx", lag, S()("EI_z") * S()("v_xx"));
    check("phi", twist, mm * (km1 * km1 + km2 * km2) * S()("phi_tt") + mm * (km2 * km2 - km1 * km1) * S()("phi"));
    check("phi_x", twist, S()("GJ") * S()("phi_x"));
    // the flap-torsion gyroscopic pair of the section's rotary inertia is skew: -2 m k_m1^2 phi_t in R_w',
    // +2 m k_m1^2 w_t' in R_phi
    const ex cw = part(residual(d, "w_x"), twist).coeff(S()("phi_t"), 1);
    const ex cp = part(residual(d, "phi"), flap).coeff(S()("w_xt"), 1);
    EXPECT_TRUE(same(cw, -2 * mm * km1 * km1)) << scheme << ": " << cw;
    EXPECT_TRUE(same(cp, 2 * mm * km1 * km1)) << scheme << ": " << cp;
    // centrifugal tension density m x, with the lag Coriolis 2 m v_t except under linear, where the axial
    // density counts one field degree more and max_field_degree 1 leaves only the steady part
    const ex axial = part(d.axial.value, lag);
    EXPECT_TRUE(same(axial, mm * S()("x") + (std::string(scheme) == "linear" ? ex(0) : 2 * mm * S()("v_t"))))
        << scheme << ": " << axial;
  }
}

// The propeller moment with pitch: m (k_m2^2 - k_m1^2) [sin(theta) cos(theta) + cos(2 theta) phi].
TEST(physics, propeller_moment_with_pitch) {
  const Derivation d = derive(load_named("linear"));
  GiNaC::exmap m = plain_beam();
  m.erase(S()("theta"));
  const ex th = S()("theta");
  ex r = trig_normal(residual(d, "phi").subs(m));
  for (const char* z : {"v", "v_x", "w", "w_x", "v_tt", "v_xtt", "w_tt", "w_xtt", "phi_tt", "v_t", "w_t", "v_xt", "w_xt"})
    r = r.subs(S()(z) == 0);
  const ex km = S()("k_m2") * S()("k_m2") - S()("k_m1") * S()("k_m1");
  const ex expected =
      S()("m") * km * (GiNaC::sin(th) * GiNaC::cos(th) + (GiNaC::pow(GiNaC::cos(th), 2) - GiNaC::pow(GiNaC::sin(th), 2)) * S()("phi"));
  EXPECT_TRUE(same(r, expected)) << trig_normal(r - expected);
}

// Coriolis terms of the lag equation: foreshortening -2 m uF_t, precone -2 m beta_pc w_t; and the flap
// partner +2 m beta_pc v_t; the Coriolis part of the axial force 2 m v_t.
TEST(physics, lag_coriolis_terms) {
  for (const char* scheme : {"hodges_dowell", "reddy_warmbrodt", "cubic"}) {
    const Derivation d = derive(load_named(scheme));
    GiNaC::exmap m = plain_beam();
    m.erase(S()("precone"));
    const ex Rv = trig_normal(residual(d, "v").subs(m));
    const ex Rw = trig_normal(residual(d, "w").subs(m));
    const ex mm = S()("m"), bp = S()("precone");
    EXPECT_TRUE(same(Rv.coeff(S()("uF_t"), 1), -2 * mm)) << scheme << ": " << Rv.coeff(S()("uF_t"), 1);
    EXPECT_TRUE(same(Rv.coeff(S()("w_t"), 1).coeff(bp, 1).subs(S()("w_x") == 0), -2 * mm)) << scheme;
    EXPECT_TRUE(same(Rw.coeff(S()("v_t"), 1).coeff(bp, 1), 2 * mm)) << scheme;
    EXPECT_TRUE(same(trig_normal(d.axial.value.subs(m)).coeff(S()("v_t"), 1), 2 * mm)) << scheme;
  }
}

// The nonlinear bending-torsion coupling (EI_z - EI_y)[(w''^2 - v''^2) sin(theta) cos(theta) + v'' w'' cos(2 theta)]
// in the torsion equation, which must vanish under `linear`.
TEST(physics, bending_torsion_coupling) {
  const ex th = S()("theta");
  const ex wxx = S()("w_xx"), vxx = S()("v_xx");
  const ex expected = (S()("EI_z") - S()("EI_y")) *
                      ((wxx * wxx - vxx * vxx) * GiNaC::sin(th) * GiNaC::cos(th) +
                       vxx * wxx * (GiNaC::pow(GiNaC::cos(th), 2) - GiNaC::pow(GiNaC::sin(th), 2)));
  for (const char* scheme : {"hodges_dowell", "reddy_warmbrodt", "cubic", "linear"}) {
    const Derivation d = derive(load_named(scheme));
    GiNaC::exmap m = plain_beam();
    m.erase(th);
    // only the terms quadratic in the curvatures, at zero slopes and twist
    ex r = trig_normal(residual(d, "phi").subs(m));
    for (const char* z : {"phi", "phi_x", "v_x", "w_x", "v", "w", "N", "u_F"}) r = trig_normal(r.subs(S()(z) == 0));
    ex quad = 0;
    const ex x = r;
    for (std::size_t i = 0; i < (GiNaC::is_a<GiNaC::add>(x) ? x.nops() : 1); ++i) {
      const ex t = GiNaC::is_a<GiNaC::add>(x) ? x.op(i) : x;
      if (t.degree(wxx) + t.degree(vxx) == 2) quad += t;
    }
    if (std::string(scheme) == "linear") {
      EXPECT_TRUE(quad.is_zero()) << quad;
    } else {
      EXPECT_TRUE(same(quad, expected)) << scheme << ": " << trig_normal(quad - expected);
    }
  }
}

// Rigid, centrally hinged flap blade, no reversed flow, no drag: the Galerkin projection of the flap
// densities on w = x beta gives beta'' + (g/8)(1 + 4/3 mu sin psi) beta' + [1 + (g/8)(4/3 mu cos psi +
// mu^2 sin 2psi)] beta = (g/8)[theta (1 + 8/3 mu sin psi + 2 mu^2 sin^2 psi) - lambda (4/3 + 2 mu sin psi)].
TEST(physics, rigid_flap_equation) {
  const GiNaC::symbol beta("beta"), beta_t("beta_t"), beta_tt("beta_tt");
  const ex x = S()("x"), gam = S()("lock"), mu = S()("mu"), th = S()("theta"), lam = S()("lambda");
  const ex c = S()("cos_psi"), s = S()("sin_psi");
  for (const char* scheme : {"hodges_dowell", "reddy_warmbrodt", "cubic", "linear"}) {
    const Derivation d = derive(load_named(scheme));
    GiNaC::exmap m;
    for (const char* n : {"theta_x", "theta_t", "theta_tt", "precone", "e_g", "e_A", "k_A", "EI_yz", "x_A", "chord",
                          "cd0", "k_m1", "k_m2", "v", "v_x", "v_xx", "v_t", "v_xt", "v_tt", "v_xtt", "phi", "phi_x",
                          "phi_t", "phi_tt", "w_xx", "EI_y", "EI_z", "GJ"})
      m[S()(n)] = 0;
    m[S()("m")] = 1;
    m[S()("rev")] = 1;
    m[S()("w")] = x * beta;
    m[S()("w_x")] = beta;
    m[S()("w_t")] = x * beta_t;
    m[S()("w_xt")] = beta_t;
    m[S()("w_tt")] = x * beta_tt;
    m[S()("w_xtt")] = beta_tt;
    m[S()("u_F")] = x * beta * beta / 2;
    m[S()("uF_t")] = x * beta * beta_t;
    m[S()("uF_tt")] = x * (beta_t * beta_t + beta * beta_tt);
    m[S()("N")] = (1 - x * x) / 2;  // centrifugal tension of the uniform blade; its beta-dependent part is nonlinear
    const ex density = trig_normal(residual(d, "w").subs(m) * x + residual(d, "w_x").subs(m));
    ex eq = 3 * GiNaC::integral(x, 0, 1, density).eval_integ();  // divided by I_beta = 1/3
    eq = GiNaC::expand(eq);
    // linear part in (beta, beta_t, beta_tt) plus the forcing
    ex lin = 0;
    for (std::size_t i = 0; i < (GiNaC::is_a<GiNaC::add>(eq) ? eq.nops() : 1); ++i) {
      const ex t = GiNaC::is_a<GiNaC::add>(eq) ? eq.op(i) : eq;
      if (t.degree(beta) + t.degree(beta_t) + t.degree(beta_tt) <= 1) lin += t;
    }
    const ex expected = beta_tt + gam / 8 * (1 + GiNaC::numeric(4, 3) * mu * s) * beta_t +
                        (1 + gam / 8 * (GiNaC::numeric(4, 3) * mu * c + mu * mu * 2 * s * c)) * beta -
                        gam / 8 * (th * (1 + GiNaC::numeric(8, 3) * mu * s + 2 * mu * mu * s * s) -
                                   lam * (GiNaC::numeric(4, 3) + 2 * mu * s));
    EXPECT_TRUE(GiNaC::expand(lin - expected).is_zero()) << scheme << ": " << GiNaC::expand(lin - expected);
  }
}

// The foreshortening of the inextensional axis, derived from its unit tangent t1 = (sqrt(1 - v'^2 - w'^2), v', w')
// (|t1| = 1) rather than from the quadratic formula: g = 1 - t1.e1, expanded in the slopes (slopes scaled by eps).
// A scheme keeps every order of g whose tension variations its truncation reaches: cubic (flap, lag truncation 3)
// the quartic (v'^2 + w'^2)^2/8 too, with N v'(v'^2 + w'^2)/2 in R_v' and N w'(v'^2 + w'^2)/2 in R_w'; hodges_dowell
// (truncation 2) only the quadratic part. docs/derivation.md (D.3c).
TEST(physics, foreshortening_from_the_unit_tangent) {
  const GiNaC::symbol vx = S()("v_x"), wx = S()("w_x"), vxt = S()("v_xt"), wxt = S()("w_xt"), N = S()("N");
  const GiNaC::symbol eps("eps");
  const ex t1_e1 = GiNaC::sqrt(1 - GiNaC::pow(eps * vx, 2) - GiNaC::pow(eps * wx, 2));
  const ex g = GiNaC::series_to_poly((1 - t1_e1).series(eps, 8));
  ASSERT_TRUE(same(g.coeff(eps, 2), (vx * vx + wx * wx) / 2));
  ASSERT_TRUE(same(g.coeff(eps, 4), GiNaC::pow(vx * vx + wx * wx, 2) / 8));
  for (const auto& [scheme, through] : {std::pair{"hodges_dowell", 2}, std::pair{"cubic", 4}}) {
    ex expected = 0;
    for (int k = 2; k <= through; k += 2) expected += g.coeff(eps, k);
    const Derivation d = derive(load_named(scheme));
    const GiNaC::exmap m = plain_beam();  // k_A = e_A = 0: G is g alone
    ASSERT_EQ(d.foreshortening.size(), 3u);
    EXPECT_TRUE(same(d.foreshortening[0].value.subs(m), expected))
        << scheme << ": u_F' - g = " << trig_normal(d.foreshortening[0].value.subs(m) - expected);
    const ex g_t = expected.diff(vx) * vxt + expected.diff(wx) * wxt;  // d/dpsi of v', w' are v_xt, w_xt
    EXPECT_TRUE(same(d.foreshortening[1].value.subs(m), g_t)) << scheme;
    EXPECT_TRUE(same(d.foreshortening[2].value.subs(m), g_t.diff(vx) * vxt + g_t.diff(wx) * wxt +
                                                            g_t.diff(vxt) * S()("v_xtt") +
                                                            g_t.diff(wxt) * S()("w_xtt")))
        << scheme;
    EXPECT_TRUE(same(trig_normal(residual(d, "v_x").subs(m)).coeff(N, 1), expected.diff(vx))) << scheme;
    EXPECT_TRUE(same(trig_normal(residual(d, "w_x").subs(m)).coeff(N, 1), expected.diff(wx))) << scheme;
  }
}
