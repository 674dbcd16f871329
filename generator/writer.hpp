// Writes one scheme's folder generated/<scheme>/: C++ sources, equations.md and the manifest.
#pragma once

#include <filesystem>
#include <functional>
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

/// The hidden folder next to `out` in which write_folder stages and sets aside copies of `out`: OUT/../.rotorgen/.
/// It is one level below generated/, so the runtime's globs generated/*/*.cpp and generated/*/blade_equations.hpp
/// never see a staged file, even one an interrupted run left behind (docs/generated_code.md, "Writing a folder").
std::filesystem::path work_folder(const std::filesystem::path& out);

/// Replace folder `out` by a folder holding exactly `files` (name -> bytes), so that an interruption at any instant
/// leaves either the complete previous folder or the complete new one (after recover_folder, which write_folder runs
/// first): the files are written into WORK/NAME.staging-PID/, the previous `out` is renamed to WORK/NAME.old-PID/,
/// the staging folder is renamed to `out`, and the old copy is removed. Files of the previous folder that are not in
/// `files` go with it. Throws std::filesystem::filesystem_error or std::runtime_error on an I/O failure, after putting
/// the previous folder back. `after_step`, if given, is called with a description after each step (the test hook:
/// an exception that is not a std::exception thrown from it behaves as an interruption, nothing is cleaned up).
void write_folder(const std::filesystem::path& out, const std::map<std::string, std::string>& files,
                  const std::function<void(const std::string& step)>& after_step = {});

/// Undo what interrupted runs of write_folder left for `out`: if `out` is missing and a set-aside copy exists, rename
/// it back; remove every staged or set-aside copy of `out` whose process is no longer running (or is this one), and
/// the work folder if it is then empty.
void recover_folder(const std::filesystem::path& out);

}  // namespace rotorgen
