// The `analysis` section of a model file (docs/model_format.md; the machinery is in reader.hpp).
#include "reader.hpp"
#include "rotor/scheme_registry.hpp"

namespace rotor::model_io {

const std::vector<std::string> kAnalysisKeys = {"scheme", "harmonics", "frame", "floquet_method", "multiblade_equations"};

void read_analysis(const Reader& in, const Mapping& s, Analysis& a) {
  s.check_keys(kAnalysisKeys);
  if (const Entry* e = s.find("scheme")) {
    const std::string name = scalar_text(in, *e, "the name of a compiled ordering scheme");
    std::vector<std::string> known;
    for (const gen::SchemeEquations* scheme : gen::all_schemes()) known.emplace_back(scheme->name);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      const std::string m = near_match(name, known);
      in.fail(e->line, e->key,
              "unknown ordering scheme '" + name + "'" +
                  (m.empty() ? " (compiled in: " + join(known, ", ") + ")" : " (did you mean '" + m + "'?)"));
    }
    a.scheme = name;
  }
  if (const Entry* e = s.find("harmonics")) a.harmonics = integer(in, *e, 0, 64);
  if (const Entry* e = s.find("frame"))
    a.frame = choice(in, *e, {"single_blade", "multiblade"}) == "multiblade" ? Frame::multiblade : Frame::single_blade;
  if (const Entry* e = s.find("floquet_method"))
    a.floquet_method = choice(in, *e, {"floquet", "constant_coefficient"}) == "constant_coefficient"
                           ? FloquetMethod::constant_coefficient
                           : FloquetMethod::floquet;
  if (const Entry* e = s.find("multiblade_equations"))
    a.multiblade_equations = choice(in, *e, {"generated", "numeric"}) == "generated" ? MultibladePath::generated
                                                                                       : MultibladePath::numeric;
}

// Cross-section checks of the analysis keys: the multiblade transformation needs b >= 2 blades, and the
// constant-coefficient approximation and the dynamic inflow models live in the fixed frame.
void check_analysis(const Reader& in, const Mapping& s, const Model& m) {
  if (m.analysis.frame == Frame::multiblade && m.rotor.blades < 2) {
    const Entry* e = s.find("frame");
    in.fail(e->line, e->key,
            "multiblade needs rotor.blades >= 2 (the Coleman transformation of " + std::to_string(m.rotor.blades) +
                " blade is the blade itself; use single_blade)");
  }
  if (m.analysis.floquet_method == FloquetMethod::constant_coefficient && m.analysis.frame != Frame::multiblade) {
    const Entry* e = s.find("floquet_method");
    in.fail(e->line, e->key, "constant_coefficient needs analysis.frame: multiblade (the rotating-frame coefficients "
                             "are periodic; their average is not a fixed-frame system)");
  }
  if (m.analysis.multiblade_equations == MultibladePath::generated && m.analysis.frame != Frame::multiblade) {
    const Entry* e = s.find("multiblade_equations");
    in.fail(e->line, e->key, "generated is the multiblade analysis' fixed-frame equations; it needs analysis.frame: "
                             "multiblade");
  }
}

}  // namespace rotor::model_io
