// rotorgen: derive the ordered blade equations for one ordering scheme and write generated/<scheme>/.
//   rotorgen --scheme models/orderings/NAME.yaml --out generated/NAME [--summary]
//   rotorgen --check --scheme models/orderings/NAME.yaml --out generated/NAME
//   rotorgen [--check] --interface . --scheme models/orderings/hodges_dowell.yaml   (interface.hpp: the runtime's
//     generated_interface.hpp and docs/symbols_table.md, from the symbol registry; the scheme gives the table's orders)
// Exit codes: 0 ok, 1 generated files differ (--check), 2 usage, 3 scheme error, 4 I/O.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "consistency.hpp"
#include "derive.hpp"
#include "interface.hpp"
#include "report.hpp"
#include "scheme.hpp"
#include "symbols.hpp"
#include "writer.hpp"

namespace fs = std::filesystem;
using namespace rotorgen;

namespace {

std::string read_file(const fs::path& p, bool* ok) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    *ok = false;
    return {};
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  *ok = true;
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

// A short diff: the first differing line with three lines of context on both sides.
void print_difference(const std::string& name, const std::string& expected, const std::string& actual) {
  const auto a = lines_of(actual), b = lines_of(expected);
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  std::fprintf(stderr, "--- %s (committed)\n+++ %s (generator output)\n@@ line %zu @@\n", name.c_str(), name.c_str(),
               i + 1);
  const std::size_t lo = i >= 3 ? i - 3 : 0;
  for (std::size_t k = lo; k < i; ++k) std::fprintf(stderr, " %s\n", a[k].c_str());
  for (std::size_t k = i; k < std::min(a.size(), i + 4); ++k) std::fprintf(stderr, "-%s\n", a[k].c_str());
  for (std::size_t k = i; k < std::min(b.size(), i + 4); ++k) std::fprintf(stderr, "+%s\n", b[k].c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rotorgen: derive the ordered nonlinear flap-lag-torsion equations of an elastic rotor blade"};
  std::string scheme_path, out_dir, interface_root;
  bool check = false, summary = false, quiet = false;
  app.add_option("--scheme", scheme_path, "ordering scheme file (models/orderings/NAME.yaml)")->required();
  auto* out_option = app.add_option("--out", out_dir, "output folder (generated/NAME)");
  app.add_option("--interface", interface_root,
                 "repository root: write the interface header and docs/symbols_table.md from the symbol registry")
      ->excludes(out_option);
  app.add_flag("--check", check, "regenerate into memory and compare with --out; exit 1 on any difference");
  app.add_flag("--summary", summary, "print the equation summary and the consistency report");
  app.add_flag("--quiet", quiet, "print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (out_dir.empty() && interface_root.empty()) {
    std::fprintf(stderr, "rotorgen: give --out (a scheme's folder) or --interface (the repository root)\n");
    return 2;
  }
  if (!interface_root.empty()) {
    try {
      const Symbols& S = Symbols::get();
      return write_interface_files(interface_root, load_scheme(scheme_path, S.orderable(), S.argument_names()), check,
                                   quiet);
    } catch (const SchemeError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 3;
    }
  }

  Scheme scheme;
  Derivation d;
  ConsistencyReport report;
  GeneratedFiles files;
  const auto t0 = std::chrono::steady_clock::now();
  auto t_derive = t0, t_check = t0;
  try {
    const Symbols& S = Symbols::get();
    scheme = load_scheme(scheme_path, S.orderable(), S.argument_names());
    d = derive(scheme);
    t_derive = std::chrono::steady_clock::now();
    report = check_consistency(d);
    t_check = std::chrono::steady_clock::now();
    // An inconsistent scheme is an error unless the scheme says it accepts it (docs/ordering.md).
    if (const std::string error = consistency_error(scheme, d, report); !error.empty()) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 3;
    }
    files = generate_files(scheme, d, report);
  } catch (const SchemeError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", scheme_path.c_str(), e.what());
    return 3;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const fs::path out(out_dir);
  if (check) {
    int differ = 0;
    for (const auto& [name, text] : files.files) {
      bool ok = false;
      const std::string committed = read_file(out / name, &ok);
      if (!ok) {
        std::fprintf(stderr, "%s: missing\n", (out / name).string().c_str());
        ++differ;
      } else if (committed != text) {
        print_difference((out / name).string(), text, committed);
        ++differ;
      }
    }
    if (fs::exists(out)) {
      for (const auto& entry : fs::directory_iterator(out)) {
        if (!files.files.count(entry.path().filename().string())) {
          std::fprintf(stderr, "%s: not produced by the generator (remove it)\n", entry.path().string().c_str());
          ++differ;
        }
      }
    }
    if (differ) {
      std::fprintf(stderr, "%d file(s) of %s differ from what rotorgen prints for %s.\nFix: rotorgen --scheme %s --out %s"
                           "   (or: cmake --build build --target regenerate)\n",
                   differ, out_dir.c_str(), scheme_path.c_str(), scheme_path.c_str(), out_dir.c_str());
      return 1;
    }
    if (!quiet) std::printf("%s is up to date (%s)\n", out_dir.c_str(), scheme_path.c_str());
    return 0;
  }

  // Replace the whole folder at once (writer.hpp: write_folder), so that an interruption leaves the old or the new
  // folder, never a mix.
  try {
    write_folder(out, files.files);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", out_dir.c_str(), e.what());
    return 4;
  }
  if (summary) {
    std::printf("%s", summary_text(scheme, d, report).c_str());
    std::printf("  generated in %.3f s (derivation %.3f s, consistency %.3f s, emission %.3f s) into %s\n", seconds,
                std::chrono::duration<double>(t_derive - t0).count(),
                std::chrono::duration<double>(t_check - t_derive).count(),
                seconds - std::chrono::duration<double>(t_check - t0).count(), out_dir.c_str());
  } else if (!quiet) {
    std::printf("%s: %zu files written to %s in %.3f s; consistency: %s\n", scheme.name.c_str(), files.files.size(),
                out_dir.c_str(), seconds,
                report.linear_consistent && report.nonlinear_consistent
                    ? "ok"
                : report.linear_consistent
                    ? "nonlinear terms asymmetric, accepted by the scheme (see equations.md)"
                    : "LINEAR terms asymmetric, accepted by the scheme (see equations.md)");
  }
  return 0;
}
