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
#include <optional>
#include <sstream>

#include <unistd.h>

#include "rotor/blade.hpp"
#include "rotor/forward.hpp"
#include "rotor/hover.hpp"
#include "rotor/model.hpp"
#include "rotor/scheme_registry.hpp"

namespace rotor::cli {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Full-precision number for text output and --set values (%.17g, STYLE.md).
std::string num(double v) { return fmt::format("{:.17g}", v); }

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
bool hover_flight(const Model& m, int& code) {
  if (m.flight.advance_ratio == 0.0) return true;
  std::fprintf(stderr, "%s: key 'flight.advance_ratio': the hover analyses need advance_ratio 0, got %s (use rotor trim "
               "or rotor floquet)\n", m.source.c_str(), num(m.flight.advance_ratio).c_str());
  code = kModelError;
  return false;
}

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
  if (model->aero.inflow == Inflow::dynamic) {
    std::fprintf(stderr, "%s: key 'aero.inflow': dynamic inflow is not implemented in forward flight (use uniform or "
                 "prescribed)\n", model->source.c_str());
    return kModelError;
  }
  const auto blade = build(*model, code);
  if (!blade) return code;
  const ForwardOptions fo = forward_options(o);
  const ForwardSolution s = solve_forward(*blade, fo);
  if (s.status != SolveStatus::converged) {
    std::fprintf(stderr, "%s: %s\n", name, failure_line(s).c_str());
    return kNoConvergence;
  }
  json out = {{"trim", trim_json(s)}, {"response", response_json(*blade, s)}};
  FloquetResult f;
  if (with_floquet) {
    f = forward_floquet(*blade, s, fo);
    if (!f.ok) {
      std::fprintf(stderr, "%s: Floquet analysis failed (%s): %s; periodic solution residual %.3e\n", name,
                   to_string(f.status), f.message.c_str(), s.residual);
      return kNoConvergence;
    }
    out["exponents"] = exponents_json(f);
    out["floquet"] = {{"steps", f.steps}, {"refinement_change", f.refinement_change}};
  }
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
    fmt::print("\n# Floquet exponents per rev (s = real +- i imag), {} steps, refinement change {:.2e}\n", f.steps,
               f.refinement_change);
    fmt::print("{:<10} {:>24} {:>24} {:>24}\n", "mode", "real", "imag", "damping_ratio");
    for (const FloquetMode& m : f.modes)
      fmt::print("{:<10} {:>24} {:>24} {:>24}\n", m.label, num(m.exponent.real()), num(m.exponent.imag()),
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

// Writes DIR/modes.dat (one gnuplot data block per mode label) and DIR/plot.gp, then pipes the script to gnuplot.
// Returns false (after a warning) when gnuplot is missing or fails; the data files stay.
bool plot(const fs::path& dir, const std::string& key, const std::vector<SweepPoint>& points) {
  std::map<std::string, std::vector<std::array<double, 3>>> series;  // label -> (value, real, imag)
  std::vector<std::string> order;
  for (const SweepPoint& p : points)
    for (const HoverMode& m : p.modes) {
      if (!series.count(m.label)) order.push_back(m.label);
      series[m.label].push_back({p.value, m.exponent.real(), m.exponent.imag()});
    }
  {
    std::ofstream dat(dir / "modes.dat");
    dat << "# " << key << " real imag, one block per mode label (gnuplot index)\n";
    for (std::size_t i = 0; i < order.size(); ++i) {
      dat << "# " << order[i] << "\n";
      for (const auto& r : series[order[i]]) dat << num(r[0]) << ' ' << num(r[1]) << ' ' << num(r[2]) << '\n';
      dat << "\n\n";
    }
    if (!dat) throw std::runtime_error("cannot write " + (dir / "modes.dat").string());
  }
  std::ostringstream gp;
  const std::string data = gnuplot_quote((dir / "modes.dat").string());
  gp << "set terminal pngcairo size 900,600 noenhanced\nset grid\nset key outside right\n";
  auto plot_cmd = [&](const std::string& using_cols) {
    gp << "plot ";
    for (std::size_t i = 0; i < order.size(); ++i)
      gp << (i ? ", \\\n     " : "") << data << " index " << i << " using " << using_cols
         << " with linespoints title " << gnuplot_quote(order[i]);
    gp << "\n";
  };
  gp << "set output " << gnuplot_quote((dir / "damping.png").string()) << "\n";
  gp << "set title 'Damping (real part of the exponent)'\nset xlabel " << gnuplot_quote(key)
     << "\nset ylabel 'Re s (per rev)'\n";
  plot_cmd("1:2");
  gp << "set output " << gnuplot_quote((dir / "frequency.png").string()) << "\n";
  gp << "set title 'Frequency'\nset ylabel 'Im s (per rev)'\n";
  plot_cmd("1:3");
  gp << "set output " << gnuplot_quote((dir / "root_locus.png").string()) << "\n";
  gp << "set title " << gnuplot_quote("Root locus over " + key) << "\nset xlabel 'Re s (per rev)'\n"
     << "set ylabel 'Im s (per rev)'\n";
  plot_cmd("2:3");
  gp << "unset output\n";
  {
    std::ofstream f(dir / "plot.gp");
    f << gp.str();
    if (!f) throw std::runtime_error("cannot write " + (dir / "plot.gp").string());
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

int run_sweep(const Options& o) {
  if (o.steps < 2) {
    std::fprintf(stderr, "rotor sweep: --steps must be at least 2\n");
    return kUsage;
  }
  std::vector<SweepPoint> points;
  bool all_converged = true;
  // Forward flight (trim + Floquet at every point) when the advance ratio is swept or the model flies forward.
  bool forward = o.key == "flight.advance_ratio";
  if (!forward) {
    int code = kOk;
    const auto model = load(o.model, o.overrides, code);
    if (!model) return code;
    forward = model->flight.advance_ratio > 0.0;
  }
  for (int i = 0; i < o.steps; ++i) {
    SweepPoint p;
    p.value = i == o.steps - 1 ? o.to : o.from + (o.to - o.from) * i / (o.steps - 1);
    std::vector<std::string> overrides = o.overrides;
    overrides.push_back(o.key + "=" + num(p.value));
    int code = kOk;
    const auto model = load(o.model, overrides, code);
    if (!model) return code;
    const auto blade = build(*model, code);
    if (!blade) return code;
    if (forward) {
      p.forward = true;
      p.fs = solve_forward(*blade, forward_options(o));
      FloquetResult f;
      if (p.fs.status == SolveStatus::converged) {
        f = forward_floquet(*blade, p.fs, forward_options(o));
        if (!f.ok) {
          p.fs.status = f.status;
          p.fs.message = "Floquet analysis failed: " + f.message;
        }
      }
      if (p.converged()) {
        for (const FloquetMode& fm : f.modes) {
          HoverMode hm;
          hm.label = fm.label, hm.field = fm.field, hm.index = fm.index, hm.exponent = fm.exponent;
          hm.damping_ratio = fm.damping_ratio, hm.energy_share = fm.energy_share;
          p.modes.push_back(hm);
        }
        std::fprintf(stderr, "sweep %d/%d %s=%s: trimmed (%d iterations)\n", i + 1, o.steps, o.key.c_str(),
                     num(p.value).c_str(), p.fs.iterations);
      } else {
        all_converged = false;
        std::fprintf(stderr, "sweep %d/%d %s=%s: %s\n", i + 1, o.steps, o.key.c_str(), num(p.value).c_str(),
                     failure_line(p.fs).c_str());
      }
      points.push_back(std::move(p));
      continue;
    }
    if (!hover_flight(*model, code)) return code;
    p.eq = solve_hover(*blade, hover_options(o));
    if (p.eq.status == SolveStatus::converged) {
      p.modes = hover_modes(*blade, p.eq);
      std::fprintf(stderr, "sweep %d/%d %s=%s: converged (%d iterations)\n", i + 1, o.steps, o.key.c_str(),
                   num(p.value).c_str(), p.eq.iterations);
    } else {
      all_converged = false;
      std::fprintf(stderr, "sweep %d/%d %s=%s: %s\n", i + 1, o.steps, o.key.c_str(), num(p.value).c_str(),
                   failure_line(p.eq).c_str());
    }
    points.push_back(std::move(p));
  }

  const fs::path dir(o.out);
  try {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw std::runtime_error("cannot create directory " + dir.string());
    // CSV, one row per (point, mode); an unconverged point is one row with its status and no numbers.
    {
      std::ofstream csv(dir / "sweep.csv");
      if (forward) {
        csv << o.key << ",status,theta_0,theta_1c,theta_1s,shaft_angle,inflow,thrust_coefficient,mode,real,imag,"
            << "damping_ratio\n";
      } else {
        csv << o.key
            << ",status,collective,inflow,thrust_coefficient,tip_flap,tip_lag,tip_torsion,mode,real,imag,damping_ratio\n";
      }
      for (const SweepPoint& p : points) {
        if (p.forward) {
          if (!p.converged()) {
            csv << num(p.value) << ',' << to_string(p.fs.status) << ",,,,,,,,,,\n";
            continue;
          }
          const std::string tr = fmt::format("{},{},{},{},{},{},{}", to_string(p.fs.status), num(p.fs.trim.theta_0),
                                             num(p.fs.trim.theta_1c), num(p.fs.trim.theta_1s),
                                             num(p.fs.trim.shaft_angle), num(p.fs.trim.inflow),
                                             num(p.fs.thrust_coefficient));
          for (const HoverMode& m : p.modes)
            csv << num(p.value) << ',' << tr << ',' << m.label << ',' << num(m.exponent.real()) << ','
                << num(m.exponent.imag()) << ',' << num(m.damping_ratio) << '\n';
          continue;
        }
        if (p.eq.status != SolveStatus::converged) {
          csv << num(p.value) << ',' << to_string(p.eq.status) << ",,,,,,,,,,\n";
          continue;
        }
        const std::string eq = fmt::format("{},{},{},{},{},{},{}", to_string(p.eq.status), num(p.eq.collective),
                                           num(p.eq.inflow), num(p.eq.thrust_coefficient), num(p.eq.tip[1]),
                                           num(p.eq.tip[0]), num(p.eq.tip[2]));
        for (const HoverMode& m : p.modes)
          csv << num(p.value) << ',' << eq << ',' << m.label << ',' << num(m.exponent.real()) << ','
              << num(m.exponent.imag()) << ',' << num(m.damping_ratio) << '\n';
      }
      if (!csv) throw std::runtime_error("cannot write " + (dir / "sweep.csv").string());
    }
    {
      json jp = json::array();
      for (const SweepPoint& p : points) {
        if (p.forward) {
          json e = {{"value", p.value}, {"status", to_string(p.fs.status)}};
          if (p.converged()) {
            e["trim"] = trim_json(p.fs);
            e["exponents"] = modes_json(p.modes);
          } else {
            e["message"] = failure_line(p.fs);
          }
          jp.push_back(e);
          continue;
        }
        json e = {{"value", p.value}, {"status", to_string(p.eq.status)}};
        if (p.eq.status == SolveStatus::converged) {
          e["equilibrium"] = equilibrium_json(p.eq);
          e["modes"] = modes_json(p.modes);
        } else {
          e["message"] = failure_line(p.eq);
        }
        jp.push_back(e);
      }
      std::ofstream js(dir / "sweep.json");
      js << json{{"model", o.model}, {"key", o.key}, {"overrides", o.overrides}, {"points", jp}}.dump(2) << '\n';
      if (!js) throw std::runtime_error("cannot write " + (dir / "sweep.json").string());
    }
    if (!o.no_plot) plot(dir, o.key, points);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotor sweep: %s\n", e.what());
    return kIoError;
  }
  std::fprintf(stderr, "rotor sweep: results in %s\n", dir.c_str());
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
         app.add_option("--key", o.key, "the swept model key, e.g. flight.collective")->required();
         app.add_option("--from", o.from, "first value")->required();
         app.add_option("--to", o.to, "last value")->required();
         app.add_option("--steps", o.steps, "number of points, >= 2")->required();
         app.add_option("--out", o.out, "output directory (default rotor-sweep)");
         app.add_flag("--no-plot", o.no_plot, "skip the gnuplot plots");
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
