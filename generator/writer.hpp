// Writes one scheme's folder generated/<scheme>/: C++ sources, equations.md and the manifest.
#pragma once

#include <map>
#include <string>

#include "consistency.hpp"
#include "derive.hpp"
#include "scheme.hpp"

namespace rotorgen {

/// The text of every file of a scheme's folder, keyed by file name. Pure: no I/O, deterministic.
struct GeneratedFiles {
  std::map<std::string, std::string> files;
  std::string input_hash;  // sha256 of scheme bytes + generator version + GiNaC version
  std::map<std::string, std::size_t> operations;  // per emitted function
};

/// sha256 of a byte string, lower-case hex.
std::string sha256_hex(const std::string& bytes);

/// The canonical (repository-relative) path of a scheme, used in banners: models/orderings/NAME.yaml.
std::string canonical_scheme_path(const Scheme& s);

/// How a banner is commented: `// ` (C++), `<!-- ... -->` (markdown), `# ` (manifest.txt).
enum class BannerStyle { cpp, markdown, text };

/// The four-line banner of every generated file (docs/architecture.md §4, docs/generated_code.md): generator
/// version, source scheme, input hash, what the file holds (`block`), how to regenerate. The one place banners
/// are written, so that every file carries the version and the input hash.
std::string generated_banner(const Scheme& s, const std::string& hash, const std::string& block,
                             BannerStyle style = BannerStyle::cpp);

GeneratedFiles generate_files(const Scheme& scheme, const Derivation& d, const ConsistencyReport& report);

}  // namespace rotorgen
