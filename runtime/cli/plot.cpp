// gnuplot output of `rotor sweep`: data, script, and the pipe to gnuplot. See plot.hpp.
#include "plot.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "files.hpp"
#include "shared.hpp"

namespace rotor::cli {

namespace {

namespace fs = std::filesystem;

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

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string failed_list(const std::string& key, const PlotSweep& sweep) {
  std::string list;
  int shown = 0, more = 0;
  for (std::size_t i = 0; i < sweep.values.size() && i < sweep.failed.size(); ++i) {
    if (!sweep.failed[i]) continue;
    if (shown == 10) {
      ++more;
      continue;
    }
    list += (shown++ ? ", " : "") + num(sweep.values[i]);
  }
  if (shown == 0) return {};
  if (more > 0) list += " and " + std::to_string(more) + " more";
  return key + " = " + list;
}

bool plot(const fs::path& dir, const std::string& key, const std::vector<PlotPoint>& points,
          const fs::path& damping_only, const PlotSweep& sweep) {
  std::map<std::string, std::vector<const PlotPoint*>> series;  // label -> its points, in sweep order
  std::vector<std::string> order;
  for (const PlotPoint& p : points) {
    if (!series.count(p.label)) order.push_back(p.label);
    series[p.label].push_back(&p);
  }
  auto failed_between = [&sweep](int a, int b) {  // a failed point strictly between points a < b
    for (int k = a + 1; k < b && k < static_cast<int>(sweep.failed.size()); ++k)
      if (sweep.failed[k]) return true;
    return false;
  };
  const std::string failed = failed_list(key, sweep);
  const bool single = !damping_only.empty();
  const fs::path dat_path = single ? fs::path(damping_only.string() + ".dat") : dir / "modes.dat";
  const fs::path gp_path = single ? fs::path(damping_only.string() + ".gp") : dir / "plot.gp";
  {
    std::ostringstream dat;
    dat << "# " << key << " real imag, one block per mode label (gnuplot index)\n";
    if (!failed.empty())
      dat << "# not converged (no numbers; a blank line breaks the curves there): " << failed << "\n";
    for (std::size_t i = 0; i < order.size(); ++i) {
      dat << "# " << order[i] << "\n";
      int last = -1;
      for (const PlotPoint* p : series[order[i]]) {
        if (last >= 0 && failed_between(last, p->point)) dat << '\n';  // a gap in the line, not a new block
        dat << num(p->value) << ' ' << num(p->exponent.real()) << ' ' << num(p->exponent.imag()) << '\n';
        last = p->point;
      }
      dat << "\n\n";
    }
    write_file(dat_path, dat.str());
  }
  if (order.empty()) {
    std::fprintf(stderr, "rotor sweep: warning: no point has a mode to plot; no plots (data in %s)\n",
                 dat_path.c_str());
    return false;
  }
  // The script names its outputs; the copy on disk the final names, the one piped to gnuplot temporaries that
  // are renamed once gnuplot has finished (a reader never sees a half-drawn plot).
  const std::vector<fs::path> outputs =
      single ? std::vector<fs::path>{damping_only}
             : std::vector<fs::path>{dir / "damping.png", dir / "frequency.png", dir / "root_locus.png"};
  double lo = 0, hi = 0;
  if (!sweep.values.empty()) {
    lo = *std::min_element(sweep.values.begin(), sweep.values.end());
    hi = *std::max_element(sweep.values.begin(), sweep.values.end());
  }
  auto script = [&](const std::vector<fs::path>& out) {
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
    // Against the key: the sweep's whole range, a dashed red line at every failed point, the list as caption.
    auto against_key = [&] {
      if (lo < hi) gp << "set xrange [" << num(lo) << ":" << num(hi) << "]\n";
      if (failed.empty()) return;
      gp << "set bmargin 6\nset label 1 " << gnuplot_quote("not converged (dashed lines, no numbers): " + failed)
         << " at screen 0.01, screen 0.03 left textcolor rgb 'red'\n";
      int arrow = 0;
      for (std::size_t i = 0; i < sweep.values.size() && i < sweep.failed.size(); ++i)
        if (sweep.failed[i])
          gp << "set arrow " << ++arrow << " from first " << num(sweep.values[i]) << ", graph 0 to first "
             << num(sweep.values[i]) << ", graph 1 nohead dashtype 2 linecolor rgb 'red'\n";
    };
    gp << "set output " << gnuplot_quote(out[0].string()) << "\n";
    gp << "set title 'Damping (real part of the exponent)'\nset xlabel " << gnuplot_quote(key)
       << "\nset ylabel 'Re s (per rev)'\n";
    against_key();
    plot_cmd("1:2");
    if (!single) {
      gp << "set output " << gnuplot_quote(out[1].string()) << "\n";
      gp << "set title 'Frequency'\nset ylabel 'Im s (per rev)'\n";
      plot_cmd("1:3");
      gp << "set output " << gnuplot_quote(out[2].string()) << "\n";
      gp << "set autoscale x\nunset arrow\n";
      if (!failed.empty())
        gp << "set label 1 " << gnuplot_quote("not converged (no numbers): " + failed)
           << " at screen 0.01, screen 0.03 left textcolor rgb 'red'\n";
      gp << "set title " << gnuplot_quote("Root locus over " + key) << "\nset xlabel 'Re s (per rev)'\n"
         << "set ylabel 'Im s (per rev)'\n";
      plot_cmd("2:3");
    }
    gp << "unset output\n";
    return gp.str();
  };
  write_file(gp_path, script(outputs));
  const auto gnuplot = find_in_path("gnuplot");
  if (!gnuplot) {
    std::fprintf(stderr, "rotor sweep: warning: gnuplot not found; no plots (data and script in %s)\n",
                 dir.c_str());
    return false;
  }
  std::vector<fs::path> temporaries;
  for (const fs::path& o : outputs) temporaries.push_back(temporary_beside(o));
  auto remove_temporaries = [&temporaries] {
    std::error_code ignored;
    for (const fs::path& t : temporaries) fs::remove(t, ignored);
  };
  FILE* pipe = popen((*gnuplot + " 2>&1").c_str(), "w");
  if (!pipe) {
    std::fprintf(stderr, "rotor sweep: warning: cannot start gnuplot; no plots\n");
    return false;
  }
  std::fputs(script(temporaries).c_str(), pipe);
  const int rc = pclose(pipe);
  if (rc != 0) {
    remove_temporaries();
    std::fprintf(stderr, "rotor sweep: warning: gnuplot failed (status %d); plots may be missing\n", rc);
    return false;
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    try {
      commit_file(temporaries[i], outputs[i]);
    } catch (...) {
      remove_temporaries();
      throw;
    }
  }
  return true;
}

}  // namespace rotor::cli
