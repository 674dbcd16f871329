// Loads benchmark (docs/loads.md): the loads of one trimmed point of the seed-001 soft-inplane blade (2 modes per
// field, propulsive trim at mu = 0.3, H = 4): the trim alone, the loads alone (root, hub and three stations on the
// converged orbit), and both; and one harmonic-control optimisation (issue #14 item 4) on the same point: the
// T-matrix of two 3/rev and 4/rev flap forces near the tip (sensitivity from the harmonic-balance tangents, the
// loads along it), the least squares and the re-solved response at the optimum.
#include <benchmark/benchmark.h>

#include <string>

#include "rotor/analysis/forward.hpp"
#include "rotor/analysis/loads.hpp"
#include "rotor/blade/blade.hpp"
#include "rotor/control/hhc.hpp"
#include "rotor/model/model.hpp"

namespace {

const std::string kModel = std::string(ROTOR_SOURCE_DIR) + "/models/blades/seed001_soft_inplane.yaml";

rotor::LoadsOptions options() {
  rotor::LoadsOptions o;
  o.stations = {0.25, 0.5, 0.75};
  return o;
}

void BM_trim_of_the_point(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(kModel));
  for (auto _ : state) benchmark::DoNotOptimize(rotor::solve_forward(blade).residual);
}
BENCHMARK(BM_trim_of_the_point)->Unit(benchmark::kMillisecond);

void BM_loads_on_the_orbit(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(kModel));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  const rotor::LoadsOptions o = options();
  for (auto _ : state) benchmark::DoNotOptimize(rotor::compute_loads(blade, s, o).indices.fixed);
}
BENCHMARK(BM_loads_on_the_orbit)->Unit(benchmark::kMillisecond);

void BM_loads_of_a_trimmed_point(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(kModel));
  const rotor::LoadsOptions o = options();
  for (auto _ : state) {
    const rotor::ForwardSolution s = rotor::solve_forward(blade);
    benchmark::DoNotOptimize(rotor::compute_loads(blade, s, o).indices.fixed);
  }
}
BENCHMARK(BM_loads_of_a_trimmed_point)->Unit(benchmark::kMillisecond);

void BM_harmonic_control_optimisation(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(
      kModel, {"actuation.harmonic_loads=[{component: flap, span: [0.8, 0.9], amplitude: 0, harmonic: 3}, "
               "{component: flap, span: [0.8, 0.9], amplitude: 0, harmonic: 4}]"}));
  const rotor::ForwardSolution s = rotor::solve_trimmed(blade);
  rotor::HhcOptions o;
  o.controls = {0, 1};
  for (auto _ : state) benchmark::DoNotOptimize(rotor::harmonic_control(blade, s, o).achieved);
}
BENCHMARK(BM_harmonic_control_optimisation)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
