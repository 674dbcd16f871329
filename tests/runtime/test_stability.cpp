// One stability result for both frames (rotor/rotor/stability.hpp) and the analyses' preconditions as library
// calls. Tests `stability.*`.
#include <gtest/gtest.h>

#include <string>

#include "rotor/analysis/forward.hpp"
#include "rotor/analysis/hover.hpp"
#include "rotor/blade/blade.hpp"
#include "rotor/model/model.hpp"
#include "rotor/rotor/multiblade.hpp"
#include "rotor/rotor/stability.hpp"

namespace {

using namespace rotor;

const std::string kModel = std::string(ROTOR_SOURCE_DIR) + "/models/blades/seed001_soft_inplane.yaml";

// The single-blade frame: exactly forward_floquet's modes, energy shares, steps and refinement change.
TEST(stability, single_blade_result_is_the_floquet_result) {
  const BladeSystem blade(load_model(kModel, {"flight.advance_ratio=0.3"}));
  const ForwardSolution s = solve_forward(blade);
  ASSERT_TRUE(s.ok()) << s.message;
  const FloquetResult f = forward_floquet(blade, s);
  const StabilityResult r = stability(blade, s);
  ASSERT_TRUE(f.ok() && r.ok()) << r.message;
  EXPECT_EQ(r.frame, Frame::single_blade);
  EXPECT_EQ(r.states, 2 * blade.size());
  EXPECT_EQ(r.steps, f.steps);
  EXPECT_EQ(r.refinement_change, f.refinement_change);
  ASSERT_EQ(r.modes.size(), f.modes.size());
  for (std::size_t i = 0; i < f.modes.size(); ++i) {
    EXPECT_EQ(r.modes[i].label, f.modes[i].label);
    EXPECT_EQ(r.modes[i].exponent, f.modes[i].exponent);
    EXPECT_TRUE(r.modes[i].group.empty());
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.modes[i].share[k], f.modes[i].energy_share[k]);
    EXPECT_EQ(r.modes[i].share[3], 0.0);
  }
}

// The multiblade frame with dynamic inflow: exactly multiblade_stability's result.
TEST(stability, multiblade_result_is_the_multiblade_result) {
  const BladeSystem blade(
      load_model(kModel, {"flight.advance_ratio=0.3", "analysis.frame=multiblade", "aero.inflow=pitt_peters"}));
  const ForwardSolution s = solve_forward(blade);
  ASSERT_TRUE(s.ok()) << s.message;
  const MultibladeSystem sys(blade, s);
  const MultibladeResult m = multiblade_stability(sys, layout_of(blade), FloquetMethod::floquet);
  const StabilityResult r = stability(blade, s);
  ASSERT_TRUE(m.ok() && r.ok()) << r.message;
  EXPECT_EQ(r.frame, Frame::multiblade);
  EXPECT_EQ(r.states, 39);
  EXPECT_EQ(r.inflow_states, 3);
  EXPECT_EQ(r.blades, 3);
  EXPECT_EQ(r.period, m.period);
  ASSERT_EQ(r.modes.size(), m.modes.size());
  for (std::size_t i = 0; i < m.modes.size(); ++i) {
    EXPECT_EQ(r.modes[i].label, m.modes[i].label);
    EXPECT_EQ(r.modes[i].group, m.modes[i].group);
    EXPECT_EQ(r.modes[i].exponent, m.modes[i].exponent);
    EXPECT_EQ(r.modes[i].share, m.modes[i].share);
  }
}

TEST(stability, preconditions_are_library_model_errors) {
  EXPECT_EQ(hover_model_error(load_model(kModel, {"flight.advance_ratio=0"})), "");
  EXPECT_EQ(hover_model_error(load_model(kModel, {"flight.advance_ratio=0.3"})),
            kModel + ": key 'flight.advance_ratio': the hover analyses need advance_ratio 0, got 0.3 (use rotor trim "
                     "or rotor floquet)");
  EXPECT_EQ(hover_model_error(load_model(kModel, {"flight.advance_ratio=0", "aero.inflow=prescribed",
                                                  "aero.inflow_ratio=0.05"}))
                .rfind(kModel + ": key 'aero.inflow': ", 0),
            0u);
  EXPECT_EQ(stability_model_error(load_model(kModel)), "");
  EXPECT_EQ(stability_model_error(load_model(kModel, {"aero.inflow=pitt_peters"})),
            kModel + ": key 'aero.inflow': pitt_peters inflow couples the blades through the rotor loads; it needs "
                     "analysis.frame: multiblade");
  EXPECT_EQ(stability_model_error(load_model(kModel, {"aero.inflow=pitt_peters", "analysis.frame=multiblade"})), "");
}

}  // namespace
