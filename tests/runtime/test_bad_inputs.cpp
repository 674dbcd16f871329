// bad_inputs.*: every file in tests/bad_inputs/{models,schemes}/ through the CLI (`rotor hover FILE`,
// `rotorgen --scheme FILE --out DIR`): the exit code and the exact one-line stderr of its NAME.expect sidecar,
// nothing on stdout, no crash, no hang (each run under `timeout`). The executables are found next to this
// test's build folder (BUILD/runtime/rotor, BUILD/generator/rotorgen) or through ROTOR_EXE / ROTORGEN_EXE.
// fuzz_regressions.*: the same for the inputs the fuzz targets (fuzz/, scripts/fuzz) found, kept in
// tests/fuzz_regressions/{models,schemes}/, and the --set overrides of tests/fuzz_regressions/overrides/ through
// rotor::load_model (they hold bytes no command line can carry).
#include <gtest/gtest.h>

#include <unistd.h>

#include "rotor/model/model.hpp"
#include "cli_fixtures.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

using rotor::test::slurp;

const std::string kSrc = ROTOR_SOURCE_DIR;
constexpr int kTimeoutSeconds = 60;  // generous for sanitizer builds; a healthy run takes milliseconds

std::string exe(const char* env, const char* sub, const char* name) {
  if (const char* e = std::getenv(env)) return e;
  return (fs::canonical("/proc/self/exe").parent_path().parent_path() / sub / name).string();
}

struct Run {
  int code = -1;  // exit status; 128 + signal if it crashed (the shell's convention); 124 on timeout
  std::string out, err;
};

Run run(const std::string& command_line) {
  static int calls = 0;
  const fs::path dir =
      fs::path(testing::TempDir()) / ("rotor_bad_" + std::to_string(::getpid()) + "_" + std::to_string(calls++));
  fs::create_directories(dir);
  const std::string cmd = "cd '" + kSrc + "' && timeout -s KILL " + std::to_string(kTimeoutSeconds) + " " +
                          command_line + " >'" + (dir / "out").string() + "' 2>'" + (dir / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  fs::remove_all(dir);
  return r;
}

struct Expect {
  int code = -1;
  std::string err;  // the whole stderr, one line with its newline
};

Expect expectation(const fs::path& sidecar) {
  std::ifstream f(sidecar);
  std::string first, second, extra;
  std::getline(f, first);
  std::getline(f, second);
  Expect e;
  if (first.rfind("exit ", 0) == 0) e.code = std::atoi(first.c_str() + 5);
  e.err = second + "\n";
  EXPECT_FALSE(std::getline(f, extra)) << sidecar << ": more than two lines";
  return e;
}

std::vector<fs::path> inputs(const std::string& folder, const std::string& kind, const char* extension = ".yaml") {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(kSrc) / "tests" / folder / kind))
    if (e.path().extension() == extension) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

void check_all(const std::string& kind, const std::string& tool, const std::string& args_after,
               const std::string& folder = "bad_inputs", std::size_t at_least = 5) {
  const std::vector<fs::path> files = inputs(folder, kind);
  ASSERT_GE(files.size(), at_least) << folder << "/" << kind;
  for (const fs::path& file : files) {
    const std::string rel = fs::relative(file, kSrc).string();
    SCOPED_TRACE(rel);
    fs::path sidecar = file;
    sidecar.replace_extension(".expect");
    ASSERT_TRUE(fs::exists(sidecar)) << "every bad input needs NAME.expect";
    const Expect want = expectation(sidecar);
    const Run r = run("'" + tool + "' " + args_after.substr(0, args_after.find("{}")) + "'" + rel + "'" +
                      args_after.substr(args_after.find("{}") + 2));
    EXPECT_NE(r.code, 124) << "killed by the timeout (hang)";
    EXPECT_LT(r.code, 128) << "crashed (signal " << r.code - 128 << ")";
    EXPECT_EQ(r.code, want.code) << r.err;
    EXPECT_EQ(r.err, want.err);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line";
    EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
  }
}

}  // namespace

TEST(bad_inputs, models_through_rotor_hover) {
  const std::string rotor = exe("ROTOR_EXE", "runtime", "rotor");
  ASSERT_TRUE(fs::exists(rotor)) << rotor;
  check_all("models", rotor, "hover {}");
}

TEST(bad_inputs, schemes_through_rotorgen) {
  const std::string rotorgen = exe("ROTORGEN_EXE", "generator", "rotorgen");
  if (!fs::exists(rotorgen)) GTEST_SKIP() << "rotorgen not built (ROTOR_BUILD_GENERATOR=OFF): " << rotorgen;
  const fs::path out = fs::path(testing::TempDir()) / ("rotorgen_bad_inputs_" + std::to_string(::getpid()));
  fs::remove_all(out);
  check_all("schemes", rotorgen, "--scheme {} --out '" + out.string() + "'");
  EXPECT_FALSE(fs::exists(out)) << "a refused scheme must not create the output folder";
  fs::remove_all(out);
}

TEST(fuzz_regressions, models_through_rotor_hover) {
  const std::string rotor = exe("ROTOR_EXE", "runtime", "rotor");
  ASSERT_TRUE(fs::exists(rotor)) << rotor;
  check_all("models", rotor, "hover {}", "fuzz_regressions", 2);
}

TEST(fuzz_regressions, schemes_through_rotorgen) {
  const std::string rotorgen = exe("ROTORGEN_EXE", "generator", "rotorgen");
  if (!fs::exists(rotorgen)) GTEST_SKIP() << "rotorgen not built (ROTOR_BUILD_GENERATOR=OFF): " << rotorgen;
  const fs::path out = fs::path(testing::TempDir()) / ("rotorgen_fuzz_regressions_" + std::to_string(::getpid()));
  fs::remove_all(out);
  check_all("schemes", rotorgen, "--scheme {} --out '" + out.string() + "'", "fuzz_regressions", 2);
  EXPECT_FALSE(fs::exists(out)) << "a refused scheme must not create the output folder";
  fs::remove_all(out);
}

// NAME.txt: line 1 the model file, every further line one override (a final newline ends the last one), as
// `rotor hover MODEL --set LINE...` would pass them; NAME.expect as above (exit 3 = rotor::ModelError).
TEST(fuzz_regressions, overrides_through_load_model) {
  const std::vector<fs::path> files = inputs("fuzz_regressions", "overrides", ".txt");
  ASSERT_GE(files.size(), 2u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(fs::relative(file, kSrc).string());
    fs::path sidecar = file;
    sidecar.replace_extension(".expect");
    ASSERT_TRUE(fs::exists(sidecar)) << "every regression input needs NAME.expect";
    const Expect want = expectation(sidecar);
    ASSERT_EQ(want.code, 3) << "overrides are model errors";
    std::string text = slurp(file);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    std::vector<std::string> lines;
    for (std::size_t start = 0;;) {
      const std::size_t end = text.find('\n', start);
      lines.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
      if (end == std::string::npos) break;
      start = end + 1;
    }
    ASSERT_GE(lines.size(), 2u);
    const std::vector<std::string> overrides(lines.begin() + 1, lines.end());
    std::string message;
    try {
      rotor::load_model(lines[0], overrides);  // relative: ctest runs this from the source folder
    } catch (const rotor::ModelError& e) {
      message = std::string(e.what()) + "\n";
    }
    EXPECT_EQ(message, want.err);
  }
}
