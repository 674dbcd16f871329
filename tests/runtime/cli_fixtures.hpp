// What the runtime tests that run the `rotor` executable share (header-only, test code).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace rotor::test {

// The rotor executable: $ROTOR_EXE, or BUILD/runtime/rotor beside this test executable's BUILD/tests/.
inline std::string rotor_exe() {
  if (const char* e = std::getenv("ROTOR_EXE")) return e;
  return (std::filesystem::canonical("/proc/self/exe").parent_path().parent_path() / "runtime" / "rotor").string();
}

// The whole file, bytes as they are ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

}  // namespace rotor::test
