// failures.*: the numerical guards (docs/architecture.md §4, Errors). Each failure mode of the solvers is forced through a real
// input, and every command that runs a solver (`rotor hover`, `rotor trim`, `rotor floquet`, `rotor sweep`) must
// exit 1, name the failure status and the residual on stderr, print nothing on stdout (no result numbers), and
// leave no file behind but the sweep's own record (whose failed points carry their status and no numbers).
//
//   singular_jacobian: a rigid blade with hinge offset 0 and no lag spring (blade.lag_frequency 0) has no lag
//                      stiffness at all, in hover and in the harmonic balance;
//   max_iterations:    --max-newton 1;
//   non_finite:        rotor.lock_number 1e308 (a valid number: the aerodynamic forces overflow to inf).
// The Floquet analysis itself cannot be made to fail from a model file (its mass matrix is positive definite and
// a converged periodic solution has finite tangents), so its guards are checked on the library function.
#include <gtest/gtest.h>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "rotor/blade/blade.hpp"
#include "rotor/analysis/floquet.hpp"
#include "rotor/analysis/forward.hpp"
#include "rotor/analysis/hover.hpp"
#include "rotor/model/model.hpp"
#include "cli_fixtures.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using rotor::test::rotor_exe;
using rotor::test::slurp;

const std::string kSrc = ROTOR_SOURCE_DIR;
const std::string kRigid = kSrc + "/models/blades/rigid_flap_lag.yaml";
const std::string kSoft = kSrc + "/models/blades/seed001_soft_inplane.yaml";
const std::string kSingular = " --set blade.lag_frequency=0";  // on kRigid
const std::string kForward = " --set flight.advance_ratio=0.2 --set flight.shaft_angle=0";
const std::string kNonFinite = " --set rotor.lock_number=1e308";  // on either
constexpr double kTolerance = 1e-10;  // the default Newton tolerance

struct CliRun {
  int code = -1;
  std::string out, err;
  std::set<std::string> files;  // what the command left in its (empty) working folder, recursively
};

// Runs `rotor ARGS` in a fresh empty folder (models by absolute path), so anything it writes is seen.
CliRun run_rotor(const std::string& args) {
  static int calls = 0;
  const fs::path base =
      fs::path(testing::TempDir()) / ("rotor_failures_" + std::to_string(::getpid()) + "_" + std::to_string(calls++));
  const fs::path cwd = base / "cwd";
  fs::remove_all(base);
  fs::create_directories(cwd);
  const std::string cmd = "cd '" + cwd.string() + "' && timeout -s KILL 120 '" + rotor_exe() + "' " + args + " >'" +
                          (base / "out").string() + "' 2>'" + (base / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = slurp(base / "out");
  r.err = slurp(base / "err");
  for (const auto& e : fs::recursive_directory_iterator(cwd)) r.files.insert(fs::relative(e.path(), cwd).string());
  fs::remove_all(base);
  return r;
}

// The residual a failure line reports: "no convergence (STATUS): residual R after N Newton iterations; ...".
// Returns NaN (and fails) if the line does not have that form or names another status.
double reported_residual(const std::string& line, const std::string& status) {
  const std::regex form("no convergence \\(" + status +
                        "\\): residual ([-+0-9.e]+|inf|nan) after [0-9]+ Newton iterations; .+");
  std::smatch m;
  if (!std::regex_search(line, m, form)) {
    ADD_FAILURE() << "not a '" << status << "' failure line with its residual: " << line;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return m[1] == "inf" ? HUGE_VAL : std::strtod(m[1].str().c_str(), nullptr);
}

// One command, one failure: exit 1, stdout empty, no file written, stderr exactly one line
// "rotor CMD: no convergence (STATUS): residual R ...", R > tolerance (inf for non_finite).
void expect_failure(const std::string& command, const std::string& args, const std::string& status) {
  SCOPED_TRACE("rotor " + command + " " + args);
  for (const char* format : {"", " --json"}) {
    const CliRun r = run_rotor(command + " " + args + format);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.out, "") << "result numbers printed for a failed solve";
    EXPECT_TRUE(r.files.empty()) << "left " << *r.files.begin();
    ASSERT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("rotor " + command + ": no convergence (" + status + "): residual ", 0), 0u) << r.err;
    const double residual = reported_residual(r.err, status);
    if (status == "non_finite") {
      EXPECT_TRUE(std::isinf(residual)) << r.err;
    } else {
      EXPECT_TRUE(std::isfinite(residual) && residual > kTolerance) << r.err;
    }
  }
}

}  // namespace

// -- The solvers through the CLI. ---------------------------------------------------------------------------------

TEST(failures, hover_reports_each_status) {
  expect_failure("hover", "'" + kRigid + "'" + kSingular, "singular_jacobian");
  expect_failure("hover", "'" + kRigid + "' --set flight.collective=0.3 --max-newton 1", "max_iterations");
  expect_failure("hover", "'" + kRigid + "' --set flight.collective=0.1" + kNonFinite, "non_finite");
}

TEST(failures, trim_reports_each_status) {
  // Before the rank test in solve_forward this one spent its 30 iterations and said max_iterations.
  expect_failure("trim", "'" + kRigid + "'" + kSingular + kForward,
                 "singular_jacobian");
  expect_failure("trim", "'" + kSoft + "' --max-newton 1", "max_iterations");
  expect_failure("trim", "'" + kSoft + "'" + kNonFinite, "non_finite");
}

TEST(failures, floquet_reports_each_status_of_its_trim) {
  expect_failure("floquet", "'" + kRigid + "'" + kSingular + kForward,
                 "singular_jacobian");
  expect_failure("floquet", "'" + kSoft + "' --max-newton 1", "max_iterations");
  expect_failure("floquet", "'" + kSoft + "'" + kNonFinite, "non_finite");
}

// A hover sweep whose first point is singular and second converges: exit 1; the failed point is a line on stderr
// with status and residual, a CSV row with its status and empty columns, a JSON point with status and message and
// no equilibrium or modes; the converged point keeps its numbers. Only the sweep's files are written.
TEST(failures, sweep_marks_failed_points_without_numbers) {
  const fs::path dir = fs::path(testing::TempDir()) / ("rotor_failures_sweep_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const CliRun r = run_rotor("sweep '" + kRigid + "' --over blade.lag_frequency=0:1.5:1.5 --no-plot" +
                             " --out '" + dir.string() + "'");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(r.files.empty());
  std::set<std::string> written;
  for (const auto& e : fs::directory_iterator(dir)) written.insert(e.path().filename().string());
  EXPECT_EQ(written, (std::set<std::string>{"sweep.csv", "sweep.json"}));

  // points run in parallel, so the progress lines come in any order: find the failed point's line
  const std::string tag = "sweep 1/2 blade.lag_frequency=0: no convergence (singular_jacobian): residual ";
  const auto at = r.err.find(tag);
  ASSERT_NE(at, std::string::npos) << r.err;
  const auto first = r.err.substr(at, r.err.find('\n', at) - at);
  const double residual = reported_residual(first, "singular_jacobian");
  EXPECT_TRUE(std::isfinite(residual) && residual > kTolerance) << first;

  std::ifstream csv(dir / "sweep.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(row, "0,singular_jacobian" + std::string(18, ','));
  int converged_rows = 0;
  while (std::getline(csv, row)) converged_rows += row.rfind("1.5,converged,", 0) == 0;
  EXPECT_EQ(converged_rows, 2);  // flap 1 and lag 1

  const json j = json::parse(std::ifstream(dir / "sweep.json"));
  ASSERT_EQ(j.at("points").size(), 2u);
  const json& failed = j["points"][0];
  EXPECT_EQ(failed.at("status"), "singular_jacobian");
  EXPECT_FALSE(failed.contains("equilibrium"));
  EXPECT_FALSE(failed.contains("modes"));
  EXPECT_DOUBLE_EQ(reported_residual(failed.at("message").get<std::string>(), "singular_jacobian"), residual);
  EXPECT_EQ(j["points"][1].at("status"), "converged");
  EXPECT_GT(j["points"][1]["modes"].size(), 0u);
  fs::remove_all(dir);
}

// The other two statuses in a hover sweep, and a forward-flight sweep (trim + Floquet per point) that fails at
// every point: exit 1, each failure with its status and residual, no numbers in the failed CSV rows.
TEST(failures, sweep_reports_max_iterations_and_non_finite) {
  struct Case {
    std::string args, status;
    int failed_point;  // 1-based
  };
  const std::vector<Case> cases = {
      {"'" + kRigid + "' --over rotor.lock_number=5:1e308:1e308", "non_finite", 2},
      {"'" + kRigid + "' --over flight.collective=0.3:0.31:0.01 --max-newton 1", "max_iterations", 1},
      {"'" + kSoft + "' --over flight.advance_ratio=0.1:0.3:0.2 --max-newton 1", "max_iterations", 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const fs::path dir = fs::path(testing::TempDir()) / ("rotor_failures_sweep2_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const CliRun r = run_rotor("sweep " + c.args + " --no-plot --out '" + dir.string() + "'");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.out, "");
    const std::regex point("sweep " + std::to_string(c.failed_point) + "/2 [^:]+: (no convergence .*)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.err, m, point)) << r.err;
    const double residual = reported_residual(m[1].str(), c.status);
    EXPECT_TRUE(c.status == "non_finite" ? std::isinf(residual) : residual > kTolerance) << m[1];
    std::ifstream csv(dir / "sweep.csv");
    std::string row;
    std::getline(csv, row);  // header
    int rows = 0;
    while (std::getline(csv, row)) {
      if (row.find("," + c.status + ",") == std::string::npos) continue;
      ++rows;
      EXPECT_EQ(row.substr(row.find(c.status) + c.status.size()), std::string(18, ',')) << "numbers in a failed row";
    }
    EXPECT_GE(rows, 1);
    fs::remove_all(dir);
  }
}

// A sweep that stops on a model error at a later point (2nd collective out of range) writes nothing at all.
TEST(failures, sweep_stopped_by_a_model_error_writes_no_partial_output) {
  const fs::path dir = fs::path(testing::TempDir()) / ("rotor_failures_sweep3_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const CliRun r = run_rotor("sweep '" + kRigid + "' --over flight.collective=0:1.6:1.6 --out '" +
                      dir.string() + "'");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("--set flight.collective=1.6: key 'flight.collective': expected an angle"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(r.files.empty());
  EXPECT_FALSE(fs::exists(dir)) << "partial sweep output";
}

// -- The solvers as library calls: status, iteration count, residual and its history. ----------------------------

TEST(failures, hover_status_carries_iterations_and_history) {
  rotor::BladeSystem blade(rotor::load_model(kRigid, {"flight.collective=0.3"}));
  rotor::HoverOptions opt;
  opt.max_newton = 1;
  const rotor::HoverEquilibrium eq = rotor::solve_hover(blade, opt);
  EXPECT_EQ(eq.status, rotor::SolveStatus::max_iterations);
  EXPECT_GT(eq.iterations, 0);
  EXPECT_EQ(eq.history.size(), static_cast<std::size_t>(eq.iterations));
  EXPECT_GT(eq.residual, opt.tolerance);
  EXPECT_FALSE(eq.message.empty());

  rotor::BladeSystem singular(rotor::load_model(kRigid, {"blade.lag_frequency=0"}));
  const rotor::HoverEquilibrium s = rotor::solve_hover(singular);
  EXPECT_EQ(s.status, rotor::SolveStatus::singular_jacobian) << s.message;
  EXPECT_GT(s.residual, 1e-6);
}

TEST(failures, forward_singular_jacobian_is_found_at_once) {
  rotor::BladeSystem blade(
      rotor::load_model(kRigid, {"blade.lag_frequency=0", "flight.advance_ratio=0.2", "flight.shaft_angle=0"}));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  EXPECT_EQ(s.status, rotor::SolveStatus::singular_jacobian) << s.message;
  EXPECT_EQ(s.iterations, 0);
  EXPECT_GT(s.residual, 1e-6);
  EXPECT_NE(s.message.find("singular_jacobian"), std::string::npos) << s.message;
}

// Floquet on M q'' + C q' + K q = 0 with one coefficient NaN, a singular M, and the healthy oscillator
// (q'' + 0.2 q' + 4 q = 0: s = -0.1 +- i sqrt(3.99)) for contrast.
TEST(failures, floquet_guards_are_statuses) {
  rotor::CoordinateLayout layout;
  layout.offset = {0, 0, 1};
  layout.count = {0, 1, 0};  // one flap coordinate
  auto oscillator = [](double m, double k) {
    return [m, k](double, Eigen::MatrixXd& M, Eigen::MatrixXd& C, Eigen::MatrixXd& K) {
      M = Eigen::MatrixXd::Constant(1, 1, m);
      C = Eigen::MatrixXd::Constant(1, 1, 0.2);
      K = Eigen::MatrixXd::Constant(1, 1, k);
    };
  };
  rotor::FloquetOptions opt;
  opt.steps = 64;
  const rotor::FloquetResult ok = rotor::floquet(oscillator(1.0, 4.0), layout, opt);
  ASSERT_TRUE(ok.ok()) << ok.message;
  EXPECT_EQ(ok.status, rotor::SolveStatus::converged);
  ASSERT_EQ(ok.modes.size(), 1u);
  EXPECT_NEAR(ok.modes[0].exponent.real(), -0.1, 1e-6);
  EXPECT_NEAR(ok.modes[0].exponent.imag(), std::sqrt(3.99), 1e-6);

  const rotor::FloquetResult nan = rotor::floquet(oscillator(1.0, std::nan("")), layout, opt);
  EXPECT_FALSE(nan.ok());
  EXPECT_EQ(nan.status, rotor::SolveStatus::non_finite);
  EXPECT_TRUE(nan.modes.empty());
  EXPECT_EQ(nan.message.rfind("Floquet integration stopped at psi = ", 0), 0u) << nan.message;

  const rotor::FloquetResult singular = rotor::floquet(oscillator(0.0, 4.0), layout, opt);
  EXPECT_FALSE(singular.ok());
  EXPECT_EQ(singular.status, rotor::SolveStatus::singular_jacobian);
  EXPECT_TRUE(singular.modes.empty());
  EXPECT_NE(singular.message.find("singular mass matrix"), std::string::npos) << singular.message;
}
