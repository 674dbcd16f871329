// Mode identification: unique labels from the coordinates that exist (one blade, hover or Floquet), and the
// tracking of modes from one sweep point to the next by eigenvector continuity (docs/analysis.md §3, "Tracking").
//
// Units: exponents s = eta + i omega per rev; a mode's frequency is defined modulo `step` per rev (1 for the
// single-blade Floquet exponents, 2 pi/T for a period T, 0 for the eigenvalues of constant coefficients).
#pragma once

#include <Eigen/Dense>

#include <nlohmann/json.hpp>

#include <array>
#include <complex>
#include <string>
#include <vector>

#include "rotor/blade/field.hpp"

namespace rotor {

struct CoordinateLayout;  // rotor/analysis/floquet.hpp

/// What identifies a mode across sweep points: its harmonic-resolved shape. Column h (h = 0 .. cols-1) is the
/// Fourier coefficient (a vector over the coordinates) of the mode's solution at the absolute frequency
/// base + (h - H) step per rev, H = (cols - 1)/2; a constant-coefficient mode has one column (its eigenvector)
/// and step 0.
struct ModeSignature {
  double base = 0;
  double step = 0;
  Eigen::MatrixXcd spectrum;
};

/// Thresholds of the identification (docs/analysis.md §3).
struct TrackingOptions {
  /// A match whose modal assurance criterion (MAC) is below this is ambiguous.
  double min_overlap = 0.5;
  /// A match is ambiguous when another candidate's MAC is within this margin of it.
  double margin = 0.1;
  /// A frequency branch is ambiguous when the continued frequency moved by more than this fraction of `step`
  /// from the previous point's (two branches about equally near).
  double branch_margin = 0.4;
};

/// Labels of one point's modes from the coordinates that exist (docs/analysis.md §3): the members of each real
/// pair (two real multipliers, or two real hover roots, of the same shape) are grouped into one unit, and each unit
/// (complex mode or real pair) takes the uncoupled coordinate it shares the most energy with, each coordinate
/// once, largest shares first; with n coordinates there are n units, so every label is a coordinate that exists,
/// used once. `share[k]` is mode k's energy share per coordinate (size n, summing to 1),
/// `real[k]` whether it is a real root / real multiplier, `exponent[k]` its exponent (orders the pair members).
struct ModeIdentity {
  /// "flap 2"; "flap 1 real a" / "flap 1 real b" for the members of a real pair (a: the larger Re s).
  std::string label;
  /// The coordinate's field and its index within the field (1-based).
  Field field = Field::flap;
  int index = 0;
  /// The other member of this mode's real pair (an index into the input), -1 if none.
  int partner = -1;
  /// The field holding most of the mode's energy, and whether it differs from the label's field (a mixed mode:
  /// the label's field holds less than half of the energy).
  Field dominant = Field::flap;
  bool mixed = false;
};
std::vector<ModeIdentity> identify_modes(const std::vector<Eigen::VectorXd>& share, const std::vector<bool>& real,
                                         const std::vector<std::complex<double>>& exponent,
                                         const CoordinateLayout& layout);

/// Optimal assignment (Hungarian method): the row -> column map (-1: unassigned row, when rows > cols) that
/// maximises the total score; scores must be finite.
std::vector<int> best_assignment(const Eigen::MatrixXd& score);

/// One mode of one point as the tracking sees it.
struct TrackCandidate {
  /// The point's own exponent (Im s >= 0) and label.
  std::complex<double> exponent;
  std::string label;
  /// The other member of its real pair in the same candidate list, -1 if none.
  int partner = -1;
  ModeSignature signature;
};

/// What one sweep point hands to the next: the tracked modes (labels, exponents on their continued frequency
/// branches, signatures). Plain numbers and strings, with to_json/from_json, so that a resumed sweep continues
/// with identical results.
struct TrackingState {
  struct Mode {
    std::string label;
    double real = 0, imag = 0;
    double base = 0, step = 0;
    int rows = 0, cols = 0;
    /// spectrum, column-major, real and imaginary parts
    std::vector<double> re, im;
  };
  /// Sweep points tracked so far (converged ones; a failed point leaves the state as it is).
  int points = 0;
  std::vector<Mode> modes;
  bool empty() const { return modes.empty(); }
};
void to_json(nlohmann::json& j, const TrackingState& s);
/// Throws nlohmann::json exceptions on a malformed document.
void from_json(const nlohmann::json& j, TrackingState& s);

/// Candidates as JSON and back, exactly (doubles round-trip): what a sweep stores per point so that tracking can run
/// over stored points (a resumed sweep) with identical results. from_json throws nlohmann::json exceptions.
nlohmann::json candidates_to_json(const std::vector<TrackCandidate>& candidates);
std::vector<TrackCandidate> candidates_from_json(const nlohmann::json& j);

/// One mode of a point after tracking.
struct TrackedMode {
  /// The label continued from the previous point (the point's own for a first point or a new mode).
  std::string label;
  /// The exponent on the frequency branch continuous with the previous point's (Im s >= 0).
  std::complex<double> exponent;
  /// MAC with the matched previous mode; -1 at the first point (nothing to match) or for a new mode.
  double overlap = -1;
  /// The identification is ambiguous (reason says why, one phrase).
  bool ambiguous = false;
  std::string reason;
};

struct TrackResult {
  /// In the order of the candidates.
  std::vector<TrackedMode> modes;
  /// The state to hand to the next point.
  TrackingState state;
  bool ambiguous() const;
};

/// Tracks `current` against `previous` (empty: the first point; every mode keeps its own label and exponent):
/// the MAC of every pair of previous and current modes on their harmonic-resolved signatures (spectra aligned
/// on the absolute frequency, each current mode in both conjugate representations), an optimal one-to-one
/// assignment (Hungarian) on the MAC, the label inherited from the match, and the frequency branch base + k step
/// nearest to the matched mode's previous frequency. Deterministic: the same state and candidates give the same
/// result bit for bit.
TrackResult track_modes(const TrackingState& previous, const std::vector<TrackCandidate>& current,
                        const TrackingOptions& options = {});

}  // namespace rotor
