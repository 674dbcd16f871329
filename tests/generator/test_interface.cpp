// interface.*: the runtime's interface header and docs/symbols_table.md are what rotorgen prints from the symbol
// registry (generator/interface.hpp), and the compiled interface is the registry's: names, defaults, version.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "interface.hpp"
#include "rotor/generated_interface.hpp"
#include "scheme.hpp"
#include "symbols.hpp"
#include "writer.hpp"

namespace fs = std::filesystem;
using namespace rotorgen;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Scheme hodges_dowell() {
  const Symbols& S = Symbols::get();
  return load_scheme(std::string(ROTOR_SOURCE_DIR) + "/models/orderings/hodges_dowell.yaml", S.orderable(),
                     S.argument_names());
}

int run(const std::string& args) {
  const std::string cmd = std::string(ROTORGEN_EXE) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(interface, up_to_date) {
  for (const auto& [file, text] : interface_files(hodges_dowell()))
    EXPECT_EQ(slurp(fs::path(ROTOR_SOURCE_DIR) / file), text)
        << file << " is stale. Fix: build/generator/rotorgen --interface . --scheme models/orderings/hodges_dowell.yaml"
        << "   (or: cmake --build build --target regenerate)";
}

// The header this test was compiled against carries the registry's defaults and version (a stale header that
// up_to_date would report also fails here, where the compiler saw it).
TEST(interface, compiled_header_is_the_registry) {
  const Symbols& S = Symbols::get();
  const rotor::gen::StationArgs unset{};
  ASSERT_EQ(rotor::gen::kStationFields.size(), S.all().size());
  for (std::size_t i = 0; i < S.all().size(); ++i) {
    const auto& [name, member] = rotor::gen::kStationFields[i];
    EXPECT_EQ(name, S.all()[i].name);
    EXPECT_EQ(unset.*member, S.all()[i].default_value) << name;
  }
  EXPECT_EQ(unset.lift_slope, 5.7);  // the physical default of docs/symbols.md, from the registry alone
  const std::string literal = interface_version_literal();
  ASSERT_EQ(literal.size(), 2 + 16 + 3);
  EXPECT_EQ(rotor::gen::kInterfaceVersion, std::stoull(literal.substr(2, 16), nullptr, 16));
}

// The version is a function of the canonical field list: every field's name, kind and default is in it.
TEST(interface, version_covers_every_field) {
  const std::string text = interface_canonical_text();
  for (const SymbolInfo& s : Symbols::get().all())
    EXPECT_NE(text.find("field " + s.name + " " + to_string(s.kind) + " "), std::string::npos) << s.name;
  EXPECT_NE(text.find("field lift_slope property 5.7\n"), std::string::npos);
  EXPECT_EQ(interface_version_literal(), "0x" + sha256_hex(text).substr(0, 16) + "ULL");
}

// Every generated scheme asserts the version it was written against (the runtime refuses any other at compile time).
TEST(interface, generated_code_asserts_the_version) {
  const std::string line = "static_assert(rotor::gen::kInterfaceVersion == " + interface_version_literal() + ",";
  for (const auto& e : fs::directory_iterator(fs::path(ROTOR_SOURCE_DIR) / "generated")) {
    if (!fs::exists(e.path() / "blade_equations.cpp")) continue;
    EXPECT_NE(slurp(e.path() / "blade_equations.cpp").find(line), std::string::npos) << e.path();
  }
}

TEST(interface, rotorgen_check_and_write) {
  const std::string scheme = std::string(ROTOR_SOURCE_DIR) + "/models/orderings/hodges_dowell.yaml";
  EXPECT_EQ(run("--check --quiet --interface " + std::string(ROTOR_SOURCE_DIR) + " --scheme " + scheme), 0);
  const fs::path root = fs::temp_directory_path() / "rotorgen_interface_test";
  fs::remove_all(root);
  fs::create_directories(root / "runtime/include/rotor");
  fs::create_directories(root / "docs");
  EXPECT_EQ(run("--check --quiet --interface " + root.string() + " --scheme " + scheme), 1);  // missing
  EXPECT_EQ(run("--quiet --interface " + root.string() + " --scheme " + scheme), 0);
  EXPECT_EQ(slurp(root / "runtime/include/rotor/generated_interface.hpp"), interface_header());
  EXPECT_EQ(run("--check --quiet --interface " + root.string() + " --scheme " + scheme), 0);
  std::ofstream(root / "docs/symbols_table.md", std::ios::app) << "edited by hand\n";
  EXPECT_EQ(run("--check --quiet --interface " + root.string() + " --scheme " + scheme), 1);
  EXPECT_EQ(run("--quiet --scheme " + scheme), 2);  // neither --out nor --interface
  fs::remove_all(root);
}
