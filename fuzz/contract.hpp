// What every fuzz target checks of a refused input: the error is one line that starts with where the input came
// from (docs/architecture.md §4, Errors). A violation aborts, which libFuzzer reports as a crash and saves the input.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace rotor::fuzz {

inline void check_message(const char* what, const std::string& prefix, const std::string& prefix2 = "") {
  const bool located = std::strncmp(what, prefix.c_str(), prefix.size()) == 0 ||
                       (!prefix2.empty() && std::strncmp(what, prefix2.c_str(), prefix2.size()) == 0);
  bool one_line = true;  // one printable line: no control characters at all
  for (const char* c = what; *c != '\0'; ++c)
    if (static_cast<unsigned char>(*c) < 0x20 || *c == 0x7f) one_line = false;
  const bool keyed = std::strstr(what, ": key '") != nullptr;
  if (located && one_line && keyed) return;
  std::fprintf(stderr, "contract violated (%s%s%s): %s\n", located ? "" : "not located ",
               one_line ? "" : "not one line ", keyed ? "" : "no key ", what);
  std::abort();
}

}  // namespace rotor::fuzz
