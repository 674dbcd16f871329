// The gnuplot output of `rotor sweep`: the data file, the script, and gnuplot run on it through a pipe.
#pragma once

#include <complex>
#include <filesystem>
#include <string>
#include <vector>

namespace rotor::cli {

/// One mode at one sweep value: the curve it belongs to (its label) and its exponent (per rev).
struct PlotPoint {
  double value = 0;
  std::string label;
  std::complex<double> exponent;
};

/// Writes DIR/modes.dat (one gnuplot data block per mode label, in the order the labels first appear) and
/// DIR/plot.gp, then pipes the script to gnuplot: damping.png, frequency.png, root_locus.png in DIR, or (with
/// `damping_only`) only the damping versus the key in that file (.png or .svg; data and script beside it as
/// FILE.dat, FILE.gp). Returns false (after a warning on stderr) when gnuplot is missing or fails; the data files
/// stay. Throws std::runtime_error when a file cannot be written.
bool plot(const std::filesystem::path& dir, const std::string& key, const std::vector<PlotPoint>& points,
          const std::filesystem::path& damping_only);

}  // namespace rotor::cli
