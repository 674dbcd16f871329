// `rotor sweep`: one model key over a range, every point in parallel (hover, or trim + Floquet), CSV, JSON and
// the plots (docs/analysis.md §5). The blade is calibrated once when the key leaves the structure alone
// (rotor::changes_structure), otherwise per point.
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

#include "files.hpp"
#include "plot.hpp"
#include "shared.hpp"
#include "rotor/analysis/forward.hpp"
#include "rotor/analysis/hover.hpp"
#include "rotor/blade/blade.hpp"
#include "rotor/model/model.hpp"
#include "rotor/rotor/stability.hpp"

namespace rotor::cli {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct SweepPoint {
  double value = 0;
  HoverEquilibrium eq;
  std::vector<HoverMode> modes;
  // forward-flight points (trim + Floquet): fs and the exponents as modes (label, exponent, damping ratio)
  bool forward = false;
  ForwardSolution fs;
  // The validity warnings of the point's solution (rotor/analysis/validity.hpp).
  std::vector<ValidityWarning> warnings;
  bool converged() const { return forward ? fs.status == SolveStatus::converged : eq.status == SolveStatus::converged; }
};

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
        p.warnings = solution_warnings(blade, p.fs);
        const StabilityResult f = stability(blade, p.fs, forward_options(o));
        if (!f.ok()) {
          p.fs.status = f.status;
          p.fs.message = "Floquet analysis failed: " + f.message;
        }
        for (const StabilityMode& fm : f.modes) {
          HoverMode hm;
          hm.label = fm.label, hm.field = fm.field, hm.index = fm.index, hm.exponent = fm.exponent;
          hm.damping_ratio = fm.damping_ratio, hm.energy_share = {fm.share[0], fm.share[1], fm.share[2]};
          p.modes.push_back(hm);
        }
      }
      return p;
    }
    p.eq = solve_hover(blade, hover_options(o));
    if (p.eq.status == SolveStatus::converged) {
      p.modes = hover_modes(blade, p.eq);
      p.warnings = solution_warnings(blade, p.eq);
    }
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

// The modes of every point, in order, as the plot's curves.
std::vector<PlotPoint> plot_points(const std::vector<SweepPoint>& points) {
  std::vector<PlotPoint> out;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (const HoverMode& m : points[i].modes)
      out.push_back({static_cast<int>(i), points[i].value, m.label, m.exponent});
  return out;
}

// Every output the command line asks for, checked before any point is computed (a sweep must not spend its
// work and then find it cannot write): empty if all can be written, else the one-line reason.
std::string outputs_writable(const Options& o, bool bundle) {
  if (bundle) {
    const fs::path dir(o.out.empty() ? "rotor-sweep" : o.out);
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) return "--out: cannot write in " + dir.string() + ": not a folder";
    if (std::string why = folder_writable(dir); !why.empty()) return "--out: " + why;
  }
  if (!o.csv.empty())
    if (std::string why = file_writable(o.csv); !why.empty()) return "--csv: " + why;
  if (!o.plot.empty())
    if (std::string why = file_writable(o.plot); !why.empty()) return "--plot: " + why;
  if (o.json) {
    const int flags = ::fcntl(STDOUT_FILENO, F_GETFL);
    if (flags < 0 || (flags & O_ACCMODE) == O_RDONLY) return "--json: standard output is not open for writing";
  }
  return {};
}

}  // namespace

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
  std::vector<ValidityWarning> model_level;  // of the model file and the keys the sweep's analysis does not use
  {
    std::vector<std::string> first = o.overrides;
    first.push_back(key + "=" + num(values.front()));
    int code = kOk;
    const auto model = load(o.model, first, code);
    if (!model) return code;
    forward = forward || model->flight.advance_ratio > 0.0;
    // A key the trim solves for would give the same point at every value: refuse it, naming the trim.
    const SolvedKeys solved = forward ? forward_solved_keys(*model) : hover_solved_keys(*model);
    if (solved.contains(key)) {
      std::fprintf(stderr, "rotor sweep: --over '%s': %s is solved by the trim (%s), not read, so every point would "
                   "be the same; sweep the trim's target instead\n", o.over.c_str(), key.c_str(), solved.trim.c_str());
      return kUsage;
    }
    // A key the analysis does not use would give the same point at every value too (rotor/analysis/validity.hpp).
    // (unused_keys: also the keys every such model has, e.g. rotor.blades in hover.)
    const UsingCommand analysis = forward ? UsingCommand::floquet : UsingCommand::hover;
    for (const ValidityWarning& w : unused_keys(*model, analysis)) {
      if (w.key != key) continue;
      const std::string why = w.message.substr(w.message.find("not used by"));
      std::fprintf(stderr, "rotor sweep: --over '%s': %s is %s, so every point would be the same\n", o.over.c_str(),
                   key.c_str(), why.c_str());
      return kUsage;
    }
    model_level = model_warnings(*model);
    for (ValidityWarning& w : unused_key_warnings(*model, analysis)) model_level.push_back(std::move(w));
    if (!changes_structure(key)) {
      try {
        calibrated = std::make_unique<BladeSystem>(*model);
      } catch (const ModelError& e) {
        calibration_error = e.what();
      }
    }
  }
  const bool bundle = !o.out.empty() || (o.csv.empty() && o.plot.empty() && !o.json);
  if (const std::string why = outputs_writable(o, bundle); !why.empty()) {
    std::fprintf(stderr, "rotor sweep: %s\n", why.c_str());
    return kIoError;
  }
  const json model_warnings_json = report_warnings(model_level);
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
  PlotSweep plotted;
  for (const SweepPoint& p : points) {
    plotted.values.push_back(p.value);
    plotted.failed.push_back(!p.converged());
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
    e["warnings"] = warnings_json(p.warnings);
    for (const HoverMode& m : p.modes)
      csv << num(p.value) << ',' << head << ',' << m.label << ',' << num(m.exponent.real()) << ','
          << num(m.exponent.imag()) << ',' << num(m.damping_ratio) << '\n';
    jp.push_back(e);
  }
  // The points' warnings on stderr: one line per condition, with how many points and which.
  std::vector<std::string> codes;
  for (const SweepPoint& p : points)
    for (const ValidityWarning& w : p.warnings)
      if (std::find(codes.begin(), codes.end(), w.code) == codes.end()) codes.push_back(w.code);
  for (const std::string& code : codes) {
    std::string which, first;
    int count = 0;
    for (int i = 0; i < total; ++i) {
      bool hit = false;
      for (const ValidityWarning& w : points[i].warnings)
        if (w.code == code && !hit) {
          hit = true;
          if (first.empty()) first = w.message;
        }
      if (!hit) continue;
      ++count;
      which += (which.empty() ? "" : ", ") + key + "=" + num(points[i].value);
    }
    std::fprintf(stderr, "warning: rotor sweep: %s at %d of %d points (%s); first: %s\n", code.c_str(), count, total,
                 which.c_str(), first.c_str());
  }
  const json doc = {{"model", o.model}, {"key", key}, {"overrides", o.overrides}, {"warnings", model_warnings_json},
                    {"points", jp}};
  try {
    if (bundle) {
      const fs::path dir(o.out.empty() ? "rotor-sweep" : o.out);
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec || !fs::is_directory(dir)) throw std::runtime_error("cannot create directory " + dir.string());
      write_file(dir / "sweep.csv", csv.str());
      write_file(dir / "sweep.json", doc.dump(2) + "\n");
      if (!o.no_plot) plot(dir, key, plot_points(points), {}, plotted);
      std::fprintf(stderr, "rotor sweep: results in %s\n", dir.c_str());
    }
    if (!o.csv.empty()) write_file(o.csv, csv.str());
    if (!o.plot.empty()) {
      const fs::path target(o.plot);
      const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
      plot(dir, key, plot_points(points), target, plotted);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotor sweep: %s\n", e.what());
    return kIoError;
  }
  if (o.json) {
    bool written = true;
    try {
      fmt::print("{}\n", doc.dump(2));  // throws when fwrite fails
    } catch (const std::exception&) {
      written = false;
    }
    if (!written || std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::fprintf(stderr, "rotor sweep: --json: cannot write standard output: %s\n", std::strerror(errno));
      return kIoError;
    }
  }
  if (!all_converged) {
    // The summary: which points have no numbers (their rows carry the status, the plots mark them).
    const int failed = static_cast<int>(std::count(plotted.failed.begin(), plotted.failed.end(), true));
    const bool plots = (bundle && !o.no_plot) || !o.plot.empty();
    std::fprintf(stderr, "rotor sweep: %d of %d points did not converge (%s): no numbers for them in the files%s\n",
                 failed, total, failed_list(key, plotted).c_str(), plots ? ", dashed lines in the plots" : "");
  }
  return all_converged ? kOk : kNoConvergence;
}

}  // namespace rotor::cli
