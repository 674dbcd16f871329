// The compiled-in ordering schemes (one per generated/<scheme>/ folder), by name.
#pragma once

#include <cstring>
#include <vector>

#include "rotor/generated_interface.hpp"

namespace rotor::gen {

/// Every scheme compiled into this build, in folder-name order.
const std::vector<const SchemeEquations*>& all_schemes();

/// The scheme of that name, or nullptr.
inline const SchemeEquations* find_scheme(const char* name) {
  for (const SchemeEquations* s : all_schemes())
    if (std::strcmp(s->name, name) == 0) return s;
  return nullptr;
}

}  // namespace rotor::gen
