// bad_inputs.*: every file in tests/bad_inputs/{models,schemes}/ through the CLI (`rotor hover FILE`,
// `rotorgen --scheme FILE --out DIR`): the exit code and the exact one-line stderr of its NAME.expect sidecar,
// nothing on stdout, no crash, no hang (each run under `timeout`). The executables are found next to this
// test's build folder (BUILD/runtime/rotor, BUILD/generator/rotorgen) or through ROTOR_EXE / ROTORGEN_EXE.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

const std::string kSrc = ROTOR_SOURCE_DIR;
constexpr int kTimeoutSeconds = 60;  // generous for sanitizer builds; a healthy run takes milliseconds

std::string exe(const char* env, const char* sub, const char* name) {
  if (const char* e = std::getenv(env)) return e;
  return (fs::canonical("/proc/self/exe").parent_path().parent_path() / sub / name).string();
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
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

std::vector<fs::path> inputs(const std::string& kind) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(kSrc) / "tests" / "bad_inputs" / kind))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

void check_all(const std::string& kind, const std::string& tool, const std::string& args_after) {
  const std::vector<fs::path> files = inputs(kind);
  ASSERT_GE(files.size(), 5u) << kind;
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
