// Human-readable outputs of a derivation: generated/<scheme>/equations.md and the terminal summary.
#pragma once

#include <string>

#include "consistency.hpp"
#include "derive.hpp"
#include "scheme.hpp"

namespace rotorgen {

/// The review document: ordering, term counts per order, consistency report, strong-form equations (LaTeX).
std::string equations_markdown(const Scheme& scheme, const Derivation& d, const ConsistencyReport& report,
                               const std::string& input_hash);

/// A few lines for the terminal: kept terms per equation and the consistency summary.
std::string summary_text(const Scheme& scheme, const Derivation& d, const ConsistencyReport& report);

}  // namespace rotorgen
