// The stability of the blade, or of the whole rotor, about a forward-flight solution in the frame the model asks
// for (analysis.frame, analysis.floquet_method): the single-blade Floquet analysis (docs/forward_flight.md §4) or
// the multiblade one (docs/multiblade.md), as one result type with one status, so a caller prints one thing.
//
// Units: time psi = Omega*t, exponents per rev.
#pragma once

#include <array>
#include <complex>
#include <string>
#include <vector>

#include "rotor/analysis/forward.hpp"
#include "rotor/analysis/status.hpp"
#include "rotor/analysis/tracking.hpp"
#include "rotor/blade/blade.hpp"
#include "rotor/model/model.hpp"

namespace rotor {

/// One characteristic exponent (a complex pair once, Im s >= 0; a real multiplier on its own).
struct StabilityMode {
  /// "lag 1", "flap 2" (single blade), "lag 1 regressing", "inflow 0+1c" (multiblade): FloquetMode::label and
  /// MultibladeMode::label.
  std::string label;
  Field field = Field::flap;
  int index = 0;
  /// The multiblade group ("collective", "1c", "differential", "inflow"); empty in the single-blade frame.
  std::string group;
  /// s = eta + i omega per rev (frequency resolved) and the multiplier as computed.
  std::complex<double> exponent, multiplier;
  bool real_multiplier = false;
  /// Damping ratio -eta/|s|.
  double damping_ratio = 0;
  /// Shares of the lag, flap, torsion and inflow states, summing to 1: the modal energy of the fields over the rev
  /// in the single-blade frame (inflow 0), the participation factors in the multiblade frame.
  std::array<double, 4> share{0, 0, 0, 0};
  /// The other member of this mode's real pair (index into StabilityResult::modes), -1 if none;
  /// `mixed`: the label's field holds less than half of the energy (single blade, docs/analysis.md §3).
  int partner = -1;
  bool mixed = false;
  /// exponent and damping_ratio are in the result's frame (single blade: rotating; multiblade: fixed). The
  /// rotating-frame frequency and damping ratio (single blade: the same values; multiblade:
  /// MultibladeMode::rotating_frequency); has_rotating false for an inflow mode.
  bool has_rotating = false;
  double rotating_frequency = 0, rotating_damping_ratio = 0;
  /// The harmonic-resolved shape for tracking along a sweep (rotor/analysis/tracking.hpp).
  ModeSignature signature;
};

/// "rotating" (single blade) or "fixed" (multiblade): the frame of the exponents and damping ratios.
const char* frame_name(Frame frame);

/// Outcome of the stability analysis (not ok(): the status and message of the Floquet integration or eigen-solver;
/// then there are no modes).
struct StabilityResult : SolveOutcome {
  Frame frame = Frame::single_blade;
  FloquetMethod method = FloquetMethod::floquet;
  /// Blades of the multiblade transformation (0 in the single-blade frame), first-order states, inflow states.
  int blades = 0, states = 0, inflow_states = 0;
  /// Period of the coefficients (2 pi single blade, 2 pi/b multiblade), integration steps over it (samples of the
  /// average for the constant-coefficient method), refinement change (-1 if not checked).
  double period = 0;
  int steps = 0;
  double refinement_change = -1;
  /// Multiblade: the fixed-frame equations used (generated or numeric) and why, one sentence
  /// (MultibladeSystem::equations_reason).
  MultibladePath equations = MultibladePath::numeric;
  std::string equations_reason;
  /// Modes, ascending in Im s (then |s|).
  std::vector<StabilityMode> modes;
};

/// The tracking candidates of a result's modes (rotor/analysis/tracking.hpp), in the order of r.modes.
std::vector<TrackCandidate> track_candidates(const StabilityResult& r);

/// The stability analysis a model cannot have, as its one-line model error "FILE: key 'K': ..." (empty if none):
/// dynamic inflow couples the blades through the rotor loads, so it needs analysis.frame: multiblade;
/// analysis.multiblade_equations: generated where the generated equations do not cover the model
/// (generated_multiblade_gap).
std::string stability_model_error(const Model& model);

/// Floquet (or, multiblade, the constant-coefficient approximation) about `solution` at its operating point, in
/// the frame of blade.model().analysis.frame.
StabilityResult stability(const BladeSystem& blade, const ForwardSolution& solution, const ForwardOptions& options = {});

}  // namespace rotor
