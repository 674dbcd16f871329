// `rotor optimise`: the design optimiser over model keys (rotor/control/optimise.hpp, docs/analysis.md §7):
// checks the variables, the objective and the model at the start and at every bound, then NLopt with progress
// lines on stderr, and the result as text or JSON, with --out DIR: optimise.json, history.csv, objective.dat,
// objective.gp and objective.png (every file atomic, files.hpp).
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "files.hpp"
#include "plot.hpp"
#include "shared.hpp"
#include "rotor/control/optimise.hpp"
#include "rotor/analysis/validity.hpp"
#include "rotor/rotor/stability.hpp"
#include "rotor/text.hpp"

namespace rotor::cli {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// 42s, 3m05s, 2h07m (as the sweep's progress).
std::string eta_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
}

std::string meaning(const DampingObjective& d) {
  const std::string over = d.modes.empty() ? "all modes" : "modes " + text::join(d.modes, ", ");
  return d.kind == DampingObjective::Kind::min_damping
             ? "max Re s over " + over + " (per rev), minimised: the least damping -max Re s maximised"
             : "max -zeta (zeta = -Re s/|s|) over " + over + ", minimised: the least damping ratio maximised";
}

std::string variables_text(const std::vector<DesignVariable>& vars, const std::vector<double>& x) {
  std::string out;
  for (std::size_t i = 0; i < vars.size(); ++i)
    out += (i ? " " : "") + vars[i].key + "=" + num(x[i]) + (vars[i].degrees ? "deg" : "");
  return out;
}

}  // namespace

int run_optimise(const Options& o) {
  const char* me = "rotor optimise";
  // The variables, the objective, the analysis and the algorithm: usage errors (exit 2).
  std::vector<DesignVariable> vars;
  std::set<std::string> keys;
  for (const std::string& spec : o.vary) {
    DesignVariable v;
    if (const std::string why = parse_design_variable(spec, v); !why.empty()) {
      std::fprintf(stderr, "%s: --vary '%s': %s\n", me, spec.c_str(), why.c_str());
      return kUsage;
    }
    if (!keys.insert(v.key).second) {
      std::fprintf(stderr, "%s: --vary '%s': key '%s' is varied twice\n", me, spec.c_str(), v.key.c_str());
      return kUsage;
    }
    vars.push_back(v);
  }
  DampingObjective objective;
  if (const std::string why = parse_damping_objective(o.objective, objective); !why.empty()) {
    std::fprintf(stderr, "%s: --objective '%s': %s\n", me, o.objective.c_str(), why.c_str());
    return kUsage;
  }
  DampingAnalysis analysis = o.analysis == "floquet" ? DampingAnalysis::floquet : DampingAnalysis::hover;
  const auto algorithm = parse_algorithm(o.algorithm);
  if (!algorithm) {
    std::fprintf(stderr, "%s: --algorithm '%s': expected cobyla, bobyqa, sbplx, direct-l or crs2\n", me,
                 o.algorithm.c_str());
    return kUsage;
  }
  if (*algorithm == OptimiseAlgorithm::bobyqa && vars.size() < 2) {
    std::fprintf(stderr, "%s: --algorithm bobyqa needs two or more --vary (its quadratic model); use cobyla or "
                 "sbplx for one\n", me);
    return kUsage;
  }
  // The model at the start and with each variable at each bound (the others at their start): a value the model
  // reader refuses is the user's error (exit 3) before any analysis; so is a key the analysis does not read.
  std::vector<double> x0;
  for (const DesignVariable& v : vars) x0.push_back(v.initial());
  std::vector<ValidityWarning> model_level;
  {
    auto with = [&](const std::vector<double>& x) {
      std::vector<std::string> all = o.overrides;
      for (std::string& s : design_overrides(vars, x)) all.push_back(std::move(s));
      return all;
    };
    int code = kOk;
    const auto model = load(o.model, with(x0), code);
    if (!model) return code;
    // auto: trim + Floquet in forward flight or with a switching smart spring at the start, else hover (as a sweep).
    if (o.analysis == "auto")
      analysis = model->flight.advance_ratio > 0.0 || actuation_switches(*model) ? DampingAnalysis::floquet
                                                                                  : DampingAnalysis::hover;
    const std::string error = analysis == DampingAnalysis::hover ? hover_model_error(*model) : stability_model_error(*model);
    if (!error.empty()) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return kModelError;
    }
    const UsingCommand command = analysis == DampingAnalysis::hover ? UsingCommand::hover : UsingCommand::floquet;
    const SolvedKeys solved = analysis == DampingAnalysis::hover ? hover_solved_keys(*model) : forward_solved_keys(*model);
    for (const DesignVariable& v : vars) {
      if (solved.contains(v.key)) {
        std::fprintf(stderr, "%s: --vary %s: the key is solved by the trim (%s), not read, so the objective would not "
                     "change; vary the trim's target instead\n", me, v.key.c_str(), solved.trim.c_str());
        return kUsage;
      }
      for (const ValidityWarning& w : unused_keys(*model, command))
        if (w.key == v.key) {
          std::fprintf(stderr, "%s: --vary %s: the key is %s, so the objective would not change\n", me, v.key.c_str(),
                       w.message.substr(w.message.find("not used by")).c_str());
          return kUsage;
        }
    }
    model_level = model_warnings(*model);
    for (ValidityWarning& w : unused_key_warnings(*model, command)) model_level.push_back(std::move(w));
    for (std::size_t i = 0; i < vars.size(); ++i)
      for (double bound : {vars[i].lower, vars[i].upper}) {
        std::vector<double> x = x0;
        x[i] = bound;
        try {
          (void)load_model(o.model, with(x));
        } catch (const ModelError& e) {
          std::fprintf(stderr, "%s: --vary %s: the bound %s%s is not a valid value: %s\n", me, vars[i].key.c_str(),
                       num(bound).c_str(), vars[i].degrees ? " deg" : "", e.what());
          return kModelError;
        }
      }
  }
  const fs::path dir(o.out);
  if (!o.out.empty()) {
    if (const std::string why = folder_writable(dir); !why.empty()) {
      std::fprintf(stderr, "%s: %s\n", me, why.c_str());
      return kIoError;
    }
  }
  const json warnings = report_warnings(model_level);

  OptimiseOptions options;
  options.algorithm = *algorithm;
  options.max_evals = o.max_evals;
  options.xtol_rel = o.xtol;
  options.ftol_abs = o.ftol;
  HoverOptions ho = hover_options(o);
  ForwardOptions fo = forward_options(o);
  const Objective f = model_objective(o.model, o.overrides, vars, damping_objective(objective, analysis, ho, fo));
  const auto start = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO) != 0;
  const OptimiseProgress progress = [&](int index, const Evaluation& e, const Evaluation* best) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int done = index + 1;
    const std::string eta = done < o.max_evals ? ", ETA " + eta_text(elapsed / done * (o.max_evals - done)) +
                                                     " if the budget is spent"
                                               : "";
    const std::string now = e.ok ? num(e.value) : "FAILED (" + e.message + ")";
    const std::string best_text = best ? num(best->value) + " at " + variables_text(vars, best->x) : "none yet";
    std::fprintf(stderr, "%soptimise %d/%d: %s -> %s; best %s%s%s", tty ? "\r\033[K" : "", done, o.max_evals,
                 variables_text(vars, e.x).c_str(), now.c_str(), best_text.c_str(), eta.c_str(), tty ? "" : "\n");
  };
  OptimiseResult r;
  try {
    r = minimise(vars, f, options, progress);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return kUsage;
  }
  if (tty && r.evaluations > 0) std::fprintf(stderr, "\n");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The history: JSON and CSV, and the objective's plot data.
  json history = json::array();
  std::ostringstream csv, dat;
  csv << "evaluation";
  for (const DesignVariable& v : vars) csv << "," << csv_field(v.key + (v.degrees ? " (deg)" : ""));
  csv << ",status,objective,best_so_far,message\n";
  dat << "# evaluation objective(penalty if failed) best_so_far ok; " << objective.text << "\n";
  double best = HUGE_VAL;
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    const Evaluation& e = r.history[k];
    if (e.ok) best = std::min(best, e.value);
    json jx = json::object();
    for (std::size_t i = 0; i < vars.size(); ++i) jx[vars[i].key] = e.x[i];
    json h = {{"evaluation", k + 1}, {"variables", jx}, {"ok", e.ok}, {"objective", e.value}};
    if (!e.ok) h["penalty"] = true, h["message"] = e.message;
    history.push_back(std::move(h));
    csv << k + 1;
    for (double v : e.x) csv << "," << num(v);
    csv << "," << (e.ok ? "ok" : "failed") << "," << num(e.value) << "," << (std::isfinite(best) ? num(best) : "")
        << "," << csv_field(e.message) << "\n";
    dat << k + 1 << " " << num(e.value) << " " << (std::isfinite(best) ? num(best) : "NaN") << " " << (e.ok ? 1 : 0)
        << "\n";
  }
  json out = {{"model", o.model},
              {"overrides", o.overrides},
              {"analysis", analysis == DampingAnalysis::hover ? "hover" : "floquet"},
              {"objective", {{"text", objective.text}, {"meaning", meaning(objective)}, {"modes", objective.modes}}},
              {"algorithm", to_string(*algorithm)},
              {"options", {{"max_evals", o.max_evals}, {"xtol", o.xtol}, {"ftol", o.ftol}}},
              {"evaluations", r.evaluations},
              {"failed", r.failed},
              {"seconds", seconds},
              {"return_code", {{"code", r.nlopt_code},
                               {"name", r.return_code.substr(0, r.return_code.find(':'))},
                               {"text", r.return_code}}},
              {"history", history},
              {"warnings", warnings}};
  json jvars = json::array();
  for (const DesignVariable& v : vars)
    jvars.push_back({{"key", v.key}, {"lower", v.lower}, {"upper", v.upper}, {"start", v.initial()},
                     {"unit", v.degrees ? "deg" : "model"}});
  out["variables"] = jvars;
  const bool ok = r.found && r.stopped_normally;
  ModeExponents at_optimum;
  if (ok) {
    json jx = json::object();
    for (std::size_t i = 0; i < vars.size(); ++i) jx[vars[i].key] = r.x[i];
    out["optimum"] = {{"variables", jx}, {"objective", r.value}, {"evaluation", r.best_evaluation + 1}};
    if (objective.kind == DampingObjective::Kind::min_damping) out["optimum"]["least_damping"] = -r.value;
    else out["optimum"]["least_damping_ratio"] = -r.value;
    // The modes there (one more analysis, not counted in the budget).
    std::vector<std::string> all = o.overrides;
    for (std::string& s : design_overrides(vars, r.x)) all.push_back(std::move(s));
    try {
      at_optimum = analysis_exponents(load_model(o.model, all), analysis, ho, fo);
    } catch (const ModelError& e) {
      at_optimum.message = e.what();
    }
    json modes = json::array();
    for (const auto& [label, s] : at_optimum.modes)
      modes.push_back({{"label", label}, {"real", s.real()}, {"imag", s.imag()},
                       {"damping_ratio", std::abs(s) > 0 ? -s.real() / std::abs(s) : 0.0}});
    out["optimum"]["modes"] = modes;
  }
  if (!o.out.empty()) {
    try {
      fs::create_directories(dir);
      write_file(dir / "optimise.json", out.dump(2) + "\n");
      write_file(dir / "history.csv", csv.str());
      write_file(dir / "objective.dat", dat.str());
      plot_objective(dir, "rotor optimise " + fs::path(o.model).filename().string() + ": " + objective.text,
                     objective.kind == DampingObjective::Kind::min_damping ? "max Re s (per rev)" : "max -zeta");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", me, e.what());
      return kIoError;
    }
  }
  if (!r.found) {  // the start failed (minimise evaluates it first): no search
    std::fprintf(stderr, "%s: %s\n", me, r.return_code.c_str());
    return kNoConvergence;
  }
  if (!r.stopped_normally) {
    std::fprintf(stderr, "%s: NLopt stopped with an error after %d evaluations: %s\n", me, r.evaluations,
                 r.return_code.c_str());
    return kNoConvergence;
  }
  if (o.json) {
    fmt::print("{}\n", out.dump(2));
    return kOk;
  }
  fmt::print("# rotor optimise, {} ({} analysis, algorithm {})\n", o.model,
             analysis == DampingAnalysis::hover ? "hover" : "floquet", to_string(*algorithm));
  fmt::print("# objective {}: {}\n", objective.text, meaning(objective));
  fmt::print("return_code   {}\n", r.return_code);
  fmt::print("evaluations   {} ({} failed), {:.1f} s\n", r.evaluations, r.failed, seconds);
  for (std::size_t i = 0; i < vars.size(); ++i)
    fmt::print("{:<40} {}{}   (bounds {} .. {})\n", vars[i].key, num(r.x[i]), vars[i].degrees ? " deg" : "",
               num(vars[i].lower), num(vars[i].upper));
  fmt::print("objective     {}\n", num(r.value));
  fmt::print("{}  {}\n", objective.kind == DampingObjective::Kind::min_damping ? "least_damping      "
                                                                                : "least_damping_ratio",
             num(-r.value));
  if (at_optimum.ok) {
    fmt::print("\n# modes at the optimum, per rev\n{:<24} {:>24} {:>24}\n", "mode", "real", "imag");
    for (const auto& [label, s] : at_optimum.modes)
      fmt::print("{:<24} {:>24} {:>24}\n", label, num(s.real()), num(s.imag()));
  }
  return kOk;
}

}  // namespace rotor::cli
