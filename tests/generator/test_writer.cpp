// writer.*: a scheme's folder is replaced as a whole (generator/writer.hpp: write_folder, recover_folder), so that an
// interruption at any instant leaves the complete old or the complete new folder, as its manifest says.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <unistd.h>

#include "writer.hpp"

namespace fs = std::filesystem;
using rotorgen::recover_folder;
using rotorgen::sha256_hex;
using rotorgen::write_folder;

namespace {

using Files = std::map<std::string, std::string>;

// A fresh, empty temporary folder, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("rotorgen_test_writer_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The files of a folder as the generator prints them: the data files and a manifest with their sha256.
Files with_manifest(Files files) {
  std::string manifest = "# file sha256\n";
  for (const auto& [name, text] : files) manifest += name + " " + sha256_hex(text) + "\n";
  files["manifest.txt"] = manifest;
  return files;
}

// The folder's contents.
Files read_folder(const fs::path& dir) {
  Files out;
  for (const auto& e : fs::directory_iterator(dir)) out[e.path().filename().string()] = slurp(e.path());
  return out;
}

// True when the folder holds exactly the files its manifest lists, with the listed sha256, and the manifest.
bool matches_its_manifest(const fs::path& dir) {
  const Files files = read_folder(dir);
  if (!files.count("manifest.txt")) return false;
  std::istringstream in(files.at("manifest.txt"));
  std::string line;
  std::set<std::string> listed{"manifest.txt"};
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.find(' ');
    const std::string name = line.substr(0, space), sha = line.substr(space + 1);
    if (!files.count(name) || sha256_hex(files.at(name)) != sha) return false;
    listed.insert(name);
  }
  return listed.size() == files.size();
}

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// Thrown by the test hook; not a std::exception, so write_folder does not clean up: an interruption at that instant.
struct Interrupted {};

// The old and the new version differ in every file and in the set of files, so that any mix is visible.
const Files kOld = with_manifest({{"blade_equations.cpp", "old cpp\n"}, {"equations.md", "old md\n"},
                                  {"retired.md", "only in the old folder\n"}});
const Files kNew = with_manifest({{"blade_equations.cpp", "new cpp\n"}, {"equations.md", "new md\n"},
                                  {"modal_equations.md", "only in the new folder\n"}});

}  // namespace

// For every step k of the replacement, an interruption right after it leaves the parent folder holding either the
// complete old folder, the complete new one, or (between the two renames) no folder and the complete old copy set
// aside; the next run's recovery restores a complete folder and leaves nothing else behind.
TEST(writer, interrupted_at_every_step_leaves_old_or_new) {
  int steps = 0;
  {
    TempDir t;
    write_folder(t.path() / "s", kOld);
    write_folder(t.path() / "s", kNew, [&](const std::string&) { ++steps; });
    EXPECT_EQ(read_folder(t.path() / "s"), kNew);
    EXPECT_EQ(entries(t.path()), std::set<std::string>{"s"});
  }
  // staging created, 4 files written, old set aside, new renamed in, old removed
  ASSERT_EQ(steps, 1 + static_cast<int>(kNew.size()) + 3);
  for (int k = 1; k <= steps; ++k) {
    TempDir t;
    const fs::path out = t.path() / "s";
    write_folder(out, kOld);
    int done = 0;
    EXPECT_THROW(write_folder(out, kNew,
                              [&](const std::string&) {
                                if (++done == k) throw Interrupted{};
                              }),
                 Interrupted);
    const bool new_in_place = k >= steps - 1;  // the last two steps: new renamed in, old removed
    if (k == steps - 2) {
      // between the renames: no folder; the old one is set aside whole
      EXPECT_FALSE(fs::exists(out)) << "k = " << k;
    } else {
      ASSERT_TRUE(matches_its_manifest(out)) << "k = " << k;
      EXPECT_EQ(read_folder(out), new_in_place ? kNew : kOld) << "k = " << k;
    }
    recover_folder(out);
    ASSERT_TRUE(matches_its_manifest(out)) << "k = " << k;
    EXPECT_EQ(read_folder(out), new_in_place ? kNew : kOld) << "k = " << k;
    EXPECT_EQ(entries(t.path()), std::set<std::string>{"s"}) << "k = " << k;
    // and the next run writes the new folder and leaves nothing else behind
    write_folder(out, kNew);
    EXPECT_EQ(read_folder(out), kNew) << "k = " << k;
    EXPECT_EQ(entries(t.path()), std::set<std::string>{"s"}) << "k = " << k;
  }
}

// A write that fails (here: a file in a folder that does not exist) throws, keeps the old folder and leaves nothing
// else behind.
TEST(writer, failed_write_keeps_the_old_folder) {
  TempDir t;
  const fs::path out = t.path() / "s";
  write_folder(out, kOld);
  Files bad = kNew;
  bad["missing_folder/x.md"] = "x\n";
  EXPECT_THROW(write_folder(out, bad), std::runtime_error);
  EXPECT_EQ(read_folder(out), kOld);
  EXPECT_EQ(entries(t.path()), std::set<std::string>{"s"});
}

// rotorgen itself: a folder left by an interrupted run (the old copy set aside, a partial staging folder, of a
// process that is gone) is recovered and replaced by exactly the committed generated/linear/.
TEST(writer, rotorgen_recovers_an_interrupted_run) {
  TempDir t;
  const fs::path out = t.path() / "linear";
  // PID 4194305 is above Linux's largest pid_max (2^22), so no process has it.
  const fs::path work = t.path() / ".rotorgen";
  fs::create_directories(work / "linear.staging-4194305");
  { std::ofstream(work / "linear.staging-4194305" / "equations.md") << "partial\n"; }
  fs::create_directories(work / "linear.old-4194305");
  for (const auto& [name, text] : kOld) std::ofstream(work / "linear.old-4194305" / name, std::ios::binary) << text;
  const std::string cmd = std::string(ROTORGEN_EXE) + " --quiet --scheme " + ROTOR_SOURCE_DIR +
                          "/models/orderings/linear.yaml --out " + out.string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(entries(t.path()), std::set<std::string>{"linear"});
  EXPECT_EQ(read_folder(out), read_folder(fs::path(ROTOR_SOURCE_DIR) / "generated" / "linear"));
}
