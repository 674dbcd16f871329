// Hover benchmarks (issue: runtime): the time of `rotor modes` (calibration, rotating FE modes, basis) and of one
// `rotor hover` point (equilibrium by Newton with continuation + eigenanalysis) for the Hodges-Ormiston
// hypothetical blade at collective 0.3, with 2 and with 6 modes per field. Not a test: asserts nothing.
#include <benchmark/benchmark.h>

#include <string>

#include "rotor/blade/blade.hpp"
#include "rotor/analysis/hover.hpp"
#include "rotor/model/model.hpp"

namespace {

const std::string kModel = std::string(ROTOR_SOURCE_DIR) + "/models/blades/hodges_ormiston_hover.yaml";

rotor::Model model(int modes) {
  const std::string n = std::to_string(modes);
  return rotor::load_model(kModel, {"blade.modes.flap=" + n, "blade.modes.lag=" + n, "blade.modes.torsion=" + n,
                                    "flight.collective=0.3"});
}

void BM_modes(benchmark::State& state) {
  const rotor::Model m = model(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    rotor::BladeSystem blade(m);
    benchmark::DoNotOptimize(rotor::uncoupled_modes(blade).size());
  }
}
BENCHMARK(BM_modes)->Arg(2)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_hover_point(benchmark::State& state) {
  const rotor::Model m = model(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    rotor::BladeSystem blade(m);
    const rotor::HoverEquilibrium eq = rotor::solve_hover(blade);
    if (eq.status != rotor::SolveStatus::converged) {
      state.SkipWithError("hover did not converge");
      break;
    }
    benchmark::DoNotOptimize(rotor::hover_modes(blade, eq).size());
  }
}
BENCHMARK(BM_hover_point)->Arg(2)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
