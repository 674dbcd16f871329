// libFuzzer target: the model-file parser (rotor::parse_model, runtime/src/model/model.cpp) on arbitrary bytes.
// Every input must either load or throw rotor::ModelError with a one-line "fuzz.yaml:LINE: key 'K': ..." message;
// any other exception, a crash, a hang or a leak is a finding (scripts/fuzz).
#include <cstddef>
#include <cstdint>
#include <string>

#include "contract.hpp"
#include "rotor/model/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)rotor::parse_model(text, "fuzz.yaml");
  } catch (const rotor::ModelError& e) {
    rotor::fuzz::check_message(e.what(), "fuzz.yaml:");
  }
  return 0;
}
