// cli.*: the `rotor` executable (runtime/cli/): exit codes, JSON shapes, one-line model errors, the sweep
// files, and the uniform cantilever through `rotor modes`. The executable is found next to this test's build
// folder (BUILD/runtime/rotor) or through the environment variable ROTOR_EXE.
#include <gtest/gtest.h>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kSrc = ROTOR_SOURCE_DIR;

std::string rotor_exe() {
  if (const char* e = std::getenv("ROTOR_EXE")) return e;
  return (fs::canonical("/proc/self/exe").parent_path().parent_path() / "runtime" / "rotor").string();
}

struct RunResult {
  int code = -1;
  std::string out, err;
};

// Runs `rotor ARGS` from the source folder; stdout and stderr captured through temporary files.
RunResult rotor_cli(const std::string& args) {
  // one folder per test process and call: ctest runs the tests of this file in parallel processes
  static int calls = 0;
  const fs::path dir =
      fs::path(testing::TempDir()) / ("rotor_cli_" + std::to_string(::getpid()) + "_" + std::to_string(calls++));
  fs::create_directories(dir);
  const std::string out = (dir / "out.txt").string(), err = (dir / "err.txt").string();
  const std::string cmd = "cd '" + kSrc + "' && '" + rotor_exe() + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST(cli, executable_exists) { ASSERT_TRUE(fs::exists(rotor_exe())) << rotor_exe(); }

TEST(cli, usage_errors_exit_2) {
  EXPECT_EQ(rotor_cli("").code, 2);
  EXPECT_EQ(rotor_cli("hover").code, 2);
  EXPECT_EQ(rotor_cli("hover models/blades/rigid_flap_lag.yaml --no-such-flag").code, 2);
  EXPECT_EQ(rotor_cli("frobnicate").code, 2);
  const RunResult help = rotor_cli("hover --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--set"), std::string::npos);
}

// A bad model file: exit 3 and exactly ModelError's one line on stderr, nothing on stdout.
TEST(cli, bad_model_exits_3_with_one_line) {
  for (const char* file : {"tests/bad_models/unknown_key.yaml", "tests/bad_models/malformed.yaml",
                           "tests/bad_models/no_such_file.yaml"}) {
    const RunResult r = rotor_cli(std::string("hover ") + file);
    EXPECT_EQ(r.code, 3) << file;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind(file, 0), 0u) << r.err;  // starts with FILE:
    EXPECT_TRUE(r.out.empty());
  }
  const RunResult r = rotor_cli("modes models/blades/rigid_flap_lag.yaml --set blade.lag_frequency=abc");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "--set blade.lag_frequency=abc: key 'blade.lag_frequency': expected a number, got 'abc'\n");
}

// Uniform rotating cantilever, lambda = 4 (cases.md §3; EI = 1/16): flap per rev 5.5850/4, 24.2733/4, 63.9668/4;
// lag sqrt(flap^2 - 16)/4; ascending within a field. Table rounding: 2e-5 relative.
TEST(cli, modes_json_uniform_cantilever) {
  const fs::path model = fs::path(testing::TempDir()) / "cantilever.yaml";
  {
    std::ofstream f(model);
    f << "rotor: {blades: 4, lock_number: 5.0, solidity: 0.1, lift_slope: 6.283185307179586, profile_drag: 0.01,\n"
         "        precone: 0.0, hub_radius: 0.0}\n"
         "blade: {structure: elastic, flap_stiffness: 0.0625, lag_stiffness: 0.0625, torsion_stiffness: 0.001,\n"
         "        coupling: 1.0, chord: 0.0785, mass_radius_of_gyration: 0.025, inertia_ratio: 0.0,\n"
         "        tension_torsion: 0.0, twist: 0.0, modes: {flap: 3, lag: 3, torsion: 1}}\n"
         "flight: {collective: 0.0, advance_ratio: 0.0}\n";
  }
  const RunResult r = rotor_cli("modes '" + model.string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_TRUE(j.contains("modes"));
  const double flap[] = {5.5850, 24.2733, 63.9668};
  int nflap = 0, nlag = 0;
  double last[3] = {-1, -1, -1};
  for (const json& m : j["modes"]) {
    const std::string field = m["field"];
    const int i = m["index"];
    const double f = m["frequency"];
    ASSERT_TRUE(m.contains("generalized_mass"));
    const int k = field == "lag" ? 0 : field == "flap" ? 1 : 2;
    EXPECT_GT(f, last[k]) << field << " not ascending";
    last[k] = f;
    if (field == "flap") {
      ++nflap;
      EXPECT_NEAR(f, flap[i - 1] / 4, 2e-5 * flap[i - 1]) << i;
    } else if (field == "lag") {
      ++nlag;
      EXPECT_NEAR(f, std::sqrt(flap[i - 1] * flap[i - 1] - 16) / 4, 3e-5 * flap[i - 1]) << i;
    } else {
      EXPECT_NEAR(f, std::sqrt(M_PI * M_PI / 4 * 0.001 / (0.025 * 0.025) + 1), 1e-6);
    }
  }
  EXPECT_EQ(nflap, 3);
  EXPECT_EQ(nlag, 3);
}

TEST(cli, hover_json_shape) {
  const RunResult r = rotor_cli("hover models/blades/hodges_ormiston_hover.yaml --set flight.collective=0.2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const json& e = j.at("equilibrium");
  for (const char* k : {"inflow", "thrust_coefficient", "collective", "iterations", "residual"})
    EXPECT_TRUE(e.contains(k)) << k;
  for (const char* k : {"flap", "lag", "torsion"}) EXPECT_TRUE(e.at("tip").contains(k)) << k;
  EXPECT_DOUBLE_EQ(e["collective"].get<double>(), 0.2);
  EXPECT_NEAR(2 * std::pow(e["inflow"].get<double>(), 2), e["thrust_coefficient"].get<double>(), 1e-12);
  ASSERT_EQ(j.at("modes").size(), 6u);
  std::set<std::string> labels;
  for (const json& m : j["modes"]) {
    for (const char* k : {"label", "real", "imag", "damping_ratio"}) EXPECT_TRUE(m.contains(k)) << k;
    labels.insert(m["label"].get<std::string>());
  }
  EXPECT_EQ(labels, (std::set<std::string>{"lag 1", "lag 2", "flap 1", "flap 2", "torsion 1", "torsion 2"}));
}

// No convergence: exit 1, the residual norm on stderr, and no numbers on stdout.
TEST(cli, hover_no_convergence_exits_1) {
  const RunResult r = rotor_cli("hover models/blades/hodges_ormiston_hover.yaml --set flight.collective=0.3 --max-newton 1 --json");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("residual"), std::string::npos) << r.err;
}

TEST(cli, sweep_writes_results_and_io_error_exits_4) {
  const fs::path dir = fs::path(testing::TempDir()) / ("rotor_sweep_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const RunResult r = rotor_cli("sweep models/blades/rigid_flap_lag.yaml --over flight.collective=0:0.2:0.1 "
                      "--out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("sweep 3/3"), std::string::npos);  // progress on stderr (one line per point: not a tty)
  EXPECT_TRUE(fs::exists(dir / "sweep.csv"));
  const json j = json::parse(std::ifstream(dir / "sweep.json"));
  ASSERT_EQ(j.at("points").size(), 3u);
  EXPECT_DOUBLE_EQ(j["points"][2]["equilibrium"]["collective"].get<double>(), 0.2);
  EXPECT_EQ(j["points"][1]["status"], "converged");
  std::ifstream csv(dir / "sweep.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("flight.collective,status,", 0), 0u);
  // plots when gnuplot is on the PATH (otherwise a warning)
  const bool gnuplot = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  if (gnuplot) {
    for (const char* png : {"damping.png", "frequency.png", "root_locus.png"})
      EXPECT_GT(fs::file_size(dir / png), 1000u) << png;
  }
  const RunResult bad = rotor_cli("sweep models/blades/rigid_flap_lag.yaml --over flight.collective=0:0.1:0.1 "
                        "--no-plot --out /proc/rotor_cannot_write_here");
  EXPECT_EQ(bad.code, 4) << bad.err;
  // --over syntax errors are usage errors (exit 2) with one line naming the option
  for (const char* over : {"flight.collective", "flight.collective=0:0.1", "flight.collective=0:0.1:0",
                           "flight.collective=0.2:0:0.1", "=0:1:0.5", "flight.collective=0:x:0.1"}) {
    const RunResult u = rotor_cli(std::string("sweep models/blades/rigid_flap_lag.yaml --over '") + over + "' --json");
    EXPECT_EQ(u.code, 2) << over << ": " << u.err;
    EXPECT_NE(u.err.find("--over"), std::string::npos) << u.err;
    EXPECT_TRUE(u.out.empty());
  }
  // --plot FILE.svg writes that one damping plot
  if (gnuplot) {
    const fs::path svg = dir / "damping_vs_collective.svg";
    const RunResult p = rotor_cli("sweep models/blades/rigid_flap_lag.yaml --over flight.collective=0:0.2:0.1 --plot '" +
                              svg.string() + "'");
    ASSERT_EQ(p.code, 0) << p.err;
    EXPECT_GT(fs::file_size(svg), 1000u);
  }
  fs::remove_all(dir);
}

// Issue 12 item 3a: a sweep over a structural damping ratio (a key inside a mapping). The rigid lag alone at zero
// collective without profile drag has no aerodynamic lag damping (hover.rigid_lag_damper_closed_form), so each
// point's lag damping ratio is the swept zeta itself and Re s = -1.5 zeta (nu_zeta = 1.5), to 1e-12.
TEST(cli, sweep_over_structural_damping) {
  const RunResult r = rotor_cli("sweep models/blades/rigid_flap_lag.yaml --set 'blade.modes={flap: 0, lag: 1, torsion: 0}' "
                            "--set rotor.profile_drag=0 --over blade.structural_damping.lag=0:0.2:0.1 --json --no-plot");
  ASSERT_EQ(r.code, 0) << r.err;
  const json points = json::parse(r.out).at("points");
  ASSERT_EQ(points.size(), 3u);
  for (const json& p : points) {
    const double zeta = p.at("value").get<double>();
    ASSERT_EQ(p.at("modes").size(), 1u);
    EXPECT_NEAR(p["modes"][0]["damping_ratio"].get<double>(), zeta, 1e-12);
    EXPECT_NEAR(p["modes"][0]["real"].get<double>(), -1.5 * zeta, 1e-12);
  }
}

// The hover analyses solve the momentum inflow: any other aero.inflow is a model error naming the key, not a
// silently ignored setting (also in a hover sweep).
TEST(cli, hover_refuses_other_inflow_models) {
  for (const char* inflow : {"prescribed --set aero.inflow_ratio=0.05", "none", "pitt_peters"}) {
    for (const char* cmd : {"hover", "sweep"}) {
      const std::string extra = std::string(cmd) == "sweep" ? " --over flight.collective=0:0.1:0.1 --json" : " --json";
      const RunResult r = rotor_cli(std::string(cmd) + " models/blades/hodges_ormiston_hover.yaml --set aero.inflow=" +
                                inflow + extra);
      EXPECT_EQ(r.code, 3) << cmd << " " << inflow << ": " << r.err;
      EXPECT_NE(r.err.find("key 'aero.inflow': the hover analyses use the momentum inflow"), std::string::npos) << r.err;
      EXPECT_TRUE(r.out.empty());
    }
  }
}

// A trim without a solution (seed-001 soft inplane beyond its propulsive-trim fold at mu = 0.42): exit 1, the
// residual on stderr, nothing on stdout.
TEST(cli, trim_without_solution_exits_1) {
  for (const char* cmd : {"trim", "floquet"}) {
    const RunResult r = rotor_cli(std::string(cmd) +
                              " models/blades/seed001_soft_inplane.yaml --set flight.advance_ratio=0.45 --json");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find("residual"), std::string::npos) << r.err;
  }
}

// Points run in parallel; the results are the same for any thread count (every point is computed on its own).
TEST(cli, sweep_results_do_not_depend_on_threads) {
  const fs::path dir = fs::path(testing::TempDir()) / ("rotor_sweep_threads_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string csv[2];
  for (int t = 1; t <= 2; ++t) {
    const fs::path file = dir / ("t" + std::to_string(t) + ".csv");
    const RunResult r = rotor_cli("sweep models/blades/seed001_soft_inplane.yaml --set blade.modes.torsion=1 "
                              "--over flight.advance_ratio=0.1:0.3:0.1 --threads " + std::to_string(t) +
                              " --csv '" + file.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream f(file);
    csv[t - 1].assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  EXPECT_GT(csv[0].size(), 200u);
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_NE(csv[0].find("\n0.2,converged,"), std::string::npos) << csv[0];
  fs::remove_all(dir);
}

// flight.collective leaves the structure alone, so the sweep calibrates the blade once and shares it; every point
// is still exactly `rotor hover --set KEY=VALUE` with its own calibration (the same JSON, number for number).
TEST(cli, sweep_with_a_shared_blade_equals_the_points_alone) {
  const fs::path dir = fs::path(testing::TempDir()) / ("rotor_shared_" + std::to_string(::getpid()));
  const RunResult sweep = rotor_cli("sweep models/blades/hodges_ormiston_hover.yaml --over flight.collective=0.1:0.2:0.1 "
                                "--threads 2 --json --no-plot --out '" + dir.string() + "'");
  fs::remove_all(dir);
  ASSERT_EQ(sweep.code, 0) << sweep.err;
  const json points = json::parse(sweep.out).at("points");
  ASSERT_EQ(points.size(), 2u);
  for (const json& p : points) {
    const RunResult alone = rotor_cli("hover models/blades/hodges_ormiston_hover.yaml --set flight.collective=" +
                                  p.at("value").dump() + " --json");
    ASSERT_EQ(alone.code, 0) << alone.err;
    const json j = json::parse(alone.out);
    EXPECT_EQ(p.at("equilibrium"), j.at("equilibrium"));
    // every field of `rotor hover`'s modes, number for number (the sweep adds its tracking fields, analysis.md §3)
    ASSERT_EQ(p.at("modes").size(), j.at("modes").size());
    for (std::size_t k = 0; k < j.at("modes").size(); ++k)
      for (const auto& [name, value] : j.at("modes")[k].items()) EXPECT_EQ(p.at("modes")[k].at(name), value) << name;
  }
}

TEST(cli, info_lists_schemes_and_model) {
  const RunResult r = rotor_cli("info models/blades/hodges_ormiston_hover.yaml --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  bool found = false;
  for (const json& s : j.at("schemes")) found |= s == "hodges_dowell";
  EXPECT_TRUE(found);
  EXPECT_EQ(j.at("model").at("scheme"), "hodges_dowell");
  EXPECT_NEAR(j["model"]["blade"]["stiffness"]["flap"]["root_value"].get<double>(), 0.0146108794, 1e-9);
  EXPECT_EQ(rotor_cli("info").code, 0);
}

// units: SI (docs/model_format.md "Dimensional input"): rotor info lists the reference quantities, the derived Lock
// number and solidity and every converted value; a sweep over rotor.speed is a Campbell diagram in Hz. Reference:
// Wright et al. 1982 (reference/cases.md §3), omega sqrt(m R^4/EI) at lambda = Omega sqrt(m R^4/EI); the shipped
// model has sqrt(m R^4/EI) = 0.1 s, so rotor.speed 20, 40, 60 rad/s are lambda = 2, 4, 6. The air density is made
// negligible (gamma ~ 3e-11) and the section isotropic, so the hover frequencies are the beam's. Tolerance 1e-4
// relative: the table's 5 digits, and the hover eigenanalysis (Galerkin over 3 modes, 32 Gauss points) differs from
// the beam's own mode frequencies by up to 5e-5 (measured: flap 3 at lambda = 2, 31.13812 vs 31.13660 per rev); the
// beam's modes meet the table to 2e-5 (units.rotor_speed_reproduces_the_rotating_cantilever_in_hz).
TEST(cli, si_info_and_rotor_speed_sweep_in_hz) {
  const RunResult info = rotor_cli("info models/blades/uniform_cantilever_si.yaml --json");
  ASSERT_EQ(info.code, 0) << info.err;
  const json u = json::parse(info.out).at("model").at("units");
  EXPECT_EQ(u.at("system"), "SI");
  EXPECT_EQ(u.at("radius_m").get<double>(), 5.0);
  EXPECT_EQ(u.at("reference_mass_kg_per_m").get<double>(), 10.0);
  EXPECT_NEAR(u.at("lock_number").get<double>(), 3 * 1.225 * 2 * M_PI * 0.35 * 5 / 10, 1e-12);
  EXPECT_NEAR(u.at("solidity").get<double>(), 4 * 0.35 / (M_PI * 5), 1e-15);
  bool flap = false;
  for (const json& q : u.at("converted"))
    if (q.at("key") == "blade.flap_stiffness")
      flap = q.at("si").get<double>() == 625000 && q.at("unit") == "N m^2" && q.at("value").get<double>() == 0.0625;
  EXPECT_TRUE(flap);
  const RunResult text = rotor_cli("info models/blades/uniform_cantilever_si.yaml");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("blade.flap_stiffness: 625000 N m^2 -> 0.0625 (/ m0 Omega^2 R^4)"), std::string::npos)
      << text.out;

  const fs::path dir = fs::path(testing::TempDir()) / ("rotor_campbell_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const RunResult r = rotor_cli("sweep models/blades/uniform_cantilever_si.yaml --over rotor.speed=20:60:20 "
                            "--set rotor.air_density=1e-12 --set 'blade.modes={flap: 3, lag: 0, torsion: 0}' "
                            "--set blade.lag_stiffness=625000 --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(std::ifstream(dir / "sweep.json"));
  const double table[3][3] = {{4.1373, 22.6149, 62.2732}, {5.5850, 24.2733, 63.9668}, {7.3604, 26.8091, 66.6839}};
  ASSERT_EQ(j.at("points").size(), 3u);
  for (int p = 0; p < 3; ++p) {
    const json& point = j["points"][p];
    const double speed = point.at("rotor_speed_rad_per_s").get<double>();
    EXPECT_EQ(speed, 20.0 * (p + 1));
    std::vector<double> hz;
    for (const json& m : point.at("modes")) {
      EXPECT_NEAR(m.at("frequency_hz").get<double>(), m.at("imag").get<double>() * speed / (2 * M_PI), 1e-12);
      hz.push_back(m.at("frequency_hz").get<double>());
    }
    std::sort(hz.begin(), hz.end());
    ASSERT_EQ(hz.size(), 3u);
    for (int n = 0; n < 3; ++n) {
      const double reference = table[p][n] / 0.1 / (2 * M_PI);
      EXPECT_NEAR(hz[n], reference, 1e-4 * reference) << "speed " << speed << " mode " << n + 1;
    }
  }
  std::ifstream csv(dir / "sweep.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.substr(header.size() - 13), ",frequency_hz");
  std::ifstream gp(dir / "plot.gp");
  const std::string script((std::istreambuf_iterator<char>(gp)), {});
  EXPECT_NE(script.find("Campbell diagram"), std::string::npos);
  EXPECT_NE(script.find("title '1P'"), std::string::npos);
  EXPECT_NE(script.find("frequency (Hz)"), std::string::npos);
  fs::remove_all(dir);
  // A stiffness given by a frequency per rev stays per rev as the speed changes: the sweep says so.
  const fs::path by_frequency = fs::path(testing::TempDir()) / ("si_frequency_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ifstream in(kSrc + "/models/blades/uniform_cantilever_si.yaml");
    std::string model((std::istreambuf_iterator<char>(in)), {});
    model.replace(model.find("flap_stiffness: 625000"), 22, "flap_frequency: 1.4");
    std::ofstream(by_frequency) << model;
  }
  const RunResult held = rotor_cli("sweep '" + by_frequency.string() +
                               "' --over rotor.speed=20:40:20 --set 'blade.modes={flap: 1, lag: 0, torsion: 0}' --json");
  EXPECT_EQ(held.code, 0) << held.err;
  EXPECT_NE(held.err.find("rotor sweep: note: the flap stiffness is given by a frequency per rev, which stays fixed "
                          "per rev as rotor.speed changes"), std::string::npos) << held.err;
  EXPECT_EQ(r.err.find("rotor sweep: note:"), std::string::npos) << r.err;
  fs::remove(by_frequency);
  // A nondimensional model has no rotor speed to sweep: a model error, exit 3, one line.
  const RunResult nd = rotor_cli("sweep models/blades/rigid_flap_lag.yaml --over rotor.speed=20:40:20 --json");
  EXPECT_EQ(nd.code, 3) << nd.err;
  EXPECT_NE(nd.err.find("key 'rotor.speed': only with units: SI"), std::string::npos) << nd.err;
}

// Issue 11, items 5-7 in the sweep files: every row says its frame (rotating for the single blade, fixed for the
// multiblade rotor) and gives the rotating-frame frequency and damping ratio, the two real roots of the overdamped
// Lock-20 flap are one real pair (real_pair a and b, labels "flap 1 real a/b", not "flap 1" and "flap 2"), and the
// tracking columns (overlap with the previous point, ambiguous) are there, in the JSON too. The rotating-frame
// values of a multiblade mode reproduce its fixed-frame Re s (the same exponent, another frequency).
TEST(cli, sweep_marks_frames_real_pairs_and_tracking) {
  const fs::path dir = fs::path(testing::TempDir()) / ("rotor_sweep_frames_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto rows_of = [](const fs::path& file) {
    std::ifstream f(file);
    std::vector<std::vector<std::string>> rows;
    for (std::string line; std::getline(f, line);) {
      std::vector<std::string> cells;
      std::string cell;
      std::stringstream ss(line);
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
      if (!line.empty() && line.back() == ',') cells.push_back("");
      rows.push_back(cells);
    }
    return rows;
  };
  const std::vector<std::string> tail = {"frame", "real_pair", "multiplier_sign", "mixed", "frequency_rotating",
                                         "damping_ratio_rotating", "overlap", "ambiguous"};
  const RunResult h = rotor_cli("sweep models/blades/rigid_flap_lag.yaml --set rotor.lock_number=20 --set "
                            "blade.flap_frequency=1.0 --over flight.collective=0:0.05:0.05 --json --csv '" +
                            (dir / "hover.csv").string() + "'");
  ASSERT_EQ(h.code, 0) << h.err;
  auto rows = rows_of(dir / "hover.csv");
  ASSERT_EQ(rows.size(), 7u);  // header, 2 points x (lag 1, flap 1 real a, flap 1 real b)
  ASSERT_EQ(rows[0].size(), 20u);
  EXPECT_EQ(std::vector<std::string>(rows[0].end() - 8, rows[0].end()), tail);
  std::set<std::string> labels, members;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), 20u) << r;
    EXPECT_EQ(rows[r][12], "rotating");
    EXPECT_EQ(rows[r][16], rows[r][10]);  // rotating frame: the same frequency and damping ratio
    EXPECT_EQ(rows[r][17], rows[r][11]);
    EXPECT_EQ(rows[r][19], "0");
    EXPECT_EQ(rows[r][15], "0");  // not mixed
    EXPECT_EQ(rows[r][18].empty(), r <= 3) << r;  // an overlap from the second point on
    labels.insert(rows[r][8]);
    if (!rows[r][13].empty()) members.insert(rows[r][13]);
  }
  EXPECT_EQ(labels, (std::set<std::string>{"lag 1", "flap 1 real a", "flap 1 real b"}));
  EXPECT_EQ(members, (std::set<std::string>{"a", "b"}));
  const json j = json::parse(h.out);
  EXPECT_EQ(j["points"][1]["ambiguous"], false);
  EXPECT_EQ(j["points"][1]["modes"][0]["frame"], "rotating");
  EXPECT_TRUE(j["points"][1]["modes"][0].contains("overlap"));

  const RunResult m = rotor_cli("sweep models/blades/rigid_flap_lag.yaml --set analysis.frame=multiblade --set "
                            "flight.shaft_angle=0 --set blade.lag_frequency=0.7 --over flight.advance_ratio=0.1:0.15:0.05 "
                            "--csv '" + (dir / "mb.csv").string() + "'");
  ASSERT_EQ(m.code, 0) << m.err;
  rows = rows_of(dir / "mb.csv");
  ASSERT_GT(rows.size(), 2u);
  bool regressing = false;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), 20u) << r;
    EXPECT_EQ(rows[r][12], "fixed");
    const double re = std::stod(rows[r][9]), wr = std::stod(rows[r][16]), zr = std::stod(rows[r][17]);
    EXPECT_NEAR(zr, -re / std::hypot(re, wr), 1e-12) << rows[r][8];
    if (rows[r][8] == "lag 1 regressing") {
      regressing = true;
      EXPECT_NEAR(wr, 1 - std::stod(rows[r][10]), 1e-12);  // below 1/rev: omega_R = 1 - omega_F
    }
  }
  EXPECT_TRUE(regressing);
}

// rotor loads (docs/loads.md §5): the Output contract of issue #14 (root_loads and hub_loads, each Fx..Mz with
// cos and sin of n = 0 .. H, sin[0] = 0), the hub thrust against the trim's C_T, --csv rows, --out files equal to
// --json, usage and I/O errors; rotor sweep --loads writes loads.csv and the loads in sweep.json.
TEST(cli, loads_contract_csv_out_and_sweep) {
  const auto slurp = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const std::string model = "loads models/blades/seed001_soft_inplane.yaml --set analysis.harmonics=4 ";
  const RunResult r = rotor_cli(model + "--stations 0.5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* k : {"trim", "response", "warnings", "root_loads", "hub_loads", "root_loads_modal",
                        "sectional_loads", "vibration_index", "loads"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* q : {"root_loads", "hub_loads"})
    for (const char* c : {"Fx", "Fy", "Fz", "Mx", "My", "Mz"}) {
      const json& h = j.at(q).at(c);
      ASSERT_EQ(h.at("cos").size(), 5u) << q << " " << c;
      ASSERT_EQ(h.at("sin").size(), 5u) << q << " " << c;
      EXPECT_EQ(h["sin"][0].get<double>(), 0.0);
    }
  // three blades: C_T = (3 sigma a / gamma) <F_z> / b (forward_flight.md §1), sigma = 0.1, a = 2 pi, gamma = 5
  const double kappa = 3 * 0.1 * 2 * std::numbers::pi / 5.0;
  EXPECT_NEAR(kappa * j["hub_loads"]["Fz"]["cos"][0].get<double>() / 3, j["trim"]["thrust_coefficient"].get<double>(),
              1e-10);
  ASSERT_EQ(j["sectional_loads"].size(), 1u);
  EXPECT_EQ(j["sectional_loads"][0]["x"].get<double>(), 0.5);
  EXPECT_FALSE(j["vibration_index"]["fixed"]["value"].is_null());
  EXPECT_EQ(j["loads"]["blades"].get<int>(), 3);
  // CSV: header and one row per quantity, component and harmonic: root 6, modal 3, hub 6, station 6 + 3
  const RunResult c = rotor_cli(model + "--stations 0.5 --csv");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(c.out.rfind("quantity,x,component,harmonic,cos,sin,amplitude\n", 0), 0u);
  EXPECT_EQ(lines(c.out), 1 + (6 + 3 + 6 + 6 + 3) * 5);
  // --out: the same JSON and CSV in files
  const fs::path dir = fs::path(testing::TempDir()) / ("rotor_loads_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const RunResult o = rotor_cli(model + "--stations 0.5 --json --out '" + dir.string() + "'");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(json::parse(std::ifstream(dir / "loads.json")), j);
  EXPECT_EQ(slurp(dir / "loads.csv"), c.out);
  // usage (2) and I/O (4) errors, nothing on stdout
  for (const char* bad : {"--stations 1.5", "--stations -0.1", "--rotating-weights 1,2", "--fixed-weights 1,1,1,1,1,-1",
                          "--json --csv"}) {
    const RunResult u = rotor_cli(model + bad);
    EXPECT_EQ(u.code, 2) << bad << ": " << u.err;
    EXPECT_TRUE(u.out.empty()) << bad;
  }
  const RunResult io = rotor_cli(model + "--out /proc/rotor_cannot_write_here");
  EXPECT_EQ(io.code, 4) << io.err;
  // rotor sweep --loads
  const fs::path sdir = dir / "sweep";
  const RunResult s = rotor_cli("sweep models/blades/seed001_soft_inplane.yaml --set analysis.harmonics=4 "
                            "--over flight.advance_ratio=0.1:0.2:0.1 --loads --no-plot --out '" + sdir.string() + "'");
  ASSERT_EQ(s.code, 0) << s.err;
  const std::string lc = slurp(sdir / "loads.csv");
  EXPECT_EQ(lc.rfind("flight.advance_ratio,status,quantity,x,component,harmonic,cos,sin,amplitude\n", 0), 0u) << lc;
  EXPECT_EQ(lines(lc), 1 + 2 * (6 + 3 + 6) * 5);
  const json sj = json::parse(std::ifstream(sdir / "sweep.json"));
  EXPECT_EQ(sj["points"][1]["hub_loads"], json::parse(rotor_cli(model + "--set flight.advance_ratio=0.2 --json").out)["hub_loads"]);
  const RunResult hover = rotor_cli("sweep models/blades/rigid_flap_lag.yaml --over flight.collective=0:0.1:0.1 --loads --json");
  EXPECT_EQ(hover.code, 2) << hover.err;
  fs::remove_all(dir);
}

// A smart spring's damping, mass and switching are not in the load integration (docs/loads.md §7): rotor loads
// refuses the model (exit 3, naming the device) and rotor sweep --loads the sweep (exit 2), rather than printing
// loads without the device.
TEST(cli, loads_refuse_smart_springs) {
  const RunResult r = rotor_cli("loads models/blades/smart_spring_case1.yaml --set flight.collective=0.2");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("actuation.smart_spring[0]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not include smart-spring devices"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  const RunResult s = rotor_cli("sweep models/blades/smart_spring_case1.yaml --over flight.collective=0.1:0.2:0.1 --loads "
                            "--json --no-plot");
  EXPECT_EQ(s.code, 2) << s.err;
  EXPECT_NE(s.err.find("smart-spring"), std::string::npos) << s.err;
  // duty 1 with stiffness 0: the device adds nothing, the loads run
  const RunResult z = rotor_cli("loads models/blades/smart_spring_case1.yaml --set flight.collective=0.2 "
                            "--set actuation.smart_spring.0.stiffness=0 --json");
  EXPECT_EQ(z.code, 0) << z.err;
}
