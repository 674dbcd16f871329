// gnuplot output of `rotor sweep`: data, script, and the pipe to gnuplot. See plot.hpp.
#include "plot.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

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

bool plot(const fs::path& dir, const std::string& key, const std::vector<PlotPoint>& points,
          const fs::path& damping_only) {
  std::map<std::string, std::vector<std::array<double, 3>>> series;  // label -> (value, real, imag)
  std::vector<std::string> order;
  for (const PlotPoint& p : points) {
    if (!series.count(p.label)) order.push_back(p.label);
    series[p.label].push_back({p.value, p.exponent.real(), p.exponent.imag()});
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

}  // namespace rotor::cli
