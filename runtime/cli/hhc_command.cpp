// `rotor hhc MODEL --control N ...`: harmonic control (issue #14 item 4; docs/loads.md §9). The baseline trim and
// response as `rotor loads` solves them, the T-matrix of the fixed-frame b/rev hub loads in the cos and sin
// amplitudes of the control loads (actuation.harmonic_loads), the bounded least-squares optimum of the vibration
// index J_N and the re-solved nonlinear response there; text, --json, --csv, --out DIR (hhc.json, hhc.csv, atomic).
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include "files.hpp"
#include "shared.hpp"
#include "rotor/control/hhc.hpp"

namespace rotor::cli {

using nlohmann::json;

namespace {

// "N", "actuation.harmonic_loads.N" or "actuation.harmonic_loads[N]" -> N; false if it is none of them.
bool hhc_control_index(const std::string& text, std::size_t& out) {
  std::string t = text;
  for (const char* prefix : {"actuation.harmonic_loads.", "actuation.harmonic_loads["})
    if (t.rfind(prefix, 0) == 0) {
      t = t.substr(std::string(prefix).size());
      if (std::string(prefix).back() == '[') {
        if (t.empty() || t.back() != ']') return false;
        t.pop_back();
      }
      break;
    }
  if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::stoul(t);
  return true;
}

const char* hhc_component_name(HarmonicLoad::Component c) {
  return c == HarmonicLoad::Component::flap ? "flap" : c == HarmonicLoad::Component::lag ? "lag" : "pitch";
}

json hhc_inputs_json(double uc, double us) {
  const double a = std::hypot(uc, us), phase = a > 0 ? std::atan2(-us, uc) : 0.0;
  return {{"cos", uc}, {"sin", us}, {"amplitude", a}, {"phase", phase}, {"phase_deg", phase * 180 / std::numbers::pi}};
}

}  // namespace

void hhc_options(CLI::App& app, Options& o) {
  app.add_option("--control", o.controls,
                 "the control loads: indices of actuation.harmonic_loads (N or actuation.harmonic_loads.N), comma "
                 "separated or repeated")
      ->delimiter(',')
      ->required();
  app.add_option("--max-amplitude", o.max_amplitude,
                 "bound on every control's amplitude (hypot of its cos and sin amplitudes), the model's units")
      ->check(CLI::PositiveNumber);
  app.add_option("--fixed-weights", o.fixed_weights,
                 "weights of the fixed-frame b/rev hub-load index, Fx,Fy,Fz,Mx,My,Mz (default 1 each)")
      ->delimiter(',');
  app.add_flag("--json", o.json, "print JSON");
  app.add_flag("--csv", o.csv_stdout, "print the T-matrix as CSV (row,input,value)");
  app.add_option("--out", o.out, "directory for hhc.json and hhc.csv (written atomically)");
}

int run_hhc(const Options& o) {
  const char* name = "rotor hhc";
  int code = kOk;
  HhcOptions ho;
  if (!o.fixed_weights.empty()) {
    if (o.fixed_weights.size() != 6) {
      std::fprintf(stderr, "%s: --fixed-weights: expected 6 weights (Fx,Fy,Fz,Mx,My,Mz), got %zu\n", name,
                   o.fixed_weights.size());
      return kUsage;
    }
    for (int c = 0; c < 6; ++c) {
      if (!(o.fixed_weights[c] >= 0)) {
        std::fprintf(stderr, "%s: --fixed-weights: expected weights >= 0\n", name);
        return kUsage;
      }
      ho.loads.fixed_weights[c] = o.fixed_weights[c];
    }
  }
  if (o.json && o.csv_stdout) {
    std::fprintf(stderr, "%s: --json and --csv: choose one\n", name);
    return kUsage;
  }
  for (const std::string& c : o.controls) {
    std::size_t i = 0;
    if (!hhc_control_index(c, i)) {
      std::fprintf(stderr, "%s: --control '%s': expected an index N of actuation.harmonic_loads (N or "
                           "actuation.harmonic_loads.N)\n", name, c.c_str());
      return kUsage;
    }
    for (std::size_t j : ho.controls)
      if (j == i) {
        std::fprintf(stderr, "%s: --control '%s': given twice\n", name, c.c_str());
        return kUsage;
      }
    ho.controls.push_back(i);
  }
  if (o.max_amplitude > 0) ho.max_amplitude = o.max_amplitude;
  if (!o.out.empty()) {
    const std::string why = folder_writable(o.out);
    if (!why.empty()) {
      std::fprintf(stderr, "%s: %s\n", name, why.c_str());
      return kIoError;
    }
  }
  const auto model = load(o.model, o.overrides, code);
  if (!model) return code;
  for (std::size_t i : ho.controls)
    if (i >= model->actuation.harmonic_loads.size()) {
      std::fprintf(stderr, "%s: --control %zu: the model has %zu harmonic loads (actuation.harmonic_loads)\n", name, i,
                   model->actuation.harmonic_loads.size());
      return kUsage;
    }
  const auto blade = build(*model, code);
  if (!blade) return code;
  // (also every switching smart spring: rotor hhc's orbit is the harmonic balance's)
  if (const std::string e = loads_model_error(*model); !e.empty()) {
    std::fprintf(stderr, "%s\n", e.c_str());
    return kModelError;
  }
  ho.forward = forward_options(o);
  ForwardSolution s;
  try {
    s = solve_trimmed(*blade, ho.forward);
  } catch (const ModelError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kModelError;
  }
  if (s.status != SolveStatus::converged) {
    std::fprintf(stderr, "%s: baseline: %s\n", name, failure_line(s).c_str());
    return kNoConvergence;
  }
  const HhcResult r = harmonic_control(*blade, s, ho);  // ModelError (b > H): main prints it, exit 3
  if (!r.verified) {
    std::fprintf(stderr, "%s: the response at the optimum did not converge: %s\n", name, r.message.c_str());
    return kNoConvergence;
  }
  // The control loads are used (their baseline amplitude may be 0, which rotor loads reports as unused).
  std::vector<ValidityWarning> w;
  for (ValidityWarning& v : model_and_unused(*model, UsingCommand::loads)) {
    bool control = false;
    for (std::size_t i : ho.controls)
      control = control || (v.code == "unused_key" && v.key.rfind(fmt::format("actuation.harmonic_loads[{}].", i), 0) == 0);
    if (!control) w.push_back(std::move(v));
  }
  append(w, solution_warnings(*blade, s));

  // The vibration vector's rows: the b/rev cos and sin of the six hub loads.
  json rows = json::array();
  for (int c = 0; c < 6; ++c)
    for (const char* part : {"cos", "sin"}) rows.push_back(fmt::format("{}.{}", kLoadComponents[c], part));
  json controls = json::array(), T = json::array();
  for (std::size_t j = 0; j < ho.controls.size(); ++j) {
    const HarmonicLoad& h = model->actuation.harmonic_loads[ho.controls[j]];
    controls.push_back({{"load", ho.controls[j]},
                        {"key", fmt::format("actuation.harmonic_loads.{}", ho.controls[j])},
                        {"component", hhc_component_name(h.component)},
                        {"harmonic", h.harmonic},
                        {"span", {h.x1, h.x2}},
                        {"baseline", hhc_inputs_json(r.u0[2 * j], r.u0[2 * j + 1])},
                        {"optimum", hhc_inputs_json(r.u_opt[2 * j], r.u_opt[2 * j + 1])}});
  }
  for (int i = 0; i < 12; ++i) {
    json row = json::array();
    for (Eigen::Index k = 0; k < r.T.cols(); ++k) row.push_back(r.T(i, k));
    T.push_back(row);
  }
  json y0 = json::array();
  for (int i = 0; i < 12; ++i) y0.push_back(r.y0[i]);
  json fw = json::object();
  for (int c = 0; c < 6; ++c) fw[kLoadComponents[c]] = ho.loads.fixed_weights[c];
  json out = {{"trim", trim_json(s)}, {"optimum_trim", trim_json(r.optimum_solution)}};
  out["hhc"] = {{"blades", r.blades},
                {"harmonic", r.blades},
                {"trimmed", r.trimmed},
                {"controls", controls},
                {"inputs", "per control: cos, sin (load = cos * cos(n psi) + sin * sin(n psi))"},
                {"rows", rows},
                {"weights", fw},
                {"t_matrix", T},
                {"baseline_vector", y0},
                {"index", {{"baseline", r.index0}, {"predicted", r.predicted}, {"achieved", r.achieved}}},
                {"bounded", r.bounded},
                {"max_amplitude", std::isfinite(ho.max_amplitude) ? json(ho.max_amplitude) : json(nullptr)},
                {"solver", r.solver}};
  json hub = json::object(), hub_opt = json::object();
  for (int c = 0; c < 6; ++c) {
    hub[kLoadComponents[c]] = {{"cos", r.baseline.hub.cos[c][r.blades]}, {"sin", r.baseline.hub.sin[c][r.blades]}};
    hub_opt[kLoadComponents[c]] = {{"cos", r.optimum.hub.cos[c][r.blades]}, {"sin", r.optimum.hub.sin[c][r.blades]}};
  }
  out["hhc"]["hub_loads_b_per_rev"] = {{"baseline", hub}, {"optimum", hub_opt}};
  out["warnings"] = report_warnings(w);
  std::string csv = "row,input,value\n";
  for (int i = 0; i < 12; ++i) {
    csv += fmt::format("{},baseline,{}\n", rows[i].get<std::string>(), num(r.y0[i]));
    for (Eigen::Index k = 0; k < r.T.cols(); ++k)
      csv += fmt::format("{},{}.{},{}\n", rows[i].get<std::string>(), ho.controls[k / 2], k % 2 == 0 ? "cos" : "sin",
                         num(r.T(i, k)));
  }
  if (const int code = write_outputs(o, name, "hhc", out, csv); code >= 0) return code;
  print_trim_text(*model, out, s);
  fmt::print("\n# harmonic control (docs/loads.md §9): {}/rev hub loads, {}\n", r.blades,
             r.trimmed ? "trim held (the sensitivity includes the trim controls)" : "controls held");
  for (std::size_t j = 0; j < ho.controls.size(); ++j) {
    const json& c = controls[j];
    fmt::print("control {} ({} load, {}/rev, span [{}, {}]): baseline amplitude {} phase {} rad; optimum "
               "amplitude {} phase {} rad ({} deg)\n",
               ho.controls[j], c["component"].get<std::string>(), c["harmonic"].get<int>(), num(c["span"][0].get<double>()),
               num(c["span"][1].get<double>()), num(c["baseline"]["amplitude"].get<double>()), num(c["baseline"]["phase"].get<double>()),
               num(c["optimum"]["amplitude"].get<double>()), num(c["optimum"]["phase"].get<double>()), num(c["optimum"]["phase_deg"].get<double>()));
  }
  fmt::print("\n# T-matrix d(hub b/rev)/d(control cos, sin), weighted by sqrt(w)\n{:<8} {:>24}", "row", "baseline");
  for (Eigen::Index k = 0; k < r.T.cols(); ++k)
    fmt::print(" {:>24}", fmt::format("{}.{}", ho.controls[k / 2], k % 2 == 0 ? "cos" : "sin"));
  fmt::print("\n");
  for (int i = 0; i < 12; ++i) {
    fmt::print("{:<8} {:>24}", rows[i].get<std::string>(), num(r.y0[i]));
    for (Eigen::Index k = 0; k < r.T.cols(); ++k) fmt::print(" {:>24}", num(r.T(i, k)));
    fmt::print("\n");
  }
  fmt::print("\nvibration index J_{}  baseline {}  predicted {}  achieved {} (re-solved; {}{})\n", r.blades,
             num(r.index0), num(r.predicted), num(r.achieved), r.solver, r.bounded ? ", on the amplitude bound" : "");
  return kOk;
}

}  // namespace rotor::cli
