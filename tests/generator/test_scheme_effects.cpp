// scheme_effects.*: what a scheme change does to the equations, the consistency report, and the CLI's
// handling of bad scheme files.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "consistency.hpp"
#include "derive.hpp"
#include "scheme.hpp"
#include "series.hpp"
#include "symbols.hpp"

namespace fs = std::filesystem;
using namespace rotorgen;
using GiNaC::ex;

namespace {

Scheme load_path(const std::string& rel) {
  const Symbols& S = Symbols::get();
  return load_scheme(std::string(ROTOR_SOURCE_DIR) + "/" + rel, S.orderable(), S.argument_names());
}

// Kept terms by (density, source): collected per source so that equal terms of different sources stay apart.
std::map<std::string, const TermFate*> kept_terms(const Derivation& d) {
  std::map<std::string, const TermFate*> out;
  auto add = [&](const Density& den) {
    for (const auto& f : den.fates) {
      if (!f.kept) continue;
      std::ostringstream key;
      key << den.name << "|" << to_string(f.source) << "|" << f.term;
      out[key.str()] = &f;
    }
  };
  for (const auto& r : d.residual) add(r);
  add(d.axial);
  return out;
}

struct RunResult {
  int code;
  std::string err;
};

// What rotorgen says about tests/schemes/inconsistent_coriolis.yaml, after "PATH".
const char* const kInconsistentCoriolisError =
    ":54: key 'rules[2]': the linear gyroscopic matrix is not skew-symmetric, first at the pair (v, w): kept term "
    "`-2.0*m*precone*w_t` of R_v (order 2, inertial source: order 2 <= truncation 2); dropped term "
    "`2.0*m*precone*v_t` of R_w (order 2, inertial source: dropped by the rule at line 54 (drops the flap partner of "
    "the lag Coriolis term 2 m beta_pc w_t)) (fix the scheme, or set accept_inconsistency: true to generate it "
    "anyway)";

RunResult run(const std::string& args) {
  const std::string errfile = (fs::temp_directory_path() / "rotorgen_test_stderr.txt").string();
  const std::string cmd = std::string(ROTORGEN_EXE) + " " + args + " 2>" + errfile + " >/dev/null";
  const int status = std::system(cmd.c_str());
  std::ifstream in(errfile);
  std::ostringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

}  // namespace

// reddy_warmbrodt = hodges_dowell + its keep rules: every extra term is aerodynamic, contains a rate and was
// re-admitted by a rule; no term of hodges_dowell is lost.
TEST(scheme_effects, reddy_warmbrodt_adds_only_its_rule_terms) {
  const Derivation hd = derive(load_path("models/orderings/hodges_dowell.yaml"));
  const Derivation rw = derive(load_path("models/orderings/reddy_warmbrodt.yaml"));
  const auto a = kept_terms(hd), b = kept_terms(rw);
  for (const auto& [key, f] : a) EXPECT_TRUE(b.count(key)) << "hodges_dowell term lost in reddy_warmbrodt: " << key;
  std::size_t extra = 0;
  const Symbols& S = Symbols::get();
  for (const auto& [key, f] : b) {
    if (a.count(key)) continue;
    ++extra;
    EXPECT_EQ(f->source, Source::aero) << key;
    bool has_rate = false;
    for (const char* r : {"v_t", "v_xt", "w_t", "w_xt", "phi_t"}) has_rate |= f->term.has(S(r));
    EXPECT_TRUE(has_rate) << key;
    EXPECT_NE(f->reason.find("kept by the rule"), std::string::npos) << key << ": " << f->reason;
  }
  EXPECT_GT(extra, 10u);
}

// cubic keeps everything hodges_dowell keeps; what it adds lies above hodges_dowell's truncation of that
// equation and either within cubic's truncation or re-admitted by one of cubic's keep rules.
TEST(scheme_effects, cubic_adds_the_next_order) {
  const Scheme hs = load_path("models/orderings/hodges_dowell.yaml");
  const Scheme cs = load_path("models/orderings/cubic.yaml");
  const Derivation hd = derive(hs);
  const Derivation cu = derive(cs);
  const auto a = kept_terms(hd), b = kept_terms(cu);
  for (const auto& [key, f] : a) EXPECT_TRUE(b.count(key)) << "hodges_dowell term lost in cubic: " << key;
  std::map<std::string, Equation> equation_of;
  for (const auto& r : cu.residual) equation_of[r.name] = r.equation;
  equation_of[cu.axial.name] = cu.axial.equation;
  std::size_t extra = 0;
  for (const auto& [key, f] : b) {
    if (a.count(key)) continue;
    ++extra;
    const Equation e = equation_of.at(key.substr(0, key.find('|')));
    EXPECT_TRUE(hs.truncation.at(e) < f->order) << key << " order " << to_string(f->order);
    const bool by_truncation = !(cs.truncation.at(e) < f->order);
    const bool by_rule = f->reason.find("kept by the rule") != std::string::npos;
    EXPECT_TRUE(by_truncation || by_rule) << key << ": " << f->reason;
  }
  EXPECT_GT(extra, 100u);
}

// linear = hodges_dowell restricted to field degree <= 1 (axial terms count one more).
TEST(scheme_effects, linear_is_the_degree_one_part) {
  const Derivation hd = derive(load_path("models/orderings/hodges_dowell.yaml"));
  const Derivation li = derive(load_path("models/orderings/linear.yaml"));
  const auto a = kept_terms(hd), b = kept_terms(li);
  for (const auto& [key, f] : b) {
    EXPECT_TRUE(a.count(key)) << key;
    EXPECT_LE(f->degree, 1) << key;
  }
  for (const auto& [key, f] : a)
    if (f->degree <= 1) EXPECT_TRUE(b.count(key)) << "linear term missing: " << key;
}

// Every shipped scheme is consistent; the deliberately inconsistent one is reported with its terms named.
TEST(scheme_effects, consistency_report) {
  for (const char* s : {"hodges_dowell", "reddy_warmbrodt", "linear", "cubic"}) {
    Scheme scheme = load_path(std::string("models/orderings/") + s + ".yaml");
    const Derivation d = derive(scheme);
    const ConsistencyReport r = check_consistency(d);
    EXPECT_TRUE(r.linear_consistent) << s;
    EXPECT_TRUE(r.nonlinear_consistent) << s;
    EXPECT_EQ(consistency_error(scheme, d, r), "") << s;
    // accepting an inconsistency the scheme does not have is an error too (a stale key would hide a future one)
    scheme.accept_inconsistency = true;
    scheme.accept_inconsistency_line = 7;
    EXPECT_EQ(consistency_error(scheme, d, r),
              scheme.path + ":7: key 'accept_inconsistency': the scheme is consistent (remove the key, so that a "
                            "future inconsistency is an error)");
  }
  Scheme scheme = load_path("tests/schemes/inconsistent_coriolis.yaml");
  const Derivation d = derive(scheme);
  const ConsistencyReport r = check_consistency(d);
  // refused, naming the first offending pair and the rule that dropped its partner
  EXPECT_EQ(consistency_error(scheme, d, r), scheme.path + kInconsistentCoriolisError);
  scheme.accept_inconsistency = true;
  EXPECT_EQ(consistency_error(scheme, d, r), "");
  EXPECT_FALSE(r.linear_consistent);
  bool found = false;
  for (const auto& v : r.violations) {
    if (v.state != "linear" || v.matrix != "gyroscopic") continue;
    if (!(v.arg_i == "v" && v.arg_j == "w")) continue;
    found = true;
    ASSERT_FALSE(v.breakers.empty());
    const std::string& e = v.breakers.front().explanation;
    EXPECT_NE(e.find("dropped by the rule at line 54"), std::string::npos) << e;
    EXPECT_NE(e.find("kept term"), std::string::npos) << e;
    EXPECT_NE(e.find("precone"), std::string::npos) << e;
  }
  EXPECT_TRUE(found) << "the (v, w) gyroscopic pair was not reported";
}

// An inconsistent scheme that does not accept its inconsistency: exit 3 with the one-line error, also under --quiet,
// and nothing written.
TEST(scheme_effects, inconsistent_scheme_is_refused_through_the_cli) {
  const fs::path base = fs::temp_directory_path() / ("rotorgen_inconsistent_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  const fs::path out = base / "out";
  const std::string path = std::string(ROTOR_SOURCE_DIR) + "/tests/schemes/inconsistent_coriolis.yaml";
  const RunResult r = run("--quiet --scheme " + path + " --out " + out.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, path + kInconsistentCoriolisError + "\n");
  EXPECT_TRUE(fs::is_empty(base));  // neither the folder nor a staging folder
  fs::remove_all(base);
}

// Bad scheme files: one-line error naming file, line and key, exit code 3, and the output folder untouched.
TEST(scheme_effects, bad_schemes_through_the_cli) {
  const fs::path out = fs::temp_directory_path() / "rotorgen_bad_scheme_out";
  fs::remove_all(out);
  fs::create_directories(out);
  { std::ofstream(out / "sentinel.txt") << "untouched\n"; }
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(ROTOR_SOURCE_DIR) / "tests" / "bad_schemes")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    const RunResult r = run("--scheme " + e.path().string() + " --out " + out.string());
    EXPECT_EQ(r.code, 3) << e.path() << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << e.path() << ": " << r.err;
    EXPECT_EQ(r.err.rfind(e.path().string() + ":", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("key '"), std::string::npos) << r.err;
  }
  EXPECT_GE(n, 8u);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++files;
  EXPECT_EQ(files, 1u);
  std::ifstream in(out / "sentinel.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "untouched");
  // usage errors exit 2
  EXPECT_EQ(run("--scheme").code, 2);
}
