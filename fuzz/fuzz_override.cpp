// libFuzzer target: the `--set KEY=VALUE` override parser (rotor::parse_override and the override application
// and validation inside rotor::parse_model, runtime/src/model/model.cpp).
//
// Input: line 1 picks the base model (an index into models/blades/*.yaml in name order, modulo their number;
// anything else is 0); every further line is one override, as `rotor ... --set LINE` would pass it (at most 16).
// Every input must either load or throw rotor::ModelError with a one-line message located at "--set " or at the
// base model file; anything else is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "contract.hpp"
#include "rotor/model/model.hpp"

namespace {

struct Base {
  std::string name;  // "models/blades/NAME.yaml", as messages give it
  std::string text;
};

std::vector<Base>& bases() {
  static std::vector<Base> b;
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(ROTOR_SOURCE_DIR) / "models" / "blades";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    bases().push_back({"models/blades/" + f.filename().string(), std::string(std::istreambuf_iterator<char>(in), {})});
  }
  if (bases().empty()) std::abort();  // no base models: the run would test nothing
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= input.size() && lines.size() < 17) {
    const std::size_t end = std::min(input.find('\n', start), input.size());
    lines.push_back(input.substr(start, end - start));
    start = end + 1;
  }
  std::size_t index = 0;
  if (!lines.empty() && !lines[0].empty() && lines[0].size() < 6 &&
      std::all_of(lines[0].begin(), lines[0].end(), [](char c) { return c >= '0' && c <= '9'; }))
    index = static_cast<std::size_t>(std::stoul(lines[0])) % bases().size();
  const Base& base = bases()[index];
  const std::vector<std::string> overrides(lines.size() > 1 ? lines.begin() + 1 : lines.end(), lines.end());
  try {
    (void)rotor::parse_model(base.text, base.name, overrides);
  } catch (const rotor::ModelError& e) {
    rotor::fuzz::check_message(e.what(), "--set ", base.name + ":");
  }
  return 0;
}
