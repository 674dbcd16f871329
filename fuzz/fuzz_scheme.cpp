// libFuzzer target: the ordering-scheme parser (rotorgen::parse_scheme, generator/scheme.cpp) on arbitrary bytes,
// checked against the generator's real symbol table.
//
// The file is named after the input's first `name:` line (when that is a plain identifier), so inputs can get past
// the name-equals-file-stem check into the orders, truncation and rules. Every input must either load or throw
// rotorgen::SchemeError with a one-line "fuzz/STEM.yaml:LINE: key 'K': ..." message; anything else is a finding.
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "contract.hpp"
#include "scheme.hpp"
#include "symbols.hpp"

namespace {

std::vector<std::string> orderable, arguments;

std::string stem_of(const std::string& text) {
  const std::string key = "name:";
  std::size_t at = text.rfind(key, 0) == 0 ? 0 : text.find("\n" + key);
  if (at == std::string::npos) return "fuzz";
  at += text[at] == '\n' ? key.size() + 1 : key.size();
  while (at < text.size() && text[at] == ' ') ++at;
  std::string stem;
  while (at < text.size() && (std::isalnum(static_cast<unsigned char>(text[at])) || text[at] == '_'))
    stem += text[at++];
  return stem.empty() || stem.size() > 64 ? "fuzz" : stem;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const rotorgen::Symbols& s = rotorgen::Symbols::get();
  orderable = s.orderable();
  arguments = s.argument_names();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string path = "fuzz/" + stem_of(text) + ".yaml";
  try {
    (void)rotorgen::parse_scheme(text, path, orderable, arguments);
  } catch (const rotorgen::SchemeError& e) {
    rotor::fuzz::check_message(e.what(), path + ":");
  }
  return 0;
}
