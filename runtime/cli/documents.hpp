// The JSON documents of `rotor modes`, `hover`, `trim`, `floquet` and `loads` (what --json prints), built once here
// for the CLI (commands.cpp, loads_command.cpp) and the Python module (python/rotor_module.cpp): both give the same
// JSON from the same code.
#pragma once

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rotor/analysis/forward.hpp"
#include "rotor/analysis/hover.hpp"
#include "rotor/analysis/loads.hpp"
#include "rotor/analysis/validity.hpp"
#include "rotor/blade/blade.hpp"
#include "rotor/model/model.hpp"
#include "rotor/rotor/stability.hpp"

namespace rotor::cli {

/// One analysis of one model: the exit code the CLI gives, the one line it prints on failure (a model error
/// "FILE:LINE: key 'K': ...", or "rotor hover: no convergence (...): residual R ..."), the --json document with its
/// "warnings" (code kOk), the warnings themselves (the CLI prints them on stderr), and the results the text output
/// and the Python module read.
struct Document {
  int code = kOk;
  std::string error;
  nlohmann::json json;
  std::vector<ValidityWarning> warnings;
  std::shared_ptr<const BladeSystem> blade;
  HoverEquilibrium equilibrium;
  std::vector<HoverMode> modes;
  ForwardSolution solution;
  StabilityResult stability;
  std::optional<LoadsResult> loads;
};

/// `rotor modes --json`, `rotor hover --json`, `rotor trim --json` / `rotor floquet --json` (with_floquet), `rotor
/// loads --json` of a loaded model. A model error an analysis finds is the document's error (code kModelError).
Document modes_document(const Model& model);
Document hover_document(const Model& model, const HoverOptions& options);
Document forward_document(const Model& model, const ForwardOptions& options, bool with_floquet);
Document loads_document(const Model& model, const ForwardOptions& options, const LoadsOptions& loads);

/// Prints the document's warnings on stderr ("warning: MESSAGE", one line each).
void print_warnings(const Document& d);

}  // namespace rotor::cli
