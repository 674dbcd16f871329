// The immutable blade and its operating point (rotor/blade/blade.hpp, docs/analysis.md §1): the analyses do not
// change the blade, a BladeSystem sharing another's calibration gives exactly its results, and one blade serves
// several threads at once. Tests `operating_point.*`.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "rotor/analysis/forward.hpp"
#include "rotor/analysis/hover.hpp"
#include "rotor/blade/blade.hpp"
#include "rotor/model/model.hpp"

namespace {

using namespace rotor;

const std::string kDir = std::string(ROTOR_SOURCE_DIR) + "/models/blades/";

Model seed001(double mu) { return load_model(kDir + "seed001_soft_inplane.yaml", {"flight.advance_ratio=" + std::to_string(mu)}); }

// Trim + Floquet of one point: the trim controls and every exponent, for exact comparison.
std::vector<double> forward_numbers(const BladeSystem& blade) {
  const ForwardSolution s = solve_forward(blade);
  EXPECT_EQ(s.status, SolveStatus::converged) << s.message;
  std::vector<double> out{s.trim.theta_0, s.trim.theta_1c, s.trim.theta_1s, s.trim.shaft_angle, s.trim.inflow,
                          s.residual};
  for (const FloquetMode& m : forward_floquet(blade, s).modes) {
    out.push_back(m.exponent.real());
    out.push_back(m.exponent.imag());
  }
  return out;
}

TEST(operating_point, structural_keys) {
  for (const char* k : {"flight.advance_ratio", "flight.collective", "flight.theta_1c", "flight.shaft_angle",
                        "flight.trim", "aero.inflow", "aero.inflow_ratio", "analysis.harmonics", "analysis.frame",
                        "analysis.floquet_method", "analysis.multiblade_equations", "rotor.blades"})
    EXPECT_FALSE(changes_structure(k)) << k;
  for (const char* k : {"blade.lag_frequency", "blade.modes.flap", "blade.twist", "blade.sections[0].mass",
                        "rotor.lock_number", "rotor.precone", "rotor.hub_radius", "analysis.scheme", "flightx.mu",
                        "unknown"})
    EXPECT_TRUE(changes_structure(k)) << k;
}

// A blade for mu = 0.3 sharing the calibration made at mu = 0.05 gives bit for bit what its own calibration gives,
// and really shares it (the same mode shapes, not a copy).
TEST(operating_point, shared_calibration_gives_identical_results) {
  const BladeSystem calibrated(seed001(0.05));
  const BladeSystem own(seed001(0.3));
  const BladeSystem shared(calibrated, seed001(0.3));
  EXPECT_EQ(&shared.modes(), &calibrated.modes());
  EXPECT_EQ(&shared.assembler(), &calibrated.assembler());
  EXPECT_EQ(shared.model().flight.advance_ratio, 0.3);
  EXPECT_EQ(forward_numbers(shared), forward_numbers(own));
  // aero.reversed_flow is not structural: the shared blade reads it from its own model (the residual and tangents
  // at psi = 4.4, where the region covers x < 0.29, bit for bit those of the blade calibrated with it).
  const Model rev =
      load_model(kDir + "seed001_soft_inplane.yaml", {"flight.advance_ratio=0.3", "aero.reversed_flow=true"});
  const BladeSystem own_rev(rev), shared_rev(calibrated, rev);
  const OperatingPoint op = initial_operating_point(rev);
  Eigen::VectorXd q(own_rev.size());
  for (int i = 0; i < q.size(); ++i) q[i] = 0.01 * std::cos(1.0 + i);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(q.size());
  EXPECT_EQ(shared_rev.residual(op, 4.4, q, z, z), own_rev.residual(op, 4.4, q, z, z));
  EXPECT_EQ(shared_rev.tangents(op, 4.4, q, z, z).damping, own_rev.tangents(op, 4.4, q, z, z).damping);
  EXPECT_NE(shared_rev.residual(op, 4.4, q, z, z), shared.residual(op, 4.4, q, z, z));
}

// The analyses leave the blade as it was: solving again gives the same numbers, and the hover modes are those of
// the equilibrium's operating point whatever was solved in between.
TEST(operating_point, analyses_do_not_change_the_blade) {
  const BladeSystem blade(load_model(kDir + "hodges_ormiston_hover.yaml", {"flight.collective=0.3"}));
  const HoverEquilibrium eq = solve_hover(blade);
  ASSERT_EQ(eq.status, SolveStatus::converged) << eq.message;
  EXPECT_EQ(eq.operating_point.collective, eq.collective);
  EXPECT_EQ(eq.operating_point.inflow, eq.inflow);
  const std::vector<HoverMode> modes = hover_modes(blade, eq);
  const BladeSystem lower(blade, load_model(kDir + "hodges_ormiston_hover.yaml", {"flight.collective=0.1"}));
  const HoverEquilibrium other = solve_hover(lower);  // the same calibration, another collective
  ASSERT_EQ(other.status, SolveStatus::converged) << other.message;
  EXPECT_NE(other.collective, eq.collective);
  const std::vector<HoverMode> again = hover_modes(blade, eq);
  ASSERT_EQ(again.size(), modes.size());
  for (std::size_t i = 0; i < modes.size(); ++i) EXPECT_EQ(again[i].exponent, modes[i].exponent) << modes[i].label;
  const HoverEquilibrium eq2 = solve_hover(blade);
  EXPECT_EQ(eq2.q, eq.q);
  EXPECT_EQ(eq2.inflow, eq.inflow);
}

// One calibrated blade, two threads, four advance ratios: the results equal the sequential ones exactly (no state,
// no caches in the blade).
TEST(operating_point, threads_share_one_blade) {
  const BladeSystem calibrated(seed001(0.05));
  const std::vector<double> mus{0.1, 0.2, 0.3, 0.35};
  std::vector<std::vector<double>> sequential, parallel(mus.size());
  for (double mu : mus) sequential.push_back(forward_numbers(BladeSystem(calibrated, seed001(mu))));
  auto work = [&](std::size_t first) {
    for (std::size_t i = first; i < mus.size(); i += 2)
      parallel[i] = forward_numbers(BladeSystem(calibrated, seed001(mus[i])));
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  for (std::size_t i = 0; i < mus.size(); ++i) EXPECT_EQ(parallel[i], sequential[i]) << "mu " << mus[i];
}

}  // namespace
