// Stability in the model's frame: forward_floquet or the multiblade analysis, as one StabilityResult. See
// rotor/rotor/stability.hpp.
#include "rotor/rotor/stability.hpp"

#include <fmt/core.h>

#include "rotor/analysis/floquet.hpp"
#include "rotor/rotor/multiblade.hpp"

namespace rotor {

std::string stability_model_error(const Model& m) {
  if (std::string e = forward_model_error(m); !e.empty()) return e;
  if (dynamic_inflow(m.aero.inflow) && m.analysis.frame != Frame::multiblade)
    return model_error(m, "aero.inflow",
                       fmt::format("{} inflow couples the blades through the rotor loads; it needs analysis.frame: "
                                   "multiblade",
                                   to_string(m.aero.inflow)))
        .what();
  if (m.analysis.frame == Frame::multiblade && m.analysis.multiblade_equations == MultibladePath::generated)
    if (std::string gap = generated_multiblade_gap(m); !gap.empty())
      return model_error(m, "analysis.multiblade_equations", "generated does not cover this model: " + gap).what();
  if (m.analysis.frame == Frame::multiblade && m.analysis.floquet_method == FloquetMethod::constant_coefficient &&
      actuation_switches(m))
    return model_error(m, "analysis.floquet_method",
                       "constant_coefficient averages the fixed-frame matrices over one rev; a switching smart spring "
                       "(actuation.smart_spring) makes them jump: use floquet")
        .what();
  return {};
}

StabilityResult stability(const BladeSystem& blade, const ForwardSolution& s, const ForwardOptions& options) {
  StabilityResult r;
  const Model& m = blade.model();
  r.frame = m.analysis.frame;
  if (m.analysis.frame == Frame::multiblade) {
    const MultibladeSystem sys(blade, s, options);
    const MultibladeResult mr = multiblade_stability(sys, layout_of(blade), m.analysis.floquet_method, options);
    r.status = mr.status, r.message = mr.message;
    r.method = mr.method, r.blades = mr.blades, r.states = mr.states, r.inflow_states = mr.inflow_states;
    r.period = mr.period, r.steps = mr.steps, r.refinement_change = mr.refinement_change;
    r.equations = mr.equations, r.equations_reason = mr.equations_reason;
    for (const MultibladeMode& mm : mr.modes) {
      StabilityMode sm;
      sm.label = mm.label, sm.field = mm.field, sm.index = mm.index, sm.group = mm.group;
      sm.exponent = mm.exponent, sm.multiplier = mm.multiplier, sm.real_multiplier = mm.real_multiplier;
      sm.damping_ratio = mm.damping_ratio, sm.share = mm.share;
      sm.partner = mm.partner;
      sm.has_rotating = mm.has_rotating;
      sm.rotating_frequency = mm.rotating_frequency, sm.rotating_damping_ratio = mm.rotating_damping_ratio;
      sm.signature = mm.signature;
      r.modes.push_back(std::move(sm));
    }
    return r;
  }
  const FloquetResult f = forward_floquet(blade, s, options);
  r.status = f.status, r.message = f.message;
  r.states = 2 * blade.size();
  r.period = f.period, r.steps = f.steps, r.refinement_change = f.refinement_change;
  for (const FloquetMode& fm : f.modes) {
    StabilityMode sm;
    sm.label = fm.label, sm.field = fm.field, sm.index = fm.index;
    sm.exponent = fm.exponent, sm.multiplier = fm.multiplier, sm.real_multiplier = fm.real_multiplier;
    sm.damping_ratio = fm.damping_ratio, sm.share = {fm.energy_share[0], fm.energy_share[1], fm.energy_share[2], 0.0};
    sm.partner = fm.partner, sm.mixed = fm.mixed;
    sm.has_rotating = true;
    sm.rotating_frequency = fm.exponent.imag(), sm.rotating_damping_ratio = fm.damping_ratio;
    sm.signature = fm.signature;
    r.modes.push_back(std::move(sm));
  }
  return r;
}

const char* frame_name(Frame frame) { return frame == Frame::multiblade ? "fixed" : "rotating"; }

std::vector<TrackCandidate> track_candidates(const StabilityResult& r) {
  std::vector<TrackCandidate> out;
  for (const StabilityMode& m : r.modes) out.push_back({m.exponent, m.label, m.partner, m.signature});
  return out;
}

}  // namespace rotor
