#include "report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "emit/cpp_emitter.hpp"
#include "emit/latex.hpp"
#include "series.hpp"
#include "symbols.hpp"
#include "writer.hpp"

#ifndef ROTORGEN_VERSION
#define ROTORGEN_VERSION "0.0.0"
#endif

namespace rotorgen {

using GiNaC::ex;

namespace {

// What a term contains, found in one walk: accelerations (including uF_tt, theta_tt) and rates (including
// uF_t, theta_t). Symbols are looked up in GiNaC's canonical order (deterministic).
struct TermKinds {
  bool accel = false, rate = false;
};

TermKinds kinds_of(const ex& t) {
  static const std::map<ex, int, GiNaC::ex_is_less> kind = [] {
    const Symbols& S = Symbols::get();
    std::map<ex, int, GiNaC::ex_is_less> k;
    for (const auto& s : S.all()) {
      if (s.kind == SymbolKind::accel) k[s.sym] = 2;
      if (s.kind == SymbolKind::rate) k[s.sym] = 1;
    }
    k[S("uF_tt")] = 2;
    k[S("theta_tt")] = 2;
    k[S("uF_t")] = 1;
    k[S("theta_t")] = 1;
    return k;
  }();
  TermKinds r;
  for (auto it = t.preorder_begin(); it != t.preorder_end(); ++it) {
    if (!GiNaC::is_a<GiNaC::symbol>(*it)) continue;
    const auto f = kind.find(*it);
    if (f == kind.end()) continue;
    (f->second == 2 ? r.accel : r.rate) = true;
  }
  return r;
}

// Physical grouping of the kept terms of one source: inertia (accelerations), damping and gyroscopic
// (rates), stiffness and forcing (the rest).
std::vector<std::pair<std::string, ex>> groups_of(const ex& e) {
  GiNaC::exvector acc, rate, rest;
  const ex x = trig_normal(e);
  std::vector<ex> terms;
  if (GiNaC::is_a<GiNaC::add>(x)) {
    for (std::size_t i = 0; i < x.nops(); ++i) terms.push_back(x.op(i));
  } else if (!x.is_zero()) {
    terms.push_back(x);
  }
  for (const ex& t : terms) {
    const TermKinds k = kinds_of(t);
    if (k.accel) acc.push_back(t);
    else if (k.rate) rate.push_back(t);
    else rest.push_back(t);
  }
  return {{"accelerations", GiNaC::add(acc)},
          {"rates (damping, Coriolis, gyroscopic)", GiNaC::add(rate)},
          {"displacements and forcing", GiNaC::add(rest)}};
}

// Where a group of terms comes from, so that a reviewer finds its derivation (docs/derivation.md section, whose
// equation numbers the comments of derive.cpp cite) from equations.md in two steps.
struct Origin {
  std::string name;     // "inertial", "elastic", "tension", "circulatory aerodynamics", ...
  std::string section;  // "§D.3a (kinetic energy), §D.5 (weak form)"
  ex terms;
};

bool has_pi(const ex& t) {
  for (auto it = t.preorder_begin(); it != t.preorder_end(); ++it)
    if (it->is_equal(GiNaC::Pi)) return true;
  return false;
}

std::vector<Origin> origins_of(Source src, const ex& e, const Density& den) {
  const bool hub = den.equation == Equation::hub;
  const std::string weak = hub ? "§D.7 (hub loads)" : den.equation == Equation::axial ? "§D.5b (axial density)" : "§D.5 (weak form)";
  switch (src) {
    case Source::inertial:
      if (hub) return {{"inertial", "§D.7 (hub loads: inertial force of the section's mass center)", e}};
      return {{"inertial", "§D.3a (kinetic energy), " + weak, e}};
    case Source::elastic: return {{"elastic", "§D.3b (strain energy), " + weak, e}};
    case Source::tension:
      if (den.name.rfind("uF_", 0) == 0) return {{"tension (foreshortening)", "§D.3c (tension), §D.5c (foreshortening)", e}};
      return {{"tension", "§D.3c (axial-force terms), " + weak, e}};
    case Source::aero: {
      // The noncirculatory pitch-rate lift and couple are the only airload terms carrying pi (their factor
      // pi gamma c / (12 a), D.4); the circulatory lift and drag have the rational factor gamma/6.
      GiNaC::exvector circ, nc;
      const ex x = trig_normal(e);
      if (GiNaC::is_a<GiNaC::add>(x)) {
        for (std::size_t i = 0; i < x.nops(); ++i) (has_pi(x.op(i)) ? nc : circ).push_back(x.op(i));
      } else {
        (has_pi(x) ? nc : circ).push_back(x);
      }
      std::vector<Origin> o;
      if (!circ.empty())
        o.push_back({"circulatory aerodynamics", "§D.4 (airloads: quasi-steady lift and drag), " + weak, GiNaC::add(circ)});
      if (!nc.empty())
        o.push_back({"noncirculatory aerodynamics", "§D.4 (noncirculatory pitch-rate terms), " + weak, GiNaC::add(nc)});
      return o;
    }
  }
  return {{to_string(src), weak, e}};
}

std::size_t count_terms(const ex& e) {
  const ex x = trig_normal(e);
  if (x.is_zero()) return 0;
  return GiNaC::is_a<GiNaC::add>(x) ? x.nops() : 1;
}

std::string order_table(const Derivation& d) {
  std::set<std::pair<long, long>> orders;  // (num*den_common) sorted as rationals
  std::vector<const Density*> all;
  for (const auto& r : d.residual) all.push_back(&r);
  all.push_back(&d.axial);
  if (!d.foreshortening.empty()) all.push_back(&d.foreshortening.front());
  for (const auto& h : d.hub) all.push_back(&h);
  std::vector<Order> cols;
  for (const Density* den : all)
    for (const auto& f : den->fates)
      if (std::find(cols.begin(), cols.end(), f.order) == cols.end()) cols.push_back(f.order);
  std::sort(cols.begin(), cols.end(), [](const Order& a, const Order& b) { return a < b; });
  std::string s = "| density | equation |";
  for (const Order& o : cols) s += " eps^" + to_string(o) + " |";
  s += " kept |\n|---|---|";
  for (std::size_t i = 0; i < cols.size(); ++i) s += "---|";
  s += "---|\n";
  for (const Density* den : all) {
    s += fmt::format("| `{}` | {} |", den->name, to_string(den->equation));
    std::size_t total = 0;
    for (const Order& o : cols) {
      std::size_t kept = 0, seen = 0;
      for (const auto& f : den->fates) {
        if (!(f.order == o)) continue;
        ++seen;
        kept += f.kept ? 1 : 0;
      }
      total += kept;
      s += seen ? fmt::format(" {}/{} |", kept, seen) : std::string(" |");
    }
    s += fmt::format(" {} |\n", total);
  }
  s += "\nEach cell: terms kept / terms derived at that order (before collecting like terms across sources).\n";
  return s;
}

}  // namespace

std::string summary_text(const Scheme& scheme, const Derivation& d, const ConsistencyReport& report) {
  std::string s = fmt::format("scheme {}: ", scheme.name);
  std::size_t flap = 0, lag = 0, torsion = 0;
  for (const auto& r : d.residual) {
    const std::size_t n = count_terms(r.value);
    if (r.equation == Equation::flap) flap += n;
    if (r.equation == Equation::lag) lag += n;
    if (r.equation == Equation::torsion) torsion += n;
  }
  std::size_t hub = 0;
  for (const auto& h : d.hub) hub += count_terms(h.value);
  s += fmt::format("terms kept: flap {}, lag {}, torsion {}, axial {}, hub {}\n", flap, lag, torsion,
                   count_terms(d.axial.value), hub);
  for (const auto& line : report.summary) s += "  consistency " + line + "\n";
  for (const auto& v : report.violations) {
    s += fmt::format("  {} {}: entry ({}, {}) vs ({}, {}) differs by {}\n", v.state, v.matrix, v.arg_i, v.arg_j,
                     v.arg_j, v.arg_i, emit::cpp_expr(v.difference));
    for (const auto& b : v.breakers) s += "    " + b.explanation + "\n";
  }
  return s;
}

std::string equations_markdown(const Scheme& scheme, const Derivation& d, const ConsistencyReport& report,
                               const std::string& input_hash) {
  const Symbols& S = Symbols::get();
  const auto lx = S.latex_names();
  std::string md = generated_banner(scheme, input_hash, "ordering, term counts, consistency, strong form",
                                    BannerStyle::markdown);
  md += fmt::format("\n# Equations of the `{}` ordering scheme\n\n{}\n\n", scheme.name, scheme.description);
  md += "Symbols and their nondimensionalisation: `docs/symbols.md`. Derivation: `docs/derivation.md`. "
        "How to read this file: `docs/generated_code.md`.\n\n";

  md += "## 1. Ordering\n\n| symbol | order (power of eps) |\n|---|---|\n";
  // Plain names: they are keys of the scheme file, and backticks on these pages quote only identifiers of the
  // generated headers (codegen.backtick_identifiers).
  for (const auto& [name, o] : scheme.orders) md += fmt::format("| {} | {} |\n", name, to_string(o));
  md += "\n| equation | truncation (highest power kept) |\n|---|---|\n";
  for (Equation e : kAllEquations)
    md += fmt::format("| {} | {} |\n", to_string(e), to_string(scheme.truncation.at(e)));
  if (scheme.max_field_degree) md += fmt::format("\nmax_field_degree: {}\n", *scheme.max_field_degree);
  if (!scheme.rules.empty()) {
    md += "\n| rule (line) | action | terms matched |\n|---|---|---|\n";
    for (const Rule& r : scheme.rules) {
      std::size_t hits = 0;
      auto scan = [&](const Density& den) {
        for (const auto& f : den.fates) hits += f.rule_line == r.line ? 1 : 0;
      };
      for (const auto& den : d.residual) scan(den);
      scan(d.axial);
      for (const auto& den : d.hub) scan(den);
      md += fmt::format("| {} | {} | {} |\n", r.line, r.action == Rule::Action::keep ? "keep" : "drop", hits);
    }
  }

  md += "\n## 2. Term counts per order\n\n" + order_table(d);

  md += "\n## 3. Scheme consistency\n\nConservative part (inertial, elastic and tension terms; airloads excluded), "
        "pointwise in the station densities, all rates zero. *linear*: tangents at the undeformed blade; "
        "*nonlinear*: at an arbitrary static deformed state.\n\n";
  for (const auto& line : report.summary) md += "- " + line + "\n";
  for (const auto& v : report.violations) {
    md += fmt::format("\n### {} {}: ({}, {})\n\n", v.state, v.matrix, v.arg_i, v.arg_j);
    md += "Difference:\n\n" + emit::display_equation(emit::latex(v.difference, lx)) + "\n";
    for (const auto& b : v.breakers)
      md += fmt::format("- ${}$: {}\n", emit::latex(b.monomial, lx), b.explanation);
  }

  md += "\n## 4. Strong form\n\nFor each field f the weak form reads "
        "$\\int_e^1 (R_f\\,\\delta f + R_{f'}\\,\\delta f' + R_{f''}\\,\\delta f'')\\,dx = 0$, i.e. the strong form "
        "$R_f - (R_{f'})' + (R_{f''})'' = 0$ with the boundary terms at the root and tip. The axial force is "
        "$N(x) = \\int_x^1 p_u\\,d\\xi$. Terms are grouped by source and by physical effect.\n";
  auto write_density = [&](const Density& den) {
    md += fmt::format("\n### ${}$ ({} equation)\n", den.latex, to_string(den.equation));
    for (Source src : kAllSources) {
      const ex e = den.by_source.at(src);
      if (trig_normal(e).is_zero()) continue;
      for (const Origin& o : origins_of(src, e, den)) {
        for (const auto& [label, g] : groups_of(o.terms)) {
          if (g.is_zero()) continue;
          md += fmt::format("\n**{}, {}** ({} terms; docs/derivation.md {})\n\n{}", o.name, label, count_terms(g),
                            o.section, emit::display_equation(emit::latex(g, lx)));
        }
      }
    }
  };
  for (const auto& den : d.residual) write_density(den);
  md += "\n## 5. Axial load density and foreshortening\n";
  write_density(d.axial);
  if (!d.foreshortening.empty()) {
    md += "\nThe foreshortening $u_F(x) = \\int_e^x u_F'\\,d\\xi$ (and its rates, the exact time derivatives) "
          "carries the terms of the tension factor whose variations the residuals keep:\n";
    write_density(d.foreshortening.front());
    for (const auto& m : d.foreshortening_mismatch) md += "\n- inconsistent: " + m + "\n";
  }
  md += "\n## 6. Hub-load densities (blade on hub, rotating frame, about the hub center)\n";
  for (const auto& den : d.hub) write_density(den);
  return md;
}

}  // namespace rotorgen
