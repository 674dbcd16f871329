// architecture.*: the runtime's layers depend only downward (docs/architecture.md §3). Every
// `#include "rotor/LAYER/..."` in runtime/include/rotor/L/ and runtime/src/L/ must name L itself or a layer before
// it in the order model < aero < blade < analysis < rotor < control; the interface headers at the top of
// rotor/ (generated_interface.hpp, scheme_registry.hpp) and common/ may be included anywhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {

namespace fs = std::filesystem;

constexpr std::array<const char*, 6> kLayers = {"model", "aero", "blade", "analysis", "rotor", "control"};

int rank(const std::string& layer) {
  const auto it = std::find(kLayers.begin(), kLayers.end(), layer);
  return it == kLayers.end() ? -1 : static_cast<int>(it - kLayers.begin());
}

}  // namespace

TEST(architecture, layers_depend_downward) {
  const fs::path root = fs::path(ROTOR_SOURCE_DIR) / "runtime";
  const std::regex include(R"re(^\s*#\s*include\s*"rotor/([a-z_]+)/)re");
  int files = 0, includes = 0;
  for (const fs::path base : {root / "include" / "rotor", root / "src"}) {
    for (const auto& entry : fs::recursive_directory_iterator(base)) {
      if (!entry.is_regular_file()) continue;
      const fs::path rel = fs::relative(entry.path(), base);
      if (rel.begin() == rel.end() || std::next(rel.begin()) == rel.end()) continue;  // top-level interface files
      const std::string layer = rel.begin()->string();
      ASSERT_GE(rank(layer), 0) << entry.path() << ": folder '" << layer << "' is not a layer of docs/architecture.md";
      ++files;
      std::ifstream in(entry.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        std::smatch m;
        if (!std::regex_search(line, m, include)) continue;
        ++includes;
        const std::string used = m[1].str();
        ASSERT_GE(rank(used), 0) << entry.path() << ":" << n << ": 'rotor/" << used << "/' is not a layer";
        EXPECT_LE(rank(used), rank(layer))
            << entry.path() << ":" << n << ": layer '" << layer << "' includes the higher layer '" << used << "'";
      }
    }
  }
  // The walk saw the layered sources (a moved tree would make this test vacuous).
  EXPECT_GE(files, 20);
  EXPECT_GE(includes, 20);
}
