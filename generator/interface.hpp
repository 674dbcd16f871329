// The runtime's interface to generated code, printed from the symbol registry (symbols.cpp): the header
// runtime/include/rotor/generated_interface.hpp (StationArgs, kStationFields, kInterfaceVersion, the block and
// column sizes) and the table docs/symbols_table.md. `rotorgen --interface ROOT` writes or checks both
// (docs/generated_code.md "The interface header"); tests/generator/test_interface.cpp checks the committed copies.
#pragma once

#include <map>
#include <string>

#include "scheme.hpp"

namespace rotorgen {

/// One line per interface fact, in order: every argument field (name, kind, default), the tangent column groups
/// and the density block sizes. Any change to what generated code and the runtime must agree on changes it.
std::string interface_canonical_text();

/// kInterfaceVersion: the first 64 bits of sha256(interface_canonical_text()), as a C++ literal "0x...ULL".
std::string interface_version_literal();

/// The text of runtime/include/rotor/generated_interface.hpp.
std::string interface_header();

/// The text of docs/symbols_table.md; the last column gives the orders of `orders` (the shipped hodges_dowell).
std::string symbols_table_markdown(const Scheme& orders);

/// Both files keyed by their path relative to the repository root.
std::map<std::string, std::string> interface_files(const Scheme& orders);

/// rotorgen --interface ROOT: write the files under ROOT, or with `check` compare them (exit codes as rotorgen's:
/// 0 ok, 1 differ, 4 I/O).
int write_interface_files(const std::string& root, const Scheme& orders, bool check, bool quiet);

}  // namespace rotorgen
