#include "consistency.hpp"

#include <fmt/format.h>

#include <map>

#include "emit/cpp_emitter.hpp"
#include "series.hpp"
#include "symbols.hpp"

namespace rotorgen {

using GiNaC::ex;

namespace {

// Map each static argument to its rate and acceleration (the columns of G and M).
const std::map<std::string, std::pair<std::string, std::string>>& time_partners() {
  static const std::map<std::string, std::pair<std::string, std::string>> k{
      {"v", {"v_t", "v_tt"}},       {"v_x", {"v_xt", "v_xtt"}}, {"w", {"w_t", "w_tt"}},
      {"w_x", {"w_xt", "w_xtt"}},   {"phi", {"phi_t", "phi_tt"}},  {"u_F", {"uF_t", "uF_tt"}},
      {"v_xx", {"v_xxt", "v_xxtt"}}, {"w_xx", {"w_xxt", "w_xxtt"}}, {"phi_x", {"phi_xt", "phi_xtt"}}};
  return k;
}

GiNaC::exmap static_state(bool linear) {
  const Symbols& S = Symbols::get();
  GiNaC::exmap m;
  for (const auto& s : S.all()) {
    if (s.kind == SymbolKind::rate || s.kind == SymbolKind::accel) m[s.sym] = 0;
    if (linear && s.kind == SymbolKind::field) m[s.sym] = 0;
  }
  m[S("uF_t")] = 0;
  m[S("uF_tt")] = 0;
  m[S("theta_t")] = 0;
  m[S("theta_tt")] = 0;
  if (linear) m[S("u_F")] = 0;
  return m;
}

ex conservative(const Density& d) {
  return d.by_source.at(Source::inertial) + d.by_source.at(Source::elastic) + d.by_source.at(Source::tension);
}

// Entry (i, j): derivative of expression e with respect to column symbol, at the static state.
ex entry(const ex& e, const GiNaC::symbol& col, const GiNaC::exmap& state) {
  return trig_normal(diff_terms(e, col).subs(state));
}

// monomial -> numeric coefficient of an expanded sum
std::map<ex, GiNaC::numeric, GiNaC::ex_is_less> monomials(const ex& e) {
  std::map<ex, GiNaC::numeric, GiNaC::ex_is_less> out;
  const ex x = trig_normal(e);
  auto add_term = [&](const ex& t) {
    GiNaC::numeric c = 1;
    ex mono = 1;
    if (GiNaC::is_a<GiNaC::mul>(t)) {
      for (std::size_t k = 0; k < t.nops(); ++k) {
        if (GiNaC::is_a<GiNaC::numeric>(t.op(k))) c *= GiNaC::ex_to<GiNaC::numeric>(t.op(k));
        else mono *= t.op(k);
      }
    } else if (GiNaC::is_a<GiNaC::numeric>(t)) {
      c = GiNaC::ex_to<GiNaC::numeric>(t);
    } else {
      mono = t;
    }
    out[mono] += c;
  };
  if (x.is_zero()) return out;
  if (GiNaC::is_a<GiNaC::add>(x)) {
    for (std::size_t k = 0; k < x.nops(); ++k) add_term(x.op(k));
  } else {
    add_term(x);
  }
  return out;
}

std::string text(const ex& e) { return emit::cpp_expr(e); }

// Which terms of density `d` produce `mono` in d(d)/d(col) at the state: kept ones and dropped ones.
// `rule_line`, if 0, is set to the line of the first rule that decided one of these terms.
std::string attribute(const Density& d, const GiNaC::symbol& col, const GiNaC::exmap& state, const ex& mono,
                      bool want_kept, int* rule_line) {
  std::string out;
  for (const TermFate& f : d.fates) {
    if (f.source == Source::aero || f.kept != want_kept) continue;
    const auto m = monomials(entry(f.term, col, state));
    if (!m.count(mono)) continue;
    if (*rule_line == 0) *rule_line = f.rule_line;
    if (!out.empty()) out += "; ";
    out += fmt::format("{} term `{}` of {} (order {}, {} source: {})", want_kept ? "kept" : "dropped", text(f.term),
                       d.name, to_string(f.order), to_string(f.source), f.reason);
  }
  return out;
}

}  // namespace

ConsistencyReport check_consistency(const Derivation& d) {
  const Symbols& S = Symbols::get();
  // The axial foreshortening u_F is a coordinate too: p_u is its residual (D.5b), so the coupling of the
  // local densities with u_F must mirror the dependence of p_u on the local arguments.
  std::vector<std::string> args = residual_variation_args();
  args.push_back("u_F");
  std::vector<const Density*> dens;
  for (const auto& r : d.residual) dens.push_back(&r);
  dens.push_back(&d.axial);
  const int n = static_cast<int>(args.size());
  std::vector<ex> cons;  // the conservative part of each density, expanded once
  for (const Density* x : dens) cons.push_back(GiNaC::expand(conservative(*x)));
  ConsistencyReport rep;

  for (bool linear : {true, false}) {
    const GiNaC::exmap state = static_state(linear);
    const std::string state_name = linear ? "linear" : "nonlinear";
    int broken[3] = {0, 0, 0};
    const char* matrix_names[3] = {"mass", "gyroscopic", "stiffness"};
    for (int mat = 0; mat < 3; ++mat) {
      for (int i = 0; i < n; ++i) {
        for (int j = i; j < n; ++j) {
          // Columns: stiffness by the static arguments; mass and gyroscopic only where a rate exists.
          const std::string &ai = args[static_cast<std::size_t>(i)], &aj = args[static_cast<std::size_t>(j)];
          std::string ci = ai, cj = aj;
          if (mat < 2) {
            if (!time_partners().count(ai) || !time_partners().count(aj)) continue;
            ci = mat == 0 ? time_partners().at(ai).second : time_partners().at(ai).first;
            cj = mat == 0 ? time_partners().at(aj).second : time_partners().at(aj).first;
          }
          const Density& Ri = *dens[static_cast<std::size_t>(i)];
          const Density& Rj = *dens[static_cast<std::size_t>(j)];
          const ex Aij = entry(cons[static_cast<std::size_t>(i)], S(cj), state);
          const ex Aji = entry(cons[static_cast<std::size_t>(j)], S(ci), state);
          const ex diff = trig_normal(mat == 1 ? Aij + Aji : Aij - Aji);
          if (diff.is_zero()) continue;
          ++broken[mat];
          Violation v;
          v.matrix = matrix_names[mat];
          v.state = state_name;
          v.i = i;
          v.j = j;
          v.arg_i = ai;
          v.arg_j = aj;
          v.difference = diff;
          const auto mij = monomials(Aij), mji = monomials(Aji), md = monomials(diff);
          for (const auto& [mono, c] : md) {
            Breaker b;
            b.monomial = mono;
            b.in_ij = mij.count(mono) ? ex(mij.at(mono)) : ex(0);
            b.in_ji = mji.count(mono) ? ex(mji.at(mono)) : ex(0);
            // The entry with the larger share keeps the term; look for the partner among the other's drops.
            std::string expl;
            // The rule that dropped a partner is the likelier cause than one that kept a term: looked up first.
            int drop_line = 0, keep_line = 0;
            const std::string drop_i = attribute(Ri, S(cj), state, mono, false, &drop_line);
            const std::string drop_j = attribute(Rj, S(ci), state, mono, false, &drop_line);
            const std::string kept_i = attribute(Ri, S(cj), state, mono, true, &keep_line);
            const std::string kept_j = attribute(Rj, S(ci), state, mono, true, &keep_line);
            b.rule_line = drop_line != 0 ? drop_line : keep_line;
            for (const std::string* s : {&kept_i, &kept_j, &drop_i, &drop_j}) {
              if (s->empty()) continue;
              if (!expl.empty()) expl += "; ";
              expl += *s;
            }
            if (expl.empty()) expl = "no single term of the scheme explains it (check the derivation)";
            b.explanation = expl;
            v.breakers.push_back(std::move(b));
          }
          rep.violations.push_back(std::move(v));
        }
      }
    }
    const bool ok = broken[0] + broken[1] + broken[2] == 0;
    (linear ? rep.linear_consistent : rep.nonlinear_consistent) = ok;
    rep.summary.push_back(fmt::format(
        "{}: mass {}, gyroscopic {}, stiffness {}", state_name,
        broken[0] ? fmt::format("NOT symmetric ({} pairs)", broken[0]) : std::string("symmetric"),
        broken[1] ? fmt::format("NOT skew-symmetric ({} pairs)", broken[1]) : std::string("skew-symmetric"),
        broken[2] ? fmt::format("NOT symmetric ({} pairs)", broken[2]) : std::string("symmetric")));
  }
  // u_F = int u_F' must carry exactly the terms whose tension variations the residuals keep (D.5c).
  if (d.foreshortening_mismatch.empty()) {
    rep.summary.push_back("foreshortening: u_F' carries exactly the terms whose tension variations are kept");
  } else {
    rep.nonlinear_consistent = false;
    std::string list;
    for (const auto& m : d.foreshortening_mismatch) list += (list.empty() ? "" : "; ") + m;
    rep.summary.push_back(fmt::format("foreshortening: NOT consistent ({} terms): {}",
                                      d.foreshortening_mismatch.size(), list));
  }
  return rep;
}

std::string consistency_error(const Scheme& s, const Derivation& d, const ConsistencyReport& r) {
  const bool consistent = r.linear_consistent && r.nonlinear_consistent;
  const auto at = [&](int line, const std::string& key, const std::string& message) {
    return rotor::text::one_line(s.path + ":" + std::to_string(line) + ": key '" + key + "': " + message);
  };
  if (consistent) {
    if (!s.accept_inconsistency) return "";
    return at(s.accept_inconsistency_line, "accept_inconsistency",
              "the scheme is consistent (remove the key, so that a future inconsistency is an error)");
  }
  if (s.accept_inconsistency) return "";
  int line = s.truncation_line;
  std::string key = "truncation", what;
  if (!r.violations.empty()) {
    const Violation& v = r.violations.front();
    what = fmt::format("the {} {} matrix is not {}symmetric, first at the pair ({}, {})", v.state, v.matrix,
                       v.matrix == "gyroscopic" ? "skew-" : "", v.arg_i, v.arg_j);
    if (!v.breakers.empty()) {
      const Breaker& b = v.breakers.front();
      what += ": " + b.explanation;
      for (std::size_t k = 0; k < s.rules.size(); ++k) {
        if (b.rule_line == 0 || s.rules[k].line != b.rule_line) continue;
        line = b.rule_line;
        key = "rules[" + std::to_string(k) + "]";
        break;
      }
    } else {
      what += ": " + text(v.difference);
    }
  } else if (!d.foreshortening_mismatch.empty()) {
    what = "the foreshortening is not consistent, first at " + d.foreshortening_mismatch.front();
  }
  return at(line, key, what + " (fix the scheme, or set accept_inconsistency: true to generate it anyway)");
}

}  // namespace rotorgen
