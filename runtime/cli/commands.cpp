// The subcommands of `rotor`: modes, hover, trim, floquet, sweep, info. Each only wires runtime calls (DESIGN.md §3).
#include "commands.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>
#include <mutex>
#include <atomic>
#include <algorithm>

#include <unistd.h>

#include "rotor/blade/blade.hpp"
#include "rotor/analysis/forward.hpp"
#include "rotor/analysis/hover.hpp"
#include "rotor/model/model.hpp"
#include "rotor/rotor/multiblade.hpp"
#include "rotor/scheme_registry.hpp"

namespace rotor::cli {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// The shortest text that reads back as exactly v (fmt's round-trip format): full precision without the
// binary noise of %.17g (0.3, not 0.29999999999999999).
std::string num(double v) { return fmt::format("{}", v); }

void model_options(CLI::App& app, Options& o) {
  app.add_option("MODEL", o.model, "model file (docs/model_format.md)")->required();
  app.add_option("--set", o.overrides, "override a model key, KEY=VALUE (YAML value); repeatable")
      ->allow_extra_args(false);
}

void solver_options(CLI::App& app, Options& o) {
  app.add_option("--max-newton", o.max_newton, "Newton iterations per continuation step (default 30)")
      ->check(CLI::PositiveNumber);
  app.add_option("--tolerance", o.tolerance, "Newton tolerance on ||Q||_2 (default 1e-10)")->check(CLI::PositiveNumber);
}

// Loads the model; a ModelError is printed as its one line and becomes exit code 3.
std::optional<Model> load(const std::string& path, const std::vector<std::string>& overrides, int& code) {
  try {
    return load_model(path, overrides);
  } catch (const ModelError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    code = kModelError;
    return std::nullopt;
  }
}

std::unique_ptr<BladeSystem> build(const Model& m, int& code) {
  try {
    return std::make_unique<BladeSystem>(m);
  } catch (const ModelError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    code = kModelError;
    return nullptr;
  }
}

HoverOptions hover_options(const Options& o) {
  HoverOptions h;
  h.max_newton = o.max_newton;
  h.tolerance = o.tolerance;
  return h;
}

json equilibrium_json(const HoverEquilibrium& eq) {
  return {{"inflow", eq.inflow},
          {"thrust_coefficient", eq.thrust_coefficient},
          {"collective", eq.collective},
          {"tip", {{"flap", eq.tip[1]}, {"lag", eq.tip[0]}, {"torsion", eq.tip[2]}}},
          {"iterations", eq.iterations},
          {"residual", eq.residual}};
}

json modes_json(const std::vector<HoverMode>& modes) {
  json a = json::array();
  for (const HoverMode& m : modes)
    a.push_back({{"label", m.label},
                 {"real", m.exponent.real()},
                 {"imag", m.exponent.imag()},
                 {"damping_ratio", m.damping_ratio},
                 {"energy", {{"lag", m.energy_share[0]}, {"flap", m.energy_share[1]}, {"torsion", m.energy_share[2]}}}});
  return a;
}

std::string failure_line(const HoverEquilibrium& eq) {
  return fmt::format("no convergence ({}): residual {:.3e} after {} Newton iterations; {}", to_string(eq.status),
                     eq.residual, eq.iterations, eq.message);
}

// The hover analyses need mu = 0: a forward-flight model there is a model error (exit 3).
// What the hover analyses cannot do with a model, as its one-line model error (empty if none): they need mu = 0
// and solve the momentum inflow with the equilibrium (aero.inflow: uniform).
std::string hover_model_error(const Model& m) {
  if (m.flight.advance_ratio != 0.0)
    return fmt::format("{}: key 'flight.advance_ratio': the hover analyses need advance_ratio 0, got {} (use rotor "
                       "trim or rotor floquet)", m.source, num(m.flight.advance_ratio));
  if (m.aero.inflow != Inflow::uniform)
    return fmt::format("{}: key 'aero.inflow': the hover analyses use the momentum inflow (uniform), got {} (for "
                       "prescribed inflow or dynamic-inflow stability in hover use rotor floquet with "
                       "flight.advance_ratio 0)", m.source, to_string(m.aero.inflow));
  return {};
}

// Prints a non-empty model error as its one line and sets exit code 3; true when there is none.
bool no_model_error(const std::string& error, int& code) {
  if (error.empty()) return true;
  std::fprintf(stderr, "%s\n", error.c_str());
  code = kModelError;
  return false;
}

bool hover_flight(const Model& m, int& code) { return no_model_error(hover_model_error(m), code); }

ForwardOptions forward_options(const Options& o) {
  ForwardOptions f;
  f.max_newton = o.max_newton;
  f.tolerance = o.tolerance;
  return f;
}

std::string failure_line(const ForwardSolution& s) {
  return fmt::format("no convergence ({}): residual {:.3e} after {} Newton iterations; {}", to_string(s.status),
                     s.residual, s.iterations, s.message);
}

json trim_json(const ForwardSolution& s) {
  return {{"theta_0", s.trim.theta_0},
          {"theta_1c", s.trim.theta_1c},
          {"theta_1s", s.trim.theta_1s},
          {"shaft_angle", s.trim.shaft_angle},
          {"inflow", s.trim.inflow},
          {"thrust_coefficient", s.thrust_coefficient},
          {"h_force_coefficient", s.h_force},
          {"roll_moment_coefficient", s.roll_moment},
          {"pitch_moment_coefficient", s.pitch_moment},
          {"converged", s.status == SolveStatus::converged},
          {"iterations", s.iterations},
          {"residual", s.residual}};
}

// Harmonics of every generalised coordinate and of the tip deflections: constant, cos k psi, sin k psi (k = 1..H).
json response_json(const BladeSystem& blade, const ForwardSolution& s) {
  auto series = [&](const Eigen::RowVectorXd& row) {
    json cos = json::array(), sin = json::array();
    for (int h = 1; h <= s.harmonics; ++h) {
      cos.push_back(row[2 * h - 1]);
      sin.push_back(row[2 * h]);
    }
    return json{{"constant", row[0]}, {"cos", cos}, {"sin", sin}};
  };
  json coords = json::array();
  for (Field f : {Field::lag, Field::flap, Field::torsion})
    for (int i = 0; i < blade.count(f); ++i) {
      json c = series(s.coefficients.row(blade.offset(f) + i));
      c["field"] = to_string(f);
      c["index"] = i + 1;
      coords.push_back(c);
    }
  json tip = json::object();
  const int n = blade.size();
  for (Field f : {Field::lag, Field::flap, Field::torsion}) {
    if (blade.count(f) == 0) continue;
    Eigen::RowVectorXd t(n);
    for (int j = 0; j < n; ++j) t[j] = blade.tip(Eigen::VectorXd::Unit(n, j))[static_cast<int>(f)];
    tip[to_string(f)] = series(t * s.coefficients);
  }
  return {{"harmonics", s.harmonics}, {"coordinates", coords}, {"tip", tip}};
}

json exponents_json(const FloquetResult& f) {
  json a = json::array();
  for (const FloquetMode& m : f.modes)
    a.push_back({{"label", m.label},
                 {"real", m.exponent.real()},
                 {"imag", m.exponent.imag()},
                 {"damping_ratio", m.damping_ratio},
                 {"real_multiplier", m.real_multiplier},
                 {"energy", {{"lag", m.energy_share[0]}, {"flap", m.energy_share[1]}, {"torsion", m.energy_share[2]}}}});
  return a;
}

// Stability about the periodic solution in the frame of analysis.frame (docs/multiblade.md): the single-blade
// Floquet result, or the multiblade one.
struct Stability {
  bool ok = false;
  std::string message;
  bool multiblade = false;
  int states = 0;
  FloquetResult single;
  MultibladeResult multi;
};

// The stability analysis a model cannot have, as its one-line model error (empty if none): dynamic inflow couples
// the blades through the rotor loads, so it needs the multiblade frame.
std::string stability_model_error(const Model& m) {
  if (dynamic_inflow(m.aero.inflow) && m.analysis.frame != Frame::multiblade)
    return fmt::format("{}: key 'aero.inflow': {} inflow couples the blades through the rotor loads; it needs "
                       "analysis.frame: multiblade", m.source, to_string(m.aero.inflow));
  return {};
}

bool stability_model(const Model& m, int& code) { return no_model_error(stability_model_error(m), code); }

Stability stability(const BladeSystem& blade, const ForwardSolution& s, const ForwardOptions& fo) {
  Stability st;
  const Model& m = blade.model();
  if (m.analysis.frame == Frame::multiblade) {
    st.multiblade = true;
    const MultibladeSystem sys(blade, s, fo);
    st.multi = multiblade_stability(sys, layout_of(blade), m.analysis.floquet_method, fo);
    st.ok = st.multi.ok, st.message = st.multi.message, st.states = st.multi.states;
    return st;
  }
  st.single = forward_floquet(blade, s, fo);
  st.ok = st.single.ok, st.message = st.single.message, st.states = 2 * blade.size();
  return st;
}

// The multiblade modes as Floquet modes (label, field, index, exponent, damping, blade energy shares), for the sweep.
FloquetResult as_floquet(const Stability& st) {
  if (!st.multiblade) return st.single;
  FloquetResult f;
  f.ok = st.ok, f.message = st.message, f.steps = st.multi.steps, f.refinement_change = st.multi.refinement_change;
  for (const MultibladeMode& mm : st.multi.modes) {
    FloquetMode fm;
    fm.label = mm.label, fm.field = mm.field, fm.index = mm.index, fm.exponent = mm.exponent;
    fm.multiplier = mm.multiplier, fm.real_multiplier = mm.real_multiplier, fm.damping_ratio = mm.damping_ratio;
    fm.energy_share = {mm.share[0], mm.share[1], mm.share[2]};
    f.modes.push_back(fm);
  }
  return f;
}

json multiblade_json(const MultibladeResult& r) {
  json a = json::array();
  for (const MultibladeMode& m : r.modes)
    a.push_back({{"label", m.label},
                 {"group", m.group},
                 {"real", m.exponent.real()},
                 {"imag", m.exponent.imag()},
                 {"damping_ratio", m.damping_ratio},
                 {"real_multiplier", m.real_multiplier},
                 {"participation",
                  {{"lag", m.share[0]}, {"flap", m.share[1]}, {"torsion", m.share[2]}, {"inflow", m.share[3]}}}});
  return a;
}

// ---------------------------------------------------------------------------------------------------------------
int run_modes(const Options& o) {
  int code = kOk;
  const auto model = load(o.model, o.overrides, code);
  if (!model) return code;
  const auto blade = build(*model, code);
  if (!blade) return code;
  const std::vector<UncoupledMode> modes = uncoupled_modes(*blade);
  if (o.json) {
    json a = json::array();
    for (const UncoupledMode& m : modes)
      a.push_back({{"field", to_string(m.field)},
                   {"index", m.index},
                   {"frequency", m.frequency},
                   {"generalized_mass", m.generalized_mass}});
    fmt::print("{}\n", json{{"modes", a}}.dump(2));
    return kOk;
  }
  fmt::print("# rotating uncoupled modes at zero pitch, {} ({})\n", model->source,
             blade->rigid() ? "rigid blade: hinge rotations" : "elastic blade");
  fmt::print("{:<8} {:>5} {:>24} {:>24}\n", "field", "index", "frequency_per_rev", "generalized_mass");
  for (const UncoupledMode& m : modes)
    fmt::print("{:<8} {:>5} {:>24} {:>24}\n", to_string(m.field), m.index, num(m.frequency), num(m.generalized_mass));
  return kOk;
}

int run_hover(const Options& o) {
  int code = kOk;
  const auto model = load(o.model, o.overrides, code);
  if (!model) return code;
  if (!hover_flight(*model, code)) return code;
  const auto blade = build(*model, code);
  if (!blade) return code;
  const HoverEquilibrium eq = solve_hover(*blade, hover_options(o));
  if (eq.status != SolveStatus::converged) {
    std::fprintf(stderr, "rotor hover: %s\n", failure_line(eq).c_str());
    return kNoConvergence;
  }
  const std::vector<HoverMode> modes = hover_modes(*blade, eq);
  if (o.json) {
    fmt::print("{}\n", json{{"equilibrium", equilibrium_json(eq)}, {"modes", modes_json(modes)}}.dump(2));
    return kOk;
  }
  fmt::print("# hover equilibrium, {}\n", model->source);
  fmt::print("collective          {} rad\n", num(eq.collective));
  fmt::print("inflow              {}\n", num(eq.inflow));
  fmt::print("thrust_coefficient  {}\n", num(eq.thrust_coefficient));
  fmt::print("tip flap            {} R\n", num(eq.tip[1]));
  fmt::print("tip lag             {} R\n", num(eq.tip[0]));
  fmt::print("tip torsion         {} rad\n", num(eq.tip[2]));
  fmt::print("iterations          {}\nresidual            {:.3e}\n\n", eq.iterations, eq.residual);
  fmt::print("# eigenvalues per rev (s = real +- i imag)\n");
  fmt::print("{:<10} {:>24} {:>24} {:>24}\n", "mode", "real", "imag", "damping_ratio");
  for (const HoverMode& m : modes)
    fmt::print("{:<10} {:>24} {:>24} {:>24}\n", m.label, num(m.exponent.real()), num(m.exponent.imag()),
               num(m.damping_ratio));
  return kOk;
}

// ---------------------------------------------------------------------------------------------------------------
int run_forward(const Options& o, bool with_floquet) {
  const char* name = with_floquet ? "rotor floquet" : "rotor trim";
  int code = kOk;
  const auto model = load(o.model, o.overrides, code);
  if (!model) return code;
  if (with_floquet && !stability_model(*model, code)) return code;
  const auto blade = build(*model, code);
  if (!blade) return code;
  const ForwardOptions fo = forward_options(o);
  ForwardSolution s;
  try {
    s = solve_trimmed(*blade, fo);
  } catch (const ModelError& e) {  // the flap-only blade of flight.trim_fields: flap
    std::fprintf(stderr, "%s\n", e.what());
    return kModelError;
  }
  if (s.status != SolveStatus::converged) {
    std::fprintf(stderr, "%s: %s\n", name, failure_line(s).c_str());
    return kNoConvergence;
  }
  json out = {{"trim", trim_json(s)}, {"response", response_json(*blade, s)}};
  out["trim"]["trim_fields"] = to_string(model->flight.trim_fields);
  Stability st;
  if (with_floquet) {
    st = stability(*blade, s, fo);
    if (!st.ok) {
      std::fprintf(stderr, "%s: Floquet analysis failed (%s): %s; periodic solution residual %.3e\n", name,
                   to_string(st.multiblade ? SolveStatus::non_finite : st.single.status), st.message.c_str(),
                   s.residual);
      return kNoConvergence;
    }
    out["states"] = st.states;
    if (st.multiblade) {
      const MultibladeResult& r = st.multi;
      out["exponents"] = multiblade_json(r);
      out["floquet"] = {{"frame", "multiblade"}, {"method", to_string(r.method)}, {"blades", r.blades},
                        {"inflow", to_string(model->aero.inflow)}, {"inflow_states", r.inflow_states},
                        {"period", r.period}, {"steps", r.steps}, {"refinement_change", r.refinement_change}};
    } else {
      out["exponents"] = exponents_json(st.single);
      out["floquet"] = {{"frame", "single_blade"}, {"method", "floquet"}, {"period", 2 * std::numbers::pi},
                        {"steps", st.single.steps}, {"refinement_change", st.single.refinement_change}};
    }
  }
  const FloquetResult f = as_floquet(st);
  if (o.json) {
    fmt::print("{}\n", out.dump(2));
    return kOk;
  }
  fmt::print("# forward flight, {} (mu = {}, trim {})\n", model->source, num(model->flight.advance_ratio),
             to_string(model->flight.trim));
  for (const char* k : {"theta_0", "theta_1c", "theta_1s", "shaft_angle", "inflow", "thrust_coefficient"})
    fmt::print("{:<20}{}\n", k, num(out["trim"][k].get<double>()));
  fmt::print("{:<20}{}\nresidual            {:.3e}\n", "iterations", s.iterations, s.residual);
  if (with_floquet) {
    fmt::print("\n# {} exponents per rev (s = real +- i imag), {}, {} states, {} steps, refinement change {:.2e}\n",
               st.multiblade ? to_string(model->analysis.floquet_method) : "floquet",
               st.multiblade ? "multiblade" : "single blade", st.states, f.steps, f.refinement_change);
    fmt::print("{:<24} {:>24} {:>24} {:>24}\n", "mode", "real", "imag", "damping_ratio");
    for (const FloquetMode& m : f.modes)
      fmt::print("{:<24} {:>24} {:>24} {:>24}\n", m.label, num(m.exponent.real()), num(m.exponent.imag()),
                 num(m.damping_ratio));
  }
  return kOk;
}

int run_trim(const Options& o) { return run_forward(o, false); }
int run_floquet(const Options& o) { return run_forward(o, true); }

// ---------------------------------------------------------------------------------------------------------------
std::optional<std::string> find_in_path(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / exe;
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0) return p.string();
  }
  return std::nullopt;
}

struct SweepPoint {
  double value = 0;
  HoverEquilibrium eq;
  std::vector<HoverMode> modes;
  // forward-flight points (trim + Floquet): fs and the exponents as modes (label, exponent, damping ratio)
  bool forward = false;
  ForwardSolution fs;
  bool converged() const { return forward ? fs.status == SolveStatus::converged : eq.status == SolveStatus::converged; }
};

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// Writes DIR/modes.dat (one gnuplot data block per mode label) and DIR/plot.gp, then pipes the script to gnuplot:
// damping.png, frequency.png, root_locus.png in DIR, or (with `damping_only`) only the damping versus the key in
// that file (.png or .svg; data and script beside it as FILE.dat, FILE.gp). Returns false (after a warning) when
// gnuplot is missing or fails; the data files stay.
bool plot(const fs::path& dir, const std::string& key, const std::vector<SweepPoint>& points,
          const fs::path& damping_only) {
  std::map<std::string, std::vector<std::array<double, 3>>> series;  // label -> (value, real, imag)
  std::vector<std::string> order;
  for (const SweepPoint& p : points)
    for (const HoverMode& m : p.modes) {
      if (!series.count(m.label)) order.push_back(m.label);
      series[m.label].push_back({p.value, m.exponent.real(), m.exponent.imag()});
    }
  const bool single = !damping_only.empty();
  const fs::path dat_path = single ? fs::path(damping_only.string() + ".dat") : dir / "modes.dat";
  const fs::path gp_path = single ? fs::path(damping_only.string() + ".gp") : dir / "plot.gp";
  {
    std::ofstream dat(dat_path);
    dat << "# " << key << " real imag, one block per mode label (gnuplot index)\n";
    for (std::size_t i = 0; i < order.size(); ++i) {
      dat << "# " << order[i] << "\n";
      for (const auto& r : series[order[i]]) dat << num(r[0]) << ' ' << num(r[1]) << ' ' << num(r[2]) << '\n';
      dat << "\n\n";
    }
    if (!dat) throw std::runtime_error("cannot write " + dat_path.string());
  }
  std::ostringstream gp;
  const std::string data = gnuplot_quote(dat_path.string());
  const bool svg = single && damping_only.extension() == ".svg";
  gp << (svg ? "set terminal svg size 900,600 noenhanced" : "set terminal pngcairo size 900,600 noenhanced")
     << "\nset grid\nset key outside right\n";
  auto plot_cmd = [&](const std::string& using_cols) {
    gp << "plot ";
    for (std::size_t i = 0; i < order.size(); ++i)
      gp << (i ? ", \\\n     " : "") << data << " index " << i << " using " << using_cols
         << " with linespoints title " << gnuplot_quote(order[i]);
    gp << "\n";
  };
  gp << "set output " << gnuplot_quote(single ? damping_only.string() : (dir / "damping.png").string()) << "\n";
  gp << "set title 'Damping (real part of the exponent)'\nset xlabel " << gnuplot_quote(key)
     << "\nset ylabel 'Re s (per rev)'\n";
  plot_cmd("1:2");
  if (!single) {
    gp << "set output " << gnuplot_quote((dir / "frequency.png").string()) << "\n";
    gp << "set title 'Frequency'\nset ylabel 'Im s (per rev)'\n";
    plot_cmd("1:3");
    gp << "set output " << gnuplot_quote((dir / "root_locus.png").string()) << "\n";
    gp << "set title " << gnuplot_quote("Root locus over " + key) << "\nset xlabel 'Re s (per rev)'\n"
       << "set ylabel 'Im s (per rev)'\n";
    plot_cmd("2:3");
  }
  gp << "unset output\n";
  {
    std::ofstream f(gp_path);
    f << gp.str();
    if (!f) throw std::runtime_error("cannot write " + gp_path.string());
  }
  const auto gnuplot = find_in_path("gnuplot");
  if (!gnuplot) {
    std::fprintf(stderr, "rotor sweep: warning: gnuplot not found; no plots (data and script in %s)\n",
                 dir.c_str());
    return false;
  }
  FILE* pipe = popen((*gnuplot + " 2>&1").c_str(), "w");
  if (!pipe) {
    std::fprintf(stderr, "rotor sweep: warning: cannot start gnuplot; no plots\n");
    return false;
  }
  std::fputs(gp.str().c_str(), pipe);
  const int rc = pclose(pipe);
  if (rc != 0) {
    std::fprintf(stderr, "rotor sweep: warning: gnuplot failed (status %d); plots may be missing\n", rc);
    return false;
  }
  return true;
}

// --over KEY=FROM:TO:STEP -> the key and its values (FROM, FROM+STEP, ..., up to TO within 1e-9 STEP).
bool parse_over(const std::string& spec, std::string& key, std::vector<double>& values) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) return false;
  key = spec.substr(0, eq);
  std::vector<double> v;
  std::stringstream ss(spec.substr(eq + 1));
  std::string part;
  while (std::getline(ss, part, ':')) {
    char* end = nullptr;
    const double d = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(d)) return false;
    v.push_back(d);
  }
  if (v.size() != 3 || v[2] == 0.0 || (v[1] - v[0]) / v[2] < 0) return false;
  const double count = std::floor((v[1] - v[0]) / v[2] + 1e-9);
  if (count > 100000) return false;
  values.clear();
  // FROM + i STEP rounded to 12 significant digits (0.17, not 0.16999999999999998)
  for (int i = 0; i <= static_cast<int>(count); ++i) values.push_back(std::stod(fmt::format("{:.12g}", v[0] + i * v[2])));
  return true;
}

// One sweep point, independent of every other (so the results do not depend on the thread count): model with the
// override, blade, then hover or trim + Floquet. A model error at this value is returned in `error`. With
// `calibrated` (the swept key leaves the structure alone, changes_structure) the point's blade shares that
// calibration instead of building its own; `calibration_error` is the model error building it gave (it stands
// where this point's own BladeSystem would have failed).
SweepPoint sweep_point(const Options& o, const std::string& key, double value, bool forward,
                       const BladeSystem* calibrated, const std::string& calibration_error, std::string& error) {
  SweepPoint p;
  p.value = value;
  std::vector<std::string> overrides = o.overrides;
  overrides.push_back(key + "=" + num(value));
  try {
    const Model model = load_model(o.model, overrides);
    if (!forward) {
      error = hover_model_error(model);
      if (!error.empty()) return p;
    }
    if (!calibration_error.empty()) {
      error = calibration_error;
      return p;
    }
    std::optional<BladeSystem> own;
    if (calibrated)
      own.emplace(*calibrated, model);
    else
      own.emplace(model);
    const BladeSystem& blade = *own;
    if (forward) {
      error = stability_model_error(model);
      if (!error.empty()) return p;
      p.forward = true;
      p.fs = solve_trimmed(blade, forward_options(o));
      if (p.fs.status == SolveStatus::converged) {
        const FloquetResult f = as_floquet(stability(blade, p.fs, forward_options(o)));
        if (!f.ok) {
          p.fs.status = f.status;
          p.fs.message = "Floquet analysis failed: " + f.message;
        }
        for (const FloquetMode& fm : f.modes) {
          HoverMode hm;
          hm.label = fm.label, hm.field = fm.field, hm.index = fm.index, hm.exponent = fm.exponent;
          hm.damping_ratio = fm.damping_ratio, hm.energy_share = fm.energy_share;
          p.modes.push_back(hm);
        }
      }
      return p;
    }
    p.eq = solve_hover(blade, hover_options(o));
    if (p.eq.status == SolveStatus::converged) p.modes = hover_modes(blade, p.eq);
  } catch (const ModelError& e) {
    error = e.what();
  }
  return p;
}

// Progress on stderr: a bar redrawn in place on a terminal, one line per finished point otherwise (logs, CI).
class Progress {
 public:
  Progress(int total, std::string key) : total_(total), key_(std::move(key)), tty_(isatty(STDERR_FILENO) != 0) {}
  void done(int index, const SweepPoint& p, const std::string& status) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++finished_;
    if (!tty_) {
      // the point's own number (points finish in any order when they run in parallel)
      std::fprintf(stderr, "sweep %d/%d %s=%s: %s\n", index + 1, total_, key_.c_str(), num(p.value).c_str(),
                   status.c_str());
      return;
    }
    const int width = 30, filled = width * finished_ / total_;
    std::fprintf(stderr, "\rsweep [%s%s] %d/%d (point %d: %s=%s %s)\033[K", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), finished_, total_, index + 1, key_.c_str(),
                 num(p.value).c_str(), p.converged() ? "ok" : "FAILED");
    if (finished_ == total_) std::fprintf(stderr, "\n");
  }

 private:
  int total_, finished_ = 0;
  std::string key_;
  bool tty_;
  std::mutex mutex_;
};

// Writes `text` to `path` through a temporary file and a rename: a reader never sees a partial file.
void write_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + path.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string());
  }
}

int run_sweep(const Options& o) {
  std::string key;
  std::vector<double> values;
  if (!parse_over(o.over, key, values)) {
    std::fprintf(stderr, "rotor sweep: --over '%s': expected KEY=FROM:TO:STEP with finite numbers, STEP != 0 "
                 "towards TO (e.g. flight.advance_ratio=0:0.45:0.05)\n", o.over.c_str());
    return kUsage;
  }
  if (values.size() < 2) {
    std::fprintf(stderr, "rotor sweep: --over '%s' gives %zu point; a sweep needs at least 2\n", o.over.c_str(),
                 values.size());
    return kUsage;
  }
  if (!o.plot.empty()) {
    const std::string ext = fs::path(o.plot).extension().string();
    if (ext != ".png" && ext != ".svg") {
      std::fprintf(stderr, "rotor sweep: --plot '%s': expected a .png or .svg file name\n", o.plot.c_str());
      return kUsage;
    }
  }
  // The model (with the first value) must load: its errors are the user's, exit 3 before any work.
  bool forward = key == "flight.advance_ratio";
  // A key that leaves the calibrated blade alone (flight, inflow, ...): one calibration for every point, shared
  // by the threads (BladeSystem is immutable); otherwise each point builds its own.
  std::unique_ptr<BladeSystem> calibrated;
  std::string calibration_error;
  {
    std::vector<std::string> first = o.overrides;
    first.push_back(key + "=" + num(values.front()));
    int code = kOk;
    const auto model = load(o.model, first, code);
    if (!model) return code;
    forward = forward || model->flight.advance_ratio > 0.0;
    if (!changes_structure(key)) {
      try {
        calibrated = std::make_unique<BladeSystem>(*model);
      } catch (const ModelError& e) {
        calibration_error = e.what();
      }
    }
  }
  const int total = static_cast<int>(values.size());
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::clamp(o.threads > 0 ? o.threads : hw, 1, total);
  std::vector<SweepPoint> points(values.size());
  std::vector<std::string> errors(values.size());
  std::atomic<int> next{0};
  Progress progress(total, key);
  auto worker = [&] {
    for (int i = next++; i < total; i = next++) {
      points[i] = sweep_point(o, key, values[i], forward, calibrated.get(), calibration_error, errors[i]);
      const SweepPoint& p = points[i];
      const std::string status =
          !errors[i].empty() ? "model error"
          : p.converged()    ? fmt::format("{} ({} iterations)", forward ? "trimmed" : "converged",
                                           forward ? p.fs.iterations : p.eq.iterations)
                             : (forward ? failure_line(p.fs) : failure_line(p.eq));
      progress.done(i, p, status);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (int i = 0; i < total; ++i)
    if (!errors[i].empty()) {
      std::fprintf(stderr, "%s\n", errors[i].c_str());
      return kModelError;
    }
  bool all_converged = true;
  for (int i = 0; i < total; ++i)
    if (!points[i].converged()) {
      all_converged = false;
      std::fprintf(stderr, "rotor sweep: point %d (%s=%s): %s\n", i + 1, key.c_str(), num(points[i].value).c_str(),
                   points[i].forward ? failure_line(points[i].fs).c_str() : failure_line(points[i].eq).c_str());
    }

  // CSV: one row per (point, mode); an unconverged point is one row with its status and no numbers.
  std::ostringstream csv;
  if (forward)
    csv << key << ",status,theta_0,theta_1c,theta_1s,shaft_angle,inflow,thrust_coefficient,mode,real,imag,"
        << "damping_ratio\n";
  else
    csv << key << ",status,collective,inflow,thrust_coefficient,tip_flap,tip_lag,tip_torsion,mode,real,imag,"
        << "damping_ratio\n";
  json jp = json::array();
  for (const SweepPoint& p : points) {
    const std::string status = to_string(p.forward ? p.fs.status : p.eq.status);
    json e = {{"value", p.value}, {"status", status}};
    if (!p.converged()) {
      csv << num(p.value) << ',' << status << ",,,,,,,,,,\n";
      e["message"] = p.forward ? failure_line(p.fs) : failure_line(p.eq);
      jp.push_back(e);
      continue;
    }
    std::string head;
    if (p.forward) {
      head = fmt::format("{},{},{},{},{},{},{}", status, num(p.fs.trim.theta_0), num(p.fs.trim.theta_1c),
                         num(p.fs.trim.theta_1s), num(p.fs.trim.shaft_angle), num(p.fs.trim.inflow),
                         num(p.fs.thrust_coefficient));
      e["trim"] = trim_json(p.fs);
      e["exponents"] = modes_json(p.modes);
    } else {
      head = fmt::format("{},{},{},{},{},{},{}", status, num(p.eq.collective), num(p.eq.inflow),
                         num(p.eq.thrust_coefficient), num(p.eq.tip[1]), num(p.eq.tip[0]), num(p.eq.tip[2]));
      e["equilibrium"] = equilibrium_json(p.eq);
      e["modes"] = modes_json(p.modes);
    }
    for (const HoverMode& m : p.modes)
      csv << num(p.value) << ',' << head << ',' << m.label << ',' << num(m.exponent.real()) << ','
          << num(m.exponent.imag()) << ',' << num(m.damping_ratio) << '\n';
    jp.push_back(e);
  }
  const json doc = {{"model", o.model}, {"key", key}, {"overrides", o.overrides}, {"points", jp}};
  const bool bundle = !o.out.empty() || (o.csv.empty() && o.plot.empty() && !o.json);
  try {
    if (bundle) {
      const fs::path dir(o.out.empty() ? "rotor-sweep" : o.out);
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec || !fs::is_directory(dir)) throw std::runtime_error("cannot create directory " + dir.string());
      write_file(dir / "sweep.csv", csv.str());
      write_file(dir / "sweep.json", doc.dump(2) + "\n");
      if (!o.no_plot) plot(dir, key, points, {});
      std::fprintf(stderr, "rotor sweep: results in %s\n", dir.c_str());
    }
    if (!o.csv.empty()) write_file(o.csv, csv.str());
    if (!o.plot.empty()) {
      const fs::path target(o.plot);
      const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
      plot(dir, key, points, target);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotor sweep: %s\n", e.what());
    return kIoError;
  }
  if (o.json) fmt::print("{}\n", doc.dump(2));
  return all_converged ? kOk : kNoConvergence;
}

// ---------------------------------------------------------------------------------------------------------------
int run_info(const Options& o) {
  json schemes = json::array();
  for (const gen::SchemeEquations* s : gen::all_schemes()) schemes.push_back(s->name);
  json out = {{"schemes", schemes}};
  if (!o.model.empty()) {
    int code = kOk;
    const auto model = load(o.model, o.overrides, code);
    if (!model) return code;
    const Model& m = *model;
    const Blade& b = m.blade;
    json blade = {{"structure", to_string(b.structure)},
                  {"root", root_station(m)},
                  {"chord", b.chord},
                  {"twist", b.twist},
                  {"modes", {{"flap", b.modes.flap}, {"lag", b.modes.lag}, {"torsion", b.modes.torsion}}}};
    if (b.coupling) blade["coupling"] = *b.coupling;
    const auto blade_sys = build(m, code);
    if (!blade_sys) return code;
    if (!blade_sys->rigid()) {
      blade["stiffness"] = {
          {"flap", {{"source", to_string(b.flap_source)}, {"root_value", blade_sys->beam().flap_stiffness(root_station(m))}}},
          {"lag", {{"source", to_string(b.lag_source)}, {"root_value", blade_sys->beam().lag_stiffness(root_station(m))}}},
          {"torsion",
           {{"source", to_string(b.torsion_source)}, {"root_value", blade_sys->beam().torsion_stiffness(root_station(m))}}}};
      if (blade_sys->root_conditions().torsion_spring) blade["root_torsion_spring"] = *blade_sys->root_conditions().torsion_spring;
    } else {
      const Eigen::MatrixXd& K = blade_sys->spring_stiffness();
      json springs = json::object();
      for (Field f : {Field::lag, Field::flap, Field::torsion})
        if (blade_sys->count(f) > 0) springs[to_string(f)] = K(blade_sys->offset(f), blade_sys->offset(f));
      blade["root_springs"] = springs;
    }
    json flight = {{"advance_ratio", m.flight.advance_ratio}, {"trim", to_string(m.flight.trim)}};
    if (m.flight.collective) flight["collective"] = *m.flight.collective;
    if (m.flight.thrust_coefficient) flight["thrust_coefficient"] = *m.flight.thrust_coefficient;
    out["model"] = {{"source", m.source},
                    {"description", m.description},
                    {"scheme", m.analysis.scheme},
                    {"rotor",
                     {{"blades", m.rotor.blades},
                      {"lock_number", m.rotor.lock_number},
                      {"solidity", m.rotor.solidity},
                      {"lift_slope", m.rotor.lift_slope},
                      {"profile_drag", m.rotor.profile_drag},
                      {"precone", m.rotor.precone}}},
                    {"blade", blade},
                    {"flight", flight},
                    {"coordinates", blade_sys->size()}};
  }
  if (o.json) {
    fmt::print("{}\n", out.dump(2));
    return kOk;
  }
  fmt::print("compiled schemes:");
  for (const auto& s : schemes) fmt::print(" {}", s.get<std::string>());
  fmt::print("\n");
  if (out.contains("model")) {
    // The summary as indented "key: value" lines (the JSON tree, flattened).
    std::function<void(const json&, int)> show = [&](const json& j, int indent) {
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (it->is_object()) {
          fmt::print("{:{}}{}:\n", "", indent, it.key());
          show(*it, indent + 2);
        } else if (it->is_number_float()) {
          fmt::print("{:{}}{}: {}\n", "", indent, it.key(), num(it->get<double>()));
        } else {
          fmt::print("{:{}}{}: {}\n", "", indent, it.key(), it->is_string() ? it->get<std::string>() : it->dump());
        }
      }
    };
    fmt::print("model:\n");
    show(out["model"], 2);
  }
  return kOk;
}

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> table{
      {"modes", "rotating uncoupled modes per field at zero pitch (the Galerkin basis)",
       [](CLI::App& app, Options& o) {
         model_options(app, o);
         app.add_flag("--json", o.json, "print JSON");
       },
       run_modes},
      {"hover", "hover equilibrium (momentum inflow) and the eigenvalues of the linearised blade",
       [](CLI::App& app, Options& o) {
         model_options(app, o);
         app.add_flag("--json", o.json, "print JSON");
         solver_options(app, o);
       },
       run_hover},
      {"trim", "forward-flight trim and periodic response by harmonic balance (one Newton system)",
       [](CLI::App& app, Options& o) {
         model_options(app, o);
         app.add_flag("--json", o.json, "print JSON");
         solver_options(app, o);
       },
       run_trim},
      {"floquet", "forward-flight trim, then Floquet exponents of the blade linearised about the periodic orbit",
       [](CLI::App& app, Options& o) {
         model_options(app, o);
         app.add_flag("--json", o.json, "print JSON");
         solver_options(app, o);
       },
       run_floquet},
      {"sweep", "hover analysis (or, in forward flight or over flight.advance_ratio, trim + Floquet) over a range of "
                "one model key; CSV, JSON and gnuplot plots in --out",
       [](CLI::App& app, Options& o) {
         model_options(app, o);
         app.add_option("--over", o.over, "KEY=FROM:TO:STEP, any numeric model key, e.g. flight.advance_ratio=0:0.45:0.05")
             ->required();
         app.add_option("--threads", o.threads, "points computed in parallel (default: the available cores); the "
                                                "results do not depend on it")
             ->check(CLI::PositiveNumber);
         app.add_option("--out", o.out, "directory for sweep.csv, sweep.json and the plots (the default, rotor-sweep, "
                                        "when no other output is asked for)");
         app.add_option("--csv", o.csv, "write the CSV to this file");
         app.add_option("--plot", o.plot, "write the damping versus KEY plot, one curve per mode, to FILE.png or FILE.svg");
         app.add_flag("--json", o.json, "print the sweep JSON on stdout");
         app.add_flag("--no-plot", o.no_plot, "no plots in the --out directory");
         solver_options(app, o);
       },
       run_sweep},
      {"info", "the compiled ordering schemes and, with MODEL, the model summary",
       [](CLI::App& app, Options& o) {
         app.add_option("MODEL", o.model, "model file (optional)");
         app.add_option("--set", o.overrides, "override a model key, KEY=VALUE; repeatable")->allow_extra_args(false);
         app.add_flag("--json", o.json, "print JSON");
       },
       run_info},
  };
  return table;
}

}  // namespace rotor::cli
