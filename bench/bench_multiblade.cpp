// Multiblade benchmark (docs/multiblade.md §6): one stability point of the seed-001 soft-inplane rotor (3 blades, 2
// modes per field, propulsive trim at mu = 0.3) in the fixed frame with Pitt-Peters inflow (39 states, period
// 2 pi/3), against the single-blade point (12 states, period 2 pi). Each point is blade + trim + stability, as
// `rotor floquet` runs it; the *_stability benchmarks time the stability phase alone about a fixed trim.
// Target: the multiblade point under 4x the single-blade point.
#include <benchmark/benchmark.h>

#include <string>

#include "rotor/blade/blade.hpp"
#include "rotor/analysis/forward.hpp"
#include "rotor/model/model.hpp"
#include "rotor/rotor/multiblade.hpp"

namespace {

const std::string kModel = std::string(ROTOR_SOURCE_DIR) + "/models/blades/seed001_soft_inplane.yaml";
const std::vector<std::string> kMultiblade = {"analysis.frame=multiblade", "aero.inflow=pitt_peters"};

double single_point() {
  rotor::BladeSystem blade(rotor::load_model(kModel));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  return rotor::forward_floquet(blade, s).modes.front().exponent.real();
}

double multiblade_point(rotor::FloquetMethod method) {
  rotor::BladeSystem blade(rotor::load_model(kModel, kMultiblade));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  const rotor::MultibladeSystem sys(blade, s);
  return rotor::multiblade_stability(sys, rotor::layout_of(blade), method).modes.front().exponent.real();
}

void BM_single_blade_point(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(single_point());
}
BENCHMARK(BM_single_blade_point)->Unit(benchmark::kMillisecond);

void BM_multiblade_point_39_states(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(multiblade_point(rotor::FloquetMethod::floquet));
}
BENCHMARK(BM_multiblade_point_39_states)->Unit(benchmark::kMillisecond);

void BM_multiblade_point_constant_coefficient(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(multiblade_point(rotor::FloquetMethod::constant_coefficient));
}
BENCHMARK(BM_multiblade_point_constant_coefficient)->Unit(benchmark::kMillisecond);

void BM_single_blade_stability(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(kModel));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  for (auto _ : state) benchmark::DoNotOptimize(rotor::forward_floquet(blade, s).modes.size());
}
BENCHMARK(BM_single_blade_stability)->Unit(benchmark::kMillisecond);

// Sampling the tangents, hub-load tangents and inflow derivatives about the orbit, then Floquet over 2 pi/3.
void BM_multiblade_stability_39_states(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(kModel, kMultiblade));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  for (auto _ : state) {
    const rotor::MultibladeSystem sys(blade, s);
    benchmark::DoNotOptimize(
        rotor::multiblade_stability(sys, rotor::layout_of(blade), rotor::FloquetMethod::floquet).modes.size());
  }
}
BENCHMARK(BM_multiblade_stability_39_states)->Unit(benchmark::kMillisecond);

// The Floquet integration alone (the sampled system given).
void BM_multiblade_floquet_only_39_states(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(kModel, kMultiblade));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  const rotor::MultibladeSystem sys(blade, s);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        rotor::multiblade_stability(sys, rotor::layout_of(blade), rotor::FloquetMethod::floquet).modes.size());
}
BENCHMARK(BM_multiblade_floquet_only_39_states)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
